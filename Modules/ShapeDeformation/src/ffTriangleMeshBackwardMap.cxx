#include "ffTriangleMeshBackwardMap.h"

#include "ffInputError.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace foldfree
{

PointMatrix<2>
BackwardMapPixels(const PointMatrix<2> & rest,
                  const PointMatrix<2> & deformed,
                  const TriangleMatrix & triangles,
                  int width,
                  int height)
{
  if (width <= 0 || height <= 0)
  {
    throw InputError("backward map: the output grid must have a positive size");
  }
  if (rest.rows() != deformed.rows())
  {
    throw InputError("backward map: " + std::to_string(rest.rows()) + " rest vertices but " +
                     std::to_string(deformed.rows()) + " deformed ones");
  }
  if (triangles.rows() > 0 && (triangles.minCoeff() < 0 || triangles.maxCoeff() >= rest.rows()))
  {
    throw InputError("backward map: a triangle refers to a vertex out of range");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PointMatrix<2> source = PointMatrix<2>::Constant(Eigen::Index(width) * height, 2, nan);

  // Bands of rows, each with the triangles whose bounding box reaches it: the bands are filled in parallel and no two
  // write the same pixel.
  constexpr int BandRows = 16;
  const int bands = (height + BandRows - 1) / BandRows;
  std::vector<std::vector<Eigen::Index>> bandTriangles(static_cast<std::size_t>(bands));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    double low = INFINITY, high = -INFINITY;
    for (int c = 0; c < 3; ++c)
    {
      low = std::min(low, deformed(triangles(t, c), 1));
      high = std::max(high, deformed(triangles(t, c), 1));
    }
    if (!(high >= -0.01) || !(low <= height - 1.0 + 0.01))
    {
      continue;
    }
    const int first = std::max(0, int(std::ceil(std::max(low - 0.01, 0.0))) / BandRows);
    const int last = std::min(bands - 1, int(std::floor(std::min(high + 0.01, height - 1.0))) / BandRows);
    for (int b = first; b <= last; ++b)
    {
      bandTriangles[std::size_t(b)].push_back(t);
    }
  }
  tbb::parallel_for(
    0,
    bands,
    [&](int band)
    {
      const int rowBegin = band * BandRows;
      const int rowEnd = std::min(height, rowBegin + BandRows);
      for (const Eigen::Index t : bandTriangles[std::size_t(band)])
      {
        const Eigen::RowVector2d a = deformed.row(triangles(t, 0));
        const Eigen::RowVector2d b = deformed.row(triangles(t, 1));
        const Eigen::RowVector2d c = deformed.row(triangles(t, 2));
        const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        if (!(std::abs(area) > 0.0))
        {
          continue;
        }
        const double xLow = std::max(0.0, std::ceil(std::min({ a.x(), b.x(), c.x() }) - 0.01));
        const double xHigh = std::min(width - 1.0, std::floor(std::max({ a.x(), b.x(), c.x() }) + 0.01));
        const double yLow = std::max(double(rowBegin), std::ceil(std::min({ a.y(), b.y(), c.y() }) - 0.01));
        const double yHigh = std::min(double(rowEnd - 1), std::floor(std::max({ a.y(), b.y(), c.y() }) + 0.01));
        // A pixel within 0.01 pixel of the triangle counts as inside: pixels on a shared edge do not
        // fall between two triangles through rounding, and pixels on the image border are covered
        // when the border vertices are held only to a tolerance. (w is the signed distance to the
        // opposite edge over the height, so the distance bound divides by the height.)
        const double reach = 0.01 / std::abs(area);
        const double ta = -reach * (c - b).norm();
        const double tb = -reach * (a - c).norm();
        const double tc = -reach * (b - a).norm();
        for (double y = yLow; y <= yHigh; y += 1.0)
        {
          for (double x = xLow; x <= xHigh; x += 1.0)
          {
            const double wa = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / area;
            const double wb = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / area;
            const double wc = 1.0 - wa - wb;
            if (wa >= ta && wb >= tb && wc >= tc)
            {
              const Eigen::Index pixel = Eigen::Index(y) * width + Eigen::Index(x);
              source.row(pixel) =
                wa * rest.row(triangles(t, 0)) + wb * rest.row(triangles(t, 1)) + wc * rest.row(triangles(t, 2));
            }
          }
        }
      }
    });
  return source;
}

} // namespace foldfree
