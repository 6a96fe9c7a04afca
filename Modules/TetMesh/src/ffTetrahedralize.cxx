// TetGen tetrahedralization (tetgen.h is included only here; .node/.ele files are read by ffTetrahedralMeshIO.cxx's own
// parser).
#include "ffTetrahedralize.h"

#include "ffInputError.h"
#include "ffSurfaceChecks.h"

#include <Eigen/Geometry>

#include <tetgen.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

namespace foldfree
{
namespace
{
std::string
TetGenFailure(int code)
{
  // The reasons terminatetetgen() prints when TetGen is built as a program (tetgen.h).
  switch (code)
  {
    case 1:
      return "TetGen ran out of memory";
    case 2:
      return "TetGen met an internal error";
    case 3:
      return "TetGen detected a self-intersection of the input surfaces";
    case 4:
      return "TetGen detected a very small input feature size (nearly touching surfaces or tiny triangles)";
    case 5:
      return "TetGen detected two very close input facets";
    case 10:
      return "TetGen detected an input error";
    default:
      return "TetGen failed with code " + std::to_string(code);
  }
}

std::string
Number(double value)
{
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

void
CheckInputSurface(const TriangleSurface & surface, const std::string & source)
{
  const SurfaceCheckReport check = CheckSurface(surface, true);
  std::ostringstream problem;
  if (check.Triangles == 0)
  {
    problem << "has no triangles";
  }
  else if (check.BoundaryEdges > 0)
  {
    problem << "is not closed: " << check.BoundaryEdges << " edges belong to one triangle only";
  }
  else if (check.NonManifoldEdges > 0)
  {
    problem << "is not a manifold: " << check.NonManifoldEdges << " edges belong to three or more triangles";
  }
  else if (check.DegenerateTriangles > 0)
  {
    problem << "has " << check.DegenerateTriangles << " degenerate (zero-area) triangles";
  }
  else if (!check.ConsistentlyOriented)
  {
    problem << "is not consistently oriented (neighbouring triangles disagree on the outside)";
  }
  else if (check.SelfIntersectingPairs > 0)
  {
    problem << "intersects itself: " << check.SelfIntersectingPairs << " pairs of triangles intersect";
    if (!check.SelfIntersectionExamples.empty())
    {
      problem << " (e.g. triangles " << check.SelfIntersectionExamples.front().first << " and "
              << check.SelfIntersectionExamples.front().second << ")";
    }
  }
  else
  {
    return;
  }
  throw InputError(source + ": the surface " + problem.str() + "; TetGen needs closed, non-intersecting surfaces");
}
} // namespace

TriangleSurface
MergeSurfaces(const std::vector<TriangleSurface> & surfaces)
{
  Eigen::Index vertices = 0;
  Eigen::Index triangles = 0;
  for (const TriangleSurface & surface : surfaces)
  {
    vertices += surface.Vertices.rows();
    triangles += surface.Triangles.rows();
  }
  TriangleSurface merged;
  merged.Vertices.resize(vertices, 3);
  merged.Triangles.resize(triangles, 3);
  Eigen::Index vertexOffset = 0;
  Eigen::Index triangleOffset = 0;
  for (const TriangleSurface & surface : surfaces)
  {
    merged.Vertices.middleRows(vertexOffset, surface.Vertices.rows()) = surface.Vertices;
    merged.Triangles.middleRows(triangleOffset, surface.Triangles.rows()) =
      surface.Triangles.array() + static_cast<int>(vertexOffset);
    vertexOffset += surface.Vertices.rows();
    triangleOffset += surface.Triangles.rows();
  }
  return merged;
}

TetrahedralMesh
Tetrahedralize(const std::vector<TriangleSurface> & surfaces,
               const TetrahedralizationOptions & options,
               const std::string & source,
               TetrahedralizationReport * report)
{
  const auto start = std::chrono::steady_clock::now();
  if (surfaces.empty())
  {
    throw InputError(source + ": no surface to tetrahedralize");
  }
  if (options.RadiusEdgeRatio != 0.0 && !(options.RadiusEdgeRatio >= 1.1))
  {
    throw InputError("radius-edge ratio " + Number(options.RadiusEdgeRatio) +
                     ": must be at least 1.1 (TetGen's limit), or 0 for no quality refinement");
  }
  if (!(options.MinimumDihedralAngle >= 0.0 && options.MinimumDihedralAngle <= 25.0))
  {
    throw InputError("minimum dihedral angle " + Number(options.MinimumDihedralAngle) +
                     ": must lie in [0, 25] degrees (TetGen's refinement does not end for much larger targets)");
  }
  if (!(options.MaximumVolume >= 0.0) || !std::isfinite(options.MaximumVolume))
  {
    throw InputError("maximum tetrahedron volume " + Number(options.MaximumVolume) + ": must be >= 0 (0: no limit)");
  }
  // Each surface alone first, so that a message names the surface at fault; then together, for intersections
  // between surfaces.
  for (const TriangleSurface & surface : surfaces)
  {
    CheckInputSurface(surface, source);
  }
  const TriangleSurface merged = MergeSurfaces(surfaces);
  if (options.MaximumVolume > 0.0)
  {
    // TetGen would run for hours and then exhaust memory: estimate the tetrahedra the volume bound asks for first
    // (the enclosed volume by the divergence theorem, over the largest surface).
    double largest = 0.0;
    for (const TriangleSurface & surface : surfaces)
    {
      double volume = 0.0;
      for (Eigen::Index f = 0; f < surface.Triangles.rows(); ++f)
      {
        const Eigen::Vector3d a = surface.Vertices.row(surface.Triangles(f, 0)).transpose();
        const Eigen::Vector3d b = surface.Vertices.row(surface.Triangles(f, 1)).transpose();
        const Eigen::Vector3d c = surface.Vertices.row(surface.Triangles(f, 2)).transpose();
        volume += a.dot(b.cross(c)) / 6.0;
      }
      largest = std::max(largest, std::abs(volume));
    }
    constexpr double MaximumTetrahedra = 2e7;
    const double estimate = largest / options.MaximumVolume;
    if (estimate > MaximumTetrahedra)
    {
      throw InputError(source + ": maximum tetrahedron volume " + Number(options.MaximumVolume) + " asks for about " +
                       Number(estimate) + " tetrahedra in the enclosed volume " + Number(largest) +
                       " (at most 2e7 are made, about 4 GB): choose a volume of at least " +
                       Number(largest / MaximumTetrahedra));
    }
  }
  if (surfaces.size() > 1)
  {
    const SurfaceCheckReport check = CheckSurface(merged, true);
    if (check.SelfIntersectingPairs > 0)
    {
      throw InputError(source + ": the surfaces intersect each other (" + std::to_string(check.SelfIntersectingPairs) +
                       " pairs of triangles); nested surfaces must not touch");
    }
  }
  Eigen::VectorXi components;
  const int componentCount = TriangleComponents(merged, components);
  std::vector<TriangleSurface> componentSurfaces;
  for (int c = 0; c < componentCount; ++c)
  {
    componentSurfaces.push_back(ExtractComponent(merged, components, c));
  }

  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(merged.Vertices.rows());
  in.pointlist = new REAL[static_cast<std::size_t>(in.numberofpoints) * 3];
  std::copy(merged.Vertices.data(), merged.Vertices.data() + merged.Vertices.size(), in.pointlist);
  in.numberoffacets = static_cast<int>(merged.Triangles.rows());
  in.facetlist = new tetgenio::facet[static_cast<std::size_t>(in.numberoffacets)];
  in.facetmarkerlist = new int[static_cast<std::size_t>(in.numberoffacets)];
  for (int f = 0; f < in.numberoffacets; ++f)
  {
    tetgenio::facet & facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int c = 0; c < 3; ++c)
    {
      facet.polygonlist[0].vertexlist[c] = merged.Triangles(f, c);
    }
    in.facetmarkerlist[f] = components(f) + 1;
  }

