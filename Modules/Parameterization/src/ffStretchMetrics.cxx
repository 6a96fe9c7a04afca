#include "ffStretchMetrics.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace foldfree
{

StretchMetrics
ComputeStretch(const PointMatrix<3> & vertices, const PointMatrix<2> & uv, const TriangleMatrix & triangles)
{
  StretchMetrics metrics;
  double sumSquares = 0.0;
  double area3D = 0.0;
  double areaUV = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const int i1 = triangles(t, 0);
    const int i2 = triangles(t, 1);
    const int i3 = triangles(t, 2);
    const Eigen::Vector3d q1 = vertices.row(i1).transpose();
    const Eigen::Vector3d q2 = vertices.row(i2).transpose();
    const Eigen::Vector3d q3 = vertices.row(i3).transpose();
    const double s1 = uv(i1, 0), s2 = uv(i2, 0), s3 = uv(i3, 0);
    const double t1 = uv(i1, 1), t2 = uv(i2, 1), t3 = uv(i3, 1);
    const double doubleArea = (s2 - s1) * (t3 - t1) - (s3 - s1) * (t2 - t1);
    const double surface = 0.5 * (q2 - q1).cross(q3 - q1).norm();
    area3D += surface;
    areaUV += 0.5 * std::abs(doubleArea);
    if (!(doubleArea > 0.0))
    {
      metrics.RawL2 = metrics.RawLInfinity = std::numeric_limits<double>::infinity();
      continue;
    }
    // Sander et al. 2001, Sec. 3: S_s = dq/ds, S_t = dq/dt of the linear map on the triangle.
    const Eigen::Vector3d Ss = (q1 * (t2 - t3) + q2 * (t3 - t1) + q3 * (t1 - t2)) / doubleArea;
    const Eigen::Vector3d St = (q1 * (s3 - s2) + q2 * (s1 - s3) + q3 * (s2 - s1)) / doubleArea;
    const double a = Ss.dot(Ss);
    const double b = Ss.dot(St);
    const double c = St.dot(St);
    const double largest = std::sqrt(0.5 * (a + c + std::sqrt((a - c) * (a - c) + 4.0 * b * b)));
    sumSquares += 0.5 * (a + c) * surface;
    metrics.RawLInfinity = std::max(metrics.RawLInfinity, largest);
  }
  if (std::isfinite(metrics.RawL2))
  {
    metrics.RawL2 = std::sqrt(sumSquares / area3D);
  }
  const double scale = std::sqrt(areaUV / area3D);
  metrics.L2 = metrics.RawL2 * scale;
  metrics.LInfinity = metrics.RawLInfinity * scale;
  return metrics;
}

} // namespace foldfree
