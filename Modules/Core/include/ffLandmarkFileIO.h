#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** Coordinate system of the points in a landmark file. ITK's physical space is LPS; 3D Slicer's world is RAS.
 * They differ by the sign of x and y. */
enum class CoordinateSystem
{
  LPS,
  RAS
};

/** \class LandmarkSet
 * \brief One set of landmarks, always in ITK physical space (LPS, mm) whatever the file held.
 * \ingroup FoldFreeRegistration
 */
struct LandmarkSet
{
  /** #L by 3 points, LPS, mm. */
  Eigen::MatrixXd Points;
  /** #L labels ("" where the file has none) after a read; empty or #L for a write. */
  std::vector<std::string> Labels;
  /** The `t` column of an ANTs point CSV (antsApplyTransformsToPoints' x,y,z,t): #L values after reading a .csv/.txt
   * whose header has a `t` column, empty otherwise. A .csv/.txt written with #L values here gets ANTs' layout. */
  Eigen::VectorXd Times;
};

/** Which point of each line of a transformix `outputpoints.txt` ReadLandmarkSet takes. */
enum class TransformixPoint
{
  /** `InputPoint`: the point transformix was given (fixed space, LPS mm; also when it was given as an index). */
  Input,
  /** `OutputPoint`: its image T(InputPoint) through the elastix transform (moving space, LPS mm). */
  Output
};

/** \class ImageGeometry
 * \brief The image grid that elastix `index` points refer to, in ITK's convention:
 * physical = Origin + Direction * diag(Spacing) * index, for a continuous voxel index.
 * \ingroup FoldFreeRegistration
 */
struct ImageGeometry
{
  /** physical position of voxel index (0,0,0), LPS, mm */
  Eigen::Vector3d Origin{ Eigen::Vector3d::Zero() };
  /** voxel size along each index axis, mm, > 0 */
  Eigen::Vector3d Spacing{ Eigen::Vector3d::Ones() };
  /** column j is the LPS direction of index axis j; must be invertible */
  Eigen::Matrix3d Direction{ Eigen::Matrix3d::Identity() };
};

/** \class LandmarkPairs
 * \brief Corresponding fixed and moving landmarks (ITK convention: the transform maps Fixed(i) to Moving(i)).
 * \ingroup FoldFreeRegistration
 */
struct LandmarkPairs
{
  /** #L by 3 fixed-space points, LPS, mm */
  Eigen::MatrixXd Fixed;
  /** #L by 3 moving-space points, LPS, mm, row i corresponding to Fixed row i */
  Eigen::MatrixXd Moving;
  /** #L labels ("" where the files have none) */
  std::vector<std::string> Labels;
};

/** Reads one landmark set; the format comes from the extension (case-insensitive):
 * - `.fcsv` Slicer Markups fiducial CSV. RAS unless the header line `# CoordinateSystem = ` says `1`/`LPS`
 *   (`0`/`RAS` is RAS; Slicer before 4.11 wrote no such line and meant RAS; `2`/`IJK` is refused). The
 *   `# columns = ` header locates x, y, z and label (Slicer 3 files put label first); without it the columns
 *   are id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID. Quoted fields may hold commas.
 * - `.mrk.json` Slicer Markups JSON: the first markup's controlPoints; its coordinateSystem (`RAS` when absent)
 *   and coordinateUnits (must be mm when present). A control point whose positionStatus is present and not
 *   `defined` is refused rather than skipped, because skipping it would shift every later pair.
 * - `.csv`, `.txt` a header row naming x, y[, z] and optionally label (any order, case-insensitive), then one
 *   point per row, LPS mm; `#` lines are comments; a missing z column means z = 0. A `t` column (ANTs'
 *   antsApplyTransformsToPoints CSV, header x,y,z,t, LPS mm) is read into Times; other columns are ignored.
 * - `.txt` whose first line begins with `Point` and holds `; InputPoint = [`: transformix's `outputpoints.txt`
 *   (`Point 0 ; InputIndex = [ ... ] ; InputPoint = [ ... ] ; OutputIndexFixed = [ ... ] ; OutputPoint = [ ... ] ;
 *   Deformation = [ ... ]`, 2 or 3 numbers in each bracket, LPS mm); `transformixPoint` says which point is read.
 *   Labels are "" (transformix numbers its points in order).
 * - `.pts` elastix/transformix: `point` or `index`, the count, then one point per line (2 or 3 numbers; 2 means
 *   z = 0). `point` is LPS physical; `index` is a continuous voxel index of `geometry`, which must be given.
 *
 * `geometry` is used only for `.pts` index files, `transformixPoint` only for transformix output.
 * Throws InputError, its message beginning with `path` and naming the line and field where one is at fault:
 * unknown extension (the message lists the supported ones), missing or unreadable file, malformed number,
 * NaN/Inf, no points, a .pts count that does not match its lines, an IJK or unknown coordinate system.
 * @return #L points in LPS mm and #L labels */
