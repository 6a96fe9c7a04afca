// foldfree texmap: constrained texture mapping of a disk-like surface mesh (thesis Ch. 3).
#include "ffTexMapCommand.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffConstrainedReparameterization.h"
#include "ffFileExtension.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"
#include "ffConstrainedTextureMap.h"
#include "ffMeshOverlayPNG.h"
#include "ffReportJSON.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"
#include "ffTextureFiles.h"
#include "ffTexturedSurfaceRendering.h"
#include "ffVersion.h"
#ifdef FOLDFREE_HAS_VISUALIZATION
#  include "ffMeshQCReport.h"
#  include "ffQCReportSupport.h"
#endif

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
  std::string QCReport;
  std::string Boundary{ "circle" };
  std::string Kernel{ "tps" };
  double Tolerance{ 1e-4 };
  unsigned int MaximumIterations{ 500 };
  bool NoSubdivision{ false };
  bool CompareBaselines{ false };
  bool Force{ false };
  bool Quiet{ false };
};

void
AddTexMapOptions(CLI::App & app, TexMapSettings & settings)
{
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
                 "JSON report (Documentation/foldfree-report.schema.json): solve, constraints (residuals), quality "
                 "(folded triangles), stretch_l2, stretch_linf, added_vertices, timings; baselines with "
                 "--compare-baselines");
#ifdef FOLDFREE_HAS_VISUALIZATION
  app.add_option("--qc-report",
                 settings.QCReport,
                 QCReportHelp("the constraint table, the parameterization with the constraints and their targets, "
                              "the mesh coloured by each triangle's uv area ratio (needs an X display) and the ratio's "
                              "histogram"));
#endif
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
  app.add_flag("--compare-baselines",
               settings.CompareBaselines,
               "Also compute the baselines, the one-shot RBF (Tang et al. 2003) and the constrained harmonic map, and "
               "report their flipped triangles (report: baselines). Off by default: they are for comparison only");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No per-iteration lines");
}

/** Before any work: the outputs may be written and are not inputs, the texture and the display are usable. Returns
 * the texture --render draws (the checkerboard without --texture). */
TextureImage
CheckTexMapFiles(const TexMapSettings & settings, const std::string & material)
{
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
#ifdef FOLDFREE_HAS_VISUALIZATION
  CheckQCReportPath(settings.QCReport, settings.Force);
#endif
  CheckDistinctPaths({ settings.Mesh, settings.Constraints, settings.Texture },
                     { settings.Output,
                       settings.PNG,
                       settings.Render,
                       settings.Report,
                       settings.QCReport,
                       settings.Texture.empty() ? "" : material });
  // The texture and the display are checked before any work, so a bad one leaves nothing behind.
  TextureImage texture;
  if (!settings.Texture.empty())
  {
    texture = ReadTextureImage(settings.Texture);
  }
  if (!settings.View.empty() && !(Eigen::Vector3d(settings.View[0], settings.View[1], settings.View[2]).norm() > 0.0))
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
  return texture;
}

/** The OBJ (and its material), the picture of the parameterization and the textured render. */
void
WriteTexMapOutputs(const TexMapSettings & settings,
                   const std::string & material,
                   const TextureConstraints & constraints,
                   const ReparameterizationResult & result,
                   const TextureImage & texture,
                   StagedOutputs & staged)
{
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
}

/** Per triangle, its uv area over its surface area, relative to the whole mesh's (1: kept up to scale; <= 0 flipped).
 */
Eigen::VectorXd
TriangleAreaRatios(const ReparameterizationResult & map)
{
  const Eigen::Index count = map.Triangles.rows();
  Eigen::VectorXd uvArea(count);
  Eigen::VectorXd area(count);
  for (Eigen::Index t = 0; t < count; ++t)
  {
    const Eigen::RowVector2d a = map.UV.row(map.Triangles(t, 1)) - map.UV.row(map.Triangles(t, 0));
    const Eigen::RowVector2d b = map.UV.row(map.Triangles(t, 2)) - map.UV.row(map.Triangles(t, 0));
    uvArea[t] = 0.5 * (a.x() * b.y() - a.y() * b.x());
    const Eigen::Vector3d p =
      (map.Vertices.row(map.Triangles(t, 1)) - map.Vertices.row(map.Triangles(t, 0))).transpose();
    const Eigen::Vector3d q =
      (map.Vertices.row(map.Triangles(t, 2)) - map.Vertices.row(map.Triangles(t, 0))).transpose();
    area[t] = 0.5 * p.cross(q).norm();
  }
  const double scale = area.sum() / std::max(uvArea.sum(), 1e-300);
  return (uvArea.array() * scale / area.array().max(1e-300)).matrix();
}

