#include "ffImageFileChecks.h"

#include "ffFileExtension.h"
#include "ffInputError.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

namespace foldfree
{

namespace
{
constexpr std::uint64_t SaturatedBytes = std::uint64_t(1) << 63;

std::uint64_t
SaturatingProduct(std::uint64_t a, std::uint64_t b)
{
  return b != 0 && a > SaturatedBytes / b ? SaturatedBytes : a * b;
}

/** A non-negative real as a byte count, saturated: a header's float may be NaN, infinite or 1e38. */
std::uint64_t
ByteCount(double value)
{
  return !(value > 0.0) ? 0 : value >= double(SaturatedBytes) ? SaturatedBytes : std::uint64_t(value);
}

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

/** Where the fields the measure needs lie in the two NIfTI headers (nifti1.h, nifti2.h). */
struct NIfTIHeaderLayout
{
  std::int32_t HeaderSize;
  std::size_t DimOffset; // dim[0..7]
  std::size_t DimWidth;  // 2 (short) or 8 (int64) bytes each
  std::size_t DatatypeOffset;
  std::size_t BitpixOffset;
  std::size_t VoxOffsetOffset; // float in NIfTI-1, int64 in NIfTI-2
  double MinimumVoxOffset;     // header + the 4-byte extension flag
  std::size_t RealWidth;       // pixdim, quatern_*, qoffset_*, srow_*: float (4) or double (8)
  std::size_t PixdimOffset;
  std::size_t CodeWidth; // qform_code, sform_code: short (2) or int (4)
  std::size_t QformCodeOffset;
  std::size_t QuaternOffset; // quatern_b, c, d, then qoffset_x, y, z
  std::size_t SrowOffset;    // srow_x, srow_y, srow_z: 4 values each
};
constexpr NIfTIHeaderLayout NIfTILayouts[] = { { 348, 40, 2, 70, 72, 108, 352.0, 4, 76, 2, 252, 256, 280 },
                                               { 540, 16, 8, 12, 14, 168, 544.0, 8, 104, 4, 344, 352, 400 } };

double
ReadReal(const unsigned char * bytes, std::size_t offset, std::size_t width, bool swap)
{
  return width == 4 ? double(ReadAt<float>(bytes, offset, swap)) : ReadAt<double>(bytes, offset, swap);
}

/** What ITK would turn into a wrong geometry without a word, or abort on (vnl aborts on a non-finite sform): a voxel
 * size that is 0 or not finite, a non-finite quaternion, offset or sform row in use. "" when there is none. */
std::string
NIfTIGeometryProblem(const unsigned char * header,
                     const NIfTIHeaderLayout & layout,
                     std::int64_t dimensions,
                     bool swapped)
{
  const auto code = [&](std::size_t offset)
  {
    return layout.CodeWidth == 2 ? std::int64_t(ReadAt<std::int16_t>(header, offset, swapped))
                                 : std::int64_t(ReadAt<std::int32_t>(header, offset, swapped));
  };
  const std::int64_t qformCode = code(layout.QformCodeOffset);
  const std::int64_t sformCode = code(layout.QformCodeOffset + layout.CodeWidth);
  for (std::int64_t d = 1; d <= std::clamp<std::int64_t>(dimensions, 0, 3); ++d)
  {
    const double pixdim =
      ReadReal(header, layout.PixdimOffset + layout.RealWidth * std::size_t(d), layout.RealWidth, swapped);
    if (!std::isfinite(pixdim) || pixdim == 0.0)
    {
      return "pixdim[" + std::to_string(d) + "] (the voxel size along axis " + std::to_string(d) + ") is " +
             (std::isfinite(pixdim) ? "0" : "not a finite number");
    }
  }
  if (qformCode > 0)
  {
    static const char * const names[] = {
      "quatern_b", "quatern_c", "quatern_d", "qoffset_x", "qoffset_y", "qoffset_z"
    };
    for (std::size_t k = 0; k < 6; ++k)
    {
      if (!std::isfinite(ReadReal(header, layout.QuaternOffset + layout.RealWidth * k, layout.RealWidth, swapped)))
      {
        return std::string(names[k]) + " is not a finite number (qform_code " + std::to_string(qformCode) + ")";
      }
    }
  }
  if (sformCode > 0)
  {
    for (std::size_t k = 0; k < 12; ++k)
    {
      if (!std::isfinite(ReadReal(header, layout.SrowOffset + layout.RealWidth * k, layout.RealWidth, swapped)))
      {
        return std::string("srow_") + "xyz"[k / 4] + "[" + std::to_string(k % 4) +
               "] is not a finite number (sform_code " + std::to_string(sformCode) + ")";
      }
    }
  }
  return {};
}

std::int64_t
ReadInteger(const unsigned char * bytes, std::size_t offset, std::size_t width, bool swap)
{
  return width == 2 ? std::int64_t(ReadAt<std::int16_t>(bytes, offset, swap))
                    : ReadAt<std::int64_t>(bytes, offset, swap);
}

/** Counts the NaN and infinite reals of a NIfTI data stream fed to it in pieces of any length. */
class NonFiniteCounter
{
public:
  NonFiniteCounter(std::size_t realSize, bool complexValues, bool swapped, std::array<std::uint64_t, 3> spatial)
    : m_RealSize(realSize), m_Complex(complexValues), m_Swapped(swapped), m_Spatial(spatial)
  {
  }

