#pragma once

// Checks of image files' bytes against their own headers, made before ITK's readers see them and after ITK's writers
// are done: ITK's NIfTI reader fills the voxels a truncated file lacks with 0 and sets NaN to 0, its MetaImage reader
// goes on after "data not read completely", libpng aborts the process on a truncated PNG, and none of the writers
// reports a full disk. Plain C++ and zlib: no ITK header, so that the checks are fuzzed (Testing/Fuzz) like the
// other parsers.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace foldfree
{

/** What a single-file NIfTI-1 or NIfTI-2 image (.nii, or .nii.gz decompressed) holds against its header. */
struct NIfTIDataMeasure
{
  /** vox_offset + the voxels' bytes (dim[1..dim[0]] x bitpix / 8), saturated at 2^63. */
  std::uint64_t ExpectedBytes{ 0 };
  /** Bytes present, counted up to ExpectedBytes. */
  std::uint64_t PresentBytes{ 0 };
  /** NaN or infinite floating-point values (complex types count as two reals). */
  std::uint64_t NonFiniteValues{ 0 };
  /** The 0-based spatial index (i, j, k) of the first of them. */
  std::array<std::uint64_t, 3> FirstNonFiniteVoxel{};
  /** Whether every voxel value was checked for NaN and infinity (floating-point data types). */
  bool ValuesChecked{ false };
  /** What is wrong with the header's geometry, or "": a voxel size (pixdim) that is 0 or not finite (ITK would use
   * 1 without a word), a non-finite quaternion, offset or sform row that is in use (ITK's vnl aborts the process). */
  std::string HeaderProblem;
};

/** Measures `path` when it is named .nii or .nii.gz and starts with a NIfTI-1 or NIfTI-2 header (either byte
 * order); nothing otherwise (ITK's own header check reports what it is). */
std::optional<NIfTIDataMeasure>
MeasureNIfTIData(const std::string & path);

/** What is wrong with the structure of the PNG file `path`, or "" when nothing is (or it is not a PNG): the chunks
 * fit in the file, IHDR comes first and IEND last, and the IDAT data inflate to the rows IHDR declares. */
std::string
PNGStructureProblem(const std::string & path);

/** What is wrong with the MetaImage `path` (.mha with LOCAL data, or .mhd naming one uncompressed data file), or "":
 * its data must hold DimSize x ElementNumberOfChannels x the element size bytes. */
std::string
MetaImageDataProblem(const std::string & path);

/** Throws InputError naming `option` and `path` when the file's data are shorter than its header declares (NIfTI,
 * MetaImage, PNG), a NIfTI header's geometry is not finite (NIfTIDataMeasure::HeaderProblem) or a NIfTI file holds a
 * NaN or infinite value (naming the first voxel). Returns whether every
 * value was checked for finiteness, so that a reader need not scan them again. Other formats are left to ITK. */
bool
CheckImageDataComplete(const std::string & path, const std::string & option);

} // namespace foldfree
