#include "ffConstrainedTextureMap.h"
#include "ffElapsedSeconds.h"

#include <chrono>
#include <cmath>

namespace foldfree
{
QualityReport
TextureTriangleQuality(const PointMatrix<3> & vertices, const PointMatrix<2> & uv, const TriangleMatrix & triangles)
{
  QualityReport quality;
  quality.Element = "triangle";
  quality.Elements = std::size_t(triangles.rows());
  quality.Measure = "uv area / surface area of each written triangle, relative to the whole mesh's ratio";
  const Eigen::VectorXd uvAreas = DoubleSignedAreas(uv, triangles);
  Eigen::VectorXd areas(triangles.rows());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d b = vertices.row(triangles(t, 1)).transpose();
    const Eigen::Vector3d c = vertices.row(triangles(t, 2)).transpose();
    areas(t) = (b - a).cross(c - a).norm();
  }
  quality.Folded = std::size_t((uvAreas.array() <= 0.0).count());
  const double scale = uvAreas.sum() > 0.0 ? areas.sum() / uvAreas.sum() : 1.0;
  if (triangles.rows() > 0)
  {
    const Eigen::ArrayXd ratios = scale * uvAreas.array() / areas.array();
    quality.MinimumDeterminant = ratios.minCoeff();
    quality.MaximumDeterminant = ratios.maxCoeff();
  }
  return quality;
}

TextureMapResult
ComputeConstrainedTextureMap(const PointMatrix<3> & vertices,
                             const TriangleMatrix & triangles,
                             const std::vector<int> & constraints,
                             const PointMatrix<2> & targets,
                             const TextureMapSettings & settings)
{
  TextureMapResult result;
  const auto start = std::chrono::steady_clock::now();
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, settings.Boundary, settings.MeshContext);
  ValidateTextureConstraints(embedding, constraints, targets, settings.ConstraintsContext);
  result.EmbeddingSeconds = SecondsSince(start);
  result.InputVertices = vertices.rows();
  result.InputTriangles = triangles.rows();
  result.BoundaryLoops = embedding.Loops.size();

  const auto solveStart = std::chrono::steady_clock::now();
  result.Map = ReparameterizeWithConstraints(embedding, constraints, targets, settings.Reparameterization);
  result.SolveSeconds = SecondsSince(solveStart);
  const FoldoverFreeDeformationOptions & options = settings.Reparameterization.Deformation;
  result.Solve.Kernel = options.Kernel.Describe();
  result.Solve.SafetyFactor = options.SafetyFactor;
  result.Solve.Tolerance = options.Tolerance;
  result.Solve.Unit = "uv";
  result.Solve.Converged = result.Map.Converged;
  result.Solve.StopReason = result.Map.StopReason;
  result.Solve.ReroutedPairs = result.Map.ReroutedPairs;
  result.Solve.Iterations = result.Map.Iterations;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    result.Constraints.Residuals.push_back((result.Map.UV.row(constraints[k]) - targets.row(Eigen::Index(k))).norm());
  }
  result.Quality = TextureTriangleQuality(result.Map.Vertices, result.Map.UV, result.Map.Triangles);
  result.Stretch = ComputeStretch(result.Map.Vertices, result.Map.UV, result.Map.Triangles);
  result.InitialStretch = ComputeStretch(vertices, embedding.UV.topRows(vertices.rows()), triangles);

  if (settings.CompareBaselines)
  {
    const auto baselineStart = std::chrono::steady_clock::now();
    result.OneShot = OneShotRBFReparameterization(embedding, constraints, targets, options.Kernel);
    result.Harmonic = ConstrainedHarmonicMap(embedding, constraints, targets);
    result.BaselineSeconds = SecondsSince(baselineStart);
  }
  return result;
}

nlohmann::json
TextureMapResult::ToJSON() const
{
  nlohmann::json json;
  json["solve"] = Solve.ToJSON();
  json["constraints"] = Constraints.ToJSON();
  json["quality"] = Quality.ToJSON();
  json["vertices"] = InputVertices;
  json["triangles"] = InputTriangles;
  json["boundary_loops"] = BoundaryLoops;
  json["stretch_l2"] = ReportNumber(Stretch.L2);
  json["stretch_linf"] = ReportNumber(Stretch.LInfinity);
  json["initial_stretch_l2"] = ReportNumber(InitialStretch.L2);
  json["added_vertices"] = Map.AddedVertices;
  json["subdivision_rounds"] = Map.SubdivisionRounds;
  json["anchored_boundary_vertices"] = Map.AnchoredBoundaryVertices;
  if (OneShot && Harmonic)
  {
    json["baselines"] = {
      { "one_shot_rbf",
        { { "flipped_triangles", OneShot->FlippedTriangles }, { "max_residual", ReportNumber(OneShot->Residual) } } },
      { "constrained_harmonic",
        { { "flipped_triangles", Harmonic->FlippedTriangles }, { "max_residual", ReportNumber(Harmonic->Residual) } } }
    };
  }
  return json;
}

} // namespace foldfree
