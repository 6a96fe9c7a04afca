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
#include <iterator>
#include <map>
#include <sstream>
#include <new>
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
std::string
LowerCase(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return text;
}

bool
EndsWith(const std::string & text, const std::string & suffix)
{
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What is wrong with a PNG file's structure, or "": the chunks must fit in the file, IHDR come first and IEND last,
// and the IDAT data must inflate to the rows IHDR declares. libpng (under ITK's and VTK's readers) aborts the process
// on a short read.
std::string
PNGProblem(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto u32 = [&bytes](std::size_t at)
  {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0)
  {
    return {}; // not a PNG: the reader that recognises it (or none) decides
  }
  std::size_t at = 8;
  std::string idat;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bitDepth = 0;
  int colourType = 0;
  int interlace = 0;
  bool ended = false;
  for (int chunk = 0; !ended; ++chunk)
  {
    if (at + 12 > bytes.size())
    {
      return "the file ends inside chunk " + std::to_string(chunk + 1) + " (truncated)";
    }
    const std::uint32_t length = u32(at);
    const std::string type = bytes.substr(at + 4, 4);
    if (length > 0x7fffffffu || at + 12 + std::size_t(length) > bytes.size())
    {
      return "chunk " + std::to_string(chunk + 1) + " ('" + type + "') runs past the end of the file (truncated)";
    }
    if (chunk == 0 && (type != "IHDR" || length != 13))
    {
      return "the first chunk is not a 13-byte IHDR header";
    }
    if (type == "IHDR")
    {
      width = u32(at + 8);
      height = u32(at + 12);
      bitDepth = std::uint8_t(bytes[at + 16]);
      colourType = std::uint8_t(bytes[at + 17]);
      interlace = std::uint8_t(bytes[at + 20]);
    }
    else if (type == "IDAT")
    {
      idat.append(bytes, at + 8, length);
    }
    ended = type == "IEND";
    at += 12 + std::size_t(length);
  }
  if (width == 0 || height == 0 || width > 1000000 || height > 1000000)
  {
    return "IHDR declares " + std::to_string(width) + " x " + std::to_string(height) + " pixels";
  }
  const int channels = colourType == 0 ? 1 : colourType == 2 ? 3 : colourType == 3 ? 1 : colourType == 4 ? 2 : 4;
  const std::uint64_t rowBytes = (std::uint64_t(width) * std::uint64_t(channels * bitDepth) + 7) / 8;
  // Interlaced images hold 7 passes: at least the rows, at most about twice as many filter bytes.
  const std::uint64_t expected = std::uint64_t(height) * (rowBytes + 1);
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK)
  {
    return {};
  }
  stream.next_in = reinterpret_cast<Bytef *>(idat.data());
  stream.avail_in = uInt(idat.size());
  std::vector<unsigned char> buffer(1u << 16);
  std::uint64_t inflated = 0;
  int status = Z_OK;
  while (status == Z_OK)
  {
    stream.next_out = buffer.data();
    stream.avail_out = uInt(buffer.size());
    status = inflate(&stream, Z_NO_FLUSH);
    inflated += buffer.size() - stream.avail_out;
    if (status == Z_BUF_ERROR && stream.avail_in == 0)
    {
      break;
    }
  }
  inflateEnd(&stream);
  if (status != Z_STREAM_END || (interlace == 0 ? inflated != expected : inflated < expected))
  {
    return "its image data (IDAT) inflate to " + std::to_string(inflated) + " of the " + std::to_string(expected) +
           " bytes IHDR declares (truncated or damaged)";
  }
  return {};
}

// A MetaImage whose data (LOCAL or a separate file, uncompressed) is shorter than DimSize x channels x the element
// size: ITK prints "data not read completely" and goes on with the rest as 0.
std::string
MetaImageProblem(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  std::string line;
  std::map<std::string, std::string> keys;
  std::uint64_t headerBytes = 0;
  while (std::getline(file, line) && headerBytes < 65536)
  {
    headerBytes += line.size() + 1;
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos)
    {
      continue;
    }
    const auto trim = [](std::string text)
    {
      const std::size_t first = text.find_first_not_of(" \t\r");
      const std::size_t last = text.find_last_not_of(" \t\r");
      return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
    };
    const std::string key = trim(line.substr(0, equals));
    keys[key] = trim(line.substr(equals + 1));
    if (key == "ElementDataFile")
    {
      break;
    }
  }
  if (keys.count("ElementDataFile") == 0 || keys.count("DimSize") == 0 || keys.count("ElementType") == 0 ||
      LowerCase(keys["CompressedData"]) == "true" || keys.count("HeaderSize") != 0)
  {
    return {};
  }
  static const std::map<std::string, int> sizes = { { "MET_CHAR", 1 },       { "MET_UCHAR", 1 }, { "MET_SHORT", 2 },
                                                    { "MET_USHORT", 2 },     { "MET_INT", 4 },   { "MET_UINT", 4 },
                                                    { "MET_LONG", 4 },       { "MET_ULONG", 4 }, { "MET_LONG_LONG", 8 },
                                                    { "MET_ULONG_LONG", 8 }, { "MET_FLOAT", 4 }, { "MET_DOUBLE", 8 } };
  const auto size = sizes.find(keys["ElementType"]);
  if (size == sizes.end())
  {
    return {};
  }
  double elements = 1.0;
  std::istringstream dims(keys["DimSize"]);
  for (double n = 0.0; dims >> n;)
  {
    elements *= n;
  }
  const double channels =
    keys.count("ElementNumberOfChannels") ? std::atof(keys["ElementNumberOfChannels"].c_str()) : 1.0;
  const double expected = elements * std::max(channels, 1.0) * double(size->second);
  std::error_code error;
  double present = 0.0;
  const std::string & data = keys["ElementDataFile"];
  if (data == "LOCAL")
  {
    present = double(std::filesystem::file_size(path, error)) - double(headerBytes);
  }
  else if (data.find_first_of(" %") == std::string::npos && LowerCase(data) != "list")
  {
    const std::filesystem::path dataPath = std::filesystem::path(path).parent_path() / data;
    present = double(std::filesystem::file_size(dataPath, error));
  }
  else
  {
    return {};
  }
  if (!error && present < expected)
  {
    const auto whole = [](double value) { return std::to_string(std::uint64_t(std::max(value, 0.0))); };
    return "its data hold " + whole(present) + " of the " + whole(expected) + " bytes its header declares (DimSize " +
           keys["DimSize"] + ", " + keys["ElementType"] + "; truncated?)";
  }
  return {};
}
} // namespace

void
CheckImageDataComplete(const std::string & path, const std::string & option)
{
  // ITK's NIfTI reader fills the voxels a truncated file lacks with 0 and reports success.
  const std::string lower = LowerCase(path);
  const std::string problem = EndsWith(lower, ".png")                              ? PNGProblem(path)
                              : EndsWith(lower, ".mha") || EndsWith(lower, ".mhd") ? MetaImageProblem(path)
                                                                                   : std::string();
  if (!problem.empty())
  {
    throw InputError(option + " '" + path + "': " + problem);
  }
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
  CheckImageDataComplete(path, option);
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
  catch (const std::bad_alloc &)
  {
    err << "foldfree " << command
        << ": out of memory (an input declares more data than this machine holds, or the job is too large)\n";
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
