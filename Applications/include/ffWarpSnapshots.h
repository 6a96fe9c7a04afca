#pragma once

#include "ffCommand.h"
#include "ffPointMatrix.h"
#include "ffVolumeSurface.h"


#include <limits>
#include <string>
#include <vector>

namespace foldfree
{

/** What `foldfree warp --snapshots DIR` draws. */
struct WarpSnapshotOptions
{
  /** Isosurface value of the warped image for the surface pictures; NaN: the mean of its non-zero voxels. */
  double Threshold{ std::numeric_limits<double>::quiet_NaN() };
  /** Colour range of det J. */
  double JacobianMinimum{ 0.0 };
  double JacobianMaximum{ 2.0 };
};

/** Fails (InputError naming --snapshots) before any work when the folder cannot be used or no picture can be
 * rendered here (no X display: run under xvfb-run -a). */
void
CheckSnapshotFolder(const std::string & directory, bool overwrite);

/** The pictures of a warp, staged in `staged`: `slice-{axial,coronal,sagittal}.png` (the warped image in grey, det J
 * in colour, folded voxels highlighted, the landmarks where they landed as crosses, through the centre of the
 * landmarks) and `surface-{left,superior}.png` (where the map expands and compresses: the isosurfaces det J = 1.1, red,
 * and 0.9, blue, inside the warped image's isosurface drawn translucent; fixed camera presets so that pictures of two
 * warps line up). Returns the paths written. */
std::vector<std::string>
WriteWarpSnapshots(const std::string & directory,
                   const ScalarVolume & warped,
                   const ScalarVolume & jacobian,
                   const PointMatrix<3> & landmarks,
                   const WarpSnapshotOptions & options,
                   StagedOutputs & staged);

} // namespace foldfree
