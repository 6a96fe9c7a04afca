// The checks of image files' bytes against their headers (ffImageFileChecks.h). Every file here is built byte by byte
// from the NIfTI-1/-2, PNG and MetaImage specifications, not by a writer the checks could share a mistake with.
#include "ffImageFileChecks.h"
#include "ffInputError.h"

#include "ffTestingHelpers.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace
{
using foldfree::CheckImageDataComplete;
using foldfree::InputError;
using foldfree::MeasureNIfTIData;
using foldfree::MetaImageDataProblem;
using foldfree::PNGStructureProblem;
using Bytes = std::vector<unsigned char>;

template <typename T>
void
Put(Bytes & bytes, std::size_t offset, T value, bool bigEndian = false)
{
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (bigEndian)
  {
    std::reverse(raw, raw + sizeof(T));
  }
  std::copy(raw, raw + sizeof(T), bytes.begin() + std::ptrdiff_t(offset));
}

/** A NIfTI-1 single file: 348-byte header, 4-byte extension flag, then the voxels (zero bytes unless `data`). */
Bytes
NIfTI1(std::vector<std::int16_t> dims, std::int16_t datatype, std::int16_t bitpix, bool bigEndian = false)
{
  Bytes bytes(352, 0);
  Put<std::int32_t>(bytes, 0, 348, bigEndian);
  Put<std::int16_t>(bytes, 40, std::int16_t(dims.size()), bigEndian);
  for (std::size_t d = 0; d < dims.size(); ++d)
  {
    Put<std::int16_t>(bytes, 42 + 2 * d, dims[d], bigEndian);
  }
  Put<std::int16_t>(bytes, 70, datatype, bigEndian);
  Put<std::int16_t>(bytes, 72, bitpix, bigEndian);
  Put<float>(bytes, 108, 352.0F, bigEndian);
  for (std::size_t d = 0; d < 8; ++d)
  {
    Put<float>(bytes, 76 + 4 * d, 1.0F, bigEndian); // pixdim: 1 mm voxels
  }
  std::memcpy(bytes.data() + 344, "n+1", 4);
  return bytes;
}

/** A NIfTI-2 single file: 540-byte header, 4-byte extension flag. */
Bytes
NIfTI2(std::vector<std::int64_t> dims, std::int16_t datatype, std::int16_t bitpix)
{
  Bytes bytes(544, 0);
  Put<std::int32_t>(bytes, 0, 540);
  std::memcpy(bytes.data() + 4, "n+2\0\r\n\032\n", 8);
  Put<std::int16_t>(bytes, 12, datatype);
  Put<std::int16_t>(bytes, 14, bitpix);
  Put<std::int64_t>(bytes, 16, std::int64_t(dims.size()));
  for (std::size_t d = 0; d < dims.size(); ++d)
  {
    Put<std::int64_t>(bytes, 24 + 8 * d, dims[d]);
  }
  Put<std::int64_t>(bytes, 168, 544);
  for (std::size_t d = 0; d < 8; ++d)
  {
    Put<double>(bytes, 104 + 8 * d, 1.0); // pixdim: 1 mm voxels
  }
  return bytes;
}

std::string
Write(const std::filesystem::path & folder, const std::string & name, const Bytes & bytes)
{
  const std::string path = (folder / name).string();
  std::ofstream(path, std::ios::binary)
    .write(reinterpret_cast<const char *>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}

std::string
WriteGzip(const std::filesystem::path & folder, const std::string & name, const Bytes & bytes)
{
  const std::string path = (folder / name).string();
  gzFile file = gzopen(path.c_str(), "wb");
  gzwrite(file, bytes.data(), unsigned(bytes.size()));
  gzclose(file);
  return path;
}

void
AppendFloats(Bytes & bytes, const std::vector<float> & values, bool bigEndian = false)
{
  for (const float value : values)
  {
    bytes.resize(bytes.size() + 4);
    Put<float>(bytes, bytes.size() - 4, value, bigEndian);
  }
}

std::string
ErrorOf(const std::string & path)
{
  try
  {
    CheckImageDataComplete(path, "--moving");
  }
  catch (const InputError & error)
  {
    return error.what();
  }
  return {};
}

TEST(ImageFileChecks, CountsTheBytesANIfTI1HeaderDeclares)
{
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.NIfTI1");
  Bytes bytes = NIfTI1({ 4, 3, 2 }, 2, 8); // DT_UINT8: 24 voxels
  bytes.resize(352 + 24, 7);
  const auto whole = MeasureNIfTIData(Write(folder, "whole.nii", bytes));
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->ExpectedBytes, 376u);
  EXPECT_EQ(whole->PresentBytes, 376u);
  EXPECT_FALSE(whole->ValuesChecked);
  EXPECT_EQ(ErrorOf(Write(folder, "whole.nii", bytes)), "");

  bytes.resize(352 + 10);
  const std::string cut = Write(folder, "cut.NII", bytes); // the extension's case does not matter
  const auto measure = MeasureNIfTIData(cut);
  ASSERT_TRUE(measure);
  EXPECT_EQ(measure->PresentBytes, 362u);
  EXPECT_EQ(ErrorOf(cut),
            "--moving '" + cut +
              "': the file holds 362 of the 376 bytes its NIfTI header declares "
              "(truncated or damaged)");
  // A truncated .nii.gz: the same count through zlib.
  EXPECT_EQ(MeasureNIfTIData(WriteGzip(folder, "cut.nii.gz", bytes))->PresentBytes, 362u);
}

TEST(ImageFileChecks, FindsTheFirstNonFiniteVoxelInEitherByteOrder)
{
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.NonFinite");
  for (const bool bigEndian : { false, true })
  {
    // A 3 x 2 x 2 float image, then a 3-vector field (dim[5] = 3) whose second component holds the NaN.
    Bytes image = NIfTI1({ 3, 2, 2 }, 16, 32, bigEndian);
    std::vector<float> values(12, 1.5F);
    values[3 * 1 + 2] = std::numeric_limits<float>::quiet_NaN();    // voxel (2, 1, 0)
    values[6 + 3 * 1 + 0] = std::numeric_limits<float>::infinity(); // voxel (0, 1, 1)
    AppendFloats(image, values, bigEndian);
    const auto measure = MeasureNIfTIData(Write(folder, "image.nii", image));
    ASSERT_TRUE(measure);
    EXPECT_TRUE(measure->ValuesChecked);
    EXPECT_EQ(measure->NonFiniteValues, 2u);
    EXPECT_EQ(measure->FirstNonFiniteVoxel, (std::array<std::uint64_t, 3>{ 2, 1, 0 }));

    Bytes field = NIfTI1({ 3, 2, 2, 1, 3 }, 16, 32, bigEndian);
    std::vector<float> components(36, 0.25F);
    components[12 + 3 * 0 + 1] = -std::numeric_limits<float>::infinity(); // y component of voxel (1, 0, 0)
    AppendFloats(field, components, bigEndian);
    const std::string path = WriteGzip(folder, "field.nii.gz", field);
    EXPECT_EQ(MeasureNIfTIData(path)->FirstNonFiniteVoxel, (std::array<std::uint64_t, 3>{ 1, 0, 0 }));
    EXPECT_NE(ErrorOf(path).find("voxel [1, 0, 0] holds a NaN or infinite value (1 values in all"), std::string::npos)
      << ErrorOf(path);
  }
}

TEST(ImageFileChecks, ReadsNIfTI2AndDoublePrecision)
{
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.NIfTI2");
  Bytes bytes = NIfTI2({ 2, 2, 2 }, 64, 64); // DT_FLOAT64
  for (int v = 0; v < 8; ++v)
  {
    const double value = v == 5 ? std::nan("") : 0.5 * v;
    bytes.resize(bytes.size() + 8);
    Put<double>(bytes, bytes.size() - 8, value);
  }
  const auto measure = MeasureNIfTIData(WriteGzip(folder, "f.nii.gz", bytes));
  ASSERT_TRUE(measure);
  EXPECT_EQ(measure->ExpectedBytes, 544u + 64u);
  EXPECT_EQ(measure->PresentBytes, 608u);
  EXPECT_EQ(measure->NonFiniteValues, 1u);
  EXPECT_EQ(measure->FirstNonFiniteVoxel, (std::array<std::uint64_t, 3>{ 1, 0, 1 }));
}

TEST(ImageFileChecks, SaturatesHeadersThatLie)
{
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.Lies");
  // 32767^7 voxels of 16 bytes, and vox_offset infinite or NaN: no overflow, the count saturates at 2^63.
  Bytes huge = NIfTI1({ 32767, 32767, 32767, 32767, 32767, 32767, 32767 }, 1792, 128);
  const auto measure = MeasureNIfTIData(Write(folder, "huge.nii", huge));
  ASSERT_TRUE(measure);
  EXPECT_EQ(measure->ExpectedBytes, std::uint64_t(1) << 63);
  EXPECT_EQ(measure->PresentBytes, 352u);
  for (const float offset : { std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), -1e30F })
  {
    Bytes bytes = NIfTI1({ 2, 2, 2 }, 2, 8);
    Put<float>(bytes, 108, offset);
    bytes.resize(360, 1);
    const auto lying = MeasureNIfTIData(Write(folder, "offset.nii", bytes));
    ASSERT_TRUE(lying);
    EXPECT_EQ(lying->ExpectedBytes, std::isinf(offset) && offset > 0 ? std::uint64_t(1) << 63 : 360u) << offset;
  }
  // Not NIfTI, or not named so: left to ITK.
  EXPECT_FALSE(MeasureNIfTIData(Write(folder, "text.nii", Bytes(400, 'x'))));
  EXPECT_FALSE(MeasureNIfTIData(Write(folder, "image.mha", NIfTI1({ 2, 2, 2 }, 2, 8))));
  EXPECT_FALSE(MeasureNIfTIData(Write(folder, "short.nii", Bytes(10, 0))));
}

