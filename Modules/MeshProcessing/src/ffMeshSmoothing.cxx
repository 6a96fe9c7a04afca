#include "ffMeshSmoothing.h"

#include "ffInputError.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace foldfree
{

namespace
{

void
ValidateMesh(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, const std::string & context)
{
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": the mesh has no triangles");
  }
  const Eigen::Index n = vertices.rows();
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int index = triangles(t, c);
      if (index < 0 || index >= n)
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has corner index " + std::to_string(index) +
                         " outside [0, " + std::to_string(n) + ")");
      }
    }
    if (triangles(t, 0) == triangles(t, 1) || triangles(t, 1) == triangles(t, 2) || triangles(t, 0) == triangles(t, 2))
    {
      throw InputError(context + ": triangle " + std::to_string(t) + " repeats a corner");
    }
  }
  if (!vertices.allFinite())
  {
    throw InputError(context + ": a vertex coordinate is NaN or infinite");
  }
}

void
ValidateIndices(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, const std::string & context)
{
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(t, c) < 0 || triangles(t, c) >= vertices.rows())
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has corner index " +
                         std::to_string(triangles(t, c)) + " outside [0, " + std::to_string(vertices.rows()) + ")");
      }
    }
  }
}

Eigen::Vector3d
Point(const PointMatrix<3> & vertices, int index)
{
  return vertices.row(index).transpose();
}

/** The smallest interior angle of the triangle p[0] p[1] p[2], degrees. */
double
SmallestAngle(const Eigen::Vector3d (&p)[3])
{
  double smallest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 3; ++c)
  {
    const Eigen::Vector3d u = p[(c + 1) % 3] - p[c];
    const Eigen::Vector3d w = p[(c + 2) % 3] - p[c];
    // atan2 stays accurate for angles near 0 and 180 degrees, where acos of the cosine does not.
    smallest = std::min(smallest, std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / 3.14159265358979323846);
  }
  return smallest;
}

/** Edges keyed by (smaller, larger) index with the number of triangles using them. */
std::map<std::pair<int, int>, int>
EdgeUse(const TriangleMatrix & triangles)
{
  std::map<std::pair<int, int>, int> use;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(t, c);
      const int b = triangles(t, (c + 1) % 3);
      ++use[{ std::min(a, b), std::max(a, b) }];
    }
  }
  return use;
}

std::vector<bool>
BoundaryVertices(const TriangleMatrix & triangles, Eigen::Index vertexCount)
{
  std::vector<bool> boundary(static_cast<size_t>(vertexCount), false);
  for (const auto & [edge, count] : EdgeUse(triangles))
  {
    if (count == 1)
    {
      boundary[static_cast<size_t>(edge.first)] = boundary[static_cast<size_t>(edge.second)] = true;
    }
  }
  return boundary;
}

double
MeanEdgeLength(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  double sum = 0.0;
  const auto use = EdgeUse(triangles);
  for (const auto & entry : use)
  {
    sum += (vertices.row(entry.first.first) - vertices.row(entry.first.second)).norm();
  }
  return sum / static_cast<double>(use.size());
}

/** For each vertex, the triangles around it. */
std::vector<std::vector<int>>
IncidentTriangles(const TriangleMatrix & triangles, Eigen::Index vertexCount)
{
  std::vector<std::vector<int>> incident(static_cast<size_t>(vertexCount));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      incident[static_cast<size_t>(triangles(t, c))].push_back(static_cast<int>(t));
    }
  }
  return incident;
}

/** The 1-ring neighbours of each vertex, each once. */
std::vector<std::vector<int>>
Neighbours(const TriangleMatrix & triangles, Eigen::Index vertexCount)
{
  std::vector<std::vector<int>> ring(static_cast<size_t>(vertexCount));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      ring[static_cast<size_t>(triangles(t, c))].push_back(triangles(t, (c + 1) % 3));
      ring[static_cast<size_t>(triangles(t, c))].push_back(triangles(t, (c + 2) % 3));
    }
  }
  for (auto & neighbours : ring)
  {
    std::sort(neighbours.begin(), neighbours.end());
    neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
  }
  return ring;
}

