// foldfree smooth: tangent-plane smoothing (thesis Sec. 6.4.2) or implicit curvature flow of a triangle mesh.
#include "ffMeshProcessingCommands.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"
#include "ffMeshCommandSupport.h"
#include "ffMeshPairProcessing.h"
#include "ffReportJSON.h"
#include "ffSurfaceIO.h"
#include "ffTriangleMeshTopology.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

namespace foldfree
{
namespace
{
struct SmoothSettings
{
  std::string Mesh;
  std::string Output;
  std::string Report;
  std::string Method{ "tangent" };
  std::optional<int> Iterations;
  std::optional<double> Lambda;
  bool QualityGuard{ false };
  bool Force{ false };
};


void
AddSmoothOptions(CLI::App & app, SmoothSettings & settings)
{
  app.add_option("--mesh", settings.Mesh, "Triangle mesh (.off .obj .ply .stl .vtp), a 2-manifold (closed or not)")
    ->required();
  app
    .add_option("-o,--output", settings.Output, "Smoothed mesh (.off .obj .ply .stl .vtp), same vertices and triangles")
    ->required();
  app
    .add_option(
      "--method", settings.Method, "tangent (tangent-plane smoothing) or curvature-flow (implicit mean-curvature flow)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "tangent", "curvature-flow" }));
  app
    .add_option("--iterations",
                settings.Iterations,
                "tangent: maximum number of Gauss-Seidel sweeps (default 50); curvature-flow: number of implicit "
                "steps (default 3)")
    ->check(CLI::Range(0, 100000));
  app
    .add_option("--lambda",
                settings.Lambda,
                "Step length: tangent in (0, 0.25) (default 0.2); curvature-flow > 0, in units "
                "of (mean edge length)^2 (default 1)")
    ->check(PositiveNumber);
  app.add_flag("--quality-guard",
               settings.QualityGuard,
               "tangent: halve or skip a move that would lower the smallest angle of the triangles around the vertex "
               "or turn one of them more than 60 degrees (no flips, the worst angle never gets worse; slower to "
               "improve a badly jittered mesh)");
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: triangle quality before and after (min angle, share under 15 degrees, aspect ratio), "
                 "volume change, mean normal movement, iteration_count, timings");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
}

int
RunSmooth(const SmoothSettings & settings, std::ostream & out)
{
  const auto start = std::chrono::steady_clock::now();
  const bool tangent = settings.Method == "tangent";
  if (tangent && settings.Lambda && !(*settings.Lambda < 0.25))
  {
    std::ostringstream message;
    message << "--lambda " << *settings.Lambda << ": tangent-plane smoothing needs a step length in (0, 0.25)";
    throw InputError(message.str());
  }
  for (const auto & [path, option] :
       { std::pair<std::string, std::string>{ settings.Output, "--output" }, { settings.Report, "--report" } })
  {
    if (!path.empty())
    {
      CheckOutputPath(path, settings.Force, option);
    }
  }
  CheckDistinctPaths({ settings.Mesh }, { settings.Output, settings.Report });
  const TriangleSurface surface = ReadSurface(settings.Mesh);
  const std::size_t loops =
    BoundaryLoops(surface.Triangles, surface.Vertices.rows(), "--mesh '" + settings.Mesh + "'").size();
  const TriangleMeshSmoothing result = SmoothTriangleMesh(
    surface.Vertices, surface.Triangles, { tangent, settings.Iterations, settings.Lambda, settings.QualityGuard });

  TriangleSurface smoothed = surface;
  smoothed.Vertices = result.Smoothing.Vertices;
  StagedOutputs staged;
  WriteSurface(staged.Stage(settings.Output), smoothed);
  nlohmann::json report = ReportEnvelope("smooth", VersionString());
  report["inputs"] = { { "mesh", settings.Mesh } };
  report["vertices"] = surface.Vertices.rows();
  report["triangles"] = surface.Triangles.rows();
  report["boundary_loops"] = loops;
  report.update(result.ToJSON());
  report["outputs"] = { { "mesh", settings.Output },
                        { "report",
                          settings.Report.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Report) } };
  report["seconds"] = { { "smoothing", result.Seconds }, { "total", SecondsSince(start) } };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  out << "foldfree smooth: " << surface.Vertices.rows() << " vertices, " << surface.Triangles.rows() << " triangles, "
      << settings.Method << ", " << result.Smoothing.Iterations << " iteration(s)\n"
      << std::setprecision(4) << "min angle " << result.Before.MinimumAngle << " -> " << result.After.MinimumAngle
      << " deg, share under 15 deg " << result.Before.ShareBelow15Degrees << " -> " << result.After.ShareBelow15Degrees
      << ", mean aspect ratio " << result.Before.MeanAspectRatio << " -> " << result.After.MeanAspectRatio << "\n"
      << "volume change " << result.VolumeChange << ", mean normal movement " << result.MeanNormalMovement << "\n";
  PrintWrittenFiles(out, { { "smoothed mesh", settings.Output }, { "report", settings.Report } });
  return ExitSuccess;
}

} // namespace

int
RunSmoothCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  SmoothSettings settings;
  CLI::App app{ "Smooth a triangle mesh: tangent-plane smoothing (thesis Sec. 6.4.2, Eq. 6.8-6.9), which slides the "
                "vertices within their tangent planes to reshape skinny triangles, or the implicit mean-curvature "
                "flow of Desbrun et al. 1999 (moves vertices along the normal; shrinks closed meshes). Boundary "
                "vertices stay fixed.",
                "foldfree smooth" };
  AddSmoothOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors("smooth", err, [&]() -> int { return RunSmooth(settings, out); });
}

} // namespace foldfree
