#include "ffPlanarDeformation.h"
#include "ffElapsedSeconds.h"

#include "ffConstrainedReparameterization.h"
#include "ffDiskEmbedding.h"
#include "ffInputError.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace foldfree
{
std::string
LocalStepBoundName(LocalStepBound bound)
{
  return bound == LocalStepBound::AlphaScaling ? "alpha" : "rotation-stretch";
}

nlohmann::json
ToJSON(const DeformationDistortion & distortion)
{
  return { { "flipped_triangles", distortion.FlippedTriangles },
           { "mean_condition_number", distortion.MeanConditionNumber },
           { "max_condition_number", distortion.MaximumConditionNumber },
           { "arap_energy", distortion.ARAPEnergy } };
}

SolveReport
ShapeSolveReport(const ShapeDeformationResult & deformation, LocalStepBound bound, double tolerance, std::string unit)
{
  SolveReport solve;
  const bool finished = !deformation.FinishingRecords.empty();
  const ReparameterizationOptions finishing;
  solve.Kernel = "local/global (" + LocalStepBoundName(bound) + ")";
  if (finished)
  {
    solve.Kernel += " + " + std::string(KernelTypeName(finishing.Deformation.Kernel.Type));
  }
  // The local/global stage has no safety factor: it halves its step until no triangle flips.
  solve.SafetyFactor = finished ? finishing.Deformation.SafetyFactor : NAN;
  solve.Tolerance = tolerance;
  solve.Unit = std::move(unit);
  solve.Converged = deformation.Converged;
  solve.StopReason = deformation.StopReason;
  for (const ShapeIterationRecord & step : deformation.Iterations)
  {
    IterationRecord record;
    record.Iteration = step.Iteration;
    record.StepLength = step.StepFraction;
    record.StepLengthBound = NAN;
    record.Residual = step.Residual;
    record.MinimumStepDeterminant = step.MinimumAreaRatio;
    record.LimitedBy = step.StepFraction < 1.0 ? "flip check" : "full step";
    record.Seconds = NAN;
    solve.Iterations.push_back(record);
  }
  for (IterationRecord record : deformation.FinishingRecords)
  {
    record.Iteration += unsigned(deformation.Iterations.size());
    solve.ReroutedPairs = std::max(solve.ReroutedPairs, record.ReroutedPairs);
    solve.Iterations.push_back(record);
  }
  return solve;
}

ConstraintReport
ShapeConstraintReport(const ShapeDeformationResult & deformation,
                      const std::vector<int> & constraints,
                      const PointMatrix<2> & targets)
{
  ConstraintReport report;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    report.Residuals.push_back((deformation.Positions.row(constraints[k]) - targets.row(Eigen::Index(k))).norm());
  }
  return report;
}

QualityReport
ShapeQualityReport(const ShapeDeformationResult & deformation)
{
  QualityReport quality;
  quality.Element = "triangle";
  quality.Measure = "triangle area ratio (deformed / rest)";
  const Eigen::VectorXd rest = DoubleSignedAreas(deformation.RestVertices, deformation.Triangles);
  const Eigen::VectorXd deformed = DoubleSignedAreas(deformation.Positions, deformation.Triangles);
  quality.Elements = std::size_t(rest.size());
  if (rest.size() > 0)
  {
    const Eigen::ArrayXd ratio = deformed.array() / rest.array();
    quality.Folded = std::size_t((ratio <= 0.0).count());
    quality.MinimumDeterminant = ratio.minCoeff();
    quality.MaximumDeterminant = ratio.maxCoeff();
  }
  return quality;
}

