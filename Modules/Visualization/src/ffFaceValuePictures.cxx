#include "ffFaceValuePictures.h"

#include "ffInputError.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace foldfree
{

void
RenderFaceValuesToPNG(const std::vector<FaceValueSurface> & surfaces,
                      const SurfaceRenderingOptions & options,
                      const std::string & path)
{
  const Eigen::Vector3d right = ScreenRightDirection(options.Camera);
  // Each surface's extent along the picture's horizontal: [lowest, highest].
  std::vector<std::pair<double, double>> extents;
  double widest = 0.0;
  for (const FaceValueSurface & s : surfaces)
  {
    if (s.Values.size() != s.Surface.Triangles.rows())
    {
      throw InputError(path + ": " + std::to_string(s.Values.size()) + " values for " +
                       std::to_string(s.Surface.Triangles.rows()) + " triangles");
    }
    const Eigen::VectorXd along = s.Surface.Vertices * right;
    extents.emplace_back(along.size() > 0 ? along.minCoeff() : 0.0, along.size() > 0 ? along.maxCoeff() : 0.0);
    widest = std::max(widest, extents.back().second - extents.back().first);
  }
  std::vector<RenderedSurface> rendered;
  double next = 0.0;
  for (std::size_t k = 0; k < surfaces.size(); ++k)
  {
    const FaceValueSurface & s = surfaces[k];
    const auto [lowest, highest] = extents[k];
    const Eigen::Index faces = s.Surface.Triangles.rows();
    RenderedSurface r;
    r.Surface.Vertices.resize(3 * faces, 3);
    r.Surface.Triangles.resize(faces, 3);
    r.Scalars.resize(3 * faces);
    const double shift = next - lowest;
    next += highest - lowest + 0.1 * widest;
    for (Eigen::Index f = 0; f < faces; ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        const Eigen::Index v = 3 * f + c;
        r.Surface.Vertices.row(v) = s.Surface.Vertices.row(s.Surface.Triangles(f, c)) + shift * right.transpose();
        r.Surface.Triangles(f, c) = int(v);
        r.Scalars(v) = s.Values(f);
      }
    }
    rendered.push_back(std::move(r));
  }
  RenderSurfacesToPNG(rendered, options, path);
}

} // namespace foldfree
