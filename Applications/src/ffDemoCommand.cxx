#include "ffDemoCommand.h"
#include "ffAtomicOutputFile.h"
#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffInputError.h"
#include "ffLandmarkPairTable.h"
#include "ffOneShotDeformation.h"
#include "ffRegularGrid.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <optional>

namespace foldfree
{
namespace
{
struct DemoSettings
{
  std::string Landmarks{ DataDirectory() + "/Landmarks/demo-swap-3d.csv" };
  int GridSize{ 41 };
  double Margin{ 10.0 };
  std::string Kernel{ "biharmonic" };
  std::optional<double> Sigma;
  std::optional<double> Support;
  double SafetyFactor{ 0.9 };
  std::optional<double> Tolerance;
  unsigned int MaximumIterations{ 100 };
  bool NoReroute{ false };
  bool NoOneShot{ false };
  std::string Report;
  bool Force{ false };
  bool Quiet{ false };
};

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

template <unsigned int VDimension>
int
RunDemo(const DemoSettings & settings,
        const LandmarkPairTable & table,
        FoldoverFreeDeformationOptions options,
        std::ostream & out)
{
  const auto start = std::chrono::steady_clock::now();
  double spacing = 1.0;
  const PointMatrix<VDimension> grid =
    GridAroundLandmarks<VDimension>(table, settings.Margin, settings.GridSize, spacing);
  const PointMatrix<VDimension> source = table.FixedPoints<VDimension>();
  const PointMatrix<VDimension> target = table.MovingPoints<VDimension>();
  // DESIGN.md: the default tolerance is 1e-3 of the sample spacing.
  options.Tolerance = settings.Tolerance.value_or(1e-3 * spacing);

  out << "foldfree demo: " << source.rows() << " landmark pairs from "
      << std::filesystem::path(settings.Landmarks).filename().string() << ", " << settings.GridSize << "^" << VDimension
      << " = " << grid.rows() << " grid samples (spacing " << std::setprecision(4) << spacing << "), kernel "
      << options.Kernel.Describe() << "\n";
  if (!settings.Quiet)
  {
    out << " iter      step     bound    residual  min det(step)  rerouted pairs   seconds\n";
    options.Observer = [&out](const IterationRecord & record)
    {
      out << std::setw(5) << record.Iteration << std::fixed << std::setprecision(4) << std::setw(10)
          << record.StepLength << std::setw(10) << std::min(record.StepLengthBound, 999.0) << std::scientific
          << std::setprecision(3) << std::setw(12) << record.Residual << std::fixed << std::setprecision(4)
          << std::setw(15) << record.MinimumStepDeterminant << std::setw(16) << record.ReroutedPairs
          << std::setprecision(3) << std::setw(10) << record.Seconds << "\n"
          << std::defaultfloat;
    };
  }
  const DeformationResult<VDimension> result = DeformFoldoverFree<VDimension>(grid, source, target, options);
  // Residual measured by evaluating the composite map at the landmarks, not from the solver's bookkeeping.
  const double mappedResidual = (result.Map.TransformPoints(source) - target).rowwise().norm().maxCoeff();
  // The solver refuses a step with det <= 0, so anything not finite here would be a fold.
  const Eigen::Index folded = (!result.LogJacobianDeterminant.array().isFinite()).count();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  out << std::setprecision(4) << (result.Converged ? "converged" : "NOT converged") << " after "
      << result.Iterations.size() << " iterations (" << result.StopReason << "): landmark residual "
      << std::setprecision(3) << mappedResidual << " (tolerance " << options.Tolerance << "), min det J "
      << result.MinimumJacobianDeterminant() << " over " << grid.rows() << " samples, " << folded << " folded; "
      << result.ReroutedPairs << " crossing pair(s) rerouted; " << std::setprecision(3) << seconds << " s\n";

  nlohmann::json report;
  report["command"] = "demo";
  report["landmarks"] = settings.Landmarks;
  report["dimension"] = VDimension;
  report["landmark_pairs"] = source.rows();
  report["samples"] = grid.rows();
  report["grid_spacing"] = spacing;
  report["kernel"] = { { "type", std::string(KernelTypeName(options.Kernel.Type)) },
                       { "parameter", options.Kernel.Parameter } };
  report["safety_factor"] = options.SafetyFactor;
  report["tolerance"] = options.Tolerance;
  report["converged"] = result.Converged;
  report["stop_reason"] = result.StopReason;
  report["residual"] = mappedResidual;
  report["min_det_j"] = result.MinimumJacobianDeterminant();
  report["folded_samples"] = folded;
  report["rerouted_pairs"] = result.ReroutedPairs;
  report["seconds"] = seconds;
  nlohmann::json iterations = nlohmann::json::array();
  for (const IterationRecord & record : result.Iterations)
  {
    iterations.push_back({ { "iteration", record.Iteration },
                           { "step_length", record.StepLength },
                           { "step_length_bound", record.StepLengthBound },
                           { "residual", record.Residual },
                           { "min_step_det", record.MinimumStepDeterminant },
                           { "rerouted_pairs", record.ReroutedPairs },
                           { "seconds", record.Seconds } });
  }
  report["iterations"] = iterations;

  if (!settings.NoOneShot)
  {
    const Eigen::VectorXd oneShot = OneShotJacobianDeterminants<VDimension>(source, target, options.Kernel, grid);
    const Eigen::Index oneShotFolded = (oneShot.array() <= 0.0).count();
    out << "one-shot " << KernelTypeName(options.Kernel.Type)
        << " RBF (single solve) on the same grid: " << oneShotFolded << " folded samples (" << std::setprecision(3)
        << 100.0 * static_cast<double>(oneShotFolded) / static_cast<double>(grid.rows()) << " %), min det J "
        << oneShot.minCoeff() << "\n";
    report["one_shot"] = { { "folded_samples", oneShotFolded }, { "min_det_j", oneShot.minCoeff() } };
  }

  if (!settings.Report.empty())
  {
    AtomicOutputFile file(settings.Report);
    file.Stream() << report.dump(2) << "\n";
    file.Commit();
    out << "report: " << settings.Report << "\n";
  }
  return result.Converged ? ExitSuccess : ExitFailure;
}
} // namespace

int
RunDemoCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  DemoSettings settings;
  CLI::App app{ "Deform a regular grid around a landmark set with the foldover-free iteration (thesis Ch. 4) and\n"
                "report iterations, step lengths, landmark residual and min det J, against a one-shot RBF.",
                "foldfree demo" };
  app
    .add_option("-l,--landmarks",
                settings.Landmarks,
                "Landmark pair CSV: header fixed_x,fixed_y[,fixed_z],moving_x,moving_y[,moving_z][,label]; the "
                "fixed points are moved onto the moving points")
    ->default_str("the bundled Data/Landmarks/demo-swap-3d.csv")
    ->check(CLI::ExistingFile);
  app.add_option("--grid-size", settings.GridSize, "Grid points per axis")
    ->capture_default_str()
    ->check(CLI::Range(2, 401));
  app.add_option("--margin", settings.Margin, "Grid extent beyond the landmarks' bounding box, in landmark units")
    ->capture_default_str()
    ->check(NonNegativeNumber);
  app
    .add_option(
      "-k,--kernel", settings.Kernel, "Radial basis function: tps (r^2 log r), biharmonic (r), gaussian, wendland")
    ->capture_default_str()
    ->check(CLI::IsMember({ "tps", "biharmonic", "r", "gaussian", "wendland" }));
  app
    .add_option("--sigma", settings.Sigma, "Gaussian width sigma, in landmark units (required with --kernel gaussian)")
    ->check(PositiveNumber);
  app
    .add_option(
      "--support", settings.Support, "Wendland C2 support radius, in landmark units (required with --kernel wendland)")
    ->check(PositiveNumber);
  app.add_option("--safety-factor", settings.SafetyFactor, "s in delta = min(1, s * bound) (Eq. 4.15), in (0, 1)")
    ->capture_default_str()
    ->check(CLI::Range(1e-6, 0.999999));
  app
    .add_option("--tolerance",
                settings.Tolerance,
                "Stop when every landmark is this close to its target (default: 1e-3 of the grid spacing)")
    ->check(PositiveNumber);
  app.add_option("--max-iterations", settings.MaximumIterations, "Iteration limit")
    ->capture_default_str()
    ->check(CLI::Range(1u, 100000u));
  app.add_flag("--no-reroute",
               settings.NoReroute,
               "Do not reroute crossing landmark paths (the thesis' behaviour: may stop short of the targets)");
  app.add_flag("--no-one-shot", settings.NoOneShot, "Skip the comparison with a one-shot RBF");
  app.add_option("-r,--report", settings.Report, "Write a JSON report (iterations, residual, det J) to this file");
  app.add_flag("-f,--force", settings.Force, "Overwrite an existing report file");
  app.add_flag("-q,--quiet", settings.Quiet, "Do not print one line per iteration");

  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }

  const OutputLockScope locks;
  try
  {
    FoldoverFreeDeformationOptions options;
    options.Kernel.Type = ParseKernelType(settings.Kernel);
    if (options.Kernel.Type == KernelType::Gaussian)
    {
      if (!settings.Sigma)
      {
        err << "foldfree demo: --kernel gaussian needs --sigma\n";
        return ExitUsage;
      }
      options.Kernel.Parameter = *settings.Sigma;
    }
    if (options.Kernel.Type == KernelType::Wendland)
    {
      if (!settings.Support)
      {
        err << "foldfree demo: --kernel wendland needs --support\n";
        return ExitUsage;
      }
      options.Kernel.Parameter = *settings.Support;
    }
    if (settings.Sigma && options.Kernel.Type != KernelType::Gaussian)
    {
      err << "foldfree demo: --sigma applies only to --kernel gaussian\n";
      return ExitUsage;
    }
    if (settings.Support && options.Kernel.Type != KernelType::Wendland)
    {
      err << "foldfree demo: --support applies only to --kernel wendland\n";
      return ExitUsage;
    }
    options.SafetyFactor = settings.SafetyFactor;
    options.MaximumIterations = settings.MaximumIterations;
    options.RerouteCrossingPaths = !settings.NoReroute;
    if (!settings.Report.empty())
    {
      CheckOutputPath(settings.Report, settings.Force, "--report");
      CheckDistinctPaths({ settings.Landmarks }, { settings.Report });
    }
    const LandmarkPairTable table = ReadLandmarkPairTable(settings.Landmarks);
    CheckLandmarkFitCost(std::size_t(table.Fixed.rows()), table.Dimension, out, "demo");
    if (table.Dimension == 2)
    {
      return RunDemo<2>(settings, table, options, out);
    }
    return RunDemo<3>(settings, table, options, out);
  }
  catch (const InputError & error)
  {
    err << "foldfree demo: error: "
        << NameLandmarkFile(WithoutLibraryInternals(error.what()), settings.Landmarks, settings.Landmarks) << "\n";
    return ExitFailure;
  }
}

} // namespace foldfree