/** cot of the angle between u and v. */
double
Cotangent(const Eigen::Vector3d & u, const Eigen::Vector3d & v)
{
  const double sine = u.cross(v).norm();
  return u.dot(v) / std::max(sine, std::numeric_limits<double>::min());
}

} // namespace

/** A Gauss-Seidel move of TangentPlaneSmoothing that would flip a triangle is halved at most this often. */
constexpr int MaximumMoveHalvings = 5;
/** ... and it must keep every incident triangle's normal within 60 degrees of its input normal: a triangle squeezed
 * towards an edge swings its normal long before it flips. */
constexpr double MinimumNormalCosine = 0.5;

SmoothingResult
TangentPlaneSmoothing(const PointMatrix<3> & vertices,
                      const TriangleMatrix & triangles,
                      const TangentPlaneSmoothingOptions & options)
{
  const std::string context = "TangentPlaneSmoothing";
  // Sec. 6.4.2: lambda < 0.25 for stability; the negated comparisons also refuse NaN.
  if (!(options.StepLength > 0.0 && options.StepLength < 0.25))
  {
    throw InputError(context + ": StepLength (lambda) " + std::to_string(options.StepLength) +
                     " must lie in (0, 0.25)");
  }
  if (!(options.Tolerance > 0.0))
  {
    throw InputError(context + ": Tolerance must be positive");
  }
  if (options.MaximumIterations < 0)
  {
    throw InputError(context + ": MaximumIterations must not be negative");
  }
  ValidateMesh(vertices, triangles, context);

  const Eigen::Index n = vertices.rows();
  const std::vector<bool> boundary = BoundaryVertices(triangles, n);
  const std::vector<std::vector<int>> incident = IncidentTriangles(triangles, n);
  const std::vector<std::vector<int>> ring = Neighbours(triangles, n);
  const double scale = MeanEdgeLength(vertices, triangles);

  std::vector<Eigen::Vector3d> inputNormals(static_cast<size_t>(triangles.rows()));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = Point(vertices, triangles(t, 0));
    inputNormals[static_cast<size_t>(t)] =
      (Point(vertices, triangles(t, 1)) - a).cross(Point(vertices, triangles(t, 2)) - a).normalized();
  }

  SmoothingResult result;
  result.Vertices = vertices;
  PointMatrix<3> & v = result.Vertices;
  std::vector<double> weights;
  for (int sweep = 0; sweep < options.MaximumIterations; ++sweep)
  {
    double largestMove = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const auto & neighbours = ring[static_cast<size_t>(i)];
      if (neighbours.empty() || (options.FixBoundary && boundary[static_cast<size_t>(i)]))
      {
        continue;
      }
      const Eigen::Vector3d vi = Point(v, static_cast<int>(i));

      // The orientation reference (and fallback normal): sum of the incident triangles' cross products.
      Eigen::Vector3d areaNormal = Eigen::Vector3d::Zero();
      for (const int t : incident[static_cast<size_t>(i)])
      {
        const Eigen::Vector3d a = Point(v, triangles(t, 0));
        areaNormal += (Point(v, triangles(t, 1)) - a).cross(Point(v, triangles(t, 2)) - a);
      }

      // Sec. 6.4.2: N_i is the eigenvector of the smallest eigenvalue of the 1-ring covariance. Centring on the
      // neighbours' mean (not on v_i) makes the plane a least-squares fit, unbiased by how far v_i sits off it.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const int j : neighbours)
      {
        mean += Point(v, j);
      }
      mean /= static_cast<double>(neighbours.size());
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (const int j : neighbours)
      {
        const Eigen::Vector3d d = Point(v, j) - mean;
        covariance += d * d.transpose();
      }
      Eigen::Vector3d normal;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
      const Eigen::Vector3d values = eigen.eigenvalues();
      // With collinear neighbours two eigenvalues vanish and the smallest one's eigenvector is arbitrary in the
      // plane normal to the line; the area-weighted normal is then the only sensible tangent-plane normal.
      const bool planar = neighbours.size() >= 3 && values(1) > 1e-12 * values(2);
      if (planar)
      {
        normal = eigen.eigenvectors().col(0);
        if (normal.dot(areaNormal) < 0.0)
        {
          normal = -normal;
        }
      }
      else
      {
        const double length = areaNormal.norm();
        if (!(length > 0.0))
        {
          continue;
        }
        normal = areaNormal / length;
      }

      // Eq. 6.8: each projection is weighted by the tangent-plane areas of the 1-ring triangles on its edge.
      const auto project = [&](int j) -> Eigen::Vector3d
      {
        const Eigen::Vector3d d = Point(v, j) - vi;
        return d - d.dot(normal) * normal;
      };
      double areaSum = 0.0;
      weights.assign(neighbours.size(), 0.0);
      for (const int t : incident[static_cast<size_t>(i)])
      {
        int others[2];
        int count = 0;
        for (int c = 0; c < 3; ++c)
        {
          if (triangles(t, c) != i)
          {
            others[count++] = triangles(t, c);
          }
        }
        const double area = 0.5 * project(others[0]).cross(project(others[1])).norm();
        areaSum += area;
        for (const int j : others)
        {
          const auto position = std::lower_bound(neighbours.begin(), neighbours.end(), j) - neighbours.begin();
          weights[static_cast<size_t>(position)] += area;
        }
      }
      if (!(areaSum > 0.0))
      {
        continue;
      }
      // Eq. 6.9 with the projected neighbours p_j: the move sum_j w_j (p_j - v_i) is normal to N_i.
      Eigen::Vector3d move = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < neighbours.size(); ++k)
      {
        move += (weights[k] / (2.0 * areaSum)) * project(neighbours[k]);
      }
      move *= options.StepLength;
      if (options.QualityGuard)
      {
        // Halve the move while it would turn an incident triangle away from its normal in the input, or lower the
        // smallest angle of the incident triangles (the "smart" smoothing guard: the worst angle never gets worse).
        const auto smallestAngle = [&](const Eigen::Vector3d & candidate, bool & oriented)
        {
          oriented = true;
          double smallest = 180.0;
          for (const int t : incident[static_cast<size_t>(i)])
          {
            Eigen::Vector3d corner[3];
            for (int c = 0; c < 3; ++c)
            {
              corner[c] = triangles(t, c) == i ? candidate : Point(v, triangles(t, c));
            }
            const Eigen::Vector3d moved = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
            oriented = oriented && moved.dot(inputNormals[static_cast<size_t>(t)]) > MinimumNormalCosine * moved.norm();
            smallest = std::min(smallest, SmallestAngle(corner));
          }
          return smallest;
        };
        bool oriented = true;
        const double current = smallestAngle(vi, oriented);
        int halvings = 0;
        for (;;)
        {
          const double candidate = smallestAngle(vi + move, oriented);
          if (oriented && candidate >= current)
          {
            break;
          }
          if (++halvings > MaximumMoveHalvings)
          {
            move.setZero();
            break;
          }
          move *= 0.5;
        }
        if (move.isZero())
        {
          continue;
        }
      }
      v.row(i) += move.transpose();
      largestMove = std::max(largestMove, move.norm());
    }
    result.Iterations = sweep + 1;
    result.LastRelativeMove = largestMove / scale;
    if (result.LastRelativeMove < options.Tolerance)
    {
      break;
    }
  }
  return result;
}

