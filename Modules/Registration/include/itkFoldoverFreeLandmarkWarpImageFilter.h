#ifndef itkFoldoverFreeLandmarkWarpImageFilter_h
#define itkFoldoverFreeLandmarkWarpImageFilter_h

#include "itkFoldoverFreeRBFTransform.h"

#include "ffDigitalDiffeomorphism.h"

#include "itkImage.h"
#include "itkImageToImageFilter.h"
#include "itkInterpolateImageFunction.h"
#include "itkVector.h"

#include <vector>

namespace itk
{

/** \class FoldoverFreeLandmarkWarpImageFilter
 * \brief Warps the moving image onto landmarks with a map whose Jacobian determinant is positive at every point of
 * the output grid's box (FoldFree's iterative RBF deformation, thesis Sec. 4.2): a convenience composite of
 * FoldoverFreeRBFTransform and stock ITK.
 *
 * ITK's convention: the map T goes from the output (fixed) space to the moving space, the fixed landmarks C^(0) are
 * points of the output space, the moving landmarks C* where they must land, and output(x) = moving(T(x)).
 *
 * What it does: solves once with FoldoverFreeRBFTransform, certified over the output grid's box with a voxel of
 * margin (foldfree::CellCertificate: det J > 0 at every point, not only at voxel centres, independent of the number of
 * voxels), in a tbb::task_arena of the filter's work units; then evaluates the map once per voxel of the requested
 * region with TransformJacobianDeterminantImageSource (output 2, analytic det dT/dx, and output 1, the field
 * u(x) = T(x) - x in LPS mm, usable as itk::DisplacementFieldTransform, from the same block evaluation) and resamples
 * the moving image through that field with itk::WarpImageFilter (output 0; on the field's own grid it takes each
 * voxel's displacement as it is, so the image equals ResampleImageFilter with GetTransform(), tested voxel for voxel).
 * One block pass instead of ResampleImageFilter's and TransformToDisplacementFieldFilter's point-by-point passes:
 * 4-5x faster on 60 landmarks. The solve is cached: a later Update() with the same landmarks, settings and output grid
 * (a streamed piece, another output) reuses it.
 *
 * The written field is measured afterwards (DisplacementFieldJacobianAnalysis: direction-correct central differences
 * and the strict stencils of Liu et al. 2024); with RepairDigitalFolds (the default) a failure repeats the solve once
 * with every voxel checked. Both need the whole field, so with RepairDigitalFolds or EnforceDigitalDiffeomorphism on,
 * or the certificate off, the filter computes the largest possible region; turn them off to stream it
 * (StreamingImageFilter, ImageFileWriter::SetNumberOfStreamDivisions): the pieces then equal one whole run voxel for
 * voxel. Lighter still: the transform (GetTransform(), or FoldoverFreeRBFTransform alone) with stock filters.
 *
 * Events: StartEvent, an IterationEvent after every step of the solve (GetCurrentIteration()), ProgressEvent
 * throughout (the solve 0-0.85, resampling to 1), EndEvent.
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

  /** The radial basis function (default biharmonic). */
  void
  SetKernel(const foldfree::RadialKernel & kernel);
  const foldfree::RadialKernel &
  GetKernel() const
  {
    return m_Options.Kernel;
  }
  /** s in delta = min(1, s * bound) (Eq. 4.15), in (0, 1). Default 0.9. */
  itkSetClampMacro(SafetyFactor, double, 1e-6, 1.0 - 1e-6);
  itkGetConstMacro(SafetyFactor, double);
  /** Landmarks must end this close to their targets (mm); 0 (the default): 1e-3 of the smallest output spacing. */
  itkSetClampMacro(Tolerance, double, 0.0, NumericTraits<double>::max());
  itkGetConstMacro(Tolerance, double);
  itkSetClampMacro(MaximumNumberOfIterations, unsigned int, 1, 1000000);
  itkGetConstMacro(MaximumNumberOfIterations, unsigned int);
  /** Reroute landmark pairs whose straight paths would cross (Sec. 3.4.4). Default on. */
  itkSetMacro(RerouteCrossingPaths, bool);
  itkGetConstMacro(RerouteCrossingPaths, bool);
  itkBooleanMacro(RerouteCrossingPaths);
  /** Certify the output box cell by cell (default on); off: Eq. 4.15 at the voxel centres only (wave 1). */
  itkSetMacro(Certify, bool);
  itkGetConstMacro(Certify, bool);
  itkBooleanMacro(Certify);
  /** K: singular values of J within [1/K, K] over the output box; +infinity (default): no bound beyond det J > 0. */
  itkSetClampMacro(MaximumDistortion, double, 1.0, NumericTraits<double>::infinity());
  itkGetConstMacro(MaximumDistortion, double);

  /** All of Core's options at once, including those without a setter (crossing fraction, stall detection, the
   * certificate's cells, domain and stencil spacing, a step limiter, an observer); the setters above change the same
   * values. An empty certificate domain means the output grid's box with a voxel of margin. */
  void
  SetOptions(const OptionsType & options);
  OptionsType
  GetOptions() const;

  /** During Update (an IterationEvent observer): the step just taken. */
  const foldfree::IterationRecord &
  GetCurrentIteration() const
  {
    return m_CurrentIteration;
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
  /** Whether the last Update() computed the whole field and measured it (not when a streamed piece was asked for). */
  itkGetConstMacro(WrittenFieldMeasured, bool);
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
  /** Voxels of the last requested region whose analytic det J (chain rule at the voxel centre) is <= 0; 0 by the
   * certificate. */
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
  /** The whole grid enters the solve (samples, repair): the filter cannot compute pieces. */
  bool
  NeedsWholeGrid() const;
  /** Whether the cached solve was made for the current settings and output grid. */
  bool
  SolveIsCurrent(const OutputImageType * output) const;
  void
  Solve(const OptionsType & options, bool enforce);
  /** Resamples, fills the field and det J on the requested region, and measures the field if it is whole. */
  void
  ApplyTransform(float progressFrom, float progressTo);

  LandmarkContainer m_FixedLandmarks;
  LandmarkContainer m_MovingLandmarks;
  // Core's options without the values that have setters (members below).
  OptionsType m_Options;
  double m_SafetyFactor{ 0.9 };
  double m_Tolerance{ 0.0 };
  unsigned int m_MaximumNumberOfIterations{ 100 };
  bool m_RerouteCrossingPaths{ true };
  bool m_Certify{ true };
  double m_MaximumDistortion{ NumericTraits<double>::infinity() };
  foldfree::IterationRecord m_CurrentIteration{};
  bool m_WrittenFieldMeasured{ false };
  // The grid and filter time the cached transform was solved for.
  TimeStamp m_SolveTime;
  ModifiedTimeType m_SolvedFilterMTime{ 0 };
  RegionType m_SolvedRegion;
  PointType m_SolvedOrigin;
  SpacingType m_SolvedSpacing;
  DirectionType m_SolvedDirection;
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
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkFoldoverFreeLandmarkWarpImageFilter.hxx"
#endif

#endif
