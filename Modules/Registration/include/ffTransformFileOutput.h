#pragma once

// The map as ITK transform files: FoldFree's own transform (.h5, .tfm, .txt), and the displacement field as an
// itk::DisplacementFieldTransform .h5, the form 3D Slicer and ANTs load.
#include "ffCompositeMap.h"
#include "ffFileExtension.h"
#include "ffImageFileIO.h"
#include "ffInputError.h"

#include "itkDisplacementFieldTransform.h"
#include "itkFoldoverFreeRBFTransform.h"
#include "itkFoldoverFreeTransformFactory.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkTransformFileReader.h"
#include "itkTransformFileWriter.h"

#include <cmath>
#include <string>

namespace foldfree
{

enum class TransformFileKind
{
  FoldFreeJSON, ///< .json: FoldFree's composite-map file (Documentation/TransformFile.md)
  ITK           ///< .h5 (HDF5), .tfm or .txt (ITK's text format): read by itk::TransformFileReader
};

/** The kind of a --transform output from its extension; an unknown one is refused before any work. */
inline TransformFileKind
TransformOutputKind(const std::string & path, const std::string & option)
{
  if (HasExtension(path, ".json"))
  {
    return TransformFileKind::FoldFreeJSON;
  }
  if (HasExtension(path, ".h5") || HasExtension(path, ".hdf5") || HasExtension(path, ".tfm") ||
      HasExtension(path, ".txt"))
  {
    return TransformFileKind::ITK;
  }
  throw InputError(option + " '" + path +
                   "': unknown transform extension; use .h5, .tfm or .txt (ITK transform files) or .json (FoldFree's "
                   "map file)");
}

/** A displacement-field transform output must be HDF5 (ITK writes a whole field only there). */
inline void
CheckDisplacementTransformOutput(const std::string & path, const std::string & option)
{
  if (!path.empty() && !HasExtension(path, ".h5") && !HasExtension(path, ".hdf5"))
  {
    throw InputError(
      option + " '" + path +
      "': a displacement-field transform (ITK's DisplacementFieldTransform) is written as .h5 (HDF5); for "
      "a field image use "
      "--displacement-field");
  }
}

namespace detail
{
/** Reads back what TransformFileWriter wrote: ITK's writer can leave a file its reader refuses. */
inline itk::TransformBaseTemplate<double>::ConstPointer
ReadBackTransform(const std::string & stagedPath, const std::string & finalPath)
{
  itk::RegisterFoldoverFreeTransforms();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(stagedPath);
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError("'" + finalPath + "': the written transform file does not read back: " + ITKErrorMessage(error));
  }
  if (reader->GetTransformList()->size() != 1)
  {
    throw InputError("'" + finalPath + "': the written transform file does not hold one transform");
  }
  return reader->GetTransformList()->front().GetPointer();
}

inline void
WriteTransformFile(const itk::TransformBaseTemplate<double> * transform,
                   const std::string & stagedPath,
                   const std::string & finalPath)
{
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetInput(transform);
  writer->SetFileName(stagedPath);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError("'" + finalPath + "': cannot write the transform: " + ITKErrorMessage(error));
  }
}
} // namespace detail

/** Writes the map as itk::FoldoverFreeRBFTransform (its FixedParameters are the whole map) and checks that the file
 * reads back to the same map, bit for bit. */
template <unsigned int VDimension>
void
WriteFoldoverFreeTransformFile(const CompositeMap<VDimension> & map,
                               const std::string & stagedPath,
                               const std::string & finalPath)
{
  using TransformType = itk::FoldoverFreeRBFTransform<double, VDimension>;
  auto transform = TransformType::New();
  transform->SetCompositeMap(map);
  detail::WriteTransformFile(transform, stagedPath, finalPath);
  const auto read = detail::ReadBackTransform(stagedPath, finalPath);
  const auto * readMap = dynamic_cast<const TransformType *>(read.GetPointer());
  if (readMap == nullptr || readMap->GetFixedParameters() != transform->GetFixedParameters())
  {
    throw InputError("'" + finalPath + "': the written transform file does not read back to the same map");
  }
}

/** Writes `field` (u(x) = T(x) - x, LPS mm, on its grid) as an itk::DisplacementFieldTransform<double> and checks
 * that the file reads back to the same displacements. */
template <typename TField>
void
WriteDisplacementFieldTransformFile(const TField * field, const std::string & stagedPath, const std::string & finalPath)
{
  constexpr unsigned int Dimension = TField::ImageDimension;
  using TransformType = itk::DisplacementFieldTransform<double, Dimension>;
  using DoubleFieldType = typename TransformType::DisplacementFieldType;
  auto converted = DoubleFieldType::New();
  converted->CopyInformation(field);
  converted->SetRegions(field->GetBufferedRegion());
  converted->Allocate();
  itk::ImageRegionConstIterator<TField> from(field, field->GetBufferedRegion());
  itk::ImageRegionIterator<DoubleFieldType> to(converted, converted->GetBufferedRegion());
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    typename DoubleFieldType::PixelType value;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      value[d] = static_cast<double>(from.Get()[d]);
    }
    to.Set(value);
  }
  auto transform = TransformType::New();
  transform->SetDisplacementField(converted);
  detail::WriteTransformFile(transform, stagedPath, finalPath);
  const auto read = detail::ReadBackTransform(stagedPath, finalPath);
  const auto * readField = dynamic_cast<const TransformType *>(read.GetPointer());
  if (readField == nullptr || readField->GetParameters() != transform->GetParameters() ||
      readField->GetFixedParameters() != transform->GetFixedParameters())
  {
    throw InputError("'" + finalPath + "': the written displacement-field transform does not read back the same");
  }
}

} // namespace foldfree