  // p: mesh the piecewise linear complex; q, a: quality and size; A: number the enclosed regions; z: indices
  // from 0; Q: quiet.
  std::string switches = "pzAQ";
  if (options.RadiusEdgeRatio > 0.0)
  {
    switches += "q" + Number(options.RadiusEdgeRatio);
    if (options.MinimumDihedralAngle > 0.0)
    {
      switches += "/" + Number(options.MinimumDihedralAngle);
    }
  }
  if (options.MaximumVolume > 0.0)
  {
    switches += "a" + Number(options.MaximumVolume);
  }
  tetgenio out;
  std::vector<char> switchBuffer(switches.begin(), switches.end());
  switchBuffer.push_back('\0');
  try
  {
    tetrahedralize(switchBuffer.data(), &in, &out);
  }
  catch (int code)
  {
    throw InputError(source + ": " + TetGenFailure(code) + " (switches -" + switches + ")");
  }
  if (out.numberoftetrahedra == 0 || out.numberofcorners != 4)
  {
    throw InputError(source + ": TetGen produced no tetrahedra (switches -" + switches + ")");
  }

  // Classify each enclosed region by a point inside it (a centroid of one of its tetrahedra).
  const int attributes = out.numberoftetrahedronattributes;
  auto regionAttribute = [&](int t) { return attributes > 0 ? out.tetrahedronattributelist[t * attributes] : 1.0; };
  struct RegionClass
  {
    int Depth{ 0 };
    int Winding{ 0 };
    bool Material{ false };
    int Index{ 0 };
  };
  std::map<double, RegionClass> regions;
  for (int t = 0; t < out.numberoftetrahedra; ++t)
  {
    const double attribute = regionAttribute(t);
    if (regions.count(attribute) != 0)
    {
      continue;
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int c = 0; c < 4; ++c)
    {
      const int v = out.tetrahedronlist[t * 4 + c];
      centroid += Eigen::Vector3d(out.pointlist[v * 3], out.pointlist[v * 3 + 1], out.pointlist[v * 3 + 2]) / 4.0;
    }
    RegionClass region;
    for (const TriangleSurface & component : componentSurfaces)
    {
      const long winding = std::lround(WindingNumber(component, centroid));
      region.Winding += static_cast<int>(winding);
      region.Depth += static_cast<int>(std::abs(winding));
    }
    switch (options.Domain)
    {
      case DomainRule::Winding:
        region.Material = region.Winding > 0;
        break;
      case DomainRule::EvenOdd:
        region.Material = region.Depth % 2 == 1;
        break;
      case DomainRule::Filled:
        region.Material = region.Depth > 0;
        break;
    }
    regions[attribute] = region;
  }
  // Material regions numbered 1.. by nesting depth (outermost first), ties in TetGen's order.
  std::vector<std::pair<int, double>> order;
  for (const auto & [attribute, region] : regions)
  {
    if (region.Material)
    {
      order.emplace_back(region.Depth, attribute);
    }
  }
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    regions[order[k].second].Index = static_cast<int>(k) + 1;
  }
  if (order.empty())
  {
    throw InputError(source +
                     ": no region is material under the domain rule (the surfaces face inward? try the even-odd rule)");
  }

