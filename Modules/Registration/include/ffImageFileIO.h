#pragma once

// ITK image reading and writing with checked files: errors become InputError naming the option and the file, a
// truncated or non-finite input is refused, a written file is read back. Writers take the path to write (a staged
// temporary file, say) and the final path that errors name.
#include "ffCompositeMap.h"
#include "ffImageInformation.h"
#include "ffImageFileChecks.h"
#include "ffImageVoxelCentres.h"
#include "ffInverseDisplacementField.h"
#include "ffFileExtension.h"
#include "ffInputError.h"

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOBase.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkVector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <type_traits>

namespace foldfree
{

/** An ITK exception's description without the "ITK ERROR: Class(0x...): " prefix of itkExceptionMacro. */
inline std::string
ITKErrorMessage(const itk::ExceptionObject & error)
{
  const std::string description = error.GetDescription();
  const auto prefix = description.find("ITK ERROR: ");
  const auto end = description.find("): ", prefix == std::string::npos ? 0 : prefix);
  return prefix != std::string::npos && end != std::string::npos ? description.substr(end + 3) : description;
}

/** Opens `path` with the ITK image IO that recognises it and reads its header. Throws InputError naming `option` and
 * `path` if the file is missing, no IO reads it, or its header is unreadable. */
itk::ImageIOBase::Pointer
ReadImageHeader(const std::string & path, const std::string & option);

/** CheckImageDataComplete (ffImageFileChecks.h) once per file and version: a file already checked unchanged in this
 * process is not read again. Returns whether every value was checked for finiteness. */
bool
CheckImageDataCompleteOnce(const std::string & path, const std::string & option);

/** Throws InputError naming `finalPath` when the image written to `stagedPath` is incomplete: ITK's NIfTI, MetaImage
 * and PNG writers report a full disk on the console at most, and leave a truncated file. NIfTI (decompressed), raw
 * MetaImage and PNG files are measured against their headers; every file must exist and be re-readable by ITK. */
void
VerifyWrittenImage(const std::string & stagedPath, const std::string & finalPath);

namespace detail
{
template <typename T>
struct IsFloatingPixel : std::is_floating_point<T>
{
};
template <typename T, unsigned int N>
struct IsFloatingPixel<itk::Vector<T, N>> : std::is_floating_point<T>
{
};
} // namespace detail

/** Reads an image; a missing or unreadable file, a truncated NIfTI file and (for floating-point pixels) a NaN or
 * infinite value are InputErrors naming `option`, `path` and, for a value, the first voxel's 0-based index. */
template <typename TImage>
typename TImage::Pointer
ReadImage(const std::string & path, const std::string & option)
{
  if (std::filesystem::is_directory(path))
  {
    throw InputError(option + " '" + path + "': is a folder, not an image file");
  }
  CheckImageDataCompleteOnce(path, option);
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path);
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError(option + " '" + path + "': cannot read the image: " + ITKErrorMessage(error));
  }
  typename TImage::Pointer image = reader->GetOutput();
  using PixelType = typename TImage::PixelType;
  // Every format, NIfTI included: converting to the pixel type can overflow a finite value (1e300 read as float).
  if constexpr (detail::IsFloatingPixel<PixelType>::value)
  {
    itk::ImageRegionConstIterator<TImage> it(image, image->GetBufferedRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      bool finite = true;
      if constexpr (std::is_floating_point_v<PixelType>)
      {
        finite = std::isfinite(it.Get());
      }
      else
      {
        for (unsigned int c = 0; c < PixelType::Dimension; ++c)
        {
          finite = finite && std::isfinite(it.Get()[c]);
        }
      }
      if (!finite)
      {
        std::ostringstream index;
        index << it.GetIndex();
        throw InputError(option + " '" + path + "': voxel " + index.str() +
                         " holds a NaN or infinite value (a field or image must be finite everywhere)");
      }
    }
  }
  return image;
}

/** Throws InputError naming `finalPath` when the file system of `stagedPath` has less than `bytes` (plus a margin)
 * free: ITK's PNG writer crashes (SIGSEGV in libpng) when the disk fills during the write, so a PNG is only begun
 * when its uncompressed size fits. */
void
CheckFreeSpace(const std::string & stagedPath, const std::string & finalPath, double bytes);

template <typename TImage>
void
WriteImage(const TImage * image, const std::string & stagedPath, const std::string & finalPath)
{
  if (LowerCaseExtension(finalPath) == ".png")
  {
    CheckFreeSpace(stagedPath,
                   finalPath,
                   double(image->GetBufferedRegion().GetNumberOfPixels()) * double(sizeof(typename TImage::PixelType)));
  }
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(stagedPath);
  writer->SetUseCompression(true);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError("'" + finalPath + "': cannot write the image: " + ITKErrorMessage(error));
  }
  VerifyWrittenImage(stagedPath, finalPath);
}

/** Writes `image` with pixel type TPixel: rounded and clamped to TPixel's range for integer types. */
template <typename TPixel, unsigned int VDimension>
void
WriteImageAs(const itk::Image<float, VDimension> * image, const std::string & stagedPath, const std::string & finalPath)
{
  using TargetType = itk::Image<TPixel, VDimension>;
  auto target = TargetType::New();
  target->CopyInformation(image);
  target->SetRegions(image->GetLargestPossibleRegion());
  target->Allocate();
  itk::ImageRegionConstIterator<itk::Image<float, VDimension>> from(image, image->GetLargestPossibleRegion());
  itk::ImageRegionIterator<TargetType> to(target, target->GetLargestPossibleRegion());
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    if constexpr (std::numeric_limits<TPixel>::is_integer)
    {
      const double low = double(std::numeric_limits<TPixel>::lowest());
      const double high = double(std::numeric_limits<TPixel>::max());
      to.Set(static_cast<TPixel>(std::clamp(std::round(double(from.Get())), low, high)));
    }
    else
    {
      to.Set(static_cast<TPixel>(from.Get()));
    }
  }
  WriteImage(target.GetPointer(), stagedPath, finalPath);
}

/** Writes a float image with the component type the input file had, so a uint8 volume stays uint8. */
template <unsigned int VDimension>
void
WriteImage(const itk::Image<float, VDimension> * image,
           const std::string & stagedPath,
           const ImageInformation & like,
           const std::string & finalPath)
{
  switch (static_cast<itk::IOComponentEnum>(like.ComponentType))
  {
    case itk::IOComponentEnum::UCHAR:
      return WriteImageAs<unsigned char>(image, stagedPath, finalPath);
    case itk::IOComponentEnum::CHAR:
      return WriteImageAs<signed char>(image, stagedPath, finalPath);
    case itk::IOComponentEnum::USHORT:
      return WriteImageAs<unsigned short>(image, stagedPath, finalPath);
    case itk::IOComponentEnum::SHORT:
      return WriteImageAs<short>(image, stagedPath, finalPath);
    case itk::IOComponentEnum::UINT:
      return WriteImageAs<unsigned int>(image, stagedPath, finalPath);
    case itk::IOComponentEnum::INT:
      return WriteImageAs<int>(image, stagedPath, finalPath);
    case itk::IOComponentEnum::DOUBLE:
      return WriteImageAs<double>(image, stagedPath, finalPath);
    default:
      return WriteImage(image, stagedPath, finalPath);
  }
}

} // namespace foldfree
