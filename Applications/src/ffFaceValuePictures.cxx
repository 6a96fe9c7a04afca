#include "ffFaceValuePictures.h"

#include "ffInputError.h"

#include <algorithm>

namespace foldfree
{

void
RenderFaceValuesToPNG(const std::vector<FaceValueSurface> & surfaces,
                      const SurfaceRenderingOptions & options,
                      const std::string & path)
{
  const Eigen::Vector3d right = ScreenRightDirection(options.Camera);
  double widest = 0.0;
  for (const FaceValueSurface & s : surfaces)
  {
    if (s.Values.size() != s.Surface.Triangles.rows())
    {
      throw InputError(path + ": " + std::to_string(s.Values.size()) + " values for " +
                       std::to_string(s.Surface.Triangles.rows()) + " triangles");
    }
    if (s.Surface.Vertices.rows() > 0)
    {
      const Eigen::VectorXd along = s.Surface.Vertices * right;
      widest = std::max(widest, along.maxCoeff() - along.minCoeff());
    }
  }
  std::vector<RenderedSurface> rendered;
  double next = 0.0;
  for (const FaceValueSurface & s : surfaces)
  {
    const Eigen::Index faces = s.Surface.Triangles.rows();
    RenderedSurface r;
    r.Surface.Vertices.resize(3 * faces, 3);
    r.Surface.Triangles.resize(faces, 3);
    r.Scalars.resize(3 * faces);
    double shift = 0.0;
    if (s.Surface.Vertices.rows() > 0)
    {
      const Eigen::VectorXd along = s.Surface.Vertices * right;
      shift = next - along.minCoeff();
      next += along.maxCoeff() - along.minCoeff() + 0.1 * widest;
    }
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
