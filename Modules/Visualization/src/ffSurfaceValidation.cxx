#include "ffSurfaceValidation.h"
#include "ffInputError.h"

#include <set>

namespace foldfree::detail
{

void
ValidateSurfaceGeometry(const TriangleSurface & surface, const std::string & context)
{
  const Eigen::Index vertexCount = surface.Vertices.rows();
  for (Eigen::Index v = 0; v < vertexCount; ++v)
  {
    if (!surface.Vertices.row(v).allFinite())
    {
      throw InputError(context + ": vertex " + std::to_string(v) + " has a non-finite coordinate (NaN or Inf)");
    }
  }
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int index = surface.Triangles(t, c);
      if (index < 0 || index >= vertexCount)
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " corner " + std::to_string(c) + " is vertex " +
                         std::to_string(index) + ", outside 0.." + std::to_string(vertexCount - 1) +
                         " (the surface has " + std::to_string(vertexCount) + " vertices)");
      }
    }
  }
}

namespace
{

void
ValidateArrays(const std::vector<NamedArray> & arrays,
               Eigen::Index rows,
               const std::string & kind,
               const std::string & rowName,
               const std::string & context)
{
  std::set<std::string> names;
  for (const NamedArray & array : arrays)
  {
    const std::string label = kind + " array '" + array.Name + "'";
    if (array.Name.empty())
    {
      throw InputError(context + ": a " + kind + " array has no name");
    }
    if (!names.insert(array.Name).second)
    {
      throw InputError(context + ": two " + kind + " arrays are named '" + array.Name + "'");
    }
    if (array.Values.rows() != rows)
    {
      throw InputError(context + ": " + label + " has " + std::to_string(array.Values.rows()) + " rows for the " +
                       std::to_string(rows) + " " + rowName + " of the surface");
    }
    if (array.Values.cols() < 1)
    {
      throw InputError(context + ": " + label + " has no components");
    }
  }
}

} // namespace

void
ValidateSurface(const TriangleSurface & surface, const std::string & context)
{
  ValidateSurfaceGeometry(surface, context);
  ValidateArrays(surface.PointData, surface.Vertices.rows(), "point", "vertices", context);
  ValidateArrays(surface.CellData, surface.Triangles.rows(), "cell", "triangles", context);
}

} // namespace foldfree::detail
