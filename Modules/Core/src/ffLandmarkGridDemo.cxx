#include "ffLandmarkGridDemo.h"

#include "ffOneShotDeformation.h"
#include "ffRegularGrid.h"

#include <chrono>
#include <cmath>

namespace foldfree
{
namespace
{
// Regular grid over the landmarks' bounding box (fixed and moving) grown by `margin`, `perAxis` points per axis.
template <unsigned int VDimension>
PointMatrix<VDimension>
GridAroundLandmarks(const LandmarkPairTable & table, double margin, int perAxis, double & spacing)
{
  Eigen::MatrixXd all(table.Fixed.rows() * 2, VDimension);
  all << table.Fixed, table.Moving;
  const Eigen::RowVectorXd lower = all.colwise().minCoeff().array() - margin;
  const Eigen::RowVectorXd upper = all.colwise().maxCoeff().array() + margin;
  spacing = ((upper - lower) / (perAxis - 1)).maxCoeff();
  return RegularGrid<VDimension>(lower.transpose(), upper.transpose(), perAxis);
}

QualityReport
GridQuality(const Eigen::VectorXd & determinants)
{
  QualityReport quality;
  quality.Element = "grid_point";
  quality.Elements = std::size_t(determinants.size());
  quality.Folded = std::size_t((!(determinants.array() > 0.0) || !determinants.array().isFinite()).count());
  if (determinants.size() > 0)
  {
    quality.MinimumDeterminant = determinants.minCoeff();
    quality.MaximumDeterminant = determinants.maxCoeff();
  }
  return quality;
}

template <unsigned int VDimension>
LandmarkGridDemoResult
DeformGrid(const LandmarkPairTable & table, const LandmarkGridDemoSettings & settings)
{
  const auto start = std::chrono::steady_clock::now();
  LandmarkGridDemoResult result;
  result.Dimension = VDimension;
  const PointMatrix<VDimension> grid =
    GridAroundLandmarks<VDimension>(table, settings.Margin, settings.GridSize, result.Grid.Spacing);
  result.Grid.Samples = grid.rows();
  const PointMatrix<VDimension> source = table.FixedPoints<VDimension>();
  const PointMatrix<VDimension> target = table.MovingPoints<VDimension>();
  FoldoverFreeDeformationOptions options = settings.Deformation;
  // DESIGN.md: the default tolerance is 1e-3 of the sample spacing.
  options.Tolerance = settings.Tolerance.value_or(1e-3 * result.Grid.Spacing);
  const DeformationResult<VDimension> deformation = DeformFoldoverFree<VDimension>(grid, source, target, options);
  result.Solve.Kernel = options.Kernel.Describe();
  result.Solve.SafetyFactor = options.SafetyFactor;
  result.Solve.Tolerance = options.Tolerance;
  result.Solve.Unit = "model";
  result.Solve.Converged = deformation.Converged;
  result.Solve.StopReason = deformation.StopReason;
  result.Solve.ReroutedPairs = deformation.ReroutedPairs;
  result.Solve.Iterations = deformation.Iterations;
  const Eigen::VectorXd residuals = (deformation.Map.TransformPoints(source) - target).rowwise().norm();
  result.Constraints.Residuals.assign(residuals.data(), residuals.data() + residuals.size());
  // The solver refuses a step with det <= 0, so a determinant that is not finite and positive would be a fold.
  result.Quality = GridQuality(deformation.LogJacobianDeterminant.array().exp().matrix());
  result.Quality.Measure = "analytic det J of the composite map at each grid point";
  if (settings.CompareOneShot)
  {
    result.OneShot = GridQuality(OneShotJacobianDeterminants<VDimension>(source, target, options.Kernel, grid));
    result.OneShot->Measure = "analytic det J of the one-shot RBF at each grid point";
  }
  result.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}
} // namespace

LandmarkGridGeometry
LandmarkGridAround(const LandmarkPairTable & table, const LandmarkGridDemoSettings & settings)
{
  LandmarkGridGeometry geometry;
  geometry.Samples = table.Dimension == 2
                       ? GridAroundLandmarks<2>(table, settings.Margin, settings.GridSize, geometry.Spacing).rows()
                       : GridAroundLandmarks<3>(table, settings.Margin, settings.GridSize, geometry.Spacing).rows();
  return geometry;
}

LandmarkGridDemoResult
DeformLandmarkGrid(const LandmarkPairTable & table, const LandmarkGridDemoSettings & settings)
{
  return table.Dimension == 2 ? DeformGrid<2>(table, settings) : DeformGrid<3>(table, settings);
}

nlohmann::json
LandmarkGridDemoResult::ToJSON() const
{
  nlohmann::json json = { { "dimension", Dimension },
                          { "samples", Grid.Samples },
                          { "grid_spacing", Grid.Spacing },
                          { "solve", Solve.ToJSON() },
                          { "constraints", Constraints.ToJSON() },
                          { "quality", Quality.ToJSON() } };
  if (OneShot)
  {
    json["baselines"] = { { "one_shot", OneShot->ToJSON() } };
  }
  return json;
}

} // namespace foldfree