  void
  Feed(const unsigned char * bytes, std::size_t count, NIfTIDataMeasure & measure)
  {
    for (std::size_t at = 0; at < count;)
    {
      if (m_Carried > 0 || count - at < m_RealSize)
      {
        m_Carry[m_Carried++] = bytes[at++];
        if (m_Carried == m_RealSize)
        {
          Check(m_Carry, measure);
          m_Carried = 0;
        }
        continue;
      }
      Check(bytes + at, measure);
      at += m_RealSize;
    }
  }

private:
  void
  Check(const unsigned char * bytes, NIfTIDataMeasure & measure)
  {
    const double value =
      m_RealSize == 4 ? double(ReadAt<float>(bytes, 0, m_Swapped)) : ReadAt<double>(bytes, 0, m_Swapped);
    if (!std::isfinite(value) && measure.NonFiniteValues++ == 0)
    {
      // Vector components are NIfTI's slowest dimensions (dim[5]), so the spatial index repeats per component.
      const std::uint64_t spatialVoxels = m_Spatial[0] * m_Spatial[1] * m_Spatial[2];
      const std::uint64_t voxel = (m_Complex ? m_Element / 2 : m_Element) % spatialVoxels;
      measure.FirstNonFiniteVoxel = { voxel % m_Spatial[0],
                                      (voxel / m_Spatial[0]) % m_Spatial[1],
                                      voxel / (m_Spatial[0] * m_Spatial[1]) };
    }
    ++m_Element;
  }