  std::vector<int> newIndex(static_cast<std::size_t>(out.numberofpoints), -1);
  std::vector<int> keptPoints;
  std::vector<int> keptTetrahedra;
  for (int t = 0; t < out.numberoftetrahedra; ++t)
  {
    if (!regions[regionAttribute(t)].Material)
    {
      continue;
    }
    keptTetrahedra.push_back(t);
    for (int c = 0; c < 4; ++c)
    {
      int & index = newIndex[static_cast<std::size_t>(out.tetrahedronlist[t * 4 + c])];
      if (index < 0)
      {
        index = static_cast<int>(keptPoints.size());
        keptPoints.push_back(out.tetrahedronlist[t * 4 + c]);
      }
    }
  }
  TetrahedralMesh mesh;
  mesh.Vertices.resize(static_cast<Eigen::Index>(keptPoints.size()), 3);
  for (std::size_t k = 0; k < keptPoints.size(); ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      mesh.Vertices(static_cast<Eigen::Index>(k), d) = out.pointlist[keptPoints[k] * 3 + d];
    }
  }
  mesh.Tetrahedra.resize(static_cast<Eigen::Index>(keptTetrahedra.size()), 4);
  mesh.Regions.resize(static_cast<Eigen::Index>(keptTetrahedra.size()));
  for (std::size_t k = 0; k < keptTetrahedra.size(); ++k)
  {
    const int t = keptTetrahedra[k];
    for (int c = 0; c < 4; ++c)
    {
      mesh.Tetrahedra(static_cast<Eigen::Index>(k), c) =
        newIndex[static_cast<std::size_t>(out.tetrahedronlist[t * 4 + c])];
    }
    mesh.Regions(static_cast<Eigen::Index>(k)) = regions[regionAttribute(t)].Index;
  }
  ValidateTetrahedralMesh(mesh, source + " (TetGen output)");
  if (report)
  {
    report->Switches = switches;
    report->InputComponents = componentCount;
    report->EnclosedRegions = static_cast<int>(regions.size());
    report->MaterialRegions = static_cast<int>(order.size());
    report->Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return mesh;
}

} // namespace foldfree
