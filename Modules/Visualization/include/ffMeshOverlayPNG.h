#pragma once

// A planar triangle mesh drawn over a picture: what `texmap --png`, `deform2d --png` and `magnify --png` write.
#include "ffPointMatrix.h"
#include "ffTriangleSurface.h"

#include <string>
#include <vector>

namespace foldfree
{

/** How mesh coordinates become pixels: pixel = (p - Origin) * Scale, with y turned upwards when FlipY (texture
 * coordinates) or kept downwards (image pixel coordinates). */
struct OverlayView
{
  int Width{ 1024 };
  int Height{ 1024 };
  Eigen::RowVector2d Origin{ 0.0, 0.0 };
  double Scale{ 1.0 };
  bool FlipY{ false };

  /** A square picture of `size` pixels showing `points` and the unit square with a 2.5 % margin, y up (uv). */
  static OverlayView
  FitTextureCoordinates(const PointMatrix<2> & points, int size);
};

/** What is drawn besides the triangles. */
struct OverlayContent
{
  /** Width * Height grey values 0-255, row by row from the top; empty for white. */
  std::vector<unsigned char> Background;
  /** Constraints where they ended (filled blue dots) and their targets (red rings). */
  PointMatrix<2> ConstraintPositions;
  PointMatrix<2> Targets;
  /** A closed polygon drawn light blue (e.g. the unit square of texture space); empty for none. */
  PointMatrix<2> Frame;
};

/** The picture WriteMeshOverlayPNG writes, as view.Width * view.Height RGB triples row by row from the top. Throws
 * InputError naming `finalPath` for a picture without pixels or a background of another size. */
std::vector<unsigned char>
RasterizeMeshOverlay(const std::string & finalPath,
                     const OverlayView & view,
                     const PointMatrix<2> & positions,
                     const CellMatrix<3> & triangles,
                     const OverlayContent & content);

/** Writes a PNG (to `stagedPath`; `finalPath` names it in errors) of the triangle edges of `positions`/`triangles`
 * (grey; triangles with non-positive signed area in red) over `content`. Throws InputError naming `finalPath`. */
void
WriteMeshOverlayPNG(const std::string & stagedPath,
                    const std::string & finalPath,
                    const OverlayView & view,
                    const PointMatrix<2> & positions,
                    const CellMatrix<3> & triangles,
                    const OverlayContent & content);

} // namespace foldfree