PlanarMesh
PlanarMeshFromSurface(const PointMatrix<3> & vertices,
                      const TriangleMatrix & triangles,
                      const std::string & context,
                      bool & reversed)
{
  const double scale = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).maxCoeff();
  if (vertices.col(2).cwiseAbs().maxCoeff() > 1e-9 * std::max(scale, 1.0))
  {
    throw InputError(context + ": the mesh is not planar (a 2-D mesh has z = 0 at every vertex)");
  }
  PlanarMesh mesh;
  mesh.Vertices = vertices.leftCols(2);
  mesh.Triangles = triangles;
  BoundaryLoops(mesh.Triangles, mesh.Vertices.rows(), context);
  const Eigen::VectorXd areas = DoubleSignedAreas(mesh.Vertices, mesh.Triangles);
  reversed = areas.sum() < 0.0;
  if (reversed)
  {
    mesh.Triangles.col(1).swap(mesh.Triangles.col(2));
  }
  const Eigen::VectorXd oriented = DoubleSignedAreas(mesh.Vertices, mesh.Triangles);
  Eigen::Index worst = 0;
  if (oriented.minCoeff(&worst) <= 0.0)
  {
    throw InputError(context + ": triangle " + std::to_string(worst) +
                     (oriented(worst) == 0.0 ? " is degenerate" : " is flipped against the others") +
                     " (the input must be a valid planar triangulation)");
  }
  return mesh;
}

PlanarDeformationResult
DeformPlanarDomain(PlanarMesh mesh, const PlanarConstraints & constraints, const PlanarDeformationSettings & settings)
{
  PlanarDeformationResult result;
  const double domain = (mesh.Vertices.colwise().maxCoeff() - mesh.Vertices.colwise().minCoeff()).maxCoeff();
  ShapeDeformationOptions options = settings.Options;
  options.Tolerance = settings.Tolerance > 0.0 ? settings.Tolerance : 1e-3 * domain;
  result.InputVertices = mesh.Vertices.rows();
  result.ConstraintVertices = InsertPoints(mesh, constraints.Sources, 1e-9 * domain, settings.ConstraintContext);
  result.Targets = constraints.Targets;
  result.MeshVertices = mesh.Vertices.rows();
  result.MeshTriangles = mesh.Triangles.rows();
  result.Bound = options.Bound;
  result.Tolerance = options.Tolerance;
  result.Unit = settings.Unit;
  const auto solveStart = std::chrono::steady_clock::now();
  result.Deformation =
    DeformShapeFoldoverFree(mesh.Vertices, mesh.Triangles, result.ConstraintVertices, constraints.Targets, options);
  result.SolveSeconds = SecondsSince(solveStart);
  if (settings.CompareBaselines)
  {
    const auto baselineStart = std::chrono::steady_clock::now();
    PlanarDeformationBaselines baselines;
    baselines.ARAP = DeformLocalGlobalBaseline(mesh.Vertices,
                                               mesh.Triangles,
                                               result.ConstraintVertices,
                                               constraints.Targets,
                                               BaselineLocalStep::ClosestRotation)
                       .Distortion;
    baselines.EigenvalueClamping = DeformLocalGlobalBaseline(mesh.Vertices,
                                                             mesh.Triangles,
                                                             result.ConstraintVertices,
                                                             constraints.Targets,
                                                             BaselineLocalStep::ClampedSingularValues,
                                                             50,
                                                             options.RotationStretch.MinimumStretch,
                                                             options.RotationStretch.MaximumStretch)
                                     .Distortion;
    result.Baselines = baselines;
    result.BaselineSeconds = SecondsSince(baselineStart);
  }
  return result;
}

nlohmann::json
PlanarDeformationResult::ToJSON() const
{
  const ShapeDeformationResult & d = Deformation;
  nlohmann::json json = {
    { "solve", ShapeSolveReport(d, Bound, Tolerance, Unit).ToJSON() },
    { "constraints", ShapeConstraintReport(d, ConstraintVertices, Targets).ToJSON() },
    { "quality", ShapeQualityReport(d).ToJSON() },
    { "constraint_count", ConstraintVertices.size() },
    { "vertices", InputVertices },
    { "constraint_vertices_inserted", MeshVertices - InputVertices },
    { "triangles", MeshTriangles },
    { "bound", LocalStepBoundName(Bound) },
    { "local_global_iterations", d.LocalGlobalIterations },
    { "local_global_residual", ReportNumber(d.LocalGlobalResidual) },
    { "finishing_iterations", d.FinishingIterations },
    { "added_vertices", d.AddedVertices },
    { "distortion", foldfree::ToJSON(d.Distortion) },
  };
  if (Baselines)
  {
    json["baselines"] = { { "arap", foldfree::ToJSON(Baselines->ARAP) },
                          { "eigenvalue_clamping", foldfree::ToJSON(Baselines->EigenvalueClamping) } };
  }
  return json;
}

} // namespace foldfree
