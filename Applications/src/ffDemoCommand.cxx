#include "ffDemoCommand.h"
#include "ffAtomicOutputFile.h"
#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffInputError.h"
#include "ffLandmarkGridDemo.h"
#include "ffLandmarkPairTable.h"
#include "ffReportJSON.h"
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

int
RunDemo(const DemoSettings & settings,
        const LandmarkPairTable & table,
        const FoldoverFreeDeformationOptions & options,
        std::ostream & out)
{
  LandmarkGridDemoSettings demo;
  demo.GridSize = settings.GridSize;
  demo.Margin = settings.Margin;
  demo.Deformation = options;
  demo.Tolerance = settings.Tolerance;
  demo.CompareOneShot = !settings.NoOneShot;
  const LandmarkGridGeometry grid = LandmarkGridAround(table, demo);
  out << "foldfree demo: " << table.Fixed.rows() << " landmark pairs from "
      << std::filesystem::path(settings.Landmarks).filename().string() << ", " << settings.GridSize << "^"
      << table.Dimension << " = " << grid.Samples << " grid samples (spacing " << std::setprecision(4) << grid.Spacing
      << "), kernel " << options.Kernel.Describe() << "\n";
  if (!settings.Quiet)
  {
    out << " iter      step     bound    residual  min det(step)  rerouted pairs   seconds\n";
    demo.Deformation.Observer = [&out](const IterationRecord & record)
    {
      out << std::setw(5) << record.Iteration << std::fixed << std::setprecision(4) << std::setw(10)
          << record.StepLength << std::setw(10) << std::min(record.StepLengthBound, 999.0) << std::scientific
          << std::setprecision(3) << std::setw(12) << record.Residual << std::fixed << std::setprecision(4)
          << std::setw(15) << record.MinimumStepDeterminant << std::setw(16) << record.ReroutedPairs
          << std::setprecision(3) << std::setw(10) << record.Seconds << "\n"
          << std::defaultfloat;
    };
  }
  const LandmarkGridDemoResult result = DeformLandmarkGrid(table, demo);
  out << std::setprecision(4) << (result.Solve.Converged ? "converged" : "NOT converged") << " after "
      << result.Solve.Iterations.size() << " iterations (" << result.Solve.StopReason << "): landmark residual "
      << std::setprecision(3) << result.Constraints.MaximumResidual() << " (tolerance " << result.Solve.Tolerance
      << "), min det J " << result.Quality.MinimumDeterminant << " over " << result.Grid.Samples << " samples, "
      << result.Quality.Folded << " folded; " << result.Solve.ReroutedPairs << " crossing pair(s) rerouted; "
      << std::setprecision(3) << result.Seconds << " s\n";
  if (result.OneShot)
  {
    out << "one-shot " << KernelTypeName(options.Kernel.Type)
        << " RBF (single solve) on the same grid: " << result.OneShot->Folded << " folded samples ("
        << std::setprecision(3)
        << 100.0 * static_cast<double>(result.OneShot->Folded) / static_cast<double>(result.Grid.Samples)
        << " %), min det J " << result.OneShot->MinimumDeterminant << "\n";
  }
  if (!settings.Report.empty())
  {
    nlohmann::json report = ReportEnvelope("demo", VersionString());
    report["inputs"] = { { "landmarks", settings.Landmarks } };
    report["outputs"] = { { "report", settings.Report } };
    report.update(result.ToJSON());
    report["seconds"] = { { "total", result.Seconds } };
    AtomicOutputFile file(settings.Report);
    file.Stream() << report.dump(2) << "\n";
    file.Commit();
    out << "report: " << settings.Report << "\n";
  }
  return result.Solve.Converged ? ExitSuccess : ExitFailure;
}
void
AddDemoOptions(CLI::App & app, DemoSettings & settings)
{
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
}

/** The deformation options of the command line; nothing after a line on `err` for a kernel parameter that is missing
 * or does not apply. */
std::optional<FoldoverFreeDeformationOptions>
DemoDeformationOptions(const DemoSettings & settings, std::ostream & err)
{
  FoldoverFreeDeformationOptions options;
  options.Kernel.Type = ParseKernelType(settings.Kernel);
  if (options.Kernel.Type == KernelType::Gaussian)
  {
    if (!settings.Sigma)
    {
      err << "foldfree demo: --kernel gaussian needs --sigma\n";
      return std::nullopt;
    }
    options.Kernel.Parameter = *settings.Sigma;
  }
  if (options.Kernel.Type == KernelType::Wendland)
  {
    if (!settings.Support)
    {
      err << "foldfree demo: --kernel wendland needs --support\n";
      return std::nullopt;
    }
    options.Kernel.Parameter = *settings.Support;
  }
  if (settings.Sigma && options.Kernel.Type != KernelType::Gaussian)
  {
    err << "foldfree demo: --sigma applies only to --kernel gaussian\n";
    return std::nullopt;
  }
  if (settings.Support && options.Kernel.Type != KernelType::Wendland)
  {
    err << "foldfree demo: --support applies only to --kernel wendland\n";
    return std::nullopt;
  }
  options.SafetyFactor = settings.SafetyFactor;
  options.MaximumIterations = settings.MaximumIterations;
  options.RerouteCrossingPaths = !settings.NoReroute;
  return options;
}
} // namespace

int
RunDemoCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  DemoSettings settings;
  CLI::App app{ "Deform a regular grid around a landmark set with the foldover-free iteration (thesis Ch. 4) and\n"
                "report iterations, step lengths, landmark residual and min det J, against a one-shot RBF.",
                "foldfree demo" };
  AddDemoOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }

  const OutputLockScope locks;
  try
  {
    const std::optional<FoldoverFreeDeformationOptions> options = DemoDeformationOptions(settings, err);
    if (!options)
    {
      return ExitUsage;
    }
    if (!settings.Report.empty())
    {
      CheckOutputPath(settings.Report, settings.Force, "--report");
      CheckDistinctPaths({ settings.Landmarks }, { settings.Report });
    }
    const LandmarkPairTable table = ReadLandmarkPairTable(settings.Landmarks);
    CheckLandmarkFitCost(std::size_t(table.Fixed.rows()), table.Dimension, out, "demo");
    return RunDemo(settings, table, *options, out);
  }
  catch (const InputError & error)
  {
    err << "foldfree demo: error: "
        << NameLandmarkFile(WithoutLibraryInternals(error.what()), settings.Landmarks, settings.Landmarks) << "\n";
    return ExitFailure;
  }
}

} // namespace foldfree
