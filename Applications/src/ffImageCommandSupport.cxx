#include "ffImageCommandSupport.h"
#include "ffAtomicOutputFile.h"
#include "ffCommand.h"
#include "ffImageIO.h"
#include "ffInputError.h"

#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <vector>

#include <unistd.h>

namespace foldfree
{

namespace
{
// The bytes of a NIfTI-1 or NIfTI-2 file (decompressed for .nii.gz), counted up to `enough`; nothing if the file is
// not a single-file NIfTI.
struct NIfTISize
{
  std::uint64_t Expected{ 0 };
  std::uint64_t Present{ 0 };
  /** Floating-point values that are NaN or infinite (niftilib's reader, under ITK's, sets them to 0 silently). */
  std::uint64_t NonFinite{ 0 };
  std::array<std::uint64_t, 3> FirstNonFinite{};
};

template <typename T>
T
ReadAt(const unsigned char * bytes, std::size_t offset, bool swap)
{
  unsigned char copy[sizeof(T)];
  std::memcpy(copy, bytes + offset, sizeof(T));
  if (swap)
  {
    std::reverse(copy, copy + sizeof(T));
  }
  T value;
  std::memcpy(&value, copy, sizeof(T));
  return value;
}

std::optional<NIfTISize>
MeasureNIfTI(const std::string & path)
{
  const std::string lower = [&path]()
  {
    std::string text = path;
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return text;
  }();
  const auto endsWith = [&lower](const char * suffix)
  {
    const std::size_t n = std::strlen(suffix);
    return lower.size() >= n && lower.compare(lower.size() - n, n, suffix) == 0;
  };
  if (!endsWith(".nii") && !endsWith(".nii.gz"))
  {
    return std::nullopt;
  }
  gzFile file = gzopen(path.c_str(), "rb"); // reads uncompressed files as they are
  if (!file)
  {
    return std::nullopt;
  }
  unsigned char header[540] = {};
  const int got = gzread(file, header, sizeof(header));
  NIfTISize size;
  std::uint64_t voxels = 1;
  std::uint64_t bitsPerVoxel = 0;
  double offset = 0.0;
  int datatype = 0;
  std::array<std::uint64_t, 3> spatial{ 1, 1, 1 };
  const std::int32_t first = ReadAt<std::int32_t>(header, 0, false);
  const bool swapped = first != 348 && first != 540;
  const std::int32_t sizeofHeader = ReadAt<std::int32_t>(header, 0, swapped);
  if (got >= 348 && sizeofHeader == 348)
  {
    const int dimensions = ReadAt<std::int16_t>(header, 40, swapped);
    for (int d = 1; d <= std::clamp(dimensions, 0, 7); ++d)
    {
      const std::uint64_t n =
        std::uint64_t(std::max<std::int16_t>(1, ReadAt<std::int16_t>(header, 40 + 2 * d, swapped)));
      voxels *= n;
      if (d <= 3)
      {
        spatial[std::size_t(d - 1)] = n;
      }
    }
    datatype = ReadAt<std::int16_t>(header, 70, swapped);
    bitsPerVoxel = std::uint64_t(std::max<std::int16_t>(0, ReadAt<std::int16_t>(header, 72, swapped)));
    offset = std::max(352.0, double(ReadAt<float>(header, 108, swapped)));
  }
  else if (got >= 540 && sizeofHeader == 540)
  {
    const std::int64_t dimensions = ReadAt<std::int64_t>(header, 16, swapped);
    for (int d = 1; d <= int(std::clamp<std::int64_t>(dimensions, 0, 7)); ++d)
    {
      const std::uint64_t n =
        std::uint64_t(std::max<std::int64_t>(1, ReadAt<std::int64_t>(header, 16 + 8 * d, swapped)));
      voxels *= n;
      if (d <= 3)
      {
        spatial[std::size_t(d - 1)] = n;
      }
    }
    datatype = ReadAt<std::int16_t>(header, 12, swapped);
    bitsPerVoxel = std::uint64_t(std::max<std::int16_t>(0, ReadAt<std::int16_t>(header, 14, swapped)));
    offset = std::max(544.0, double(ReadAt<std::int64_t>(header, 168, swapped)));
  }
  else
  {
    gzclose(file);
    return std::nullopt; // not NIfTI: ITK's own header check reports it
  }
  const std::uint64_t dataStart = std::uint64_t(offset);
  size.Expected = dataStart + voxels * bitsPerVoxel / 8;
  // Floating-point data: every value is checked (complex types as pairs of reals).
  const std::size_t realSize = datatype == 16 || datatype == 32 ? 4 : (datatype == 64 || datatype == 1792 ? 8 : 0);
  const std::uint64_t spatialVoxels = spatial[0] * spatial[1] * spatial[2];
  unsigned char carry[8];
  std::size_t carried = 0;
  std::uint64_t element = 0;
  const auto check = [&](const unsigned char * bytes)
  {
    const double value = realSize == 4 ? double(ReadAt<float>(bytes, 0, swapped)) : ReadAt<double>(bytes, 0, swapped);
    if (!std::isfinite(value) && size.NonFinite++ == 0)
    {
      // Complex values count twice per voxel; vector components are NIfTI's slowest dimension.
      const std::uint64_t voxel = (datatype == 32 || datatype == 1792 ? element / 2 : element) % spatialVoxels;
      size.FirstNonFinite = { voxel % spatial[0],
                              (voxel / spatial[0]) % spatial[1],
                              voxel / (spatial[0] * spatial[1]) };
    }
    ++element;
  };
  // The bytes of the stream from `position` on: those of the data are checked value by value.
  const auto consume = [&](const unsigned char * bytes, std::uint64_t count, std::uint64_t position)
  {
    if (realSize == 0 || position + count <= dataStart)
    {
      return;
    }
    std::uint64_t at = position < dataStart ? dataStart - position : 0;
    const std::uint64_t stop = std::min(count, size.Expected > position ? size.Expected - position : 0);
    while (at < stop)
    {
      if (carried > 0 || stop - at < realSize)
      {
        carry[carried++] = bytes[at++];
        if (carried == realSize)
        {
          check(carry);
          carried = 0;
        }
        continue;
      }
      check(bytes + at);
      at += realSize;
    }
  };
  size.Present = std::uint64_t(std::max(got, 0));
  consume(header, size.Present, 0);
  std::vector<unsigned char> buffer(1u << 20);
  while (size.Present < size.Expected)
  {
    const int read = gzread(file, buffer.data(), unsigned(buffer.size()));
    if (read <= 0)
    {
      break; // end of the data, or a damaged stream (a truncated .gz ends here too)
    }
    consume(buffer.data(), std::uint64_t(read), size.Present);
    size.Present += std::uint64_t(read);
  }
  gzclose(file);
  return size;
}
} // namespace

void
CheckImageDataComplete(const std::string & path, const std::string & option)
{
  // ITK's NIfTI reader fills the voxels a truncated file lacks with 0 and reports success.
  const auto size = MeasureNIfTI(path);
  if (size && size->Present < size->Expected)
  {
    throw InputError(option + " '" + path + "': the file holds " + std::to_string(size->Present) + " of the " +
                     std::to_string(size->Expected) + " bytes its NIfTI header declares (truncated or damaged)");
  }
  // ...and the reader under ITK's NIfTI IO turns NaN and infinite values into 0 without a word.
  if (size && size->NonFinite > 0)
  {
    const auto & v = size->FirstNonFinite;
    throw InputError(option + " '" + path + "': voxel [" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
                     std::to_string(v[2]) + "] holds a NaN or infinite value (" + std::to_string(size->NonFinite) +
                     " values in all; a field or image must be finite everywhere)");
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
  return information;
}

int
RunReportingErrors(const std::string & command, std::ostream & err, const std::function<int()> & work)
{
  try
  {
    return work();
  }
  catch (const InputError & error)
  {
    err << "foldfree " << command << ": " << error.what() << "\n";
  }
  catch (const itk::ExceptionObject & error)
  {
    err << "foldfree " << command << ": " << ITKErrorMessage(error) << "\n";
  }
  catch (const std::exception & error)
  {
    err << "foldfree " << command << ": " << error.what() << "\n";
  }
  return ExitFailure;
}

void
PrintWrittenFiles(std::ostream & out, const std::vector<std::pair<std::string, std::string>> & files)
{
  std::size_t width = 0;
  for (const auto & [what, path] : files)
  {
    width = std::max(width, what.size());
  }
  out << "wrote:\n";
  for (const auto & [what, path] : files)
  {
    if (!path.empty())
    {
      out << "  " << what << std::string(width + 2 - what.size(), ' ') << path << "\n";
    }
  }
}

void
WriteText(const std::string & path, const std::string & text, const std::string & finalPath)
{
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream << text;
  stream.close();
  if (!stream)
  {
    throw InputError("'" + finalPath + "': cannot write the file");
  }
}

bool
IsTerminal(const std::ostream & stream)
{
  if (&stream == &std::cerr)
  {
    return ::isatty(fileno(stderr));
  }
  if (&stream == &std::cout)
  {
    return ::isatty(fileno(stdout));
  }
  return false;
}

ProgressBar::ProgressBar(std::ostream & stream, std::string label)
  : m_Stream(stream), m_Label(std::move(label)), m_Enabled(IsTerminal(stream))
{
}

ProgressBar::~ProgressBar()
{
  if (m_Drawn)
  {
    Update(1.0);
    m_Stream << "\n" << std::flush;
  }
}

void
ProgressBar::Update(double fraction)
{
  if (!m_Enabled)
  {
    return;
  }
  const int percent = static_cast<int>(100.0 * std::clamp(fraction, 0.0, 1.0));
  if (percent == m_Shown && m_Drawn)
  {
    return;
  }
  m_Shown = percent;
  constexpr int width = 40;
  const int filled = percent * width / 100;
  m_Stream << "\r" << m_Label << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << percent
           << "%" << std::flush;
  m_Drawn = true;
}

void
ProgressBar::Redraw()
{
  if (m_Enabled && m_Shown >= 0)
  {
    const int shown = m_Shown;
    m_Shown = -1;
    Update(shown / 100.0);
  }
}

void
ProgressBar::Clear()
{
  if (m_Drawn)
  {
    m_Stream << "\r" << std::string(m_Label.size() + 50, ' ') << "\r";
    m_Drawn = false;
  }
}

void
ProgressLine(std::ostream & stream, const std::string & line, ProgressBar * bar)
{
  if (bar)
  {
    bar->Clear();
  }
  stream << line << "\n";
  if (bar)
  {
    bar->Redraw();
  }
}

} // namespace foldfree
