#ifndef itkFoldoverFreeLandmarkWarpImageFilter_h
#define itkFoldoverFreeLandmarkWarpImageFilter_h

#include "itkFoldoverFreeRBFTransform.h"

#include "ffDigitalDiffeomorphism.h"

#include "itkImage.h"
#include "itkImageToImageFilter.h"
#include "itkInterpolateImageFunction.h"
#include "itkVector.h"

#include <mutex>
#include <vector>

namespace itk
{

/** \class FoldoverFreeLandmarkWarpImageFilter
 * \brief Warps the moving image onto landmarks with a map whose Jacobian determinant is positive at every output
 * voxel (FoldFree's iterative RBF deformation, thesis Sec. 4.2).
 *
 * ITK's convention: the map T goes from the output (fixed) space to the moving space, constraints C^(0) are the
 * fixed landmarks and C* the moving landmarks, and output(x) = moving(T(x)). The solve certifies the whole box of the
 * output grid (one voxel of margin) with foldfree::CellCertificate: det J > 0 at every point of it, not only at the
 * voxel centres, and bounded distortion; it does not depend on the number of voxels. The composite map is then
 * evaluated once per output voxel; the Jacobian-determinant output is its analytic det J (chain rule). The written
 * field is measured afterwards by finite differences (central and the strict stencils); see RepairDigitalFolds.
 *
 * Outputs: 0 the warped image; 1 the displacement field u(x) = T(x) - x in LPS mm on the output grid (ITK's
 * convention, usable as itk::DisplacementFieldTransform); 2 the Jacobian determinant det dT/dx.
 * The output grid is the reference image's (SetReferenceImage, UseReferenceImageOn) or origin/spacing/size/
 * direction set explicitly; by default the moving image's own.
 *
 * The whole output is computed at once; the iteration runs on TBB threads and reports progress, the resampling runs
 * on ITK's threads.
 * \ingroup FoldFreeRegistration
 */
template <typename TInputImage, typename TOutputImage = TInputImage, typename TFieldValueType = float>
class ITK_TEMPLATE_EXPORT FoldoverFreeLandmarkWarpImageFilter : public ImageToImageFilter<TInputImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(FoldoverFreeLandmarkWarpImageFilter);

