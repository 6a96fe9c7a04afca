#pragma once

#include "ffSurfaceRendering.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** One surface of RenderFaceValuesToPNG: a triangle mesh and one value per triangle. */
struct FaceValueSurface
{
  TriangleSurface Surface;
  Eigen::VectorXd Values;
};

/** Renders per-triangle values offscreen (RenderSurfacesToPNG): every surface is split into separate triangles, each
 * with its own three vertices carrying its value, so a triangle has one colour; several surfaces are laid side by
 * side, left to right in the picture as given, a tenth of the widest apart. Throws InputError naming `path` for a
 * value count other than the triangle count, and what RenderSurfacesToPNG refuses (no display). */
void
RenderFaceValuesToPNG(const std::vector<FaceValueSurface> & surfaces,
                      const SurfaceRenderingOptions & options,
                      const std::string & path);

} // namespace foldfree
