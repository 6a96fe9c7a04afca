#pragma once

#include "ffCompositeMap.h"

#include <string>

namespace foldfree
{

/** \file ffCompositeMapJSON.h
 * \brief The transform file: a CompositeMap saved as JSON, so that `foldfree warp --transform T.json` can store
 * the map it computed and `foldfree transform-points --transform T.json` can apply it later without recomputing.
 * Documentation/TransformFile.md is the user-facing copy of this description.
 *
 * Format "foldfree-composite-map", formatVersion 1:
 *
 * \code
 * {
 *   "format": "foldfree-composite-map",
 *   "formatVersion": 1,
 *   "dimension": 3,
 *   "coordinateSystem": "LPS",
 *   "units": "mm",
 *   "description": "x -> x + delta_k * u_k(x), k = 1..K; u_k(x) = sum_j w_kj phi(|x - c_kj|) + A_k x + b_k",
 *   "writer": { "name": "foldfree", "version": "0.1.0" },
 *   "metadata": { ... },
 *   "steps": [
 *     {
 *       "stepLength": 0.5,
 *       "kernel": { "type": "wendland", "support": 30.0 },
 *       "centres": [ [x, y, z], ... ],
 *       "weights": [ [wx, wy, wz], ... ],
 *       "affineMatrix": [ [a00, a01, a02], [a10, a11, a12], [a20, a21, a22] ],
 *       "translation": [bx, by, bz]
 *     },
 *     ...
 *   ]
 * }
 * \endcode
 *
 * The map is T = S_K o ... o S_1: the steps are applied in array order, step k (steps[k - 1]) being
 * S_k(x) = x + delta_k u_k(x) with u_k(x) = sum_j w_kj phi_k(|x - c_kj|) + A_k x + b_k, where delta_k is
 * "stepLength", phi_k the "kernel", c_kj row j of "centres", w_kj row j of "weights", A_k the "affineMatrix"
 * given row by row (affineMatrix[i][l] = (A_k)_il, so that (A_k x)_i = sum_l affineMatrix[i][l] x_l) and b_k the
 * "translation". This is CompositeMap::TransformPoint; RBFInterpolant::SetCoefficients takes the same numbers.
 *
 * Members (all required unless marked optional):
 * - "format": the string "foldfree-composite-map". It is the first member, so the first lines identify the file.
 * - "formatVersion": the integer 1. A reader refuses a newer version (it may change any other member) and
 *   says which version it reads.
 * - "dimension": 2 or 3; every point, row and vector of the file has this many numbers.
 * - "coordinateSystem": "LPS", and "units": "mm": coordinates are ITK physical coordinates (LPS, in millimetres;
 *   a 2-D map uses the first two axes). Both are checked, so that a file in another convention is refused rather
 *   than applied wrongly.
 * - "description" (optional): a string for human readers, not interpreted.
 * - "writer" (optional): {"name": string, "version": string}, both optional; the program that wrote the file.
 * - "metadata" (optional, default {}): any JSON object, not interpreted by the reader; the writer's record of how
 *   the map was made (kernel description, the fixed and moving landmark files, residual, ...).
 * - "steps": an array of K >= 0 step objects (K = 0 is the identity map), each with exactly these members:
 *   - "stepLength": delta_k, a number in (0, 1].
 *   - "kernel": {"type": name} with name one of the spellings of KernelTypeName: "tps" (r^2 log r),
 *     "biharmonic" (r), "gaussian" (exp(-r^2 / sigma^2), needs "sigma") or "wendland"
 *     ((1 - r/a)_+^4 (4 r/a + 1), needs "support" a); sigma and support are finite positive lengths in mm and
 *     are refused on the other kernels. ParseKernelType's aliases ("r", "thin-plate-spline") are refused: one
 *     spelling per kernel.
 *   - "centres": #C_k rows of `dimension` numbers (#C_k may be 0: the step is then affine).
 *   - "weights": #C_k rows of `dimension` numbers, row j the weight vector of centre j.
 *   - "affineMatrix": `dimension` rows of `dimension` numbers.
 *   - "translation": `dimension` numbers.
 *
 * Members not listed are refused everywhere except inside "metadata", which is the place for extensions; so are
 * duplicate members. Numbers are JSON numbers (integers are accepted where doubles are expected) and must be
 * finite. Writers print every double with the shortest decimal text that reads back to the same double
 * (nlohmann::json's number output), so a map read back evaluates bit for bit like the one written.
 *
 * Every failure is an InputError whose message begins with the file path, then the field in JSON-pointer-like
 * notation with 0-based indices, then what is wrong, e.g.
 * `T.json: steps[3].weights[2]: expected 3 numbers, got an array of 2`; text that is not JSON is reported with
 * nlohmann's line and column and the field being read.
 */

/** The "format" member of a transform file. */
inline constexpr const char * CompositeMapFileFormat = "foldfree-composite-map";

/** The "formatVersion" this build writes, and the newest it reads. */
inline constexpr unsigned int CompositeMapFileFormatVersion = 1;

/** What a transform file says about itself, besides the steps. */
struct CompositeMapFileInfo
{
  /** "dimension": 2 or 3. */
  unsigned int Dimension{ 0 };
  /** "writer"."version", or "" when absent. */
  std::string WriterVersion{};
  /** The "metadata" object serialized compactly ("{}" when absent); members come in sorted order. */
  std::string MetadataJSON{ "{}" };
};

/** Writes `map` to `path` in the format above, through AtomicOutputFile: on any failure no file is left at
 * `path` (an existing file stays as it was). Throws InputError, message beginning with `path`, when
 * `metadataJSON` is not the text of a JSON object, when a step length is not in (0, 1], a kernel is invalid or a
 * coefficient is not finite (the file could not be read back), or when the file cannot be written.
 * Defined and instantiated for VDimension = 2 and 3 in ffCompositeMapJSON.cxx.
 * @param[in] path           the file to write (replaced if it exists)
 * @param[in] map            the steps to save
 * @param[in] writerVersion  "writer"."version", e.g. the foldfree version
 * @param[in] metadataJSON   text of a JSON object stored as "metadata"
 */
template <unsigned int VDimension>
void
WriteCompositeMap(const std::string & path,
                  const CompositeMap<VDimension> & map,
                  const std::string & writerVersion,
                  const std::string & metadataJSON = "{}");

/** Reads and validates a transform file whose "dimension" is VDimension (use ReadCompositeMapInfo to learn it
 * first). Throws InputError, message beginning with `path` and naming the field, on any departure from the format.
 * Defined and instantiated for VDimension = 2 and 3 in ffCompositeMapJSON.cxx.
 * @param[in]  path  the file to read
 * @param[out] info  if not null, what the file says about itself
 */
template <unsigned int VDimension>
CompositeMap<VDimension>
ReadCompositeMap(const std::string & path, CompositeMapFileInfo * info = nullptr);

/** Reads and validates the whole transform file (steps included) and returns what it says about itself, so that
 * a caller can pick ReadCompositeMap<2> or <3>. Throws InputError as ReadCompositeMap does. */
CompositeMapFileInfo
ReadCompositeMapInfo(const std::string & path);

/** The certificate of a solve as a JSON object (text): the certified box ("domainLower", "domainUpper", LPS mm),
 * "maximumDistortion" K, the certified singular value range, the cone cells and their range, the cells and
 * refinements. `foldfree warp` writes it into the transform file's "metadata" as "certifiedDomain" and into its
 * report as "certificate". */
std::string
CertificateSummaryJSON(const CertificateSummary & certificate);

} // namespace foldfree
