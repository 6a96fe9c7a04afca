// foldfree warp on OpenVDB grids: the sparse path (Modules/Sparse).
#include "ffSparseWarp.h"

#include "ffCommand.h"
#include "ffCompositeMapJSON.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffIterationReport.h"
#include "ffSparseGridWarp.h"
#include "ffVDBGridAsImage.h"
#include "ffTransformFileOutput.h"
#include "ffReportJSON.h"
#include "ffVersion.h"
#include "itkVDBGridConversion.h"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <sstream>

namespace foldfree
{
namespace
{
using Clock = std::chrono::steady_clock;

SparseInterpolation
ParseSparseInterpolation(const std::string & name)
{
  if (name == "nearest")
  {
    return SparseInterpolation::Nearest;
  }
  // OpenVDB has no cubic B-spline sampler: its quadratic one is the closest.
  return name == "bspline" ? SparseInterpolation::Quadratic : SparseInterpolation::Linear;
}

PointMatrix<3>
LandmarkMatrix(const Eigen::MatrixXd & points, const std::string & source)
{
  if (points.cols() != 3)
  {
    throw InputError(source + ": landmarks of a .vdb grid must be 3-D");
  }
  return points;
}
} // namespace

void
CheckSparseWarpSettings(const WarpSettings & settings)
{
  const auto refuse = [&settings](const std::string & value, const std::string & option, const std::string & why)
  {
    if (!value.empty())
    {
      throw InputError(option + ": not available when --moving is a .vdb grid ('" + settings.Moving + "'): " + why);
    }
  };
  refuse(settings.Reference, "--reference", "the output keeps the grid's own transform");
  refuse(settings.InverseDisplacementField,
         "--inverse-displacement-field",
         "write the map with --transform and invert points with foldfree transform-points --inverse");
  refuse(settings.Snapshots, "--snapshots", "convert the result to an image first");
  refuse(settings.QCReport, "--qc-report", "convert the result to an image first");
  refuse(settings.DisplacementTransform,
         "--displacement-transform",
         "a sparse grid has no dense field; write the exact map with --transform T.h5");
  refuse(settings.InverseDisplacementTransform,
         "--inverse-displacement-transform",
         "write the map with --transform and invert points with foldfree transform-points --inverse");
  if (settings.DigitalDiffeomorphism == "enforce")
  {
    throw InputError("--digital-diffeomorphism enforce: the finite-difference test runs on dense grids only; a .vdb "
                     "warp checks det J > 0 at every candidate voxel analytically");
  }
  if (!settings.DisplacementField.empty() && !IsVDBPath(settings.DisplacementField))
  {
    throw InputError("--displacement-field '" + settings.DisplacementField +
                     "': the displacement of a .vdb warp is written as a sparse Vec3f grid (.vdb)");
  }
}

namespace
{
void
WriteSparseOutputs(const WarpSettings & settings,
                   const SparseWarpResult & result,
                   const nlohmann::json & metadata,
                   StagedOutputs & staged)
{
  if (IsVDBPath(settings.Output))
  {
    WriteVDBGrids(staged.Stage(settings.Output), { result.Output });
  }
  else
  {
    WriteGridAsImage(*result.Output, staged.Stage(settings.Output), settings.Output);
  }
  if (!settings.Jacobian.empty())
  {
    if (IsVDBPath(settings.Jacobian))
    {
      WriteVDBGrids(staged.Stage(settings.Jacobian), { result.JacobianDeterminant });
    }
    else
    {
      WriteGridAsImage(*result.JacobianDeterminant, staged.Stage(settings.Jacobian), settings.Jacobian);
    }
  }
  if (!settings.DisplacementField.empty())
  {
    WriteVDBGrids(staged.Stage(settings.DisplacementField), { result.Displacement });
  }
  if (!settings.Transform.empty())
  {
    if (TransformOutputKind(settings.Transform, "--transform") == TransformFileKind::ITK)
    {
      WriteFoldoverFreeTransformFile<3>(result.Map, staged.Stage(settings.Transform), settings.Transform);
    }
    else
    {
      WriteCompositeMap<3>(staged.Stage(settings.Transform), result.Map, VersionString(), metadata.dump());
    }
  }
}

/** solve, constraints, quality (det J of the map at the candidate voxels) and the sparse figures. */
nlohmann::json
SparseWarpReport(const SparseWarpOptions & options,
                 const SparseWarpResult & result,
                 const ConstraintReport & constraints,
                 const std::vector<std::string> & labels,
                 const std::vector<VDBGridInformation> & grids,
                 const openvdb::GridBase & grid)
{
  SolveReport solve;
  solve.Kernel = options.Deformation.Kernel.Describe();
  solve.SafetyFactor = options.Deformation.SafetyFactor;
  solve.Tolerance = result.Tolerance;
  solve.Unit = "mm";
  solve.Converged = result.Converged;
  solve.StopReason = result.StopReason;
  solve.Iterations = result.Iterations;
  for (const IterationRecord & record : result.Iterations)
  {
    solve.ReroutedPairs = std::max(solve.ReroutedPairs, record.ReroutedPairs);
  }
  QualityReport quality;
  quality.Element = "voxel";
  quality.Elements = result.CandidateVoxels;
  quality.Folded = result.FoldedVoxels;
  quality.MinimumDeterminant = result.MinimumJacobianDeterminant;
  quality.MaximumDeterminant = result.MaximumJacobianDeterminant;
  quality.Measure = "the map's Jacobian at the voxels solved on (the output's active voxels and a closing layer)";
  nlohmann::json gridList = nlohmann::json::array();
  for (const VDBGridInformation & information : grids)
  {
    gridList.push_back(information.Name);
  }
  nlohmann::json report = { { "solve", solve.ToJSON() },
                            { "constraints", constraints.ToJSON() },
                            { "quality", quality.ToJSON() },
                            { "dimension", 3 },
                            { "voxels", result.OutputActiveVoxels },
                            { "landmark_pairs", constraints.Residuals.size() } };
  report["constraints"]["labels"] = labels;
  report["digital_diffeomorphism"] = { { "mode", "off" }, { "why", "the finite-difference test needs a dense grid" } };
  report["sparse"] = { { "grid", grid.getName() },
                       { "grid_type", grid.type() },
                       { "grid_class", VDBGridClassName(grid.getGridClass()) },
                       { "grids_in_file", gridList },
                       { "input_active_voxels", result.InputActiveVoxels },
                       { "candidate_voxels", result.CandidateVoxels },
                       { "output_active_voxels", result.OutputActiveVoxels },
                       { "output_bounding_box_voxels", result.BoundingBoxVoxels },
                       { "region_rounds", result.RegionRounds },
                       { "uncovered_voxels", result.UncoveredVoxels },
                       { "level_set_renormalized", result.LevelSetRenormalized } };
  return report;
}

void
PrintSparseSummary(std::ostream & out,
                   const WarpSettings & settings,
                   const SparseWarpOptions & options,
                   const SparseWarpResult & result,
                   const ConstraintReport & constraints,
                   double largestResidual,
                   const openvdb::GridBase & grid,
                   double seconds)
{
  out << "foldfree warp: " << constraints.Residuals.size() << " landmark pairs, grid '" << grid.getName() << "' ("
      << grid.type() << ", " << VDBGridClassName(grid.getGridClass()) << "), " << result.InputActiveVoxels
      << " active voxels in, " << result.OutputActiveVoxels << " out (" << result.CandidateVoxels << " solved on, of a "
      << result.BoundingBoxVoxels << "-voxel bounding box), kernel " << options.Deformation.Kernel.Describe() << "\n"
      << (result.Converged ? "converged" : "NOT converged") << " after " << result.Iterations.size() << " iterations ("
      << result.StopReason << "); max landmark residual " << std::setprecision(3) << largestResidual
      << " mm (tolerance " << result.Tolerance << " mm)\n"
      << "det J: min " << result.MinimumJacobianDeterminant << ", max " << result.MaximumJacobianDeterminant
      << ", folded voxels " << result.FoldedVoxels << "\n"
      << "time: region " << result.EstimateSeconds << " s, solve " << result.SolveSeconds << " s, resample "
      << result.ResampleSeconds << " s, total " << seconds << " s\n";
  PrintWrittenFiles(out,
                    { { "warped grid", settings.Output },
                      { "displacement", settings.DisplacementField },
                      { "Jacobian determinant", settings.Jacobian },
                      { "transform", settings.Transform },
                      { "report", settings.Report } });
}

/** Non-zero, with the reason on `err`, when the region did not close or a landmark was not reached. */
int
SparseExitCode(const SparseWarpResult & result, double largestResidual, std::ostream & err)
{
  int exitCode = ExitSuccess;
  if (result.UncoveredVoxels > 0)
  {
    err << "foldfree warp: the output region did not close after " << result.RegionRounds << " rounds ("
        << result.UncoveredVoxels << " voxels next to it were not solved on); the output may miss part of the grid\n";
    exitCode = ExitFailure;
  }
  if (!result.Converged)
  {
    err << "foldfree warp: the landmarks were not all reached (largest residual " << largestResidual
        << " mm); the outputs are written and fold-free, but see the report\n";
    exitCode = ExitFailure;
  }
  return exitCode;
}
} // namespace

int
RunSparseWarp(const WarpSettings & settings,
              const LandmarkPairs & landmarks,
              const FoldoverFreeDeformationOptions & baseOptions,
              std::ostream & out,
              std::ostream & err)
{
  const auto start = Clock::now();
  StagedOutputs staged;
  const std::vector<VDBGridInformation> grids = ListVDBGrids(settings.Moving);
  const openvdb::GridBase::Ptr grid = ReadVDBGrid(settings.Moving, settings.Grid);
  const std::string gridLabel = "--moving '" + settings.Moving + "' grid '" + grid->getName() + "'";
  const std::string fixedSource = settings.Landmarks.empty() ? settings.FixedLandmarks : settings.Landmarks;
  const std::string movingSource = settings.Landmarks.empty() ? settings.MovingLandmarks : settings.Landmarks;
  const PointMatrix<3> fixed = LandmarkMatrix(landmarks.Fixed, fixedSource);
  const PointMatrix<3> moving = LandmarkMatrix(landmarks.Moving, movingSource);
  const double readSeconds = SecondsSince(start);

  SparseWarpOptions options;
  options.Deformation = baseOptions;
  options.Deformation.Tolerance = settings.Tolerance ? *settings.Tolerance : 0.0;
  options.Interpolation = ParseSparseInterpolation(settings.Interpolation);
  options.ComputeDisplacement = !settings.DisplacementField.empty();
  if (!settings.Quiet)
  {
    options.Log = [&err](const std::string & line) { ProgressLine(err, "  " + line); };
    options.Deformation.Observer = [&err](const IterationRecord & record)
    { ProgressLine(err, WarpIterationLine(record)); };
  }
  SparseWarpResult result;
  try
  {
    result = WarpSparseGrid(*grid, fixed, moving, options);
  }
  catch (const InputError & error)
  {
    throw InputError(gridLabel + ": " + error.what());
  }
  ConstraintReport constraints;
  double largestResidual = 0.0;
  for (Eigen::Index k = 0; k < fixed.rows(); ++k)
  {
    constraints.Residuals.push_back(
      (result.Map.TransformPoint(fixed.row(k).transpose()) - moving.row(k).transpose()).norm());
    largestResidual = std::max(largestResidual, constraints.Residuals.back());
  }

  const auto writeStart = Clock::now();
  const nlohmann::json metadata = { { "kernel", options.Deformation.Kernel.Describe() },
                                    { "fixed_landmarks", fixedSource },
                                    { "moving_landmarks", movingSource },
                                    { "landmark_pairs", fixed.rows() },
                                    { "moving_image", settings.Moving },
                                    { "grid", grid->getName() },
                                    { "residual_mm", largestResidual } };
  WriteSparseOutputs(settings, result, metadata, staged);
  nlohmann::json report = WarpReportEnvelope(settings, fixedSource, movingSource);
  report.update(SparseWarpReport(options, result, constraints, landmarks.Labels, grids, *grid));
  report["seconds"] = { { "read", readSeconds },
                        { "region_estimate", result.EstimateSeconds },
                        { "solve", result.SolveSeconds },
                        { "resample", result.ResampleSeconds },
                        { "write", SecondsSince(writeStart) },
                        { "total", SecondsSince(start) } };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintSparseSummary(out, settings, options, result, constraints, largestResidual, *grid, SecondsSince(start));
  return SparseExitCode(result, largestResidual, err);
}

} // namespace foldfree
