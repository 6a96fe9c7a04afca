#ifndef itkFoldoverFreeLandmarkWarpImageFilter_hxx
#define itkFoldoverFreeLandmarkWarpImageFilter_hxx

#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffDigitalDiffeomorphism.h"
#include "ffImageVoxelCentres.h"
#include "ffInputError.h"

#include "itkImageScanlineIterator.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMath.h"
#include "itkProgressTransformer.h"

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
    this->UpdateProgress(solveShare * float(foldfree::ResidualProgress(initialResidual, record.Residual, tolerance)));
  };

  m_DigitalDiffeomorphismStatistics = {};
  m_DigitallyFoldedVoxels = 0;
  foldfree::SampleGrid<ImageDimension> grid;
  {
    const RegionType region = output->GetBufferedRegion();
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      grid.Size[d] = static_cast<Eigen::Index>(region.GetSize(d));
    }
    grid.OrientationSign = vnl_determinant(output->GetDirection().GetVnlMatrix().as_ref()) > 0.0 ? 1.0 : -1.0;
  }
  if (m_EnforceDigitalDiffeomorphism)
  {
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

  this->UpdateProgress(0.0f);
  foldfree::DeformationResult<ImageDimension> result;
  {
    PointMatrixType samples = foldfree::ImageVoxelCentres<ImageDimension>(output);
    try
    {
      // The voxel centres become the result's positions in place: one 24-byte-per-voxel array less at the peak.
      result = foldfree::DeformFoldoverFree<ImageDimension>(std::move(samples), fixed, moving, options);
    }
    catch (const foldfree::InputError & error)
    {
      itkExceptionMacro(<< error.what());
    }
  }
  if (m_EnforceDigitalDiffeomorphism || m_CountDigitallyFoldedVoxels)
  {
    m_DigitallyFoldedVoxels =
      SizeValueType(foldfree::CountDigitallyFoldedVoxels<ImageDimension>(grid, result.Positions));
  }
  m_Iterations = result.Iterations;
  m_Converged = result.Converged;
  m_Residual = result.Residual;
  m_StopReason = result.StopReason;
  m_Transform = TransformType::New();
  typename TransformType::OptionsType transformOptions = options;
  transformOptions.Observer = nullptr;
  transformOptions.StepLimiter = m_Options.StepLimiter; // not the grid-bound digital check
  m_Transform->SetOptions(transformOptions);
  m_Transform->SetCompositeMap(std::move(result.Map));
  const auto solved = Clock::now();
  m_SolveSeconds = std::chrono::duration<double>(solved - start).count();
  this->UpdateProgress(solveShare);

  m_Interpolator->SetInputImage(this->GetInput());
  ProgressTransformer resampleProgress(solveShare, 1.0f, this);
  this->GetMultiThreader()->template ParallelizeImageRegion<ImageDimension>(
    output->GetRequestedRegion(),
    [this, &result](const RegionType & region)
    { this->ResampleRegion(region, result.Positions, result.LogJacobianDeterminant); },
    resampleProgress.GetProcessObject());

  const Eigen::VectorXd & logDet = result.LogJacobianDeterminant;
  m_MinimumJacobianDeterminant = logDet.size() ? std::exp(logDet.minCoeff()) : 1.0;
  m_MaximumJacobianDeterminant = logDet.size() ? std::exp(logDet.maxCoeff()) : 1.0;
  // Counted from the accumulated product itself: each step's det(I + delta G) > 0 at every voxel, so the log is
  // finite; a non-finite value would mean a step took det <= 0.
  m_FoldedVoxels = SizeValueType((!logDet.array().isFinite()).count());
  m_ResampleSeconds = std::chrono::duration<double>(Clock::now() - solved).count();
}

template <typename TInputImage, typename TOutputImage, typename TFieldValueType>
void
FoldoverFreeLandmarkWarpImageFilter<TInputImage, TOutputImage, TFieldValueType>::ResampleRegion(
  const RegionType & region,
  const PointMatrixType & positions,
  const Eigen::VectorXd & logDet)
{
  OutputImageType * output = this->GetOutput();
  DisplacementFieldType * field = this->GetDisplacementField();
  JacobianImageType * jacobian = this->GetJacobianDeterminantImage();
  const InputImageType * moving = this->GetInput();
  using Accumulate = typename NumericTraits<OutputPixelType>::RealType;
  // One scan line at a time: the three outputs share the grid, so their iterators advance together, and the voxel
  // centre moves by the first index axis' physical step along a line.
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
  for (; !it.IsAtEnd(); it.NextLine(), fieldIt.NextLine(), jacobianIt.NextLine())
  {
    const IndexType first = it.GetIndex();
    output->TransformIndexToPhysicalPoint(first, lineStart);
    Eigen::Index offset = static_cast<Eigen::Index>(output->ComputeOffset(first));
    for (double i = 0.0; !it.IsAtEndOfLine(); ++it, ++fieldIt, ++jacobianIt, ++offset, i += 1.0)
    {
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        mapped[d] = positions(offset, d);
        displacement[d] = static_cast<TFieldValueType>(positions(offset, d) - (lineStart[d] + step[d] * i));
      }
      fieldIt.Set(displacement);
      jacobianIt.Set(static_cast<TFieldValueType>(std::exp(logDet(offset))));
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
  os << indent << "CountDigitallyFoldedVoxels: " << (m_CountDigitallyFoldedVoxels ? "On" : "Off") << " ("
     << m_DigitallyFoldedVoxels << " voxels)" << std::endl;
  os << indent << "Iterations: " << m_Iterations.size() << ", converged " << (m_Converged ? "yes" : "no")
     << ", residual " << m_Residual << std::endl;
  os << indent << "Jacobian determinant: min " << m_MinimumJacobianDeterminant << ", max "
     << m_MaximumJacobianDeterminant << ", folded voxels " << m_FoldedVoxels << std::endl;
}

} // namespace itk

#endif
