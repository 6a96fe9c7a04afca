#include "ffConstrainedReparameterization.h"

#include "ffCompositeMap.h"
#include "ffConstraintValidation.h"
#include "ffInputError.h"
#include "ffLongestEdgeBisection.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SVD>

#include <algorithm>
#include <map>
#include <set>

namespace foldfree
{

TriangleInversionStepLimiter::TriangleInversionStepLimiter(const TriangleMatrix & triangles,
                                                           double subdivisionThreshold)
  : m_Triangles(triangles), m_SubdivisionThreshold(subdivisionThreshold)
{
}

std::vector<Eigen::Index>
TriangleInversionStepLimiter::Flipped(double delta,
                                      const PointMatrixRef & positions,
                                      const PointMatrixRef & displacements) const
{
  std::vector<Eigen::Index> flipped;
  for (Eigen::Index t = 0; t < m_Triangles.rows(); ++t)
  {
    const Eigen::RowVector2d a = positions.row(m_Triangles(t, 0)) + delta * displacements.row(m_Triangles(t, 0));
    const Eigen::RowVector2d b = positions.row(m_Triangles(t, 1)) + delta * displacements.row(m_Triangles(t, 1));
    const Eigen::RowVector2d c = positions.row(m_Triangles(t, 2)) + delta * displacements.row(m_Triangles(t, 2));
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (!(area > 0.0))
    {
      flipped.push_back(t);
    }
  }
  return flipped;
}

double
TriangleInversionStepLimiter::operator()(double proposed,
                                         const PointMatrixRef & positions,
                                         const PointMatrixRef & displacements)
{
  ++Steps;
  double delta = proposed;
  std::vector<Eigen::Index> first;
  for (int halvings = 0; halvings < 60; ++halvings)
  {
    std::vector<Eigen::Index> flipped = Flipped(delta, positions, displacements);
    if (flipped.empty())
    {
      break;
    }
    if (first.empty())
    {
      first = std::move(flipped);
    }
    delta *= 0.5;
    ++Halvings;
  }
  LimitingTriangles.clear();
  if (delta < m_SubdivisionThreshold)
  {
    // Sec. 3.3 (1) predicts the motion with 2-3 delta_threshold; the triangles that flip under the proposed step are
    // refined instead, which needs a third of the rounds (Documentation/Parameterization.md).
    LimitingTriangles = std::move(first);
  }
  return delta;
}

namespace
{
// The working mesh of the iteration: input vertices, virtual hole centres, then Steiner vertices.
struct WorkingMesh
{
  PointMatrix<3> Vertices;
  PointMatrix<2> UV;
  TriangleMatrix Triangles;
  std::vector<char> Virtual;
  /** Where each vertex is in the initial embedding: the domain the smooth map starts from and the triangles are
   * bisected in. */
  PointMatrix<2> Rest;
};

// The smooth map built so far: the solves' composite maps in order.
Eigen::RowVector2d
MapFromRest(const std::vector<CompositeMap<2>> & solves, const Eigen::RowVector2d & rest)
{
  VectorType<2> x = rest.transpose();
  for (const CompositeMap<2> & map : solves)
  {
    x = map.TransformPoint(x);
  }
  return x.transpose();
}

// Sec. 3.3 as "local upsampling of the continuous RBF": each triangle that held the step is bisected (longest edge in
// the initial embedding, Rivara) and every Steiner vertex is placed where the smooth map built so far takes its
// initial position, not at the midpoint of the current edge. The refined piecewise-linear map is then a better
// interpolant of the smooth map, which has det J > 0; a child that is still not positive is refined again, until
// none is or `budget` vertices were added. Returns the number added, or -1 (and leaves `mesh` as it was) when the
// budget ran out.
Eigen::Index
SubdivideTowardsTheSmoothMap(WorkingMesh & mesh,
                             const std::vector<Eigen::Index> & limiting,
                             const std::vector<CompositeMap<2>> & solves,
                             Eigen::Index budget)
{
  WorkingMesh refined = mesh;
  const Eigen::Index before = refined.Vertices.rows();
  const auto newVertex = [&refined, &solves](int a, int b)
  {
    const Eigen::Index v = refined.Vertices.rows();
    refined.Vertices.conservativeResize(v + 1, 3);
    refined.UV.conservativeResize(v + 1, 2);
    refined.Rest.conservativeResize(v + 1, 2);
    // The Steiner vertex is the edge's midpoint on the 3-D mesh (the surface does not change) and in the initial
    // embedding.
    refined.Vertices.row(v) = 0.5 * (refined.Vertices.row(a) + refined.Vertices.row(b));
    refined.Rest.row(v) = 0.5 * (refined.Rest.row(a) + refined.Rest.row(b));
    refined.UV.row(v) = MapFromRest(solves, refined.Rest.row(v));
    refined.Virtual.push_back(refined.Virtual[std::size_t(a)] || refined.Virtual[std::size_t(b)]);
    return int(v);
  };
  LongestEdgeBisection bisection(refined.Triangles, refined.Rest, newVertex);
  std::vector<Eigen::Index> pending = limiting;
  while (!pending.empty())
  {
    std::vector<LongestEdgeBisection::Triangle> originals;
    for (const Eigen::Index t : pending)
    {
      originals.push_back(bisection.GetTriangles()[std::size_t(t)]);
    }
    for (std::size_t k = 0; k < pending.size(); ++k)
    {
      // An earlier refinement's propagation path may have split it already.
      if (bisection.GetTriangles()[std::size_t(pending[k])] == originals[k])
      {
        bisection.Refine(pending[k]);
      }
      if (refined.Vertices.rows() - before > budget)
      {
        return -1;
      }
    }
    pending.clear();
    const auto & triangles = bisection.GetTriangles();
    for (std::size_t t = 0; t < triangles.size(); ++t)
    {
      const Eigen::RowVector2d a = refined.UV.row(triangles[t][0]);
      const Eigen::RowVector2d b = refined.UV.row(triangles[t][1]);
      const Eigen::RowVector2d c = refined.UV.row(triangles[t][2]);
      if (!((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()) > 0.0))
      {
        pending.push_back(Eigen::Index(t));
      }
    }
  }
  refined.Triangles = bisection.GetTriangleMatrix();
  mesh = std::move(refined);
  return mesh.Vertices.rows() - before;
}
bool
SpansThePlane(const PointMatrix<2> & points)
{
  if (points.rows() < 3)
  {
    return false;
  }
  const Eigen::MatrixXd centred = points.rowwise() - points.colwise().mean();
  const Eigen::Vector2d singular = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  // Nearly on one line is as bad as on it: the affine part of the fit then takes huge values across the line.
  return singular(1) > 0.05 * singular(0);
}

// The RBF's affine part needs three constraints not on one line (Eq. 4.5). With fewer, or all (nearly) on one line
// (the smaller singular value of their spread under 5 % of the larger), three outer-boundary vertices a third of the
// loop apart are held where the embedding put them, so that one or two constraints still mean "put this vertex
// there" rather than an undetermined map; the rest of the boundary stays free. Returns the constraint list with the
// anchors appended (none when the constraints span the plane).
std::vector<int>
WithBoundaryAnchors(const DiskEmbedding & embedding,
                    const std::vector<int> & constraints,
                    const PointMatrix<2> & targets,
                    PointMatrix<2> & allTargets)
{
  PointMatrix<2> source(Eigen::Index(constraints.size()), 2);
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    source.row(Eigen::Index(k)) = embedding.UV.row(constraints[k]);
  }
  std::vector<int> all = constraints;
  allTargets = targets;
  if (SpansThePlane(source) && SpansThePlane(targets))
  {
    return all;
  }
  const std::vector<int> & loop = embedding.Loops.front();
  for (int third = 0; third < 3; ++third)
  {
    for (std::size_t step = 0; step < loop.size(); ++step)
    {
      const int v = loop[(std::size_t(third) * loop.size() / 3 + step) % loop.size()];
      if (std::find(all.begin(), all.end(), v) == all.end())
      {
        all.push_back(v);
        allTargets.conservativeResize(allTargets.rows() + 1, 2);
        allTargets.row(allTargets.rows() - 1) = embedding.UV.row(v);
        break;
      }
    }
  }
  return all;
}

Eigen::Index
CountFlippedInputTriangles(const PointMatrix<2> & uv, const TriangleMatrix & triangles, Eigen::Index inputTriangles)
{
  const Eigen::VectorXd areas = DoubleSignedAreas(uv, triangles.topRows(inputTriangles));
  return Eigen::Index((areas.array() <= 0.0).count());
}

double
ConstraintResidual(const PointMatrix<2> & uv, const std::vector<int> & constraints, const PointMatrix<2> & targets)
{
  double residual = 0.0;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    residual = std::max(residual, (uv.row(constraints[k]) - targets.row(Eigen::Index(k))).norm());
  }
  return residual;
}
} // namespace

