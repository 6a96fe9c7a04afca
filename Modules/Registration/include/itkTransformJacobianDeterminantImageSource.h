#ifndef itkTransformJacobianDeterminantImageSource_h
#define itkTransformJacobianDeterminantImageSource_h

#include "itkGenerateImageSource.h"
#include "itkTransform.h"
#include "itkVector.h"

namespace itk
{

/** \class TransformJacobianDeterminantImageSource
 * \brief The analytic Jacobian determinant det dT/dx of a transform, at the voxel centres of an output grid.
 *
 * The grid comes from GenerateImageSource (size, spacing, origin, direction, or a reference image with
 * UseReferenceImageOn). Each voxel gets det of the transform's ComputeJacobianWithRespectToPosition at the voxel's
 * physical centre, so the value is that of the smooth map, not of finite differences of a sampled field, and does not
 * depend on the direction or spacing of the grid. For itk::FoldoverFreeRBFTransform the chain rule over its steps is
 * evaluated a run of voxels at a time (the map's block form).
 *
 * With ComputeDisplacementFieldOn, output 1 is the displacement u(x) = T(x) - x of the same evaluation (what
 * itk::TransformToDisplacementFieldFilter gives, in one pass with det J instead of two).
 *
 * Each voxel is independent of the others: the source fills exactly the requested region (DynamicThreadedGenerateData),
 * so it streams (StreamingImageFilter, ImageFileWriter::SetNumberOfStreamDivisions) with results identical to one
 * piece.
 * \ingroup FoldFreeRegistration
 */
template <typename TOutputImage,
          typename TTransformPrecisionType = double,
          typename TDisplacementField =
            Image<Vector<float, TOutputImage::ImageDimension>, TOutputImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT TransformJacobianDeterminantImageSource : public GenerateImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TransformJacobianDeterminantImageSource);

  using Self = TransformJacobianDeterminantImageSource;
  using Superclass = GenerateImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self) itkTypeMacro(TransformJacobianDeterminantImageSource, GenerateImageSource);

  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;

  using OutputImageType = TOutputImage;
  using OutputImageRegionType = typename TOutputImage::RegionType;
  using TransformType = Transform<TTransformPrecisionType, ImageDimension, ImageDimension>;
  using DisplacementFieldType = TDisplacementField;
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;

  /** The transform whose det J is sampled (fixed space to moving space, as ResampleImageFilter takes it). */
  itkSetConstObjectMacro(Transform, TransformType);
  itkGetConstObjectMacro(Transform, TransformType);

  /** Off by default; on: output 1 is the displacement field of the same evaluation. */
  itkSetMacro(ComputeDisplacementField, bool);
  itkGetConstMacro(ComputeDisplacementField, bool);
  itkBooleanMacro(ComputeDisplacementField);
  DisplacementFieldType *
  GetDisplacementField()
  {
    return itkDynamicCastInDebugMode<DisplacementFieldType *>(this->ProcessObject::GetOutput(1));
  }

protected:
  TransformJacobianDeterminantImageSource();
  ~TransformJacobianDeterminantImageSource() override = default;

  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;
  void
  GenerateOutputInformation() override;
  void
  AllocateOutputs() override;
  void
  BeforeThreadedGenerateData() override;
  void
  DynamicThreadedGenerateData(const OutputImageRegionType & region) override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  typename TransformType::ConstPointer m_Transform;
  bool m_ComputeDisplacementField{ false };
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTransformJacobianDeterminantImageSource.hxx"
#endif

#endif
