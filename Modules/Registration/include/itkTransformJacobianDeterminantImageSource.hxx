#ifndef itkTransformJacobianDeterminantImageSource_hxx
#define itkTransformJacobianDeterminantImageSource_hxx

#include "itkTransformJacobianDeterminantImageSource.h"

#include "itkFoldoverFreeRBFTransform.h"
#include "itkImageScanlineIterator.h"
#include "itkTotalProgressReporter.h"
#include "vnl/vnl_det.h"

#include <algorithm>

namespace itk
{

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::
  TransformJacobianDeterminantImageSource()
{
  this->DynamicMultiThreadingOn();
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
}

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
DataObject::Pointer
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::MakeOutput(
  DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return TDisplacementField::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
void
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::
  GenerateOutputInformation()
{
  // GenerateImageSource's own version casts every output to TOutputImage; the field is another type.
  using ImageBaseType = ImageBase<ImageDimension>;
  const ImageBaseType * reference = this->GetReferenceImage();
  const bool fromReference = this->GetUseReferenceImage() && reference != nullptr;
  for (unsigned int n = 0; n < this->GetNumberOfIndexedOutputs(); ++n)
  {
    auto * output = dynamic_cast<ImageBaseType *>(this->ProcessObject::GetOutput(n));
    if (output == nullptr)
    {
      continue;
    }
    if (fromReference)
    {
      output->SetLargestPossibleRegion(reference->GetLargestPossibleRegion());
      output->SetSpacing(reference->GetSpacing());
      output->SetOrigin(reference->GetOrigin());
      output->SetDirection(reference->GetDirection());
    }
    else
    {
      output->SetLargestPossibleRegion(typename ImageBaseType::RegionType(this->GetStartIndex(), this->GetSize()));
      output->SetSpacing(this->GetSpacing());
      output->SetOrigin(this->GetOrigin());
      output->SetDirection(this->GetDirection());
    }
  }
}

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
void
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::AllocateOutputs()
{
  // The field costs 3 values a voxel: allocated only when asked for.
  TOutputImage * output = this->GetOutput();
  output->SetBufferedRegion(output->GetRequestedRegion());
  output->Allocate();
  if (m_ComputeDisplacementField)
  {
    DisplacementFieldType * field = this->GetDisplacementField();
    field->SetBufferedRegion(field->GetRequestedRegion());
    field->Allocate();
  }
}

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
void
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::
  BeforeThreadedGenerateData()
{
  if (m_Transform.IsNull())
  {
    itkExceptionMacro("no transform set");
  }
}

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
void
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::
  DynamicThreadedGenerateData(const OutputImageRegionType & region)
{
  using OutputPixelType = typename TOutputImage::PixelType;
  using FoldoverFreeType = FoldoverFreeRBFTransform<TTransformPrecisionType, ImageDimension>;
  using MapType = foldfree::CompositeMap<ImageDimension>;
  constexpr int W = MapType::BlockWidth;
  TOutputImage * output = this->GetOutput();
  TotalProgressReporter progress(this, output->GetRequestedRegion().GetNumberOfPixels());
  // The block form of the map for FoldFree's own (forward) transform; any other transform one voxel at a time.
  const auto * foldoverFree = dynamic_cast<const FoldoverFreeType *>(m_Transform.GetPointer());
  const MapType * map = (foldoverFree && !foldoverFree->GetInverse()) ? &foldoverFree->GetCompositeMap() : nullptr;
  double step[ImageDimension];
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    step[d] = output->GetDirection()(d, 0) * output->GetSpacing()[0];
  }
  typename MapType::VectorType centres[W];
  typename MapType::VectorType images[W];
  typename MapType::MatrixType jacobians[W];
  typename TransformType::JacobianPositionType jacobian;
  typename TransformType::InputPointType point;
  typename TOutputImage::PointType lineStart;
  typename DisplacementFieldType::PixelType displacement;
  const SizeValueType lineLength = region.GetSize(0);
  DisplacementFieldType * field = m_ComputeDisplacementField ? this->GetDisplacementField() : nullptr;
  ImageScanlineIterator<DisplacementFieldType> fieldIt;
  if (field)
  {
    fieldIt = ImageScanlineIterator<DisplacementFieldType>(field, region);
  }
  for (ImageScanlineIterator<TOutputImage> it(output, region); !it.IsAtEnd();
       it.NextLine(), field ? fieldIt.NextLine() : void())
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
      if (map)
      {
        map->TransformBlock(centres, count, images, jacobians);
        for (int s = 0; s < count; ++s, ++it)
        {
          it.Set(static_cast<OutputPixelType>(jacobians[s].determinant()));
          if (field)
          {
            for (unsigned int d = 0; d < ImageDimension; ++d)
            {
              displacement[d] =
                static_cast<typename DisplacementFieldType::PixelType::ValueType>(images[s](d) - centres[s](d));
            }
            fieldIt.Set(displacement);
            ++fieldIt;
          }
        }
      }
      else
      {
        for (int s = 0; s < count; ++s, ++it)
        {
          for (unsigned int d = 0; d < ImageDimension; ++d)
          {
            point[d] = centres[s](d);
          }
          m_Transform->ComputeJacobianWithRespectToPosition(point, jacobian);
          it.Set(static_cast<OutputPixelType>(vnl_det(jacobian)));
          if (field)
          {
            const auto image = m_Transform->TransformPoint(point);
            for (unsigned int d = 0; d < ImageDimension; ++d)
            {
              displacement[d] = static_cast<typename DisplacementFieldType::PixelType::ValueType>(image[d] - point[d]);
            }
            fieldIt.Set(displacement);
            ++fieldIt;
          }
        }
      }
    }
    progress.Completed(lineLength);
  }
}

template <typename TOutputImage, typename TTransformPrecisionType, typename TDisplacementField>
void
TransformJacobianDeterminantImageSource<TOutputImage, TTransformPrecisionType, TDisplacementField>::PrintSelf(
  std::ostream & os,
  Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Transform: " << (m_Transform ? m_Transform->GetNameOfClass() : "(none)") << std::endl;
  os << indent << "ComputeDisplacementField: " << (m_ComputeDisplacementField ? "On" : "Off") << std::endl;
}

} // namespace itk

#endif