void
AppendBigEndian(Bytes & bytes, std::uint32_t value)
{
  for (int shift = 24; shift >= 0; shift -= 8)
  {
    bytes.push_back(static_cast<unsigned char>((value >> shift) & 0xff));
  }
}

TEST(ImageFileChecks, RefusesNIfTIGeometryITKWouldReplaceOrAbortOn)
{
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.Geometry");
  Bytes zero = NIfTI1({ 2, 2, 2 }, 2, 8);
  Put<float>(zero, 76 + 4 * 2, 0.0F); // pixdim[2] = 0: ITK would use 1
  zero.resize(360, 0);
  EXPECT_NE(ErrorOf(Write(folder, "zero.nii", zero)).find("pixdim[2] (the voxel size along axis 2) is 0"),
            std::string::npos);
  Bytes sform = NIfTI1({ 2, 2, 2 }, 2, 8);
  Put<std::int16_t>(sform, 254, 1);                                        // sform_code scanner
  Put<float>(sform, 296 + 4 * 3, std::numeric_limits<float>::quiet_NaN()); // srow_y[3]
  sform.resize(360, 0);
  EXPECT_NE(ErrorOf(Write(folder, "sform.nii", sform)).find("srow_y[3] is not a finite number (sform_code 1)"),
            std::string::npos)
    << ErrorOf(Write(folder, "sform.nii", sform));
  // The same row unused (sform_code 0) is not read by ITK, so it is not refused.
  Put<std::int16_t>(sform, 254, 0);
  EXPECT_EQ(ErrorOf(Write(folder, "unused.nii", sform)), "");
  Bytes quaternion = NIfTI2({ 2, 2, 2 }, 2, 8);
  Put<std::int32_t>(quaternion, 344, 1);                                         // qform_code
  Put<double>(quaternion, 352 + 8 * 4, std::numeric_limits<double>::infinity()); // qoffset_y
  quaternion.resize(552, 0);
  EXPECT_NE(ErrorOf(Write(folder, "q.nii", quaternion)).find("qoffset_y is not a finite number"), std::string::npos);
}