SmoothingResult
CurvatureFlowSmoothing(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const CurvatureFlowOptions & options)
{
  const std::string context = "CurvatureFlowSmoothing";
  if (!(options.StepLength > 0.0) || !std::isfinite(options.StepLength))
  {
    throw InputError(context + ": StepLength (lambda) must be positive and finite");
  }
  if (!(options.RelativeTimeStep > 0.0) || !std::isfinite(options.RelativeTimeStep))
  {
    throw InputError(context + ": RelativeTimeStep must be positive and finite");
  }
  if (options.Steps < 0)
  {
    throw InputError(context + ": Steps must not be negative");
  }
  ValidateMesh(vertices, triangles, context);

  const Eigen::Index n = vertices.rows();
  const std::vector<bool> boundary = BoundaryVertices(triangles, n);
  const double scale = MeanEdgeLength(vertices, triangles);
  const double dt = options.RelativeTimeStep * scale * scale;

  // Unknowns are the moving vertices; fixed (boundary or unreferenced) ones enter the right-hand side.
  std::vector<bool> referenced(static_cast<size_t>(n), false);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      referenced[static_cast<size_t>(triangles(t, c))] = true;
    }
  }
  std::vector<int> unknown(static_cast<size_t>(n), -1);
  int unknownCount = 0;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (referenced[static_cast<size_t>(i)] && !(options.FixBoundary && boundary[static_cast<size_t>(i)]))
    {
      unknown[static_cast<size_t>(i)] = unknownCount++;
    }
  }

  SmoothingResult result;
  result.Vertices = vertices;
  if (unknownCount == 0)
  {
    return result;
  }
  PointMatrix<3> & v = result.Vertices;
  for (int step = 0; step < options.Steps; ++step)
  {
    // Desbrun et al. 1999 re-linearize: C and M come from v^n, which keeps each step a linear SPD solve.
    Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknownCount, 3);
    std::vector<std::pair<std::pair<int, int>, double>> edgeWeights;
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      const int corner[3] = { triangles(t, 0), triangles(t, 1), triangles(t, 2) };
      const Eigen::Vector3d p[3] = { Point(v, corner[0]), Point(v, corner[1]), Point(v, corner[2]) };
      const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
      double cot[3];
      bool obtuse = false;
      for (int c = 0; c < 3; ++c)
      {
        const Eigen::Vector3d u = p[(c + 1) % 3] - p[c];
        const Eigen::Vector3d w = p[(c + 2) % 3] - p[c];
        cot[c] = Cotangent(u, w);
        obtuse = obtuse || u.dot(w) < 0.0;
      }
      for (int c = 0; c < 3; ++c)
      {
        const int a = (c + 1) % 3;
        const int b = (c + 2) % 3;
        // The edge opposite corner c gets cot(angle at c) / 2 from this triangle.
        edgeWeights.push_back({ { corner[a], corner[b] }, 0.5 * cot[c] });
        // Meyer et al. 2003, mixed area: the Voronoi part 1/8 (|pa|^2 cot b + |pb|^2 cot a) unless obtuse.
        if (!obtuse)
        {
          mass(corner[c]) += 0.125 * ((p[a] - p[c]).squaredNorm() * cot[b] + (p[b] - p[c]).squaredNorm() * cot[a]);
        }
        else
        {
          mass(corner[c]) += (p[a] - p[c]).dot(p[b] - p[c]) < 0.0 ? 0.5 * area : 0.25 * area;
        }
      }
    }
    const double lambdaDt = options.StepLength * dt;
    for (const auto & [edge, weight] : edgeWeights)
    {
      // (M - lambda dt C): off-diagonal -lambda dt C_ij, diagonal M_i + lambda dt sum_j C_ij.
      const int i = edge.first;
      const int j = edge.second;
      const int ui = unknown[static_cast<size_t>(i)];
      const int uj = unknown[static_cast<size_t>(j)];
      const double value = lambdaDt * weight;
      if (ui >= 0)
      {
        entries.emplace_back(ui, ui, value);
      }
      if (uj >= 0)
      {
        entries.emplace_back(uj, uj, value);
      }
      if (ui >= 0 && uj >= 0)
      {
        entries.emplace_back(ui, uj, -value);
        entries.emplace_back(uj, ui, -value);
      }
      else if (ui >= 0)
      {
        rhs.row(ui) += value * v.row(j);
      }
      else if (uj >= 0)
      {
        rhs.row(uj) += value * v.row(i);
      }
    }
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const int ui = unknown[static_cast<size_t>(i)];
      if (ui >= 0)
      {
        entries.emplace_back(ui, ui, mass(i));
        rhs.row(ui) += mass(i) * v.row(i);
      }
    }
    Eigen::SparseMatrix<double> system(unknownCount, unknownCount);
    system.setFromTriplets(entries.begin(), entries.end());
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver(system);
    if (solver.info() != Eigen::Success)
    {
      throw InputError(context + ": the implicit system is not positive definite (degenerate triangles?)");
    }
    const Eigen::MatrixXd solution = solver.solve(rhs);
    if (solver.info() != Eigen::Success || !solution.allFinite())
    {
      throw InputError(context + ": the implicit solve failed");
    }
    double largestMove = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const int ui = unknown[static_cast<size_t>(i)];
      if (ui >= 0)
      {
        largestMove = std::max(largestMove, (solution.row(ui) - v.row(i)).norm());
        v.row(i) = solution.row(ui);
      }
    }
    result.Iterations = step + 1;
    result.LastRelativeMove = largestMove / scale;
  }
  return result;
}