  std::size_t m_RealSize;
  bool m_Complex;
  bool m_Swapped;
  std::array<std::uint64_t, 3> m_Spatial;
  unsigned char m_Carry[8]{};
  std::size_t m_Carried{ 0 };
  std::uint64_t m_Element{ 0 };
};

std::string
Trim(const std::string & text)
{
  const std::size_t first = text.find_first_not_of(" \t\r");
  const std::size_t last = text.find_last_not_of(" \t\r");
  return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}
} // namespace

std::optional<NIfTIDataMeasure>
MeasureNIfTIData(const std::string & path)
{
  if (!HasExtension(path, ".nii") && !HasExtension(path, ".nii.gz"))
  {
    return std::nullopt;
  }
  gzFile file = gzopen(path.c_str(), "rb"); // reads an uncompressed file as it is
  if (!file)
  {
    return std::nullopt;
  }
  unsigned char header[540] = {};
  const int got = gzread(file, header, sizeof(header));
  const std::int32_t first = ReadAt<std::int32_t>(header, 0, false);
  const bool swapped = first != 348 && first != 540;
  const std::int32_t headerSize = ReadAt<std::int32_t>(header, 0, swapped);
  const NIfTIHeaderLayout * layout = nullptr;
  for (const NIfTIHeaderLayout & candidate : NIfTILayouts)
  {
    if (headerSize == candidate.HeaderSize && got >= candidate.HeaderSize)
    {
      layout = &candidate;
    }
  }
  if (!layout)
  {
    gzclose(file);
    return std::nullopt;
  }
  std::uint64_t voxels = 1;
  std::array<std::uint64_t, 3> spatial{ 1, 1, 1 };
  const std::int64_t dimensions = ReadInteger(header, layout->DimOffset, layout->DimWidth, swapped);
  for (std::int64_t d = 1; d <= std::clamp<std::int64_t>(dimensions, 0, 7); ++d)
  {
    const std::int64_t declared =
      ReadInteger(header, layout->DimOffset + layout->DimWidth * std::size_t(d), layout->DimWidth, swapped);
    const std::uint64_t n = std::uint64_t(std::max<std::int64_t>(1, declared));
    voxels = SaturatingProduct(voxels, n);
    if (d <= 3)
    {
      spatial[std::size_t(d - 1)] = n;
    }
  }
  const int datatype = ReadAt<std::int16_t>(header, layout->DatatypeOffset, swapped);
  const std::uint64_t bitsPerVoxel =
    std::uint64_t(std::max<std::int16_t>(0, ReadAt<std::int16_t>(header, layout->BitpixOffset, swapped)));
  const double declaredOffset = layout->HeaderSize == 348
                                  ? double(ReadAt<float>(header, layout->VoxOffsetOffset, swapped))
                                  : double(ReadAt<std::int64_t>(header, layout->VoxOffsetOffset, swapped));
  const std::uint64_t dataStart = ByteCount(std::max(layout->MinimumVoxOffset, declaredOffset));

  NIfTIDataMeasure measure;
  measure.HeaderProblem = NIfTIGeometryProblem(header, *layout, dimensions, swapped);
  const std::uint64_t dataBits = SaturatingProduct(voxels, bitsPerVoxel);
  measure.ExpectedBytes =
    dataBits == SaturatedBytes ? SaturatedBytes : std::min(SaturatedBytes, dataStart + dataBits / 8);
  // Floating-point data (DT_FLOAT32, DT_COMPLEX64, DT_FLOAT64, DT_COMPLEX128): every value is checked.
  const bool complexValues = datatype == 32 || datatype == 1792;
  const std::size_t realSize = datatype == 16 || datatype == 32 ? 4 : datatype == 64 || datatype == 1792 ? 8 : 0;
  measure.ValuesChecked = realSize != 0;
  NonFiniteCounter counter(realSize, complexValues, swapped, spatial);
  // The part of [position, position + count) that is voxel data goes to the counter.
  const auto consume = [&](const unsigned char * bytes, std::uint64_t count, std::uint64_t position)
  {
    const std::uint64_t begin = std::max(position, dataStart);
    const std::uint64_t end = std::min(position + count, measure.ExpectedBytes);
    if (realSize != 0 && begin < end)
    {
      counter.Feed(bytes + (begin - position), std::size_t(end - begin), measure);
    }
  };
  measure.PresentBytes = std::min(std::uint64_t(got), measure.ExpectedBytes);
  consume(header, measure.PresentBytes, 0);
  std::vector<unsigned char> buffer(1u << 20);
  while (measure.PresentBytes < measure.ExpectedBytes)
  {
    const int read = gzread(file, buffer.data(), unsigned(buffer.size()));
    if (read <= 0)
    {
      break; // the end of the data, or a damaged stream (a truncated .gz ends here too)
    }
    consume(buffer.data(), std::uint64_t(read), measure.PresentBytes);
    measure.PresentBytes = std::min(measure.PresentBytes + std::uint64_t(read), measure.ExpectedBytes);
  }
  gzclose(file);
  return measure;
}

std::string
PNGStructureProblem(const std::string & path)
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
  bool palette = false;
  bool ended = false;
  for (int chunk = 0; !ended; ++chunk)
  {
    const std::string which = "chunk " + std::to_string(chunk + 1);
    if (at + 12 > bytes.size())
    {
      return "the file ends inside " + which + " (truncated)";
    }
    const std::uint32_t length = u32(at);
    if (length > 0x7fffffffu || at + 12 + std::size_t(length) > bytes.size())
    {
      return which + " runs past the end of the file (truncated)";
    }
    const std::string type = bytes.substr(at + 4, 4);
    // libpng aborts the process on a CRC error in a critical chunk.
    const auto * data = reinterpret_cast<const Bytef *>(bytes.data() + at + 4);
    if (std::uint32_t(crc32(0, data, uInt(length + 4))) != u32(at + 8 + length))
    {
      return which + " fails its CRC check (damaged)";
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
      // The combinations of the PNG specification (11.2.2), compression and filter method 0.
      const std::map<int, std::vector<int>> depths = {
        { 0, { 1, 2, 4, 8, 16 } }, { 2, { 8, 16 } }, { 3, { 1, 2, 4, 8 } }, { 4, { 8, 16 } }, { 6, { 8, 16 } }
      };
      const auto allowed = depths.find(colourType);
      if (allowed == depths.end() ||
          std::find(allowed->second.begin(), allowed->second.end(), bitDepth) == allowed->second.end() ||
          bytes[at + 18] != 0 || bytes[at + 19] != 0 || interlace > 1)
      {
        return "IHDR declares colour type " + std::to_string(colourType) + " with bit depth " +
               std::to_string(bitDepth) + ", or a compression, filter or interlace method PNG does not define";
      }
    }
    else if (type == "PLTE")
    {
      if (length == 0 || length % 3 != 0 || length > 768)
      {
        return "its palette (PLTE) holds " + std::to_string(length) + " bytes, not 3 to 768 in threes";
      }
      palette = true;
    }
    else if (type == "IDAT")
    {
      if (colourType == 3 && !palette)
      {
        return "a palette image (colour type 3) without a PLTE chunk before its data";
      }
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
  const std::uint64_t expected = std::uint64_t(height) * (rowBytes + 1);
  if (expected > (std::uint64_t(1) << 31))
  {
    return "IHDR declares " + std::to_string(width) + " x " + std::to_string(height) +
           " pixels, more than 2 GB of image data: not read";
  }
  // Interlaced images hold 7 passes, each row with its filter byte: at least the rows' bytes, never twice as many.
  const std::uint64_t enough = interlace == 0 ? expected : 2 * expected + 7 * std::uint64_t(height);
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK)
  {
    return {};
  }
  stream.next_in = reinterpret_cast<Bytef *>(idat.data());
  stream.avail_in = uInt(std::min<std::size_t>(idat.size(), std::numeric_limits<uInt>::max()));
  std::vector<unsigned char> buffer(1u << 16);
  std::uint64_t inflated = 0;
  int status = Z_OK;
  while (status == Z_OK && inflated <= enough) // a stream inflating past what IHDR allows is damaged: stop there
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
  if (status != Z_STREAM_END || inflated < expected || inflated > enough)
  {
    return "its image data (IDAT) inflate to " + std::to_string(inflated) + (inflated > enough ? "+" : "") +
           " bytes where IHDR declares " + std::to_string(expected) + " (truncated or damaged)";
  }
  return {};
}

std::string
MetaImageDataProblem(const std::string & path)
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
    const std::string key = Trim(line.substr(0, equals));
    keys[key] = Trim(line.substr(equals + 1));
    if (key == "ElementDataFile")
    {
      break;
    }
  }
  // The geometry first: MetaIO prints its complaints to the console, reads a DimSize of 0 as an empty image that
  // the caller then blames on something else, and hands NaN spacings and directions on.
  const auto numbers = [&keys](const std::string & key, std::vector<double> & values)
  {
    values.clear();
    std::istringstream text(keys[key]);
    for (std::string word; text >> word;)
    {
      char * end = nullptr;
      values.push_back(std::strtod(word.c_str(), &end));
      if (*end != '\0')
      {
        return false;
      }
    }
    return true;
  };
  if (keys.count("NDims") != 0)
  {
    std::vector<double> dimensions;
    if (!numbers("NDims", dimensions) || dimensions.size() != 1 || !(dimensions[0] >= 1 && dimensions[0] <= 7) ||
        dimensions[0] != std::floor(dimensions[0]))
    {
      return "NDims = " + keys["NDims"].substr(0, 40) + ": a MetaImage has 1 to 7 dimensions";
    }
    const std::size_t n = std::size_t(dimensions[0]);
    std::vector<double> values;
    if (keys.count("DimSize") != 0 &&
        (!numbers("DimSize", values) || values.size() != n ||
         std::any_of(
           values.begin(), values.end(), [](double v) { return !(v >= 1 && v < 1e12) || v != std::floor(v); })))
    {
      return "DimSize = " + keys["DimSize"].substr(0, 80) + ": expected " + std::to_string(n) +
             " whole numbers of voxels, each from 1 to 1e12";
    }
    const struct
    {
      const char * Key;
      std::size_t Count;
      bool NonZero;
    } geometry[] = { { "ElementSpacing", n, true },   { "ElementSize", n, true },
                     { "Offset", n, false },          { "Position", n, false },
                     { "Origin", n, false },          { "TransformMatrix", n * n, false },
                     { "Rotation", n * n, false },    { "Orientation", n * n, false },
                     { "CenterOfRotation", n, false } };
    for (const auto & field : geometry)
    {
      if (keys.count(field.Key) != 0 &&
          (!numbers(field.Key, values) || values.size() != field.Count ||
           std::any_of(values.begin(),
                       values.end(),
                       [&field](double v) { return !std::isfinite(v) || (field.NonZero && v == 0.0); })))
      {
        return std::string(field.Key) + " = " + keys[field.Key].substr(0, 80) + ": expected " +
               std::to_string(field.Count) + " finite numbers" + (field.NonZero ? ", none of them 0" : "");
      }
    }
  }
  if (keys.count("ElementDataFile") == 0 || keys.count("DimSize") == 0 || keys.count("ElementType") == 0 ||
      keys.count("HeaderSize") != 0)
  {
    return {};
  }
  const bool compressed = LowerCase(keys["CompressedData"]) == "true";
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
  std::filesystem::path dataPath = path;
  std::uint64_t dataStart = headerBytes;
  if (data == "LOCAL")
  {
    present = double(std::filesystem::file_size(path, error)) - double(headerBytes);
  }
  else if (data.find_first_of(" %") == std::string::npos && LowerCase(data) != "list")
  {
    dataPath = std::filesystem::path(path).parent_path() / data;
    dataStart = 0;
    if (!std::filesystem::is_regular_file(dataPath, error))
    {
      return "its data file '" + dataPath.string() + "' (ElementDataFile) does not exist";
    }
    present = double(std::filesystem::file_size(dataPath, error));
  }
  else
  {
    return {};
  }
  if (compressed && !error)
  {
    // ITK's MetaImage reader prints "Uncompress failed" for a damaged stream and goes on with zeros.
    std::ifstream stream(dataPath, std::ios::binary);
    stream.seekg(std::streamoff(dataStart));
    const std::string packed((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
    z_stream inflater{};
    if (inflateInit2(&inflater, 15 + 32) != Z_OK) // zlib or gzip, as MetaIO reads them
    {
      return {};
    }
    inflater.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(packed.data()));
    inflater.avail_in = uInt(std::min<std::size_t>(packed.size(), std::numeric_limits<uInt>::max()));
    std::vector<unsigned char> buffer(1u << 16);
    double inflated = 0.0;
    int status = Z_OK;
    while (status == Z_OK && inflated < expected)
    {
      inflater.next_out = buffer.data();
      inflater.avail_out = uInt(buffer.size());
      status = inflate(&inflater, Z_NO_FLUSH);
      inflated += double(buffer.size() - inflater.avail_out);
    }
    inflateEnd(&inflater);
    if (inflated < expected)
    {
      return "its compressed data inflate to " + std::to_string(ByteCount(inflated)) + " of the " +
             (expected >= double(SaturatedBytes) ? std::string("more than 2^63")
                                                 : std::to_string(ByteCount(expected))) +
             " bytes its header declares (" + (status == Z_DATA_ERROR ? "not a zlib stream: damaged" : "truncated?") +
             ")";
    }
    return {};
  }
  if (!error && !compressed && present < expected)
  {
    return "its data hold " + std::to_string(ByteCount(present)) + " of the " +
           (expected >= double(SaturatedBytes) ? std::string("more than 2^63") : std::to_string(ByteCount(expected))) +
           " bytes its header declares (DimSize " + keys["DimSize"] + ", " + keys["ElementType"] + "; truncated?)";
  }
  return {};
}