/** The --qc-report page: verdict, summary, constraint table, the parameterization with the constraints and their
 * targets, the mesh coloured by each triangle's area ratio, the ratio's histogram. */
void
WriteTexMapQCReport(const TexMapSettings & settings,
                    const TextureConstraints & constraints,
                    const TextureMapResult & result,
                    nlohmann::json & report,
                    StagedOutputs & staged)
{
#ifdef FOLDFREE_HAS_VISUALIZATION
  if (settings.QCReport.empty())
  {
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  QCReport page("texmap", "FoldFree texmap: " + settings.Mesh);
  AddSolveSummary(
    page,
    report,
    "uv",
    { { "/vertices", "Input vertices", "" },
      { "/triangles", "Input triangles", "" },
      { "/boundary_loops", "Boundary loops", "" },
      { "/added_vertices", "Steiner vertices added", "" },
      { "/subdivision_rounds", "Subdivision rounds", "" },
      { "/stretch_l2", "Stretch L2", "" },
      { "/stretch_linf", "Stretch Linf", "" },
      { "/baselines/one_shot_rbf/flipped_triangles", "One-shot RBF: flipped triangles", "" },
      { "/baselines/constrained_harmonic/flipped_triangles", "Constrained harmonic: flipped triangles", "" },
      { "/seconds/embedding", "Time: embedding", "s" },
      { "/seconds/solve", "Time: solve", "s" },
      { "/inputs/mesh", "Mesh", "" },
      { "/inputs/constraints", "Constraints", "" } });
  const ReparameterizationResult & map = result.Map;
  const Eigen::MatrixXd reached = RowsAt(map.UV, constraints.Vertices);
  page.BeginSection("Constraints", "Each constrained vertex: its surface position, its uv target, where it ended.");
  AddConstraintTable(page,
                     VertexNames(constraints.Vertices),
                     RowsAt(map.Vertices, constraints.Vertices),
                     constraints.Targets,
                     reached,
                     ReportResiduals(report),
                     "");
  page.BeginSection("The parameterization",
                    "Texture space, v up: the triangles (flipped ones red), the constraints "
                    "where they ended (blue dots) and their targets (red rings).");
  OverlayContent content;
  content.ConstraintPositions = reached;
  content.Targets = constraints.Targets;
  content.Frame.resize(4, 2);
  content.Frame << 0, 0, 1, 0, 1, 1, 0, 1;
  const OverlayView view = OverlayView::FitTextureCoordinates(map.UV, 900);
  page.AddPicture(
    "uv",
    EncodePNG(
      RasterizeMeshOverlay(settings.QCReport, view, map.UV, map.Triangles, content), view.Width, view.Height, 3),
    nullptr);
  const Eigen::VectorXd ratios = TriangleAreaRatios(map);
  TriangleSurface surface;
  surface.Vertices = map.Vertices;
  surface.Triangles = map.Triangles;
  QCColourBar bar;
  bar.Title = "uv area ratio";
  AddFaceValueRenders(page, { surface }, { ratios }, { "the mesh" }, bar);
  AddValueHistogram(page,
                    ratios,
                    "uv area / surface area of every triangle, relative to the whole mesh's",
                    "area ratio",
                    0.0,
                    "flipped below 0");
  WriteQCReport(page, settings.QCReport, report, start, staged);
#else
  (void)settings, (void)constraints, (void)result, (void)report, (void)staged;
#endif
}

void
PrintTexMapSummary(const TextureMapResult & result, std::size_t constraints, std::ostream & out)
{
  const ReparameterizationResult & map = result.Map;
  out << "foldfree texmap: " << result.InputVertices << " vertices, " << result.InputTriangles << " triangles, "
      << result.BoundaryLoops << " boundary loop(s), " << constraints << " constraints\n"
      << (map.Converged ? "converged" : "NOT converged") << " after " << map.Iterations.size()
      << " iterations; max constraint residual " << std::setprecision(3) << map.Residual << ", flipped triangles "
      << map.FlippedTriangles << ", added vertices " << map.AddedVertices << ", stretch L2 " << result.Stretch.L2
      << " Linf " << result.Stretch.LInfinity << "\n";
  if (result.OneShot && result.Harmonic)
  {
    out << "baselines: one-shot RBF flips " << result.OneShot->FlippedTriangles << ", constrained harmonic flips "
        << result.Harmonic->FlippedTriangles << "\n";
  }
}

int
RunTexMap(const TexMapSettings & settings, std::ostream & out, std::ostream & err)
{
  const auto start = std::chrono::steady_clock::now();
  const std::string material = std::filesystem::path(settings.Output).replace_extension(".mtl").string();
  const TextureImage texture = CheckTexMapFiles(settings, material);
  const TriangleSurface surface = ReadSurface(settings.Mesh);
  const TextureConstraints constraints = ReadTextureConstraints(settings.Constraints);

  TextureMapSettings mapping;
  mapping.Boundary = settings.Boundary == "square" ? ConvexBoundary::Square : ConvexBoundary::Circle;
  mapping.Reparameterization.Deformation.Kernel = ParseKernelOption(settings.Kernel, "--kernel");
  mapping.Reparameterization.Deformation.Tolerance = settings.Tolerance;
  mapping.Reparameterization.Deformation.MaximumIterations = settings.MaximumIterations;
  mapping.Reparameterization.Subdivide = !settings.NoSubdivision;
  mapping.CompareBaselines = settings.CompareBaselines;
  mapping.MeshContext = "--mesh '" + settings.Mesh + "'";
  mapping.ConstraintsContext = "--constraints '" + settings.Constraints + "'";
  if (!settings.Quiet)
  {
    mapping.Reparameterization.Deformation.Observer = [&err](const IterationRecord & record)
    {
      std::ostringstream line;
      line << "  iteration " << std::setw(3) << record.Iteration << ": delta " << std::fixed << std::setprecision(4)
           << record.StepLength << ", constraint residual " << std::scientific << std::setprecision(3)
           << record.Residual;
      ProgressLine(err, line.str());
    };
  }
  const TextureMapResult result = ComputeConstrainedTextureMap(
    surface.Vertices, surface.Triangles, constraints.Vertices, constraints.Targets, mapping);

  StagedOutputs staged;
  WriteTexMapOutputs(settings, material, constraints, result.Map, texture, staged);
  nlohmann::json report = ReportEnvelope("texmap", VersionString());
  report["inputs"] = { { "mesh", settings.Mesh },
                       { "constraints", settings.Constraints },
                       { "texture",
                         settings.Texture.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Texture) } };
  report.update(result.ToJSON());
  report["outputs"] = nlohmann::json::object();
  for (const auto & [key, path] : { std::pair<const char *, std::string>{ "mesh", settings.Output },
                                    { "material", settings.Texture.empty() ? std::string() : material },
                                    { "png", settings.PNG },
                                    { "render", settings.Render },
                                    { "report", settings.Report } })
  {
    report["outputs"][key] = path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
  }
  report["seconds"] = { { "embedding", result.EmbeddingSeconds },
                        { "solve", result.SolveSeconds },
                        { "baselines", result.BaselineSeconds },
                        { "total", SecondsSince(start) } };
  WriteTexMapQCReport(settings, constraints, result, report, staged);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintTexMapSummary(result, constraints.Vertices.size(), out);
  PrintWrittenFiles(out,
                    { { "textured mesh", settings.Output },
                      { "material", settings.Texture.empty() ? std::string() : material },
                      { "picture", settings.PNG },
                      { "textured render", settings.Render },
                      { "report", settings.Report },
                      { "QC report", settings.QCReport } });
  if (!result.Map.Converged)
  {
    err << "foldfree texmap: the constraints were not all reached (largest residual " << result.Map.Residual
        << "); the outputs are written and have " << result.Map.FlippedTriangles << " flipped triangles\n";
    return ExitFailure;
  }
  return ExitSuccess;
}

} // namespace

int
RunTexMapCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  TexMapSettings settings;
  CLI::App app{ "Texture-map a disk-like triangle mesh with interior positional constraints and no flipped triangle "
                "(thesis Ch. 3): a mean-value embedding onto a convex domain (holes filled virtually), then the\n"
                "foldover-free RBF re-parameterization with a free boundary.",
                "foldfree texmap" };
  AddTexMapOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "texmap", err, [&]() -> int { return RunTexMap(settings, out, err); }, settings.Constraints, settings.Constraints);
}

} // namespace foldfree
