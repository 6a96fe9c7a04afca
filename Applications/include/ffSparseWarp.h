#pragma once

// The sparse (.vdb) side of foldfree warp. Its source is the only one of the command that includes OpenVDB.
#include "ffFileExtension.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffLandmarkFileIO.h"
#include "ffWarpSettings.h"

#include "itkImage.h"

#include <ostream>
#include <string>

namespace foldfree
{

class StagedOutputs;

/** True if `path` names an OpenVDB file (extension .vdb, any case). */
inline bool
IsVDBPath(const std::string & path)
{
  return LowerCaseExtension(path) == ".vdb";
}

/** Refuses, before any work, the warp options a .vdb --moving grid cannot take (--reference, the inverse field,
 * snapshots, --digital-diffeomorphism enforce) and output extensions it cannot write. Throws InputError naming the
 * option. */
void
CheckSparseWarpSettings(const WarpSettings & settings);

/** foldfree warp of grid `settings.Grid` (default: the first) of the .vdb `settings.Moving`: the landmarks are in
 * the grid's world coordinates (LPS mm for grids written from ITK images). Writes the warped grid (.vdb, or a dense
 * ITK image over its active bounding box), the Jacobian determinant and displacement as sparse grids, the map and
 * the report. Returns the exit code. */
int
RunSparseWarp(const WarpSettings & settings,
              const LandmarkPairs & landmarks,
              const FoldoverFreeDeformationOptions & options,
              std::ostream & out,
              std::ostream & err);

} // namespace foldfree
