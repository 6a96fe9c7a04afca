// foldfree texmap: constrained texture mapping of a disk-like surface mesh (thesis Ch. 3).
#include "ffTexMapCommand.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffConstrainedReparameterization.h"
#include "ffFileExtension.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"
#include "ffIterationReport.h"
#include "ffMeshOverlayPNG.h"
#include "ffStretchMetrics.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"
#include "ffTextureFiles.h"
#include "ffTexturedSurfaceRendering.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>

namespace foldfree
{
namespace
{
struct TexMapSettings
{
  std::string Mesh;
  std::string Constraints;
  std::string Output;
  std::string Texture;
  std::string PNG;
  std::string Render;
  std::vector<double> View;
  std::string Report;
  std::string Boundary{ "circle" };
  std::string Kernel{ "tps" };
  double Tolerance{ 1e-4 };
  unsigned int MaximumIterations{ 500 };
  bool NoSubdivision{ false };
  bool Force{ false };
  bool Quiet{ false };
};

} // namespace

int
RunTexMapCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  TexMapSettings settings;
  CLI::App app{ "Texture-map a disk-like triangle mesh with interior positional constraints and no flipped triangle "
                "(thesis Ch. 3): a mean-value embedding onto a convex domain (holes filled virtually), then the\n"
                "foldover-free RBF re-parameterization with a free boundary.",
                "foldfree texmap" };
  app.add_option("--mesh", settings.Mesh, "Disk-like triangle mesh (.off .obj .ply .stl .vtp), holes allowed")
    ->required();
  app
    .add_option("--constraints",
                settings.Constraints,
                "CSV with header vertex,u,v: 0-based vertex index of --mesh, target texture coordinates in [0,1]^2")
    ->required();
  app
    .add_option("-o,--output",
                settings.Output,
                "OBJ with texture coordinates: the input vertices first and in order, "
                "added (Steiner) vertices after them")
    ->required();
  app.add_option("--texture",
                 settings.Texture,
                 "Texture image (.png .jpg .bmp .tif) the OBJ's material (OUTPUT.mtl, map_Kd) refers to, and --render "
                 "draws");
  app.add_option("--render",
                 settings.Render,
                 "Offscreen PNG of the textured mesh (--texture, else a 16 x 16 checkerboard), seen along its mean "
                 "normal; needs an X display (xvfb-run -a on a server)");
  app
    .add_option(
      "--view",
      settings.View,
      "X,Y,Z: the side --render looks from (a direction in the mesh's coordinates), instead of the mean normal")
    ->delimiter(',')
    ->expected(3);
  app.add_option(
    "--png", settings.PNG, "Picture of the parameterization: triangles, constraints (blue) and targets (red)");
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: flipped_triangles, max_constraint_residual, stretch_l2, stretch_linf, added_vertices, "
                 "iterations, the baselines' flipped triangles, timings");
  app.add_option("--boundary", settings.Boundary, "Initial convex domain of the outer boundary: circle or square")
    ->capture_default_str()
    ->check(CLI::IsMember({ "circle", "square" }));
  app
    .add_option("-k,--kernel",
                settings.Kernel,
                "Radial basis function: tps (the thesis'), biharmonic, gaussian:SIGMA, "
                "wendland:RADIUS (uv units)")
    ->capture_default_str();
  app
    .add_option("--tolerance", settings.Tolerance, "Stop when every constraint is this close to its target (uv units)")
    ->capture_default_str()
    ->check(PositiveNumber);
  app.add_option("--max-iterations", settings.MaximumIterations, "Iteration limit")
    ->capture_default_str()
    ->check(CLI::Range(1u, 100000u));
  app.add_flag(
    "--no-subdivision", settings.NoSubdivision, "Do not add Steiner vertices where the step stalls (Sec. 3.3)");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No per-iteration lines");
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "texmap",
    err,
    [&]() -> int
    {
      using Clock = std::chrono::steady_clock;
      const auto start = Clock::now();
      if (LowerCaseExtension(settings.Output) != ".obj")
      {
        throw InputError("--output '" + settings.Output + "': the output is a Wavefront .obj");
      }
      for (const auto & [path, option] :
           { std::pair<std::string, std::string>{ settings.PNG, "--png" }, { settings.Render, "--render" } })
      {
        if (!path.empty() && LowerCaseExtension(path) != ".png")
        {
          throw InputError(option + " '" + path + "': the picture is a .png");
        }
      }
      const std::string material = std::filesystem::path(settings.Output).replace_extension(".mtl").string();
      for (const auto & [path, option] :
           { std::pair<std::string, std::string>{ settings.Output, "--output" },
             { settings.PNG, "--png" },
             { settings.Render, "--render" },
             { settings.Report, "--report" },
             { settings.Texture.empty() ? std::string() : material, "--texture (the .mtl)" } })
      {
        if (!path.empty())
        {
          CheckOutputPath(path, settings.Force, option);
        }
      }
      CheckDistinctPaths(
        { settings.Mesh, settings.Constraints, settings.Texture },
        { settings.Output, settings.PNG, settings.Render, settings.Report, settings.Texture.empty() ? "" : material });
      // The texture and the display are checked before any work, so a bad one leaves nothing behind.
      TextureImage texture;
      if (!settings.Texture.empty())
      {
        texture = ReadTextureImage(settings.Texture);
      }
      if (!settings.View.empty() &&
          !(Eigen::Vector3d(settings.View[0], settings.View[1], settings.View[2]).norm() > 0.0))
      {
        throw InputError("--view: the direction must be a non-zero, finite X,Y,Z");
      }
      if (!settings.Render.empty())
      {
        std::string reason;
        if (!CanRenderOffscreen(reason))
        {
          throw InputError("--render '" + settings.Render + "': cannot render: " + reason);
        }
        if (settings.Texture.empty())
        {
          texture = CheckerboardTexture();
        }
      }
      const TriangleSurface surface = ReadSurface(settings.Mesh);
      const TextureConstraints constraints = ReadTextureConstraints(settings.Constraints);
      const TriangleMatrix triangles = surface.Triangles;
      const DiskEmbedding embedding =
        EmbedDisk(surface.Vertices,
                  triangles,
                  settings.Boundary == "square" ? ConvexBoundary::Square : ConvexBoundary::Circle,
                  "--mesh '" + settings.Mesh + "'");
      ValidateTextureConstraints(
        embedding, constraints.Vertices, constraints.Targets, "--constraints '" + settings.Constraints + "'");
      const double embedSeconds = SecondsSince(start);

      ReparameterizationOptions options;
      options.Deformation.Kernel = ParseKernelOption(settings.Kernel, "--kernel");
      options.Deformation.Tolerance = settings.Tolerance;
      options.Deformation.MaximumIterations = settings.MaximumIterations;
      options.Subdivide = !settings.NoSubdivision;
      if (!settings.Quiet)
      {
        options.Deformation.Observer = [&err](const IterationRecord & record)
        {
          std::ostringstream line;
          line << "  iteration " << std::setw(3) << record.Iteration << ": delta " << std::fixed << std::setprecision(4)
               << record.StepLength << ", constraint residual " << std::scientific << std::setprecision(3)
               << record.Residual;
          ProgressLine(err, line.str());
        };
      }
      const auto solveStart = Clock::now();
      const ReparameterizationResult result =
        ReparameterizeWithConstraints(embedding, constraints.Vertices, constraints.Targets, options);
      const double solveSeconds = SecondsSince(solveStart);
      const BaselineParameterization oneShot =
        OneShotRBFReparameterization(embedding, constraints.Vertices, constraints.Targets, options.Deformation.Kernel);
      const BaselineParameterization harmonic =
        ConstrainedHarmonicMap(embedding, constraints.Vertices, constraints.Targets);
      const StretchMetrics stretch = ComputeStretch(result.Vertices, result.UV, result.Triangles);
      const StretchMetrics initialStretch =
        ComputeStretch(surface.Vertices, embedding.UV.topRows(surface.Vertices.rows()), triangles);

      StagedOutputs staged;
      if (!settings.Texture.empty())
      {
        // map_Kd relative to the .mtl's folder, where viewers look for it.
        const std::filesystem::path folder = std::filesystem::weakly_canonical(material).parent_path();
        WriteTextureMaterial(
          staged.Stage(material),
          std::filesystem::weakly_canonical(settings.Texture).lexically_relative(folder).generic_string());
      }
      WriteTexturedOBJ(staged.Stage(settings.Output),
                       result.Vertices,
                       result.UV,
                       result.Triangles,
                       settings.Texture.empty() ? std::string() : std::filesystem::path(material).filename().string());
      if (!settings.PNG.empty())
      {
        OverlayContent content;
        content.ConstraintPositions.resize(constraints.Targets.rows(), 2);
        for (std::size_t k = 0; k < constraints.Vertices.size(); ++k)
        {
          content.ConstraintPositions.row(Eigen::Index(k)) = result.UV.row(constraints.Vertices[k]);
        }
        content.Targets = constraints.Targets;
        content.Frame.resize(4, 2);
        content.Frame << 0, 0, 1, 0, 1, 1, 0, 1;
        WriteMeshOverlayPNG(staged.Stage(settings.PNG),
                            settings.PNG,
                            OverlayView::FitTextureCoordinates(result.UV, 1024),
                            result.UV,
                            result.Triangles,
                            content);
      }
      if (!settings.Render.empty())
      {
        TriangleSurface textured;
        textured.Vertices = result.Vertices;
        textured.Triangles = result.Triangles;
        TexturedRenderingOptions rendering;
        if (!settings.View.empty())
        {
          rendering.ViewDirection = Eigen::Vector3d(settings.View[0], settings.View[1], settings.View[2]);
        }
        RenderTexturedSurfaceToPNG(textured, result.UV, texture, rendering, staged.Stage(settings.Render));
      }
      nlohmann::json report;
      report["command"] = "texmap";
      report["version"] = VersionString();
      report["mesh"] = settings.Mesh;
      report["constraints"] = settings.Constraints;
      report["vertices"] = surface.Vertices.rows();
      report["triangles"] = triangles.rows();
      report["boundary_loops"] = embedding.Loops.size();
      report["constraint_count"] = constraints.Vertices.size();
      report["kernel"] = options.Deformation.Kernel.Describe();
      report["tolerance"] = settings.Tolerance;
      report["converged"] = result.Converged;
      report["stop_reason"] = result.StopReason;
      report["flipped_triangles"] = result.FlippedTriangles;
      report["max_constraint_residual"] = result.Residual;
      report["stretch_l2"] = stretch.L2;
      report["stretch_linf"] = stretch.LInfinity;
      report["initial_stretch_l2"] = initialStretch.L2;
      report["added_vertices"] = result.AddedVertices;
      report["subdivision_rounds"] = result.SubdivisionRounds;
      report["rerouted_pairs"] = result.ReroutedPairs;
      report["anchored_boundary_vertices"] = result.AnchoredBoundaryVertices;
      report["iterations"] = result.Iterations.size();
      report["iteration_records"] = IterationRecordsJSON(result.Iterations, "residual");
      report["baselines"] = {
        { "one_shot_rbf",
          { { "flipped_triangles", oneShot.FlippedTriangles }, { "max_constraint_residual", oneShot.Residual } } },
        { "constrained_harmonic",
          { { "flipped_triangles", harmonic.FlippedTriangles }, { "max_constraint_residual", harmonic.Residual } } }
      };
      report["seconds"] = { { "embedding", embedSeconds },
                            { "solve", solveSeconds },
                            { "total", SecondsSince(start) } };
      if (!settings.Report.empty())
      {
        WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
      }
      staged.Commit();
      out << "foldfree texmap: " << surface.Vertices.rows() << " vertices, " << triangles.rows() << " triangles, "
          << embedding.Loops.size() << " boundary loop(s), " << constraints.Vertices.size() << " constraints\n"
          << (result.Converged ? "converged" : "NOT converged") << " after " << result.Iterations.size()
          << " iterations; max constraint residual " << std::setprecision(3) << result.Residual
          << ", flipped triangles " << result.FlippedTriangles << ", added vertices " << result.AddedVertices
          << ", stretch L2 " << stretch.L2 << " Linf " << stretch.LInfinity << "\n"
          << "baselines: one-shot RBF flips " << oneShot.FlippedTriangles << ", constrained harmonic flips "
          << harmonic.FlippedTriangles << "\n";
      PrintWrittenFiles(out,
                        { { "textured mesh", settings.Output },
                          { "material", settings.Texture.empty() ? std::string() : material },
                          { "picture", settings.PNG },
                          { "textured render", settings.Render },
                          { "report", settings.Report } });
      if (!result.Converged)
      {
        err << "foldfree texmap: the constraints were not all reached (largest residual " << result.Residual
            << "); the outputs are written and have " << result.FlippedTriangles << " flipped triangles\n";
        return ExitFailure;
      }
      return ExitSuccess;
    },
    settings.Constraints,
    settings.Constraints);
}

} // namespace foldfree