void
ValidateTextureConstraints(const DiskEmbedding & embedding,
                           const std::vector<int> & constraints,
                           const PointMatrix<2> & targets,
                           const std::string & context)
{
  if (constraints.empty())
  {
    throw InputError(context + ": no constraints");
  }
  if (Eigen::Index(constraints.size()) != targets.rows())
  {
    throw InputError(context + ": " + std::to_string(constraints.size()) + " constraint vertices but " +
                     std::to_string(targets.rows()) + " targets");
  }
  std::set<int> seen;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    const int v = constraints[k];
    const std::string row = "constraint " + std::to_string(k + 1);
    if (v < 0 || v >= embedding.InputVertices)
    {
      throw InputError(context + ": " + row + ": vertex " + std::to_string(v) + " is out of range (the mesh has " +
                       std::to_string(embedding.InputVertices) + " vertices, numbered from 0)");
    }
    if (!seen.insert(v).second)
    {
      throw InputError(context + ": " + row + ": vertex " + std::to_string(v) + " is constrained twice");
    }
    if (!targets.row(Eigen::Index(k)).allFinite())
    {
      throw InputError(context + ": " + row + ": the target is not a finite (u, v)");
    }
  }
}

ReparameterizationResult
ReparameterizeWithConstraints(const DiskEmbedding & embedding,
                              const std::vector<int> & constraints,
                              const PointMatrix<2> & targets,
                              const ReparameterizationOptions & options)
{
  ValidateTextureConstraints(embedding, constraints, targets, "texture constraints");
  PointMatrix<2> solveTargets;
  const std::vector<int> solveConstraints = WithBoundaryAnchors(embedding, constraints, targets, solveTargets);
  WorkingMesh mesh{ embedding.Vertices, embedding.UV, embedding.Triangles, {}, embedding.UV };
  std::vector<CompositeMap<2>> solves;
  mesh.Virtual.assign(std::size_t(embedding.Vertices.rows()), 0);
  for (Eigen::Index v = embedding.InputVertices; v < embedding.Vertices.rows(); ++v)
  {
    mesh.Virtual[std::size_t(v)] = 1;
  }
  ReparameterizationResult result;
  unsigned int iterations = 0;
  for (;;)
  {
    PointMatrix<2> source(Eigen::Index(solveConstraints.size()), 2);
    for (std::size_t k = 0; k < solveConstraints.size(); ++k)
    {
      source.row(Eigen::Index(k)) = mesh.UV.row(solveConstraints[k]);
    }
    TriangleInversionStepLimiter limiter(mesh.Triangles, options.Subdivide ? options.SubdivisionThreshold : 0.0);
    FoldoverFreeDeformationOptions deformation = options.Deformation;
    // One solve runs until it converges or stalls (its rerouting plan lives inside it); a stall the triangles caused
    // is met by subdivision and a new solve from where the last one stopped.
    if (iterations >= options.Deformation.MaximumIterations)
    {
      result.StopReason = "iteration limit reached";
      break;
    }
    deformation.MaximumIterations = options.Deformation.MaximumIterations - iterations;
    if (options.Subdivide)
    {
      // Sec. 3.1.2 step (3): a step shorter than delta_threshold ends the solve, so that the mesh is subdivided there
      // rather than crawling on.
      deformation.StallStepLength = std::max(deformation.StallStepLength, options.SubdivisionThreshold);
      deformation.StallIterations = 1;
    }
    const auto userLimiter = options.Deformation.StepLimiter;
    deformation.StepLimiter =
      [&limiter, userLimiter](double proposed, const PointMatrixRef & p, const PointMatrixRef & d)
    { return limiter(userLimiter ? userLimiter(proposed, p, d) : proposed, p, d); };
    DeformationResult<2> step = DeformFoldoverFree<2>(mesh.UV, source, solveTargets, deformation);
    mesh.UV = std::move(step.Positions);
    solves.push_back(std::move(step.Map));
    for (IterationRecord record : step.Iterations)
    {
      record.Iteration = unsigned(result.Iterations.size()) + 1;
      result.Iterations.push_back(record);
    }
    iterations += unsigned(step.Iterations.size());
    result.StepHalvings += limiter.Halvings;
    result.ReroutedPairs = std::max(result.ReroutedPairs, step.ReroutedPairs);
    result.StopReason = step.StopReason;
    if (step.Converged)
    {
      result.Converged = true;
      break;
    }
    if (options.Subdivide && limiter.NeedsSubdivision())
    {
      if (result.SubdivisionRounds >= options.MaximumSubdivisionRounds)
      {
        result.StopReason +=
          "; the subdivision round limit (" + std::to_string(options.MaximumSubdivisionRounds) + ") is reached";
        break;
      }
      const Eigen::Index added =
        SubdivideTowardsTheSmoothMap(mesh, limiter.LimitingTriangles, solves, options.MaximumAddedVerticesPerRound);
      if (added > 0)
      {
        ++result.SubdivisionRounds;
        continue;
      }
      result.StopReason += "; a subdivision round would need more than " +
                           std::to_string(options.MaximumAddedVerticesPerRound) + " Steiner vertices";
    }
    break; // stalled where subdivision cannot help (the smooth step bound), or the iteration limit
  }

  // Output: the real vertices (input, then Steiner) and the real triangles.
  std::vector<int> index(std::size_t(mesh.Vertices.rows()), -1);
  Eigen::Index real = 0;
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    if (!mesh.Virtual[std::size_t(v)])
    {
      index[std::size_t(v)] = int(real++);
    }
  }
  result.Vertices.resize(real, 3);
  result.UV.resize(real, 2);
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    if (index[std::size_t(v)] >= 0)
    {
      result.Vertices.row(index[std::size_t(v)]) = mesh.Vertices.row(v);
      result.UV.row(index[std::size_t(v)]) = mesh.UV.row(v);
    }
  }
  std::vector<Eigen::RowVector3i> rows;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    const Eigen::RowVector3i triangle = mesh.Triangles.row(t);
    if (index[std::size_t(triangle[0])] >= 0 && index[std::size_t(triangle[1])] >= 0 &&
        index[std::size_t(triangle[2])] >= 0)
    {
      rows.emplace_back(
        index[std::size_t(triangle[0])], index[std::size_t(triangle[1])], index[std::size_t(triangle[2])]);
    }
  }
  result.Triangles.resize(Eigen::Index(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k)
  {
    result.Triangles.row(Eigen::Index(k)) = rows[k];
  }
  result.AddedVertices = real - embedding.InputVertices;
  result.FlippedTriangles = CountFlippedInputTriangles(result.UV, result.Triangles, result.Triangles.rows());
  result.Residual = ConstraintResidual(result.UV, constraints, targets);
  result.AnchoredBoundaryVertices = Eigen::Index(solveConstraints.size() - constraints.size());
  return result;
}