LandmarkSet
ReadLandmarkSet(const std::string & path,
                const ImageGeometry * geometry = nullptr,
                TransformixPoint transformixPoint = TransformixPoint::Input);

/** Writes `set` (LPS mm) in the format of the extension of `path` (see ReadLandmarkSet), converted to `system`:
 * .fcsv and .mrk.json state the system they hold; .csv/.txt and .pts hold LPS only, so RAS is refused there.
 * `pointsAsIndex` writes a .pts `index` file of `geometry` (only .pts). A .csv/.txt is written `x,y,z,label`, or, when
 * set.Times holds #L values, in the layout of ANTs' antsApplyTransformsToPoints: `x,y,z,t`, plus `label` only when
 * every label is a number (ANTs reads numeric columns only and passes them through). Numbers are written so that they
 * read back to the same double. The file is written to a temporary file and renamed into place, and everything is
 * validated before anything is created: on InputError (message beginning with `path`) no file is left behind. Throws
 * for: not #L by 3 with #L >= 1, NaN/Inf (in Times too), a Times count other than 0 or #L, a label count other than 0
 * or #L, line breaks in labels of CSV formats, RAS or index where the format cannot hold them, a missing or
 * non-invertible geometry, an unwritable path. */
void
WriteLandmarkSet(const std::string & path,
                 const LandmarkSet & set,
                 CoordinateSystem system = CoordinateSystem::LPS,
                 bool pointsAsIndex = false,
                 const ImageGeometry * geometry = nullptr);

/** True when `labels` is not empty and every label is a finite number (from_chars, no spaces): what the `label` column
 * of an ANTs point CSV may hold, so WriteLandmarkSet writes it there (text labels are left out of ANTs' layout). */
bool
LabelsAreNumbers(const std::vector<std::string> & labels);

/** Reads a landmark pair CSV (fixed_x..moving_z header, see ReadLandmarkPairTable). A 2-D table gets z = 0.
 * Throws InputError with a message beginning with `pairsPath`. */
LandmarkPairs
ReadLandmarkPairs(const std::string & pairsPath);

/** How ReadLandmarkPairs pairs the points of two files. */
enum class LandmarkPairing
{
  /** By label when every point of both files has a label, the labels are unique in each file and both files hold the
   * same labels (in any order); by order when the files share no label (Slicer's F-1, F-2 ... against M-1, M-2 ...),
   * a point has no label, or a label repeats. Labels that pair only in part are an InputError naming them. */
  Automatic,
  /** By order, whatever the labels (the command line's --pair-by-order). */
  ByOrder
};

/** Reads fixed and moving landmarks from two single-set files, of any formats ReadLandmarkSet reads (they may
 * differ); `geometry` applies to `.pts` index points in either file. Points pair up as `pairing` says. Labels are the
 * fixed file's, or the moving file's where those are "". Throws InputError as ReadLandmarkSet does, when the counts
 * differ (naming both files and both counts), and when the labels match in part (naming the labels only in either
 * file). */
LandmarkPairs
ReadLandmarkPairs(const std::string & fixedPath,
                  const std::string & movingPath,
                  const ImageGeometry * geometry = nullptr,
                  LandmarkPairing pairing = LandmarkPairing::Automatic);

/** As above, with a geometry per file: `.pts` index points of the fixed file refer to the fixed (reference) grid,
 * those of the moving file to the moving image's grid. */
LandmarkPairs
ReadLandmarkPairs(const std::string & fixedPath,
                  const std::string & movingPath,
                  const ImageGeometry * fixedGeometry,
                  const ImageGeometry * movingGeometry,
                  LandmarkPairing pairing = LandmarkPairing::Automatic);

} // namespace foldfree
