#ifndef itkFoldoverFreeLandmarkWarpImageFilter_hxx
#define itkFoldoverFreeLandmarkWarpImageFilter_hxx

#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffDigitalDiffeomorphism.h"
#include "ffImageVoxelCentres.h"
#include "ffInputError.h"

#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkImageScanlineIterator.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMath.h"
#include "itkProgressTransformer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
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
  // Every voxel enters every step length (Eq. 4.15): the solve cannot be streamed in pieces.
  output->SetRequestedRegionToLargestPossibleRegion();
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
  const auto start = Clock::now();
  this->AllocateOutputs();
  OutputImageType * output = this->GetOutput();
  CheckLandmarks(output);

  PointMatrixType fixed(static_cast<Eigen::Index>(m_FixedLandmarks.size()), ImageDimension);
  PointMatrixType moving(static_cast<Eigen::Index>(m_MovingLandmarks.size()), ImageDimension);
  for (std::size_t k = 0; k < m_FixedLandmarks.size(); ++k)
  {
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      fixed(Eigen::Index(k), d) = m_FixedLandmarks[k][d];
      moving(Eigen::Index(k), d) = m_MovingLandmarks[k][d];
    }
  }

  OptionsType options = m_Options;
  if (!(options.Tolerance > 0.0))
  {
    const SpacingType spacing = output->GetSpacing();
    options.Tolerance = 1e-3 * *std::min_element(spacing.Begin(), spacing.End());
  }
  // Progress of the solve: the residual falls from its start to the tolerance; log scale, since the late steps
  // (delta = 1 or close) remove most of what is left.
  double initialResidual = 0.0;
  for (Eigen::Index k = 0; k < fixed.rows(); ++k)
  {
    initialResidual = std::max(initialResidual, (moving.row(k) - fixed.row(k)).norm());
  }
  const auto userObserver = options.Observer;
  const double tolerance = options.Tolerance;
  constexpr float solveShare = 0.85f;
  options.Observer = [this, userObserver, initialResidual, tolerance](const foldfree::IterationRecord & record)
  {
    if (userObserver)
    {
      userObserver(record);
    }
    // A repeated solve (RepairDigitalFolds) starts again from 0: progress never goes back.
    const float progress = solveShare * float(foldfree::ResidualProgress(initialResidual, record.Residual, tolerance));
    if (progress > this->GetProgress())
    {
      this->UpdateProgress(progress);
    }
  };

  // The certified domain: the output grid's box (voxel edges) with a voxel of margin, and the fixed landmarks.
  if (options.Certificate.DomainLower.size() == 0)
  {
    const RegionType region = output->GetLargestPossibleRegion();
    const SpacingType spacing = output->GetSpacing();
    const double margin = *std::max_element(spacing.Begin(), spacing.End());
    Eigen::VectorXd lower = Eigen::VectorXd::Constant(ImageDimension, std::numeric_limits<double>::infinity());
    Eigen::VectorXd upper = -lower;
    for (unsigned int corner = 0; corner < (1u << ImageDimension); ++corner)
    {
      ContinuousIndex<double, ImageDimension> index;
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        index[d] = double(region.GetIndex(d)) - 0.5 + (((corner >> d) & 1u) ? double(region.GetSize(d)) : 0.0);
      }
      PointType point;
      output->TransformContinuousIndexToPhysicalPoint(index, point);
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        lower(d) = std::min(lower(d), point[d]);
        upper(d) = std::max(upper(d), point[d]);
      }
    }
    for (Eigen::Index k = 0; k < fixed.rows(); ++k)
    {
      lower = lower.cwiseMin(fixed.row(k).transpose());
      upper = upper.cwiseMax(fixed.row(k).transpose());
    }
    options.Certificate.DomainLower = lower.array() - margin;
    options.Certificate.DomainUpper = upper.array() + margin;
  }

  this->UpdateProgress(0.0f);
  m_Repaired = false;
  foldfree::DeformationResult<ImageDimension> result = Solve(fixed, moving, options, m_EnforceDigitalDiffeomorphism);
  const auto solved = Clock::now();
  m_SolveSeconds = std::chrono::duration<double>(solved - start).count();
  this->UpdateProgress(std::max(solveShare, this->GetProgress()));
  ResampleAndMeasure(result.Map);
  if (m_RepairDigitalFolds && !m_EnforceDigitalDiffeomorphism &&
      (m_DigitallyFoldedVoxels > 0 || m_CentralDifferenceFoldedVoxels > 0))
  {
    // The certificate holds for the smooth map; the written grid failed a finite-difference test: solve again with
    // every voxel checked in every step.
    result = Solve(fixed, moving, options, true);
    m_Repaired = true;
    m_SolveSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    ResampleAndMeasure(result.Map);
  }
  m_Iterations = result.Iterations;
  m_Converged = result.Converged;
  m_Residual = result.Residual;
  m_StopReason = result.StopReason;
  m_Certificate = result.Certificate;
  m_Transform = TransformType::New();
  typename TransformType::OptionsType transformOptions = options;
  transformOptions.Observer = nullptr;
  transformOptions.StepLimiter = m_Options.StepLimiter; // not the grid-bound digital check
  m_Transform->SetOptions(transformOptions);
  m_Transform->SetCompositeMap(std::move(result.Map));
  m_ResampleSeconds = std::chrono::duration<double>(Clock::now() - solved).count();
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
auto
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::Solve(const PointMatrixType & fixed,
                                                                                       const PointMatrixType & moving,
                                                                                       const OptionsType & baseOptions,
                                                                                       bool enforce)
  -> foldfree::DeformationResult<ImageDimension>
{
  OutputImageType * output = this->GetOutput();
  OptionsType options = baseOptions;
  m_DigitalDiffeomorphismStatistics = {};
  // The certified cells cover every point of the output box, so the voxels need not be samples; with the strict
  // check enforced they are, and each step is shortened until no stencil of the grid folds.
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
  // Without the certificate (wave 1, for comparison) Eq. 4.15 holds at the samples only: every voxel is one.
  if (enforce || !options.Certificate.Enabled)
  {
    samples = foldfree::ImageVoxelCentres<ImageDimension>(output);
  }
  try
  {
    return foldfree::DeformFoldoverFree<ImageDimension>(std::move(samples), fixed, moving, options);
  }
  catch (const foldfree::InputError & error)
  {
    itkExceptionMacro(<< error.what());
  }
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::ResampleAndMeasure(
  const foldfree::CompositeMap<ImageDimension> & map)
{
  OutputImageType * output = this->GetOutput();
  m_Interpolator->SetInputImage(this->GetInput());
  constexpr float solveShare = 0.85f;
  const float first = std::max(solveShare, this->GetProgress());
  ProgressTransformer resampleProgress(first, std::max(first, 0.95f), this);
  m_MinimumJacobianDeterminant = std::numeric_limits<double>::infinity();
  m_MaximumJacobianDeterminant = -std::numeric_limits<double>::infinity();
  m_FoldedVoxels = 0;
  this->GetMultiThreader()->template ParallelizeImageRegion<ImageDimension>(
    output->GetRequestedRegion(),
    [this, &map](const RegionType & region) { this->ResampleRegion(region, map); },
    resampleProgress.GetProcessObject());

  // The written field, measured as any user would: direction-correct central differences and the strict stencils.
  auto field = DisplacementFieldType::New();
  field->Graft(this->GetDisplacementField());
  auto analysis = DisplacementFieldJacobianAnalysis<DisplacementFieldType>::New();
  analysis->SetDisplacementField(field);
  analysis->Update();
  m_DigitallyFoldedVoxels = analysis->GetDigitalDiffeomorphismFoldedVoxels();
  m_CentralDifferenceFoldedVoxels = analysis->GetCentralDifferenceFoldedVoxels();
  m_MinimumCentralDifferenceJacobianDeterminant = analysis->GetMinimumJacobianDeterminant();
  m_MaximumCentralDifferenceJacobianDeterminant = analysis->GetMaximumJacobianDeterminant();
  this->UpdateProgress(std::max(0.95f, this->GetProgress()));
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::ResampleRegion(
  const RegionType & region,
  const foldfree::CompositeMap<ImageDimension> & map)
{
  using MapType = foldfree::CompositeMap<ImageDimension>;
  constexpr int W = MapType::BlockWidth;
  OutputImageType * output = this->GetOutput();
  DisplacementFieldType * field = this->GetDisplacementField();
  JacobianImageType * jacobian = this->GetJacobianDeterminantImage();
  const InputImageType * moving = this->GetInput();
  using Accumulate = typename NumericTraits<OutputPixelType>::RealType;
  // One scan line at a time, W voxels per map evaluation: the three outputs share the grid, so their iterators
  // advance together, and the voxel centre moves by the first index axis' physical step along a line.
  ImageScanlineIterator<OutputImageType> it(output, region);
  ImageScanlineIterator<DisplacementFieldType> fieldIt(field, region);
  ImageScanlineIterator<JacobianImageType> jacobianIt(jacobian, region);
  PointType lineStart;
  typename InterpolatorType::ContinuousIndexType movingIndex;
  PointType mapped;
  typename DisplacementFieldType::PixelType displacement;
  double step[ImageDimension];
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    step[d] = output->GetDirection()(d, 0) * output->GetSpacing()[0];
  }
  typename MapType::VectorType centres[W];
  typename MapType::VectorType images[W];
  typename MapType::MatrixType jacobians[W];
  double minimum = std::numeric_limits<double>::infinity();
  double maximum = -minimum;
  SizeValueType folded = 0;
  const SizeValueType lineLength = region.GetSize(0);
  for (; !it.IsAtEnd(); it.NextLine(), fieldIt.NextLine(), jacobianIt.NextLine())
  {
    output->TransformIndexToPhysicalPoint(it.GetIndex(), lineStart);
    for (SizeValueType first = 0; first < lineLength; first += W)
    {
      const int count = int(std::min<SizeValueType>(W, lineLength - first));
      for (int s = 0; s < count; ++s)
      {
        for (unsigned int d = 0; d < ImageDimension; ++d)
        {
          centres[s](d) = lineStart[d] + step[d] * double(first + SizeValueType(s));
        }
      }
      map.TransformBlock(centres, count, images, jacobians);
      for (int s = 0; s < count; ++s, ++it, ++fieldIt, ++jacobianIt)
      {
        for (unsigned int d = 0; d < ImageDimension; ++d)
        {
          mapped[d] = images[s](d);
          displacement[d] = static_cast<TFieldValueType>(images[s](d) - centres[s](d));
        }
        const double determinant = jacobians[s].determinant();
        minimum = std::min(minimum, determinant);
        maximum = std::max(maximum, determinant);
        folded += !(determinant > 0.0);
        fieldIt.Set(displacement);
        jacobianIt.Set(static_cast<TFieldValueType>(determinant));
        moving->TransformPhysicalPointToContinuousIndex(mapped, movingIndex);
        if (m_Interpolator->IsInsideBuffer(movingIndex))
        {
          const Accumulate value = static_cast<Accumulate>(m_Interpolator->EvaluateAtContinuousIndex(movingIndex));
          if constexpr (std::is_integral<OutputPixelType>::value)
          {
            const Accumulate low = static_cast<Accumulate>(NumericTraits<OutputPixelType>::NonpositiveMin());
            const Accumulate high = static_cast<Accumulate>(NumericTraits<OutputPixelType>::max());
            it.Set(static_cast<OutputPixelType>(std::round(std::clamp(value, low, high))));
          }
          else
          {
            it.Set(static_cast<OutputPixelType>(value));
          }
        }
        else
        {
          it.Set(m_DefaultPixelValue);
        }
      }
    }
  }
  const std::lock_guard<std::mutex> lock(m_StatisticsMutex);
  m_MinimumJacobianDeterminant = std::min(m_MinimumJacobianDeterminant, minimum);
  m_MaximumJacobianDeterminant = std::max(m_MaximumJacobianDeterminant, maximum);
  m_FoldedVoxels += folded;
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
  os << indent << "Tolerance: " << m_Options.Tolerance << (m_Options.Tolerance > 0 ? "" : " (1e-3 spacing)")
     << std::endl;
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
  os << indent << "Written field: " << m_CentralDifferenceFoldedVoxels << " central-difference folds, "
     << m_DigitallyFoldedVoxels << " strict-test failures" << std::endl;
  os << indent << "Certificate: " << m_Certificate.Cells << " cells, singular values in ["
     << m_Certificate.SingularValueLower << ", " << m_Certificate.SingularValueUpper << "], K "
     << m_Certificate.MaximumDistortion << std::endl;
  os << indent << "Iterations: " << m_Iterations.size() << ", converged " << (m_Converged ? "yes" : "no")
     << ", residual " << m_Residual << std::endl;
  os << indent << "Jacobian determinant: min " << m_MinimumJacobianDeterminant << ", max "
     << m_MaximumJacobianDeterminant << ", folded voxels " << m_FoldedVoxels << std::endl;
}

} // namespace itk

#endif