Bytes
PNGChunk(const std::string & type, const Bytes & data)
{
  Bytes chunk;
  AppendBigEndian(chunk, std::uint32_t(data.size()));
  for (const char c : type)
  {
    chunk.push_back(static_cast<unsigned char>(c));
  }
  for (const unsigned char c : data)
  {
    chunk.push_back(c);
  }
  AppendBigEndian(chunk, std::uint32_t(crc32(0, chunk.data() + 4, uInt(chunk.size() - 4))));
  return chunk;
}

/** An 8-bit grey PNG of `width` x `height` pixels whose IDAT holds `rowsDeclared` rows (default: `height`). */
Bytes
PNG(std::uint32_t width, std::uint32_t height, std::size_t rowsDeclared = 0)
{
  Bytes bytes = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
  Bytes header(13, 0);
  for (int b = 0; b < 4; ++b)
  {
    header[std::size_t(b)] = (width >> (24 - 8 * b)) & 0xff;
    header[std::size_t(4 + b)] = (height >> (24 - 8 * b)) & 0xff;
  }
  header[8] = 8; // bit depth; colour type 0 (grey), no interlace
  const Bytes ihdr = PNGChunk("IHDR", header);
  bytes.insert(bytes.end(), ihdr.begin(), ihdr.end());
  Bytes rows((width + 1) * (rowsDeclared ? rowsDeclared : height), 3);
  uLongf size = compressBound(uLong(rows.size()));
  Bytes packed(size);
  compress(packed.data(), &size, rows.data(), uLong(rows.size()));
  packed.resize(size);
  const Bytes idat = PNGChunk("IDAT", packed);
  const Bytes iend = PNGChunk("IEND", {});
  bytes.insert(bytes.end(), idat.begin(), idat.end());
  bytes.insert(bytes.end(), iend.begin(), iend.end());
  return bytes;
}

