#pragma once

#include "ffTriangleMeshTopology.h"

namespace foldfree
{

/** Image warping by backward mapping (Sec. 5.1): for the centre (i, j) of every pixel of a width x height output grid
 * (pixel coordinates: x = column, y = row), the point of the rest mesh that the deformed mesh maps there: the
 * barycentric coordinates of the pixel in the deformed triangle that contains it (or lies within 0.01 pixel of it),
 * applied to the same triangle at rest. Returns width * height rows (row-major: pixel (i, j) at row j * width + i);
 * pixels no deformed triangle covers get NaN. Where deformed triangles overlap (a shape folded over itself globally,
 * which a foldover-free map of the plane never does) the triangle with the larger index wins. Multi-threaded over bands
 * of rows (TBB). Throws InputError for sizes that do not match or a non-positive grid. */
PointMatrix<2>
BackwardMapPixels(const PointMatrix<2> & rest,
                  const PointMatrix<2> & deformed,
                  const TriangleMatrix & triangles,
                  int width,
                  int height);

} // namespace foldfree
