// Image headers, checked reads and verified writes (ffImageInformation.h, ffImageFileIO.h).
#include "ffImageFileIO.h"
#include "ffAtomicOutputFile.h"
#include "ffFileExtension.h"
#include "ffImageFileChecks.h"
#include "ffInputError.h"

#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <new>
#include <optional>
#include <vector>

#include <unistd.h>

namespace foldfree
{

namespace
{
/** A file the checks passed, as it was then: a command reads an image's header and then the image, and a .nii.gz
 * must not be decompressed twice for one answer. */
struct CheckedImageFile
{
  std::uintmax_t Size;
  std::filesystem::file_time_type Modified;
  bool ValuesChecked;
};
std::mutex CheckedImageFilesMutex;
std::map<std::string, CheckedImageFile> CheckedImageFiles;
} // namespace

bool
CheckImageDataCompleteOnce(const std::string & path, const std::string & option)
{
  std::error_code error;
  const std::string key = std::filesystem::absolute(path, error).lexically_normal().string();
  const auto size = std::filesystem::file_size(path, error);
  const auto modified = std::filesystem::last_write_time(path, error);
  {
    std::lock_guard<std::mutex> lock(CheckedImageFilesMutex);
    const auto found = CheckedImageFiles.find(key);
    if (!error && found != CheckedImageFiles.end() && found->second.Size == size && found->second.Modified == modified)
    {
      return found->second.ValuesChecked;
    }
  }
  const bool valuesChecked = CheckImageDataComplete(path, option);
  if (!error)
  {
    std::lock_guard<std::mutex> lock(CheckedImageFilesMutex);
    CheckedImageFiles[key] = { size, modified, valuesChecked };
  }
  return valuesChecked;
}

void
CheckFreeSpace(const std::string & stagedPath, const std::string & finalPath, double bytes)
{
  std::error_code error;
  const std::filesystem::path folder = std::filesystem::absolute(stagedPath).parent_path();
  const auto space = std::filesystem::space(folder, error);
  constexpr double margin = 1 << 20;
  if (!error && double(space.available) < bytes + margin)
  {
    throw InputError("'" + finalPath + "': the disk is full (" + std::to_string(space.available) +
                     " bytes free where the picture may need " + std::to_string(std::uint64_t(bytes + margin)) + ")");
  }
}

void
VerifyWrittenImage(const std::string & stagedPath, const std::string & finalPath)
{
  std::error_code error;
  const auto bytes = std::filesystem::file_size(stagedPath, error);
  if (error || bytes == 0)
  {
    throw InputError("'" + finalPath + "': the image was not written" + (error ? ": " + error.message() : "") +
                     " (is the disk full?)");
  }
  try
  {
    CheckImageDataComplete(stagedPath, "written");
    itk::ImageIOBase::Pointer io =
      itk::ImageIOFactory::CreateImageIO(stagedPath.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
    if (!io)
    {
      throw InputError("no reader recognises it");
    }
    io->SetFileName(stagedPath);
    io->ReadImageInformation();
  }
  catch (const std::exception & problem)
  {
    std::string why = problem.what();
    const auto staged = why.find(stagedPath);
    if (staged != std::string::npos)
    {
      why.replace(staged, stagedPath.size(), finalPath);
    }
    if (why.find("NaN or infinite") != std::string::npos)
    {
      // Written whole, but what was computed overflowed: an input too large to compute with, not a full disk.
      throw InputError("'" + finalPath +
                       "': the computed image holds NaN or infinite values (are the inputs' values too large to "
                       "compute with?); it is not written");
    }
    throw InputError("'" + finalPath + "': the written image is incomplete (is the disk full?): " + why);
  }
}

itk::ImageIOBase::Pointer
ReadImageHeader(const std::string & path, const std::string & option)
{
  if (std::filesystem::is_directory(path))
  {
    throw InputError(option + " '" + path + "': is a folder, not an image file");
  }
  if (!std::filesystem::is_regular_file(path))
  {
    throw InputError(option + " '" + path + "': no such file");
  }
  // Before ITK opens it: libpng aborts the process on a truncated PNG, even when only the header is read.
  CheckImageDataCompleteOnce(path, option);
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw InputError(option + " '" + path +
                     "': no ITK image reader recognises this file (NIfTI .nii/.nii.gz, MetaImage .mha/.mhd, NRRD "
                     ".nrrd/.nhdr, PNG are supported)");
  }
  io->SetFileName(path);
  try
  {
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError(option + " '" + path + "': cannot read the image header: " + error.GetDescription());
  }
  return io;
}

ImageInformation
ReadImageInformation(const std::string & path, const std::string & option)
{
  const itk::ImageIOBase::Pointer io = ReadImageHeader(path, option);
  ImageInformation information;
  information.Path = path;
  information.Dimension = io->GetNumberOfDimensions();
  // NIfTI stores a 2-D image as 3-D with one slice.
  if (information.Dimension == 3 && io->GetDimensions(2) == 1)
  {
    information.Dimension = 2;
  }
  information.ComponentType = static_cast<int>(io->GetComponentType());
  information.ComponentTypeName = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  information.Components = io->GetNumberOfComponents();
  if (information.Dimension != 2 && information.Dimension != 3)
  {
    throw InputError(option + " '" + path + "': a " + std::to_string(information.Dimension) +
                     "-D image; 2-D and 3-D images are supported");
  }
  // Colour images (a PNG slice with a palette, an RGB photograph) are read as their luminance, as ITK's reader
  // converts them for a scalar image type.
  const auto pixelType = io->GetPixelType();
  information.Colour =
    information.Components > 1 && (pixelType == itk::IOPixelEnum::RGB || pixelType == itk::IOPixelEnum::RGBA);
  if (information.Components != 1 && !information.Colour)
  {
    throw InputError(option + " '" + path + "': has " + std::to_string(information.Components) +
                     " components per pixel; a scalar image is expected");
  }
  for (unsigned int d = 0; d < std::min(3u, io->GetNumberOfDimensions()); ++d)
  {
    information.Geometry.Origin(d) = io->GetOrigin(d);
    information.Geometry.Spacing(d) = io->GetSpacing(d);
    const std::vector<double> axis = io->GetDirection(d);
    for (unsigned int r = 0; r < std::min<std::size_t>(3, axis.size()); ++r)
    {
      information.Geometry.Direction(r, d) = axis[r];
    }
  }
  // A header's geometry that ITK takes as it is, but no voxel grid has: named here, not later as a landmark outside
  // the grid or an index file's problem.
  const auto & geometry = information.Geometry;
  for (unsigned int d = 0; d < information.Dimension; ++d)
  {
    if (!std::isfinite(geometry.Spacing(d)) || geometry.Spacing(d) == 0.0)
    {
      throw InputError(option + " '" + path + "': the voxel spacing along axis " + std::to_string(d + 1) + " is " +
                       (std::isfinite(geometry.Spacing(d)) ? "0" : "not a finite number"));
    }
    if (io->GetDimensions(d) < 1)
    {
      throw InputError(option + " '" + path + "': the image has no voxels along axis " + std::to_string(d + 1));
    }
  }
  if (!geometry.Origin.allFinite() || !geometry.Direction.allFinite() ||
      std::abs(geometry.Direction.topLeftCorner(information.Dimension, information.Dimension).determinant()) < 1e-12)
  {
    throw InputError(option + " '" + path +
                     "': the image's origin or direction is not finite, or its direction "
                     "matrix is singular");
  }
  return information;
}

void
CheckImageOutputFormat(const std::string & path, const std::string & option)
{
  if (path.empty() || LowerCaseExtension(path) == ".vdb")
  {
    return;
  }
  if (!itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::WriteMode))
  {
    throw InputError(option + " '" + path +
                     "': no image writer for this extension; use .nii.gz or .nii (NIfTI), .mha or .mhd (MetaImage), "
                     ".nrrd or .nhdr (NRRD), or .png for 2-D");
  }
}

} // namespace foldfree