  using Self = FoldoverFreeLandmarkWarpImageFilter;
  using Superclass = ImageToImageFilter<TInputImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self) itkTypeMacro(FoldoverFreeLandmarkWarpImageFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;

  using InputImageType = TInputImage;
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename TOutputImage::PixelType;
  using RegionType = typename TOutputImage::RegionType;
  using SizeType = typename TOutputImage::SizeType;
  using IndexType = typename TOutputImage::IndexType;
  using PointType = typename TOutputImage::PointType;
  using SpacingType = typename TOutputImage::SpacingType;
  using DirectionType = typename TOutputImage::DirectionType;
  using DisplacementFieldType = Image<Vector<TFieldValueType, ImageDimension>, ImageDimension>;
  using JacobianImageType = Image<TFieldValueType, ImageDimension>;
  using TransformType = FoldoverFreeRBFTransform<double, ImageDimension>;
  using InterpolatorType = InterpolateImageFunction<InputImageType, double>;
  using LandmarkContainer = std::vector<PointType>;
  using OptionsType = foldfree::FoldoverFreeDeformationOptions;
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;

  /** The moving image (input 0). */
  void
  SetMovingImage(const InputImageType * image)
  {
    this->SetInput(image);
  }

  /** Landmarks in the output (fixed) space and where each must map to in the moving image (physical LPS). */
  void
  SetFixedLandmarks(const LandmarkContainer & landmarks);
  void
  SetMovingLandmarks(const LandmarkContainer & landmarks);
  const LandmarkContainer &
  GetFixedLandmarks() const
  {
    return m_FixedLandmarks;
  }
  const LandmarkContainer &
  GetMovingLandmarks() const
  {
    return m_MovingLandmarks;
  }

  /** Kernel, safety factor, iteration limit, rerouting, observer. A Tolerance <= 0 (the default) means 1e-3 of the
   * smallest output spacing. The filter's default options have the cell certificate on (Certificate.Enabled); an empty
   * certificate domain means the output grid's box with a voxel of margin. */
  void
  SetOptions(const OptionsType & options);
  const OptionsType &
  GetOptions() const
  {
    return m_Options;
  }

  /** Default: itk::LinearInterpolateImageFunction. Use NearestNeighborInterpolateImageFunction for label maps. */
  itkSetObjectMacro(Interpolator, InterpolatorType);
  itkGetModifiableObjectMacro(Interpolator, InterpolatorType);

  /** Value of output voxels that map outside the moving image. */
  itkSetMacro(DefaultPixelValue, OutputPixelType);
  itkGetConstReferenceMacro(DefaultPixelValue, OutputPixelType);

  /** The output grid, used when UseReferenceImage is off and the size is set (not zero). Default: the moving
   * image's grid. */
  itkSetMacro(OutputOrigin, PointType);
  itkGetConstReferenceMacro(OutputOrigin, PointType);
  itkSetMacro(OutputSpacing, SpacingType);
  itkGetConstReferenceMacro(OutputSpacing, SpacingType);
  itkSetMacro(OutputDirection, DirectionType);
  itkGetConstReferenceMacro(OutputDirection, DirectionType);
  itkSetMacro(OutputSize, SizeType);
  itkGetConstReferenceMacro(OutputSize, SizeType);
  itkSetMacro(OutputStartIndex, IndexType);
  itkGetConstReferenceMacro(OutputStartIndex, IndexType);

  /** Take the output grid from this image (e.g. the fixed image). */
  itkSetConstObjectMacro(ReferenceImage, ImageBase<ImageDimension>);
  itkGetConstObjectMacro(ReferenceImage, ImageBase<ImageDimension>);
  itkSetMacro(UseReferenceImage, bool);
  itkGetConstMacro(UseReferenceImage, bool);
  itkBooleanMacro(UseReferenceImage);

  /** Off by default. On: every voxel centre is also a sample of the solve, and every step is shortened, if need be,
   * until it folds no stencil of the output grid that was not folded before
   * (foldfree::DigitalDiffeomorphismStepLimiter). The solve then costs a pass over the voxels per step. */
  itkSetMacro(EnforceDigitalDiffeomorphism, bool);
  itkGetConstMacro(EnforceDigitalDiffeomorphism, bool);
  itkBooleanMacro(EnforceDigitalDiffeomorphism);
  /** On by default. The written displacement field is always measured (DisplacementFieldJacobianAnalysis: central
   * differences and the strict stencils of Liu et al. 2024); when it fails either, the solve is repeated once with
   * EnforceDigitalDiffeomorphism, and GetRepaired() says so. */
  itkSetMacro(RepairDigitalFolds, bool);
  itkGetConstMacro(RepairDigitalFolds, bool);
  itkBooleanMacro(RepairDigitalFolds);
  /** Whether the last Update() repeated the solve to repair digital folds. */
  itkGetConstMacro(Repaired, bool);
  /** Measured on the displacement field output after the last Update(): voxels failing the strict test, and voxels
   * whose central-difference det J is <= 0 (the measures any user applies to the written field). */
  itkGetConstMacro(DigitallyFoldedVoxels, SizeValueType);
  itkGetConstMacro(CentralDifferenceFoldedVoxels, SizeValueType);
  itkGetConstMacro(MinimumCentralDifferenceJacobianDeterminant, double);
  itkGetConstMacro(MaximumCentralDifferenceJacobianDeterminant, double);
  /** What the digital-diffeomorphism check did in the last Update(): halvings, steps it could not constrain. */
  const foldfree::DigitalDiffeomorphismStepStatistics &
  GetDigitalDiffeomorphismStatistics() const
  {
    return m_DigitalDiffeomorphismStatistics;
  }
  /** What the cell certificate of the last solve certified (domain, cells, singular value range). */
  const foldfree::CertificateSummary &
  GetCertificate() const
  {
    return m_Certificate;
  }

  /** Fixed landmarks may lie this far (in voxels) outside the output grid's voxel centres before it is an error. */
  itkSetMacro(LandmarkMarginInVoxels, double);
  itkGetConstMacro(LandmarkMarginInVoxels, double);

  DisplacementFieldType *
  GetDisplacementField();
  JacobianImageType *
  GetJacobianDeterminantImage();

  /** The map that was computed: evaluate it anywhere (landmark residuals), invert it, save it. */
  itkGetModifiableObjectMacro(Transform, TransformType);

  /** After Update(): the solver's records and the outcome at the output voxels. */
  const std::vector<foldfree::IterationRecord> &
  GetIterations() const
  {
    return m_Iterations;
  }
  itkGetConstMacro(Converged, bool);
  itkGetConstMacro(Residual, double);
  itkGetConstMacro(StopReason, std::string);
  itkGetConstMacro(MinimumJacobianDeterminant, double);
  itkGetConstMacro(MaximumJacobianDeterminant, double);
  /** Output voxels whose analytic det J (chain rule at the voxel centre) is <= 0; 0 by the certificate. */
  itkGetConstMacro(FoldedVoxels, SizeValueType);
  itkGetConstMacro(SolveSeconds, double);
  itkGetConstMacro(ResampleSeconds, double);

protected:
  FoldoverFreeLandmarkWarpImageFilter();
  ~FoldoverFreeLandmarkWarpImageFilter() override = default;

  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;

  void
  GenerateOutputInformation() override;
  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using PointMatrixType = foldfree::PointMatrix<ImageDimension>;

  void
  CheckLandmarks(const OutputImageType * output) const;
  void
  ResampleRegion(const RegionType & region, const foldfree::CompositeMap<ImageDimension> & map);
  foldfree::DeformationResult<ImageDimension>
  Solve(const PointMatrixType & fixed, const PointMatrixType & moving, const OptionsType & options, bool enforce);
  void
  ResampleAndMeasure(const foldfree::CompositeMap<ImageDimension> & map);

  LandmarkContainer m_FixedLandmarks;
  LandmarkContainer m_MovingLandmarks;
  OptionsType m_Options;
  typename InterpolatorType::Pointer m_Interpolator;
  OutputPixelType m_DefaultPixelValue{};
  PointType m_OutputOrigin;
  SpacingType m_OutputSpacing;
  DirectionType m_OutputDirection;
  SizeType m_OutputSize;
  IndexType m_OutputStartIndex;
  typename ImageBase<ImageDimension>::ConstPointer m_ReferenceImage;
  bool m_UseReferenceImage{ false };
  double m_LandmarkMarginInVoxels{ 0.5 };
  bool m_EnforceDigitalDiffeomorphism{ false };
  bool m_RepairDigitalFolds{ true };
  bool m_Repaired{ false };
  SizeValueType m_DigitallyFoldedVoxels{ 0 };
  SizeValueType m_CentralDifferenceFoldedVoxels{ 0 };
  double m_MinimumCentralDifferenceJacobianDeterminant{ 0.0 };
  double m_MaximumCentralDifferenceJacobianDeterminant{ 0.0 };
  foldfree::CertificateSummary m_Certificate;
  foldfree::DigitalDiffeomorphismStepStatistics m_DigitalDiffeomorphismStatistics;

  typename TransformType::Pointer m_Transform;
  std::vector<foldfree::IterationRecord> m_Iterations;
  bool m_Converged{ false };
  double m_Residual{ 0.0 };
  std::string m_StopReason;
  double m_MinimumJacobianDeterminant{ 0.0 };
  double m_MaximumJacobianDeterminant{ 0.0 };
  SizeValueType m_FoldedVoxels{ 0 };
  double m_SolveSeconds{ 0.0 };
  double m_ResampleSeconds{ 0.0 };
  std::mutex m_StatisticsMutex;
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkFoldoverFreeLandmarkWarpImageFilter.hxx"
#endif

#endif