Eigen::VectorXd
SmallestAngles(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  ValidateIndices(vertices, triangles, "SmallestAngles");
  Eigen::VectorXd angles(triangles.rows());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d p[3] = { Point(vertices, triangles(t, 0)),
                                   Point(vertices, triangles(t, 1)),
                                   Point(vertices, triangles(t, 2)) };
    angles(t) = SmallestAngle(p);
  }
  return angles;
}

TriangleQuality
ComputeTriangleQuality(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  const std::string context = "ComputeTriangleQuality";
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": the mesh has no triangles");
  }
  ValidateIndices(vertices, triangles, context);
  TriangleQuality quality;
  quality.MinimumAngle = std::numeric_limits<double>::infinity();
  Eigen::Index below = 0;
  double aspectSum = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d p[3] = { Point(vertices, triangles(t, 0)),
                                   Point(vertices, triangles(t, 1)),
                                   Point(vertices, triangles(t, 2)) };
    const double smallest = SmallestAngle(p);
    quality.MinimumAngle = std::min(quality.MinimumAngle, smallest);
    below += smallest < 15.0 ? 1 : 0;
    const double a = (p[1] - p[2]).norm();
    const double b = (p[2] - p[0]).norm();
    const double c = (p[0] - p[1]).norm();
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    // R / (2 r) with R = abc / (4 A) and r = 2 A / (a + b + c).
    const double aspect =
      area > 0.0 ? a * b * c * (a + b + c) / (16.0 * area * area) : std::numeric_limits<double>::infinity();
    aspectSum += aspect;
    quality.MaximumAspectRatio = std::max(quality.MaximumAspectRatio, aspect);
  }
  quality.ShareBelow15Degrees = static_cast<double>(below) / static_cast<double>(triangles.rows());
  quality.MeanAspectRatio = aspectSum / static_cast<double>(triangles.rows());
  return quality;
}