bool
CheckImageDataComplete(const std::string & path, const std::string & option)
{
  const std::string problem = HasExtension(path, ".png")                                 ? PNGStructureProblem(path)
                              : HasExtension(path, ".mha") || HasExtension(path, ".mhd") ? MetaImageDataProblem(path)
                                                                                         : std::string();
  if (!problem.empty())
  {
    throw InputError(option + " '" + path + "': " + problem);
  }
  const auto measure = MeasureNIfTIData(path);
  if (!measure)
  {
    return false;
  }
  if (!measure->HeaderProblem.empty())
  {
    throw InputError(option + " '" + path + "': its NIfTI header's " + measure->HeaderProblem);
  }
  if (measure->PresentBytes < measure->ExpectedBytes)
  {
    throw InputError(option + " '" + path + "': the file holds " + std::to_string(measure->PresentBytes) + " of the " +
                     std::to_string(measure->ExpectedBytes) +
                     " bytes its NIfTI header declares (truncated or damaged)");
  }
  if (measure->NonFiniteValues > 0)
  {
    const auto & v = measure->FirstNonFiniteVoxel;
    throw InputError(option + " '" + path + "': voxel [" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
                     std::to_string(v[2]) + "] holds a NaN or infinite value (" +
                     std::to_string(measure->NonFiniteValues) +
                     " values in all; a field or image must be finite everywhere)");
  }
  return measure->ValuesChecked;
}

} // namespace foldfree
