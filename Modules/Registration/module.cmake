foldfree_module(Registration
  DOCUMENTATION "ITK integration: FoldoverFreeRBFTransform (an itk::Transform holding the Core composite map),
FoldoverFreeLandmarkWarpImageFilter (warped image, displacement field, analytic Jacobian determinant), Jacobian and
fold analysis of any displacement field (central differences and the digital-diffeomorphism test, SDlogJ), the
inverse map, and the map as an ITK transform file (the landmark and JSON transform files are Core's)."
  DEPENDS Core
  EXTERNAL ITK nlohmann_json
  COMPONENTS_ITK
    ITKCommon
    ITKTransform
    ITKImageFunction
    ITKImageGrid
    ITKDisplacementField
    ITKImageGradient
    ITKIOImageBase
    ITKIONIFTI
    ITKIOMeta
    ITKIONRRD
    ITKIOPNG
    ITKIOTransformBase
    ITKIOTransformHDF5
    ITKIOTransformInsightLegacy
    ITKIOTransformMatlab)