double
SignedVolume(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  ValidateIndices(vertices, triangles, "SignedVolume");
  double volume = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    // Divergence theorem: each triangle spans a signed tetrahedron with the origin.
    volume +=
      Point(vertices, triangles(t, 0)).dot(Point(vertices, triangles(t, 1)).cross(Point(vertices, triangles(t, 2))));
  }
  return volume / 6.0;
}

PointMatrix<3>
AreaWeightedVertexNormals(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  ValidateIndices(vertices, triangles, "AreaWeightedVertexNormals");
  PointMatrix<3> normals = PointMatrix<3>::Zero(vertices.rows(), 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = Point(vertices, triangles(t, 0));
    const Eigen::Vector3d cross = (Point(vertices, triangles(t, 1)) - a).cross(Point(vertices, triangles(t, 2)) - a);
    for (int c = 0; c < 3; ++c)
    {
      normals.row(triangles(t, c)) += cross.transpose();
    }
  }
  for (Eigen::Index i = 0; i < normals.rows(); ++i)
  {
    const double length = normals.row(i).norm();
    if (length > 0.0)
    {
      normals.row(i) /= length;
    }
  }
  return normals;
}

double
MeanNormalMovement(const PointMatrix<3> & original, const PointMatrix<3> & moved, const TriangleMatrix & triangles)
{
  if (original.rows() != moved.rows())
  {
    throw InputError("MeanNormalMovement: " + std::to_string(original.rows()) + " original but " +
                     std::to_string(moved.rows()) + " moved vertices");
  }
  if (original.rows() == 0)
  {
    return 0.0;
  }
  const PointMatrix<3> normals = AreaWeightedVertexNormals(original, triangles);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < original.rows(); ++i)
  {
    sum += std::abs((moved.row(i) - original.row(i)).dot(normals.row(i)));
  }
  return sum / static_cast<double>(original.rows());
}

} // namespace foldfree
