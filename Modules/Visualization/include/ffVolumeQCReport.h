#pragma once
// The image parts of a `--qc-report` page (warp, jacobian): slices through each landmark and through the smallest
// det J, before and after the map, with det J in colour and the patient directions at the sides; the det J
// histogram; the landmark table; a 3-D view of where the map expands and compresses. Plain CPU sampling for the
// slices; only the 3-D view needs a display.
#include "ffPointMatrix.h"
#include "ffQCReport.h"
#include "ffSurfaceRendering.h"
#include "ffVolumeSurface.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** The landmarks of a warp in patient space (LPS, mm): where each fixed landmark is in the output (where the
 * moving image's feature landed), where it was in the moving image, and where the map sends the fixed landmark. */
struct VolumeQCLandmarks
{
  PointMatrix<3> Fixed;
  PointMatrix<3> Moving;
  /** T(Fixed), #L by 3; empty when not known. */
  PointMatrix<3> Reached;
  Eigen::VectorXd Residuals;
  std::vector<std::string> Labels;
};

/** \class VolumeQCOptions
 * \brief Sizes of the report's slices.
 * \ingroup FoldFreeVisualization
 */
struct VolumeQCOptions
{
  /** Side of the square window around each landmark, mm, and its pixels per mm. */
  double WindowMillimetres{ 64.0 };
  double WindowZoom{ 3.0 };
  /** Pixels per mm of the whole-field slices through the smallest det J. */
  double FieldZoom{ 2.0 };
  /** Landmarks with their own slices (those moved farthest first); the table lists every one. */
  int MaximumLandmarkViews{ 12 };
  QCColourBar Bar;
  /** The 3-D view shows where det J >= 1 + this and <= 1 - this. */
  double SurfaceContrast{ 0.1 };
};

/** Three slices (axial, coronal, sagittal) through each landmark, centred on it: `before` (the moving image; null
 * for none) and `after` (the warped image) in grey with one window, det J of the map in colour over the after
 * slice, the landmarks drawn where they were (before) and where they landed (after). */
void
AddLandmarkSlices(QCReport & report,
                  const ScalarVolume * before,
                  const ScalarVolume & after,
                  const ScalarVolume & jacobian,
                  const VolumeQCLandmarks & landmarks,
                  const VolumeQCOptions & options);

/** Whole-field slices through the voxel of smallest det J (marked). `after` may be null: det J is then drawn alone.
 * Returns that voxel's physical point. */
Eigen::Vector3d
AddSmallestJacobianSlices(QCReport & report,
                          const ScalarVolume * before,
                          const ScalarVolume * after,
                          const ScalarVolume & jacobian,
                          const VolumeQCLandmarks & landmarks,
                          const VolumeQCOptions & options);

/** The histogram of det J over every voxel, with det J = 0 marked. */
void
AddJacobianHistogram(QCReport & report, const ScalarVolume & jacobian, const std::string & title);

/** Name, fixed, moving, reached and residual of every landmark (table id "landmarks"). */
void
AddLandmarkTable(QCReport & report, const VolumeQCLandmarks & landmarks);

/** The isosurfaces det J = 1 + `contrast` (red) and 1 - `contrast` (blue) of `jacobian` sampled at every second
 * voxel; a level det J never reaches gives no surface, and `missing` (may be null) gets a sentence saying so. Needs
 * no display. */
std::vector<RenderedSurface>
DeformationSurfaces(const ScalarVolume & jacobian, double contrast, std::vector<std::string> * missing);

/** Renders the isosurfaces det J = 1 + c (expansion, red) and 1 - c (compression, blue) from the left and from above:
 * the structure the map moved, not the head's skin. Without a display, or where det J never leaves [1 - c, 1 + c], a
 * paragraph says so instead. */
void
AddDeformationSurfaces(QCReport & report, const ScalarVolume & jacobian, const VolumeQCOptions & options);

} // namespace foldfree
