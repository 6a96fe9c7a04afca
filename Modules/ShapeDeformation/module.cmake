foldfree_module(ShapeDeformation
  DOCUMENTATION "Topology-preserving 2-D shape and image deformation (thesis Ch. 5): the local/global scheme with
positive-Jacobian bounds in the local step (alpha scaling, Eq. 5.3, or rotation and stretch bounds of the polar
decomposition, Eq. 5.4), a discrete Hodge decomposition that makes the gradient fields integrable (Eq. 5.7-5.9), the
reconstruction of Eq. 5.10 without positional constraints, and the ARAP and eigenvalue-clamping baselines; its ITK part
deforms images and binary shapes (backward mapping) and holds the image and video magnifier of Sec. 5.3."
  DEPENDS Core Registration Parameterization
  EXTERNAL CHOLMOD CGAL ITK
  COMPONENTS_ITK
    ITKCommon
    ITKImageFunction
    ITKPath)