TEST(ImageFileChecks, WalksThePNGChunksAndInflatesTheRows)
{
  // libpng aborted the process on a CRC error and on a palette image without a palette.
  {
    const auto crcFolder = foldfree::testing::TestOutputDirectory("ImageFileChecks.PNGCRC");
    Bytes crc = PNG(5, 4);
    crc[8 + 8 + 2] ^= 1; // a bit of IHDR's width
    EXPECT_EQ(PNGStructureProblem(Write(crcFolder, "crc.png", crc)), "chunk 1 fails its CRC check (damaged)");
  }
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.PNG");
  EXPECT_EQ(PNGStructureProblem(Write(folder, "good.png", PNG(5, 4))), "");
  Bytes cut = PNG(5, 4);
  cut.resize(cut.size() - 20);
  EXPECT_NE(PNGStructureProblem(Write(folder, "cut.png", cut)).find("truncated"), std::string::npos);
  const Bytes one = PNG(1, 1);
  EXPECT_EQ(PNGStructureProblem(Write(folder, "signature.png", Bytes(one.begin(), one.begin() + 8))),
            "the file ends inside chunk 1 (truncated)");
  // IDAT holding 3 of the 4 rows IHDR declares (5 + 1 filter byte each).
  EXPECT_EQ(PNGStructureProblem(Write(folder, "short.png", PNG(5, 4, 3))),
            "its image data (IDAT) inflate to 18 bytes where IHDR declares 24 (truncated or damaged)");
  // A stream that inflates far past IHDR's rows (a decompression bomb) stops early.
  EXPECT_NE(PNGStructureProblem(Write(folder, "bomb.png", PNG(5, 4, 400000))).find("+ bytes where IHDR declares 24"),
            std::string::npos);
  EXPECT_EQ(PNGStructureProblem(Write(folder, "zero.png", PNG(0, 4))), "IHDR declares 0 x 4 pixels");
  const std::string path = Write(folder, "short.PNG", PNG(5, 4, 3));
  EXPECT_EQ(ErrorOf(path).rfind("--moving '" + path + "': its image data", 0), 0u) << ErrorOf(path);
}

