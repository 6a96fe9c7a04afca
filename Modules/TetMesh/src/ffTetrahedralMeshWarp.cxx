#include "ffTetrahedralMeshWarp.h"
#include "ffElapsedSeconds.h"

#include "ffInputError.h"
#include "ffSurfaceChecks.h"

#include <algorithm>
#include <chrono>

namespace foldfree
{
void
FlipRASAndLPS(PointMatrix<3> & points)
{
  points.col(0) *= -1.0;
  points.col(1) *= -1.0;
}

nlohmann::json
TetrahedralMeshInput::TetGenJSON() const
{
  if (!Tetrahedralized)
  {
    return nullptr;
  }
  return { { "switches", "-" + TetGen.Switches },
           { "input_components", TetGen.InputComponents },
           { "enclosed_regions", TetGen.EnclosedRegions },
           { "material_regions", TetGen.MaterialRegions },
           { "seconds", TetGen.Seconds } };
}

TetrahedralMeshInput
TetrahedralizeClosedSurfaces(const std::vector<TriangleSurface> & surfaces,
                             const TetrahedralizationOptions & options,
                             const std::string & source)
{
  TetrahedralMeshInput input;
  input.Mesh = Tetrahedralize(surfaces, options, source, &input.TetGen);
  input.Tetrahedralized = true;
  input.Description = source;
  return input;
}

TetrahedralMeshInput
TetrahedralizeLabelRegion(const ScalarVolume & labels,
                          const LabelTetrahedralizationSettings & settings,
                          const std::string & source,
                          std::ostream & log)
{
  TriangleSurface surface;
  try
  {
    surface = ExtractLabelSurface(labels, settings.Label);
    if (settings.SmoothIterations > 0)
    {
      surface = SmoothSurface(surface, static_cast<int>(settings.SmoothIterations));
    }
  }
  catch (const InputError & error)
  {
    throw InputError(source + ": " + error.what());
  }
  log << "label surface: " << surface.Vertices.rows() << " vertices, " << surface.Triangles.rows()
      << " triangles (marching cubes" << (settings.SmoothIterations > 0 ? ", smoothed" : "") << ")\n";
  return TetrahedralizeClosedSurfaces({ surface }, settings.TetGen, source);
}

Eigen::Index
BoundarySelfIntersections(const TriangleSurface & boundary, const PointMatrix<3> & positions)
{
  TriangleSurface deformed = boundary;
  deformed.Vertices = positions;
  return CheckSurface(CompactSurface(deformed), true).SelfIntersectingPairs;
}

QualityReport
TetrahedronVolumeQuality(const Eigen::VectorXd & volumeRatios)
{
  QualityReport quality;
  quality.Element = "tetrahedron";
  quality.Elements = std::size_t(volumeRatios.size());
  Eigen::Index folded = 0;
  SummarizeVolumeRatios(volumeRatios, folded, quality.MinimumDeterminant, quality.MaximumDeterminant);
  quality.Folded = std::size_t(folded);
  quality.Measure = "signed volume ratio (deformed / undeformed) of each tetrahedron of the written mesh";
  return quality;
}

TetrahedralMeshWarpResult
WarpTetrahedralMesh(const TetrahedralMesh & mesh,
                    const PointMatrix<3> & fixed,
                    const PointMatrix<3> & moving,
                    const TetrahedralMeshWarpSettings & settings)
{
  TetrahedralMeshWarpResult result;
  result.Vertices = mesh.Vertices.rows();
  result.Tetrahedra = mesh.Tetrahedra.rows();
  result.Regions = mesh.Regions.size() ? mesh.Regions.maxCoeff() : 1;
  result.MeanEdgeLength = MeanEdgeLength(mesh);
  FoldoverFreeDeformationOptions options = settings.Deformation;
  if (!(options.Tolerance > 0.0))
  {
    options.Tolerance = 1e-3 * result.MeanEdgeLength;
  }
  if (settings.Progress)
  {
    // The residual falls from its start to the tolerance, on a log scale (see itk::FoldoverFreeLandmarkWarpMeshFilter).
    const double initial = fixed.rows() > 0 ? (moving - fixed).rowwise().norm().maxCoeff() : 0.0;
    const auto observer = options.Observer;
    const double tolerance = options.Tolerance;
    options.Observer = [observer, initial, tolerance, &settings](const IterationRecord & record)
    {
      if (observer)
      {
        observer(record);
      }
      settings.Progress(0.95 * ResidualProgress(initial, record.Residual, tolerance));
    };
    settings.Progress(0.0);
  }
  const auto start = std::chrono::steady_clock::now();
  result.Deformed = DeformTetrahedralMesh(mesh, fixed, moving, options);
  result.DeformSeconds = SecondsSince(start);
  if (settings.Progress)
  {
    settings.Progress(1.0);
  }
  const DeformationResult<3> & deformation = result.Deformed.Deformation;
  result.Solve.Kernel = options.Kernel.Describe();
  result.Solve.SafetyFactor = options.SafetyFactor;
  result.Solve.Tolerance = options.Tolerance;
  result.Solve.Unit = settings.Unit;
  result.Solve.Converged = deformation.Converged;
  result.Solve.StopReason = deformation.StopReason;
  result.Solve.ReroutedPairs = deformation.ReroutedPairs;
  result.Solve.Iterations = deformation.Iterations;
  // Residuals through the composite map, not the solver's bookkeeping.
  const PointMatrix<3> reached = deformation.Map.TransformPoints(fixed);
  for (Eigen::Index k = 0; k < reached.rows(); ++k)
  {
    result.Constraints.Residuals.push_back((reached.row(k) - moving.row(k)).norm());
  }
  result.Quality = TetrahedronVolumeQuality(result.Deformed.VolumeRatios);
  result.VertexJacobian = deformation.LogJacobianDeterminant.array().exp();
  result.Boundary = RegionBoundarySurface(mesh);
  result.BoundaryIntersections = BoundarySelfIntersections(result.Boundary, deformation.Positions);
  if (settings.CompareOneShot)
  {
    const auto oneShotStart = std::chrono::steady_clock::now();
    result.OneShot = DeformTetrahedralMeshOneShot(mesh, fixed, moving, options.Kernel);
    result.OneShotSeconds = SecondsSince(oneShotStart);
    result.OneShotQuality = TetrahedronVolumeQuality(result.OneShot->VolumeRatios);
    result.OneShotBoundaryIntersections = BoundarySelfIntersections(result.Boundary, result.OneShot->Positions);
  }
  return result;
}

nlohmann::json
TetrahedralMeshWarpResult::ToJSON() const
{
  nlohmann::json json;
  json["solve"] = Solve.ToJSON();
  json["constraints"] = Constraints.ToJSON();
  json["quality"] = Quality.ToJSON();
  json["mesh"] = { { "vertices", Vertices },
                   { "tetrahedra", Tetrahedra },
                   { "regions", Regions },
                   { "mean_edge_length", MeanEdgeLength },
                   { "boundary_triangles", Boundary.Triangles.rows() } };
  json["min_volume_ratio"] = ReportNumber(Deformed.MinimumVolumeRatio);
  json["max_volume_ratio"] = ReportNumber(Deformed.MaximumVolumeRatio);
  json["min_det_j_vertices"] = ReportNumber(VertexJacobian.size() ? VertexJacobian.minCoeff() : 1.0);
  json["min_det_j_centroids"] =
    ReportNumber(Deformed.CentroidJacobianDeterminants.size() ? Deformed.CentroidJacobianDeterminants.minCoeff() : 1.0);
  json["limited_steps"] = Deformed.LimitedSteps;
  json["step_halvings"] = Deformed.Halvings;
  json["boundary_self_intersecting_pairs"] = BoundaryIntersections;
  if (OneShot)
  {
    json["baselines"] = { { "one_shot",
                            { { "kernel", Solve.Kernel },
                              { "quality", OneShotQuality.ToJSON() },
                              { "max_residual", ReportNumber(OneShot->LandmarkResidual) },
                              { "boundary_self_intersecting_pairs", OneShotBoundaryIntersections },
                              { "seconds", OneShotSeconds } } } };
  }
  return json;
}

} // namespace foldfree
