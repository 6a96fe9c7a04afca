#ifndef itkFoldoverFreeLandmarkWarpImageFilter_hxx
#define itkFoldoverFreeLandmarkWarpImageFilter_hxx

#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffDigitalDiffeomorphism.h"
#include "ffImageVoxelCentres.h"
#include "ffInputError.h"

#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkImageRegionConstIterator.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkTransformJacobianDeterminantImageSource.h"
#include "itkWarpImageFilter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace itk
{

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::FoldoverFreeLandmarkWarpImageFilter()
  : m_Interpolator(LinearInterpolateImageFunction<InputImageType, double>::New()), m_Transform(TransformType::New())
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(3);
  this->SetNthOutput(1, this->MakeOutput(1));
  this->SetNthOutput(2, this->MakeOutput(2));
  m_Options.Tolerance = 0.0;
  m_Options.Certificate.Enabled = true;
  // The solve's arena and ITK's resampling take this many threads (ITK_GLOBAL_DEFAULT_NUMBER_OF_THREADS by default).
  this->SetNumberOfWorkUnits(MultiThreaderBase::GetGlobalDefaultNumberOfThreads());
  m_OutputOrigin.Fill(0.0);
  m_OutputSpacing.Fill(1.0);
  m_OutputDirection.SetIdentity();
  m_OutputSize.Fill(0);
  m_OutputStartIndex.Fill(0);
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
DataObject::Pointer
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::MakeOutput(
  DataObjectPointerArraySizeType index)
{
  switch (index)
  {
    case 1:
      return DisplacementFieldType::New().GetPointer();
    case 2:
      return JacobianImageType::New().GetPointer();
    default:
      return Superclass::MakeOutput(index);
  }
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
auto
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::GetDisplacementField()
  -> DisplacementFieldType *
{
  return itkDynamicCastInDebugMode<DisplacementFieldType *>(this->ProcessObject::GetOutput(1));
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
auto
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::GetJacobianDeterminantImage()
  -> JacobianImageType *
{
  return itkDynamicCastInDebugMode<JacobianImageType *>(this->ProcessObject::GetOutput(2));
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::SetFixedLandmarks(
  const LandmarkContainer & landmarks)
{
  m_FixedLandmarks = landmarks;
  this->Modified();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::SetMovingLandmarks(
  const LandmarkContainer & landmarks)
{
  m_MovingLandmarks = landmarks;
  this->Modified();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::SetOptions(const OptionsType & options)
{
  m_Options = options;
  m_SafetyFactor = options.SafetyFactor;
  m_Tolerance = options.Tolerance;
  m_MaximumNumberOfIterations = options.MaximumIterations;
  m_RerouteCrossingPaths = options.RerouteCrossingPaths;
  m_Certify = options.Certificate.Enabled;
  m_MaximumDistortion = options.Certificate.MaximumDistortion;
  this->Modified();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
auto
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::GetOptions() const -> OptionsType
{
  OptionsType options = m_Options;
  options.SafetyFactor = m_SafetyFactor;
  options.Tolerance = m_Tolerance;
  options.MaximumIterations = m_MaximumNumberOfIterations;
  options.RerouteCrossingPaths = m_RerouteCrossingPaths;
  options.Certificate.Enabled = m_Certify;
  options.Certificate.MaximumDistortion = m_MaximumDistortion;
  return options;
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::SetKernel(
  const foldfree::RadialKernel & kernel)
{
  m_Options.Kernel = kernel;
  this->Modified();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::GenerateOutputInformation()
{
  Superclass::GenerateOutputInformation();
  const InputImageType * moving = this->GetInput();
  PointType origin = moving->GetOrigin();
  SpacingType spacing = moving->GetSpacing();
  DirectionType direction = moving->GetDirection();
  RegionType region = moving->GetLargestPossibleRegion();
  if (m_UseReferenceImage)
  {
    if (m_ReferenceImage.IsNull())
    {
      itkExceptionMacro("UseReferenceImage is on but no reference image is set");
    }
    origin = m_ReferenceImage->GetOrigin();
    spacing = m_ReferenceImage->GetSpacing();
    direction = m_ReferenceImage->GetDirection();
    region = m_ReferenceImage->GetLargestPossibleRegion();
  }
  else if (m_OutputSize[0] > 0)
  {
    origin = m_OutputOrigin;
    spacing = m_OutputSpacing;
    direction = m_OutputDirection;
    region = RegionType(m_OutputStartIndex, m_OutputSize);
  }
  for (unsigned int i = 0; i < this->GetNumberOfIndexedOutputs(); ++i)
  {
    auto * output = dynamic_cast<ImageBase<ImageDimension> *>(this->ProcessObject::GetOutput(i));
    if (output)
    {
      output->SetOrigin(origin);
      output->SetSpacing(spacing);
      output->SetDirection(direction);
      output->SetLargestPossibleRegion(region);
    }
  }
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The map may send any output voxel anywhere in the moving image.
  auto * moving = const_cast<InputImageType *>(this->GetInput());
  if (moving)
  {
    moving->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::EnlargeOutputRequestedRegion(
  DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  // A certified solve does not depend on the grid's voxels, so any piece can be computed; the voxel-sampled solves and
  // the repair (a measure of the whole field) need them all.
  if (NeedsWholeGrid())
  {
    output->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
bool
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::NeedsWholeGrid() const
{
  return m_RepairDigitalFolds || m_EnforceDigitalDiffeomorphism || !m_Certify;
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
bool
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::SolveIsCurrent(
  const OutputImageType * output) const
{
  return m_Transform->GetCompositeMap().GetNumberOfSteps() + m_Iterations.size() > 0 &&
         m_SolvedFilterMTime == this->GetMTime() && m_SolvedRegion == output->GetLargestPossibleRegion() &&
         m_SolvedOrigin == output->GetOrigin() && m_SolvedSpacing == output->GetSpacing() &&
         m_SolvedDirection == output->GetDirection();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::CheckLandmarks(
  const OutputImageType * output) const
{
  if (m_FixedLandmarks.size() != m_MovingLandmarks.size())
  {
    itkExceptionMacro(<< m_FixedLandmarks.size() << " fixed landmarks but " << m_MovingLandmarks.size()
                      << " moving landmarks: they must pair up one to one");
  }
  // A landmark outside its image is almost always a coordinate-system mistake (RAS read as LPS, wrong file).
  const auto checkInside =
    [this](const ImageBase<ImageDimension> * image, const LandmarkContainer & landmarks, const char * which)
  {
    const RegionType region = image->GetLargestPossibleRegion();
    for (std::size_t k = 0; k < landmarks.size(); ++k)
    {
      const auto index = image->template TransformPhysicalPointToContinuousIndex<double>(landmarks[k]);
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        const double low = double(region.GetIndex(d)) - 0.5 - m_LandmarkMarginInVoxels;
        const double high =
          double(region.GetIndex(d) + OffsetValueType(region.GetSize(d))) - 0.5 + m_LandmarkMarginInVoxels;
        if (!(index[d] >= low && index[d] <= high))
        {
          itkExceptionMacro(<< which << " landmark " << k + 1 << " at " << landmarks[k] << " (LPS mm) lies outside the "
                            << which << " image grid (continuous index " << index << "); is it in RAS instead of LPS?");
        }
      }
    }
  };
  checkInside(output, m_FixedLandmarks, "fixed");
  checkInside(this->GetInput(), m_MovingLandmarks, "moving");
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::GenerateData()
{
  using Clock = std::chrono::steady_clock;
  this->AllocateOutputs();
  OutputImageType * output = this->GetOutput();
  CheckLandmarks(output);
  constexpr float solveShare = 0.85f;
  if (SolveIsCurrent(output))
  {
    // A streamed piece, or another output of the same solve: only the resampling runs.
    const auto start = Clock::now();
    this->UpdateProgress(0.0f);
    ApplyTransform(0.0f, 1.0f);
    m_ResampleSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    this->UpdateProgress(1.0f);
    return;
  }

  const auto start = Clock::now();
  OptionsType options = this->GetOptions();
  if (!(options.Tolerance > 0.0))
  {
    const SpacingType spacing = output->GetSpacing();
    options.Tolerance = 1e-3 * *std::min_element(spacing.Begin(), spacing.End());
  }
  this->UpdateProgress(0.0f);
  m_Repaired = false;
  Solve(options, m_EnforceDigitalDiffeomorphism);
  const auto solved = Clock::now();
  m_SolveSeconds = std::chrono::duration<double>(solved - start).count();
  this->UpdateProgress(std::max(solveShare, this->GetProgress()));
  ApplyTransform(solveShare, 0.95f);
  if (m_RepairDigitalFolds && !m_EnforceDigitalDiffeomorphism && m_WrittenFieldMeasured &&
      (m_DigitallyFoldedVoxels > 0 || m_CentralDifferenceFoldedVoxels > 0))
  {
    // The certificate holds for the smooth map; the written grid failed a finite-difference test: solve again with
    // every voxel checked in every step.
    Solve(options, true);
    m_Repaired = true;
    m_SolveSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    ApplyTransform(0.95f, 0.99f);
  }
  m_SolvedFilterMTime = this->GetMTime();
  m_SolvedRegion = output->GetLargestPossibleRegion();
  m_SolvedOrigin = output->GetOrigin();
  m_SolvedSpacing = output->GetSpacing();
  m_SolvedDirection = output->GetDirection();
  m_ResampleSeconds = std::chrono::duration<double>(Clock::now() - start).count() - m_SolveSeconds;
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::Solve(const OptionsType & baseOptions,
                                                                                       bool enforce)
{
  OutputImageType * output = this->GetOutput();
  OptionsType options = baseOptions;
  m_DigitalDiffeomorphismStatistics = {};
  auto fixed = TransformType::PointSetType::New();
  auto moving = TransformType::PointSetType::New();
  auto fixedPoints = TransformType::PointSetType::PointsContainer::New();
  auto movingPoints = TransformType::PointSetType::PointsContainer::New();
  for (std::size_t k = 0; k < m_FixedLandmarks.size(); ++k)
  {
    fixedPoints->InsertElement(k, m_FixedLandmarks[k]);
    movingPoints->InsertElement(k, m_MovingLandmarks[k]);
  }
  fixed->SetPoints(fixedPoints);
  moving->SetPoints(movingPoints);

  // The certified domain: the output grid's box (voxel edges) with a voxel of margin, and the fixed landmarks.
  auto transform = TransformType::New();
  if (options.Certificate.DomainLower.size() == 0)
  {
    transform->SetCertifiedDomainFromImage(output);
    Eigen::VectorXd lower = transform->GetOptions().Certificate.DomainLower;
    Eigen::VectorXd upper = transform->GetOptions().Certificate.DomainUpper;
    const SpacingType spacing = output->GetSpacing();
    const double margin = *std::max_element(spacing.Begin(), spacing.End());
    for (const PointType & landmark : m_FixedLandmarks)
    {
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        lower(d) = std::min(lower(d), landmark[d] - margin);
        upper(d) = std::max(upper(d), landmark[d] + margin);
      }
    }
    options.Certificate.DomainLower = lower;
    options.Certificate.DomainUpper = upper;
  }

  // Progress of the solve: the residual falls from its start to the tolerance (log scale, since the late steps remove
  // most of what is left); a repeated solve (repair) starts again from 0, and progress never goes back.
  double initialResidual = 0.0;
  for (std::size_t k = 0; k < m_FixedLandmarks.size() && k < m_MovingLandmarks.size(); ++k)
  {
    initialResidual = std::max(initialResidual, m_FixedLandmarks[k].EuclideanDistanceTo(m_MovingLandmarks[k]));
  }
  const auto userObserver = options.Observer;
  const double tolerance = options.Tolerance;
  options.Observer = [this, userObserver, initialResidual, tolerance](const foldfree::IterationRecord & record)
  {
    if (userObserver)
    {
      userObserver(record);
    }
    m_CurrentIteration = record;
    this->InvokeEvent(IterationEvent());
    const float progress = 0.85f * float(foldfree::ResidualProgress(initialResidual, record.Residual, tolerance));
    if (progress > this->GetProgress())
    {
      this->UpdateProgress(progress);
    }
  };

  // With the strict check enforced the voxels are samples, and each step is shortened until no stencil of the grid
  // folds; without the certificate (wave 1, for comparison) Eq. 4.15 holds at the samples only: every voxel is one.
  PointMatrixType samples(0, ImageDimension);
  if (enforce)
  {
    foldfree::SampleGrid<ImageDimension> grid;
    const RegionType region = output->GetBufferedRegion();
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      grid.Size[d] = static_cast<Eigen::Index>(region.GetSize(d));
    }
    grid.OrientationSign = vnl_determinant(output->GetDirection().GetVnlMatrix().as_ref()) > 0.0 ? 1.0 : -1.0;
    auto digitalLimiter =
      foldfree::DigitalDiffeomorphismStepLimiter<ImageDimension>(grid, 1.0 / 64.0, &m_DigitalDiffeomorphismStatistics);
    const auto userLimiter = options.StepLimiter;
    options.StepLimiter = [userLimiter, digitalLimiter](double proposed,
                                                        const foldfree::PointMatrixRef & positions,
                                                        const foldfree::PointMatrixRef & displacement)
    {
      return digitalLimiter(
        userLimiter ? userLimiter(proposed, positions, displacement) : proposed, positions, displacement);
    };
  }
  if (enforce || !options.Certificate.Enabled)
  {
    samples = foldfree::ImageVoxelCentres<ImageDimension>(output);
  }
  transform->SetFixedLandmarks(fixed);
  transform->SetMovingLandmarks(moving);
  transform->SetSamplePoints(std::move(samples));
  transform->SetOptions(options);
  transform->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  transform->ComputeTransform();

  m_Iterations = transform->GetIterations();
  m_Converged = transform->GetConverged();
  m_Residual = transform->GetResidual();
  m_StopReason = transform->GetStopReason();
  m_Certificate = transform->GetCertificate();
  // The transform keeps the user's options: not the filter's observer or the grid-bound digital check.
  OptionsType kept = options;
  kept.Observer = nullptr;
  kept.StepLimiter = m_Options.StepLimiter;
  transform->SetOptions(kept);
  transform->SetSamplePoints(PointMatrixType(0, ImageDimension));
  m_Transform = transform;
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::ApplyTransform(float progressFrom,
                                                                                                float progressTo)
{
  OutputImageType * output = this->GetOutput();
  const RegionType requested = output->GetRequestedRegion();
  // The internal filters report into this filter's progress, each its share of [progressFrom, progressTo].
  const auto forwardProgress = [this](ProcessObject * inner, float from, float to)
  {
    inner->AddObserver(ProgressEvent(),
                       [this, inner, from, to](const EventObject &)
                       {
                         const float progress = from + (to - from) * inner->GetProgress();
                         if (progress > this->GetProgress())
                         {
                           this->UpdateProgress(progress);
                         }
                       });
  };
  const float half = (progressTo - progressFrom) / 2.0f;

  // One evaluation of the map per voxel gives the field and det J (the block form of the map);
  using JacobianSourceType = TransformJacobianDeterminantImageSource<JacobianImageType, double, DisplacementFieldType>;
  auto jacobianSource = JacobianSourceType::New();
  jacobianSource->SetTransform(m_Transform);
  jacobianSource->SetOutputParametersFromImage(output);
  jacobianSource->ComputeDisplacementFieldOn();
  jacobianSource->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  forwardProgress(jacobianSource, progressFrom, progressFrom + half);
  // The outputs are of three types: grafted object to object (ImageSource::GraftNthOutput casts to its own type).
  jacobianSource->GetOutput()->Graft(this->GetJacobianDeterminantImage());
  jacobianSource->GetDisplacementField()->Graft(this->GetDisplacementField());
  jacobianSource->GetOutput()->SetRequestedRegion(requested);
  jacobianSource->GetDisplacementField()->SetRequestedRegion(requested);
  jacobianSource->Update();
  this->GetJacobianDeterminantImage()->Graft(jacobianSource->GetOutput());
  this->GetDisplacementField()->Graft(jacobianSource->GetDisplacementField());

  // then ITK's WarpImageFilter resamples the moving image through that field: on the field's own grid it takes each
  // voxel's displacement as it is (no interpolation of the field), so the image is the map's, voxel for voxel. The
  // field goes in as a copy without a source: this filter's own output as an inner filter's input would loop the
  // pipeline.
  auto field = DisplacementFieldType::New();
  field->Graft(this->GetDisplacementField());
  using WarpType = WarpImageFilter<InputImageType, OutputImageType, DisplacementFieldType>;
  auto warp = WarpType::New();
  warp->SetInput(this->GetInput());
  warp->SetDisplacementField(field);
  warp->SetInterpolator(m_Interpolator);
  warp->SetEdgePaddingValue(m_DefaultPixelValue);
  warp->SetOutputParametersFromImage(output);
  warp->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  forwardProgress(warp, progressFrom + half, progressTo);
  warp->GraftOutput(output);
  warp->GetOutput()->SetRequestedRegion(requested);
  warp->Update();
  this->GraftOutput(warp->GetOutput());

  m_MinimumJacobianDeterminant = std::numeric_limits<double>::infinity();
  m_MaximumJacobianDeterminant = -std::numeric_limits<double>::infinity();
  m_FoldedVoxels = 0;
  for (ImageRegionConstIterator<JacobianImageType> it(this->GetJacobianDeterminantImage(), requested); !it.IsAtEnd();
       ++it)
  {
    const double determinant = it.Get();
    m_MinimumJacobianDeterminant = std::min(m_MinimumJacobianDeterminant, determinant);
    m_MaximumJacobianDeterminant = std::max(m_MaximumJacobianDeterminant, determinant);
    m_FoldedVoxels += !(determinant > 0.0);
  }

  // The written field, measured as any user would: direction-correct central differences and the strict stencils.
  m_WrittenFieldMeasured = requested == output->GetLargestPossibleRegion();
  if (!m_WrittenFieldMeasured)
  {
    return;
  }
  auto measured = DisplacementFieldType::New();
  measured->Graft(this->GetDisplacementField());
  auto analysis = DisplacementFieldJacobianAnalysis<DisplacementFieldType>::New();
  analysis->SetDisplacementField(measured);
  analysis->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  analysis->Update();
  m_DigitallyFoldedVoxels = analysis->GetDigitalDiffeomorphismFoldedVoxels();
  m_CentralDifferenceFoldedVoxels = analysis->GetCentralDifferenceFoldedVoxels();
  m_MinimumCentralDifferenceJacobianDeterminant = analysis->GetMinimumJacobianDeterminant();
  m_MaximumCentralDifferenceJacobianDeterminant = analysis->GetMaximumJacobianDeterminant();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::PrintSelf(std::ostream & os,
                                                                                           Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FixedLandmarks: " << m_FixedLandmarks.size() << std::endl;
  os << indent << "MovingLandmarks: " << m_MovingLandmarks.size() << std::endl;
  os << indent << "Kernel: " << m_Options.Kernel.Describe() << std::endl;
  os << indent << "SafetyFactor: " << m_SafetyFactor << std::endl;
  os << indent << "Tolerance: " << m_Tolerance << (m_Tolerance > 0 ? "" : " (1e-3 spacing)") << std::endl;
  os << indent << "MaximumNumberOfIterations: " << m_MaximumNumberOfIterations << std::endl;
  os << indent << "RerouteCrossingPaths: " << (m_RerouteCrossingPaths ? "On" : "Off") << std::endl;
  os << indent << "Certify: " << (m_Certify ? "On" : "Off") << std::endl;
  os << indent << "MaximumDistortion: " << m_MaximumDistortion << std::endl;
  os << indent << "OutputOrigin: " << m_OutputOrigin << std::endl;
  os << indent << "OutputSpacing: " << m_OutputSpacing << std::endl;
  os << indent << "OutputDirection: " << m_OutputDirection << std::endl;
  os << indent << "OutputSize: " << m_OutputSize << std::endl;
  os << indent << "OutputStartIndex: " << m_OutputStartIndex << std::endl;
  os << indent << "ReferenceImage: " << (m_ReferenceImage ? "set" : "(none)") << std::endl;
  os << indent << "Interpolator: " << (m_Interpolator ? m_Interpolator->GetNameOfClass() : "(none)") << std::endl;
  os << indent
     << "DefaultPixelValue: " << static_cast<typename NumericTraits<OutputPixelType>::PrintType>(m_DefaultPixelValue)
     << std::endl;
  os << indent << "UseReferenceImage: " << (m_UseReferenceImage ? "On" : "Off") << std::endl;
  os << indent << "LandmarkMarginInVoxels: " << m_LandmarkMarginInVoxels << std::endl;
  os << indent << "EnforceDigitalDiffeomorphism: " << (m_EnforceDigitalDiffeomorphism ? "On" : "Off") << " ("
     << m_DigitalDiffeomorphismStatistics.Halvings << " halvings, "
     << m_DigitalDiffeomorphismStatistics.UnconstrainedSteps << " unconstrained steps)" << std::endl;
  os << indent << "RepairDigitalFolds: " << (m_RepairDigitalFolds ? "On" : "Off") << (m_Repaired ? " (repaired)" : "")
     << std::endl;
  os << indent << "Written field: " << (m_WrittenFieldMeasured ? "" : "(not measured: a piece) ")
     << m_CentralDifferenceFoldedVoxels << " central-difference folds, " << m_DigitallyFoldedVoxels
     << " strict-test failures" << std::endl;
  os << indent << "Certificate: " << m_Certificate.Cells << " cells, singular values in ["
     << m_Certificate.SingularValueLower << ", " << m_Certificate.SingularValueUpper << "], K "
     << m_Certificate.MaximumDistortion << std::endl;
  os << indent << "Iterations: " << m_Iterations.size() << ", converged " << (m_Converged ? "yes" : "no")
     << ", residual " << m_Residual << std::endl;
  os << indent << "Jacobian determinant: min " << m_MinimumJacobianDeterminant << ", max "
     << m_MaximumJacobianDeterminant << ", folded voxels " << m_FoldedVoxels << std::endl;
  os << indent << "Transform: " << m_Transform->GetNameOfClass() << ", "
     << m_Transform->GetCompositeMap().GetNumberOfSteps() << " steps" << std::endl;
  os << indent << "SolveSeconds: " << m_SolveSeconds << ", ResampleSeconds: " << m_ResampleSeconds << std::endl;
}

} // namespace itk

#endif