TEST(ImageFileChecks, MeasuresMetaImageData)
{
  const auto folder = foldfree::testing::TestOutputDirectory("ImageFileChecks.MetaImage");
  const std::string header = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
                             "ElementDataFile = LOCAL\n";
  Bytes bytes(header.begin(), header.end());
  bytes.resize(header.size() + 48, 0);
  EXPECT_EQ(MetaImageDataProblem(Write(folder, "whole.mha", bytes)), "");
  bytes.resize(header.size() + 47);
  EXPECT_EQ(MetaImageDataProblem(Write(folder, "cut.mha", bytes)),
            "its data hold 47 of the 48 bytes its header declares (DimSize 4 3 2, MET_SHORT; truncated?)");
  // A separate data file beside an .mhd header, with two channels.
  const std::string mhd =
    "NDims = 2\nDimSize = 3 3\nElementNumberOfChannels = 2\nElementType = MET_FLOAT\nElementDataFile = d.raw\n";
  Write(folder, "d.raw", Bytes(71, 0));
  EXPECT_EQ(MetaImageDataProblem(Write(folder, "two.mhd", Bytes(mhd.begin(), mhd.end()))),
            "its data hold 71 of the 72 bytes its header declares (DimSize 3 3, MET_FLOAT; truncated?)");
  const std::string lie = "NDims = 3\nDimSize = 1e300 1e300 1e300\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
  EXPECT_EQ(MetaImageDataProblem(Write(folder, "lie.mha", Bytes(lie.begin(), lie.end()))),
            "DimSize = 1e300 1e300 1e300: expected 3 whole numbers of voxels, each from 1 to 1e12");
  // Compressed data are inflated: whole, cut, and noise (ITK printed "Uncompress failed" and read zeros).
  const std::string compressed =
    "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nCompressedData = True\nElementDataFile = LOCAL\n";
  Bytes raw(48);
  for (std::size_t k = 0; k < raw.size(); ++k)
  {
    raw[k] = static_cast<unsigned char>(k * 37);
  }
  uLongf packedSize = compressBound(uLong(raw.size()));
  Bytes packed(packedSize);
  compress(packed.data(), &packedSize, raw.data(), uLong(raw.size()));
  packed.resize(packedSize);
  Bytes whole(compressed.begin(), compressed.end());
  whole.insert(whole.end(), packed.begin(), packed.end());
  EXPECT_EQ(MetaImageDataProblem(Write(folder, "z.mha", whole)), "");
  whole.resize(whole.size() - packed.size() / 2);
  EXPECT_NE(MetaImageDataProblem(Write(folder, "zcut.mha", whole)).find("compressed data inflate to"),
            std::string::npos);
  Bytes noise(compressed.begin(), compressed.end());
  noise.insert(noise.end(), 64, 0xa7);
  EXPECT_NE(MetaImageDataProblem(Write(folder, "znoise.mha", noise)).find("damaged"), std::string::npos)
    << MetaImageDataProblem(Write(folder, "znoise.mha", noise));
  // Geometry that MetaIO complains about on the console, reads as an empty image, or hands on as NaN.
  for (const auto & [line, expected] : std::vector<std::pair<std::string, std::string>>{
         { "DimSize = 0 3 2\n", "DimSize = 0 3 2: expected 3 whole numbers of voxels, each from 1 to 1e12" },
         { "DimSize = 4 3\n", "DimSize = 4 3: expected 3" },
         { "ElementSpacing = 1 nan 1\nDimSize = 4 3 2\n",
           "ElementSpacing = 1 nan 1: expected 3 finite numbers, none of them 0" },
         { "Offset = 0 0 1e309\nDimSize = 4 3 2\n", "Offset = 0 0 1e309: expected 3 finite numbers" },
         { "TransformMatrix = 1 0 0 0 1 0 0 0\nDimSize = 4 3 2\n", "TransformMatrix = 1 0 0 0 1 0 0 0: expected 9" } })
  {
    const std::string text =
      "ObjectType = Image\nNDims = 3\n" + line + "ElementType = MET_SHORT\nElementDataFile = LOCAL\n";
    Bytes file(text.begin(), text.end());
    file.resize(file.size() + 48, 0);
    EXPECT_EQ(MetaImageDataProblem(Write(folder, "geometry.mha", file)).rfind(expected, 0), 0u)
      << MetaImageDataProblem(Write(folder, "geometry.mha", file));
  }
  const std::string nine = "NDims = 9\nDimSize = 1 1 1 1 1 1 1 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
  EXPECT_EQ(MetaImageDataProblem(Write(folder, "nine.mha", Bytes(nine.begin(), nine.end()))),
            "NDims = 9: a MetaImage has 1 to 7 dimensions");
  // A data file that is not there is named.
  const std::string absent = "NDims = 1\nDimSize = 3\nElementType = MET_UCHAR\nElementDataFile = absent.raw\n";
  EXPECT_NE(MetaImageDataProblem(Write(folder, "absent.mhd", Bytes(absent.begin(), absent.end()))).find("absent.raw"),
            std::string::npos);
}

} // namespace
