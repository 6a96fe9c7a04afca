#pragma once

#include "ffTriangleMeshTopology.h"

namespace foldfree
{

/** Sander, Snyder, Gortler and Hoppe 2001 ("Texture mapping progressive meshes"): the stretch of the map from the
 * parameterization to the surface. Per triangle, S_s and S_t are the partial derivatives of the 3-D position with
 * respect to u and v; with a = S_s.S_s, b = S_s.S_t, c = S_t.S_t, L2 = sqrt((a + c) / 2) and Linf = the largest
 * singular value sqrt((a + c + sqrt((a - c)^2 + 4 b^2)) / 2). The mesh's L2 is the 3-D-area-weighted root mean
 * square, its Linf the maximum. Both are normalized by sqrt(total uv area / total 3-D area), so an isometry up to
 * scale gives 1 (Table 3-1 reports these). A triangle with zero or negative uv area has infinite stretch. */
struct StretchMetrics
{
  double L2{ 0.0 };
  double LInfinity{ 0.0 };
  /** Before normalization. */
  double RawL2{ 0.0 };
  double RawLInfinity{ 0.0 };
};

StretchMetrics
ComputeStretch(const PointMatrix<3> & vertices, const PointMatrix<2> & uv, const TriangleMatrix & triangles);

} // namespace foldfree
