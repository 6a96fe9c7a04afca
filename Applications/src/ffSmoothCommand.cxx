// foldfree smooth: tangent-plane smoothing (thesis Sec. 6.4.2) or implicit curvature flow of a triangle mesh.
#include "ffMeshProcessingCommands.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"
#include "ffMeshCommandSupport.h"
#include "ffMeshSmoothing.h"
#include "ffSurfaceIO.h"
#include "ffTriangleMeshTopology.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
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
  int Iterations{ 0 };
  double Lambda{ 0.0 };
  bool QualityGuard{ false };
  bool Force{ false };
};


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
  CLI::Option * iterations =
    app
      .add_option("--iterations",
                  settings.Iterations,
                  "tangent: maximum number of Gauss-Seidel sweeps (default 50); curvature-flow: number of implicit "
                  "steps (default 3)")
      ->check(CLI::Range(0, 100000));
  CLI::Option * lambda = app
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
                 "volume change, mean normal movement, iterations, timings");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "smooth",
    err,
    [&]() -> int
    {
      using Clock = std::chrono::steady_clock;
      const auto start = Clock::now();
      const bool tangent = settings.Method == "tangent";
      if (tangent && lambda->count() > 0 && !(settings.Lambda < 0.25))
      {
        std::ostringstream message;
        message << "--lambda " << settings.Lambda << ": tangent-plane smoothing needs a step length in (0, 0.25)";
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
      const TriangleMatrix triangles = surface.Triangles;
      const std::size_t loops =
        BoundaryLoops(triangles, surface.Vertices.rows(), "--mesh '" + settings.Mesh + "'").size();
      const TriangleQuality before = ComputeTriangleQuality(surface.Vertices, triangles);
      const double volumeBefore = SignedVolume(surface.Vertices, triangles);

      const auto smoothStart = Clock::now();
      SmoothingResult result;
      double stepLength = 0.0;
      int iterationLimit = 0;
      if (tangent)
      {
        TangentPlaneSmoothingOptions options;
        if (iterations->count() > 0)
        {
          options.MaximumIterations = settings.Iterations;
        }
        if (lambda->count() > 0)
        {
          options.StepLength = settings.Lambda;
        }
        options.QualityGuard = settings.QualityGuard;
        stepLength = options.StepLength;
        iterationLimit = options.MaximumIterations;
        result = TangentPlaneSmoothing(surface.Vertices, triangles, options);
      }
      else
      {
        CurvatureFlowOptions options;
        if (iterations->count() > 0)
        {
          options.Steps = settings.Iterations;
        }
        if (lambda->count() > 0)
        {
          options.StepLength = settings.Lambda;
        }
        stepLength = options.StepLength;
        iterationLimit = options.Steps;
        result = CurvatureFlowSmoothing(surface.Vertices, triangles, options);
      }
      const double smoothSeconds = SecondsSince(smoothStart);
      const TriangleQuality after = ComputeTriangleQuality(result.Vertices, triangles);
      const double volumeAfter = SignedVolume(result.Vertices, triangles);
      const double volumeChange = volumeBefore != 0.0 ? (volumeAfter - volumeBefore) / std::abs(volumeBefore) : 0.0;
      const double normalMovement = MeanNormalMovement(surface.Vertices, result.Vertices, triangles);

      TriangleSurface smoothed = surface;
      smoothed.Vertices = result.Vertices;
      StagedOutputs staged;
      WriteSurface(staged.Stage(settings.Output), smoothed);
      nlohmann::json report;
      report["command"] = "smooth";
      report["version"] = VersionString();
      report["mesh"] = settings.Mesh;
      report["method"] = settings.Method;
      report["vertices"] = surface.Vertices.rows();
      report["triangles"] = triangles.rows();
      report["boundary_loops"] = loops;
      report["lambda"] = stepLength;
      report["iteration_limit"] = iterationLimit;
      report["iterations"] = result.Iterations;
      report["quality_guard"] = tangent && settings.QualityGuard;
      report["last_relative_move"] = result.LastRelativeMove;
      report["quality_before"] = TriangleQualityJSON(before);
      report["quality_after"] = TriangleQualityJSON(after);
      report["volume_before"] = volumeBefore;
      report["volume_after"] = volumeAfter;
      report["volume_change"] = volumeChange;
      report["mean_normal_movement"] = normalMovement;
      report["seconds"] = { { "smoothing", smoothSeconds }, { "total", SecondsSince(start) } };
      if (!settings.Report.empty())
      {
        WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
      }
      staged.Commit();
      out << "foldfree smooth: " << surface.Vertices.rows() << " vertices, " << triangles.rows() << " triangles, "
          << settings.Method << ", " << result.Iterations << " iteration(s)\n"
          << std::setprecision(4) << "min angle " << before.MinimumAngle << " -> " << after.MinimumAngle
          << " deg, share under 15 deg " << before.ShareBelow15Degrees << " -> " << after.ShareBelow15Degrees
          << ", mean aspect ratio " << before.MeanAspectRatio << " -> " << after.MeanAspectRatio << "\n"
          << "volume change " << volumeChange << ", mean normal movement " << normalMovement << "\n";
      PrintWrittenFiles(out, { { "smoothed mesh", settings.Output }, { "report", settings.Report } });
      return ExitSuccess;
    });
}

} // namespace foldfree