BaselineParameterization
OneShotRBFReparameterization(const DiskEmbedding & embedding,
                             const std::vector<int> & constraints,
                             const PointMatrix<2> & targets,
                             const RadialKernel & kernel)
{
  ValidateTextureConstraints(embedding, constraints, targets, "texture constraints");
  PointMatrix<2> allTargets;
  const std::vector<int> all = WithBoundaryAnchors(embedding, constraints, targets, allTargets);
  PointMatrix<2> source(Eigen::Index(all.size()), 2);
  for (std::size_t k = 0; k < all.size(); ++k)
  {
    source.row(Eigen::Index(k)) = embedding.UV.row(all[k]);
  }
  ValidateConstraintPairs<2>(source, allTargets);
  RBFInterpolant<2> interpolant;
  interpolant.Fit(source, allTargets - source, kernel);
  CompositeMap<2> map;
  map.AppendStep(std::move(interpolant), 1.0);
  BaselineParameterization baseline;
  baseline.UV = map.TransformPoints(embedding.UV);
  baseline.FlippedTriangles = CountFlippedInputTriangles(baseline.UV, embedding.Triangles, embedding.InputTriangles);
  baseline.Residual = ConstraintResidual(baseline.UV, constraints, targets);
  return baseline;
}

BaselineParameterization
ConstrainedHarmonicMap(const DiskEmbedding & embedding,
                       const std::vector<int> & constraints,
                       const PointMatrix<2> & targets)
{
  ValidateTextureConstraints(embedding, constraints, targets, "texture constraints");
  const Eigen::Index n = embedding.Vertices.rows();
  BaselineParameterization baseline;
  baseline.UV = embedding.UV;
  std::vector<char> fixed(std::size_t(n), 0);
  for (int v : embedding.Loops.front())
  {
    fixed[std::size_t(v)] = 1;
  }
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    fixed[std::size_t(constraints[k])] = 1;
    baseline.UV.row(constraints[k]) = targets.row(Eigen::Index(k));
  }
  std::vector<int> unknown(std::size_t(n), -1);
  int unknowns = 0;
  for (Eigen::Index v = 0; v < n; ++v)
  {
    if (!fixed[std::size_t(v)])
    {
      unknown[std::size_t(v)] = unknowns++;
    }
  }
  // L_II u_I = -L_IB u_B: the Dirichlet problem of the cotangent Laplacian, positive definite.
  const Eigen::SparseMatrix<double> laplacian = CotangentLaplacian(embedding.Vertices, embedding.Triangles);
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 2);
  for (int column = 0; column < laplacian.outerSize(); ++column)
  {
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, column); it; ++it)
    {
      const int row = unknown[std::size_t(it.row())];
      if (row < 0)
      {
        continue;
      }
      if (unknown[std::size_t(column)] >= 0)
      {
        entries.emplace_back(row, unknown[std::size_t(column)], it.value());
      }
      else
      {
        rhs.row(row) -= it.value() * baseline.UV.row(column);
      }
    }
  }
  if (unknowns > 0)
  {
    Eigen::SparseMatrix<double> system(unknowns, unknowns);
    system.setFromTriplets(entries.begin(), entries.end());
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver;
    solver.compute(system);
    if (solver.info() != Eigen::Success)
    {
      throw InputError("harmonic map: the cotangent Laplacian could not be factorized (CHOLMOD)");
    }
    const Eigen::MatrixXd solution = solver.solve(rhs);
    for (Eigen::Index v = 0; v < n; ++v)
    {
      if (unknown[std::size_t(v)] >= 0)
      {
        baseline.UV.row(v) = solution.row(unknown[std::size_t(v)]);
      }
    }
  }
  baseline.FlippedTriangles = CountFlippedInputTriangles(baseline.UV, embedding.Triangles, embedding.InputTriangles);
  baseline.Residual = ConstraintResidual(baseline.UV, constraints, targets);
  return baseline;
}

} // namespace foldfree
