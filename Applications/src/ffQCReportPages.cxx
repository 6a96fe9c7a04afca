// The --qc-report pages of the image commands (warp, jacobian): what each page shows, from the run's JSON report and
// the volumes in memory; the drawing is the Visualization module's.
#include "ffQCReportPages.h"

#include "ffQCReportSupport.h"

namespace foldfree
{

void
WriteWarpQCReport(const std::string & path,
                  nlohmann::json & report,
                  std::chrono::steady_clock::time_point start,
                  const ScalarVolume & moving,
                  const ScalarVolume & warped,
                  const ScalarVolume & jacobian,
                  const VolumeQCLandmarks & landmarks,
                  StagedOutputs & staged)
{
  QCReport page("warp",
                "FoldFree warp: " + report.value(nlohmann::json::json_pointer("/inputs/moving"), std::string()));
  const double residual = ReportNumber(report, "/constraints/max_residual");
  const double tolerance = ReportNumber(report, "/solve/tolerance");
  const double folded = ReportNumber(report, "/quality/folded");
  const double strict = ReportNumber(report, "/digital_diffeomorphism/folded_voxels");
  const double analytic = ReportNumber(report, "/analytic_det_j/folded_voxels");
  SetRunVerdict(page,
                report.value(nlohmann::json::json_pointer("/solve/converged"), false),
                folded + strict + analytic,
                "the written field folds (" + FormatNumber(folded, 10) +
                  " voxels with central-difference det J <= 0, " + FormatNumber(strict, 10) +
                  " failing the strict test, " + FormatNumber(analytic, 10) + " with analytic det J <= 0)",
                "every landmark within " + FormatNumber(residual, 3) + " mm (tolerance " + FormatNumber(tolerance, 3) +
                  " mm), det J from " + FormatNumber(ReportNumber(report, "/quality/min_det_j"), 3) + " to " +
                  FormatNumber(ReportNumber(report, "/quality/max_det_j"), 3) + ", 0 folded voxels by every measure",
                "the landmarks were not all reached (largest residual " + FormatNumber(residual, 3) +
                  " mm, tolerance " + FormatNumber(tolerance, 3) + " mm); the map is fold-free");
  AddSummaryFromReport(
    page,
    report,
    { { "/solve/converged", "Converged", "" },
      { "/solve/stop_reason", "Stop reason", "" },
      { "/solve/iteration_count", "Iterations", "" },
      { "/constraints/max_residual", "Largest landmark residual |T(fixed) - moving|", "mm" },
      { "/solve/tolerance", "Tolerance", "mm" },
      { "/quality/folded", "Folded voxels: central differences of the written field", "" },
      { "/digital_diffeomorphism/folded_voxels", "Voxels failing the strict finite-difference test", "" },
      { "/analytic_det_j/folded_voxels", "Folded voxels: analytic det J at the voxel centres", "" },
      { "/quality/min_det_j", "Smallest det J of the written field", "" },
      { "/quality/max_det_j", "Largest det J of the written field", "" },
      { "/analytic_det_j/min", "Smallest analytic det J", "" },
      { "/analytic_det_j/max", "Largest analytic det J", "" },
      { "/certificate/enabled", "det J > 0 certified at every point of the box", "" },
      { "/certificate/cells", "Certified cells", "" },
      { "/certificate/singularValueLower", "Smallest singular value of J (certified bound)", "" },
      { "/certificate/singularValueUpper", "Largest singular value of J (certified bound)", "" },
      { "/certificate/maximumDistortion", "Distortion bound K asked for", "" },
      { "/solve/kernel", "Kernel", "" },
      { "/landmark_pairs", "Landmark pairs", "" },
      { "/voxels", "Output voxels", "" },
      { "/seconds/solve", "Time: solve", "s" },
      { "/seconds/resample", "Time: resample", "s" },
      { "/seconds/write", "Time: writing the outputs", "s" },
      { "/seconds/total", "Time: total before this page", "s" },
      { "/inputs/moving", "Moving image", "" },
      { "/inputs/reference", "Output grid", "" },
      { "/inputs/fixed_landmarks", "Fixed landmarks", "" },
      { "/inputs/moving_landmarks", "Moving landmarks", "" },
      { "/version", "FoldFree version", "" } });
  page.BeginSection("Landmarks",
                    "Every pair: the fixed point (where the moving image's feature lands in the output), "
                    "the moving point, where the map sends the fixed point, and the distance to the moving "
                    "point. LPS mm (3D Slicer shows RAS: x and y negated).");
  AddLandmarkTable(page, landmarks);
  const VolumeQCOptions options;
  AddLandmarkSlices(page, &moving, warped, jacobian, landmarks, options);
  AddSmallestJacobianSlices(page, &moving, &warped, jacobian, landmarks, options);
  page.BeginSection("det J",
                    "Over every output voxel (the map's det J at the voxel centres, as --jacobian writes it).");
  AddJacobianHistogram(page, jacobian, "det J of the map at every output voxel");
  AddDeformationSurfaces(page, jacobian, options);
  WriteQCReport(page, path, report, start, staged);
}

void
WriteJacobianQCReport(const std::string & path,
                      nlohmann::json & report,
                      std::chrono::steady_clock::time_point start,
                      const ScalarVolume & jacobian,
                      StagedOutputs & staged)
{
  QCReport page("jacobian",
                "FoldFree jacobian: " + report.value(nlohmann::json::json_pointer("/inputs/field"), std::string()));
  const double folded = ReportNumber(report, "/folded_voxels_central_difference");
  const double strict = ReportNumber(report, "/folded_voxels_digital_diffeomorphism");
  const double smallest = ReportNumber(report, "/quality/min_det_j");
  if (folded + strict > 0)
  {
    page.SetVerdict(false,
                    "FOLDS: the field folds: " + FormatNumber(folded, 10) +
                      " voxels with central-difference det J <= 0, " + FormatNumber(strict, 10) +
                      " failing the strict finite-difference test (smallest det J " + FormatNumber(smallest, 3) + ")");
  }
  else
  {
    page.SetVerdict(true,
                    "No folds: det J from " + FormatNumber(smallest, 3) + " to " +
                      FormatNumber(ReportNumber(report, "/quality/max_det_j"), 3) +
                      ", 0 folded voxels by central differences and by the strict test");
  }
  AddSummaryFromReport(
    page,
    report,
    { { "/folded_voxels_central_difference", "Folded voxels: central differences", "" },
      { "/folded_fraction_central_difference", "Folded fraction: central differences", "" },
      { "/folded_voxels_digital_diffeomorphism", "Voxels failing the strict finite-difference test", "" },
      { "/folded_fraction_digital_diffeomorphism", "Failing fraction: strict test", "" },
      { "/quality/min_det_j", "Smallest det J (central differences)", "" },
      { "/quality/max_det_j", "Largest det J (central differences)", "" },
      { "/min_digital_diffeomorphism_det", "Smallest stencil determinant (strict test)", "" },
      { "/non_diffeomorphic_volume", "Non-diffeomorphic volume", "" },
      { "/non_diffeomorphic_volume_units", "Its unit", "" },
      { "/mean_log_j", "Mean log det J", "" },
      { "/sd_log_j", "SDlogJ", "" },
      { "/analytic_det_j/min", "Smallest analytic det J", "" },
      { "/analytic_det_j/max", "Largest analytic det J", "" },
      { "/analytic_det_j/folded_voxels", "Folded voxels: analytic det J", "" },
      { "/jacobian_image", "det J drawn", "" },
      { "/input_kind", "Input", "" },
      { "/voxels", "Voxels", "" },
      { "/voxels_in_statistics", "Voxels in the statistics (mask)", "" },
      { "/seconds/analysis", "Time: analysis", "s" },
      { "/seconds/total", "Time: total before this page", "s" },
      { "/inputs/field", "Field or transform", "" },
      { "/inputs/reference", "Grid", "" },
      { "/inputs/mask", "Mask", "" },
      { "/version", "FoldFree version", "" } });
  const VolumeQCOptions options;
  AddSmallestJacobianSlices(page, nullptr, nullptr, jacobian, VolumeQCLandmarks{}, options);
  page.BeginSection("det J", "Over every voxel of the grid.");
  AddJacobianHistogram(page, jacobian, "det J at every voxel");
  AddDeformationSurfaces(page, jacobian, options);
  WriteQCReport(page, path, report, start, staged);
}

} // namespace foldfree
