// foldfree deform2d: topology-preserving deformation of a 2-D image, mesh or shape (thesis Ch. 5).
#include "ffDeform2DCommand.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffFileExtension.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffMeshOverlayPNG.h"
#include "ffPlanarConstraintFile.h"
#include "ffPlanarDeformation.h"
#include "ffPlanarImageWarp.h"
#include "ffReportJSON.h"
#include "ffSurfaceIO.h"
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
#include <sstream>

namespace foldfree
{
namespace
{
struct Deform2DSettings
{
  std::string Image;
  std::string Mesh;
  std::string Shape;
  std::string Constraints;
  std::string Output;
  std::string Report;
  std::string QCReport;
  std::string PNG;
  double Step{ 8.0 };
  std::string Bound{ "rotation-stretch" };
  double MinimumStretch{ 0.5 };
  double MaximumStretch{ 2.0 };
  double MaximumRotation{ 180.0 };
  double MinimumDeterminant{ 0.1 };
  double MaximumDeterminant{ 10.0 };
  double Tolerance{ 0.0 };
  unsigned int MaximumIterations{ 300 };
  std::string Interpolation;
  double Background{ 0.0 };
  bool NoFinish{ false };
  bool CompareBaselines{ false };
  bool Force{ false };
  bool Quiet{ false };
};

// The solver's options from the command line, the bounds checked before any work, with the option names.
ShapeDeformationOptions
SolverOptions(const Deform2DSettings & settings)
{
  ShapeDeformationOptions options;
  options.Bound = settings.Bound == "alpha" ? LocalStepBound::AlphaScaling : LocalStepBound::RotationAndStretch;
  options.RotationStretch.MinimumStretch = settings.MinimumStretch;
  options.RotationStretch.MaximumStretch = settings.MaximumStretch;
  options.RotationStretch.MaximumRotation = settings.MaximumRotation * M_PI / 180.0;
  options.MinimumDeterminant = settings.MinimumDeterminant;
  options.MaximumDeterminant = settings.MaximumDeterminant;
  options.MaximumIterations = settings.MaximumIterations;
  options.FinishWithRBF = !settings.NoFinish;
  if (!(settings.MinimumStretch > 0.0 && settings.MinimumStretch <= 1.0) || !(settings.MaximumStretch >= 1.0))
  {
    throw InputError("--min-stretch / --max-stretch: need 0 < min <= 1 <= max");
  }
  if (!(settings.MaximumRotation >= 0.0 && settings.MaximumRotation <= 180.0))
  {
    throw InputError("--max-rotation: degrees in [0, 180]");
  }
  if (!(settings.MinimumDeterminant > 0.0 && settings.MinimumDeterminant <= 1.0) ||
      !(settings.MaximumDeterminant >= 1.0))
  {
    throw InputError("--min-det / --max-det: need 0 < min <= 1 <= max");
  }
  return options;
}

// What deform2d deforms: a planar mesh, or an image (its grid or its shape) and the mesh of its domain.
struct Deform2DDomain
{
  std::string Option;
  std::string Path;
  PlanarMesh Mesh;
  bool Reversed{ false };
  PlanarImage::Pointer Image;
  ImageInformation Information;
};

Deform2DDomain
ReadDomain(const Deform2DSettings & settings)
{
  Deform2DDomain domain;
  domain.Path = !settings.Mesh.empty() ? settings.Mesh : (settings.Image.empty() ? settings.Shape : settings.Image);
  domain.Option = !settings.Mesh.empty() ? "--mesh" : (settings.Image.empty() ? "--shape" : "--image");
  if (!settings.Mesh.empty())
  {
    const std::string extension = LowerCaseExtension(settings.Output);
    if (extension != ".obj" && extension != ".off" && extension != ".ply" && extension != ".vtp" && extension != ".stl")
    {
      throw InputError("--output '" + settings.Output + "': a --mesh deforms into a mesh (.obj .off .ply .vtp .stl)");
    }
    const TriangleSurface surface = ReadSurface(settings.Mesh);
    domain.Mesh =
      PlanarMeshFromSurface(surface.Vertices, surface.Triangles, "--mesh '" + settings.Mesh + "'", domain.Reversed);
    return domain;
  }
  domain.Information = ReadImageInformation(domain.Path, domain.Option);
  if (domain.Information.Dimension != 2)
  {
    throw InputError(domain.Option + " '" + domain.Path + "': a 2-D image is needed, this one is " +
                     std::to_string(domain.Information.Dimension) + "-D");
  }
  domain.Image = ReadImage<PlanarImage>(domain.Path, domain.Option);
  domain.Mesh = TriangulatePlanarImage(
    domain.Image, !settings.Shape.empty(), settings.Step, domain.Option + " '" + domain.Path + "'");
  return domain;
}

// The deformed mesh (with the input's orientation), or the deformed image, staged; returns the image.
PlanarImage::Pointer
WriteDeformed(StagedOutputs & staged,
              const Deform2DSettings & settings,
              const Deform2DDomain & domain,
              const ShapeDeformationResult & result,
              PlanarInterpolation interpolation)
{
  if (!domain.Image)
  {
    TriangleSurface deformed;
    deformed.Vertices = PointMatrix<3>::Zero(result.Positions.rows(), 3);
    deformed.Vertices.leftCols(2) = result.Positions;
    deformed.Triangles = result.Triangles;
    if (domain.Reversed)
    {
      deformed.Triangles.col(1).swap(deformed.Triangles.col(2));
    }
    WriteSurface(staged.Stage(settings.Output), deformed);
    return nullptr;
  }
  const PlanarImage::Pointer warped = WarpPlanarImage(domain.Image, result, interpolation, settings.Background);
  WriteImage<2>(warped.GetPointer(), staged.Stage(settings.Output), domain.Information, settings.Output);
  return warped;
}

// The deformed mesh and the constraints, over the deformed image (or framed on the mesh).
void
WriteDeform2DPicture(StagedOutputs & staged,
                     const std::string & path,
                     const PlanarDeformationResult & deformation,
                     const PlanarImage * warped)
{
  const ShapeDeformationResult & result = deformation.Deformation;
  OverlayView view;
  OverlayContent content;
  if (warped)
  {
    const auto size = warped->GetLargestPossibleRegion().GetSize();
    view.Width = int(size[0]);
    view.Height = int(size[1]);
    content.Background = GreyBytes(warped);
  }
  else
  {
    const Eigen::RowVector2d low = result.Positions.colwise().minCoeff();
    const Eigen::RowVector2d high = result.Positions.colwise().maxCoeff();
    const double extent = std::max((high - low).maxCoeff(), 1e-12) * 1.05;
    view.Width = view.Height = 1024;
    view.Origin = 0.5 * (low + high) - Eigen::RowVector2d::Constant(0.5 * extent);
    view.Scale = 1023.0 / extent;
    view.FlipY = true;
  }
  const std::vector<int> & vertices = deformation.ConstraintVertices;
  content.ConstraintPositions.resize(Eigen::Index(vertices.size()), 2);
  for (std::size_t k = 0; k < vertices.size(); ++k)
  {
    content.ConstraintPositions.row(Eigen::Index(k)) = result.Positions.row(vertices[k]);
  }
  content.Targets = deformation.Targets;
  WriteMeshOverlayPNG(staged.Stage(path), path, view, result.Positions, result.Triangles, content);
}

/** The --qc-report page: verdict, summary, constraint table, the mesh before and after (over the image and the
 * deformed image for --image), the histogram of each triangle's area ratio. */
void
WriteDeform2DQCReport(const Deform2DSettings & settings,
                      const Deform2DDomain & domain,
                      const PlanarDeformationResult & deformation,
                      const PlanarImage * warped,
                      nlohmann::json & report,
                      StagedOutputs & staged)
{
#ifdef FOLDFREE_HAS_VISUALIZATION
  if (settings.QCReport.empty())
  {
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  const ShapeDeformationResult & result = deformation.Deformation;
  QCReport page("deform2d", "FoldFree deform2d: " + domain.Path);
  const std::string unit = report.value(nlohmann::json::json_pointer("/solve/unit"), std::string());
  AddSolveSummary(
    page,
    report,
    unit,
    { { "/vertices", "Input vertices", "" },
      { "/triangles", "Triangles", "" },
      { "/added_vertices", "Steiner vertices added", "" },
      { "/bound", "Local step bound", "" },
      { "/local_global_iterations", "Local/global iterations", "" },
      { "/finishing_iterations", "RBF finishing iterations", "" },
      { "/baselines/arap/flipped_triangles", "ARAP: flipped triangles", "" },
      { "/baselines/eigenvalue_clamping/flipped_triangles", "Eigenvalue clamping: flipped triangles", "" },
      { "/seconds/solve", "Time: solve", "s" },
      { "/seconds/warp", "Time: warp", "s" },
      { "/inputs/image", "Image", "" },
      { "/inputs/mesh", "Mesh", "" },
      { "/inputs/shape", "Shape", "" },
      { "/inputs/constraints", "Constraints file", "" } });
  const Eigen::MatrixXd from = RowsAt(result.RestVertices, deformation.ConstraintVertices);
  const Eigen::MatrixXd reached = RowsAt(result.Positions, deformation.ConstraintVertices);
  page.BeginSection("Constraints", "Each constrained point: where it was, its target, where it ended.");
  AddConstraintTable(page,
                     VertexNames(deformation.ConstraintVertices),
                     from,
                     deformation.Targets,
                     reached,
                     ReportResiduals(report),
                     unit);
  // One frame for both pictures: the image's pixels, or the box of the rest and the deformed mesh.
  OverlayView view;
  OverlayContent before;
  OverlayContent after;
  if (warped != nullptr && domain.Image)
  {
    const auto size = warped->GetLargestPossibleRegion().GetSize();
    view.Width = int(size[0]);
    view.Height = int(size[1]);
    before.Background = GreyBytes(domain.Image.GetPointer());
    after.Background = GreyBytes(warped);
  }
  else
  {
    const Eigen::RowVector2d low =
      result.RestVertices.colwise().minCoeff().cwiseMin(result.Positions.colwise().minCoeff());
    const Eigen::RowVector2d high =
      result.RestVertices.colwise().maxCoeff().cwiseMax(result.Positions.colwise().maxCoeff());
    const double extent = std::max((high - low).maxCoeff(), 1e-12) * 1.05;
    view.Width = view.Height = 800;
    view.Origin = 0.5 * (low + high) - Eigen::RowVector2d::Constant(0.5 * extent);
    view.Scale = 799.0 / extent;
    view.FlipY = true;
  }
  before.ConstraintPositions = from;
  before.Targets = deformation.Targets;
  after.ConstraintPositions = reached;
  after.Targets = deformation.Targets;
  QCView pair;
  pair.Title = "the mesh before and after (flipped triangles red; constraints blue, targets red rings)";
  pair.Before = EncodePNG(RasterizeMeshOverlay(settings.QCReport, view, result.RestVertices, result.Triangles, before),
                          view.Width,
                          view.Height,
                          3);
  pair.After = EncodePNG(RasterizeMeshOverlay(settings.QCReport, view, result.Positions, result.Triangles, after),
                         view.Width,
                         view.Height,
                         3);
  page.BeginSection("Before and after");
  page.AddViews(domain.Image ? "over the input image and the deformed image" : "", { pair }, nullptr);
  Eigen::VectorXd ratios(result.Triangles.rows());
  for (Eigen::Index t = 0; t < result.Triangles.rows(); ++t)
  {
    auto area = [&](const PointMatrix<2> & p)
    {
      const Eigen::RowVector2d a = p.row(result.Triangles(t, 1)) - p.row(result.Triangles(t, 0));
      const Eigen::RowVector2d b = p.row(result.Triangles(t, 2)) - p.row(result.Triangles(t, 0));
      return 0.5 * (a.x() * b.y() - a.y() * b.x());
    };
    ratios[t] = area(result.Positions) / area(result.RestVertices);
  }
  AddValueHistogram(page, ratios, "Deformed / rest area of every triangle", "area ratio", 0.0, "flipped below 0");
  WriteQCReport(page, settings.QCReport, report, start, staged);
#else
  (void)settings, (void)domain, (void)deformation, (void)warped, (void)report, (void)staged;
#endif
}

void
PrintDeform2DSummary(std::ostream & out, const Deform2DSettings & settings, const PlanarDeformationResult & deformation)
{
  const ShapeDeformationResult & result = deformation.Deformation;
  out << "foldfree deform2d: " << deformation.MeshVertices << " vertices, " << deformation.MeshTriangles
      << " triangles, " << deformation.ConstraintVertices.size() << " constraints\n"
      << (result.Converged ? "converged" : "NOT converged") << " after " << result.LocalGlobalIterations
      << " local/global + " << result.FinishingIterations << " RBF iterations; max constraint residual "
      << std::setprecision(3) << result.Residual << ", flipped triangles " << result.Distortion.FlippedTriangles
      << ", mean condition number " << result.Distortion.MeanConditionNumber << "\n";
  if (deformation.Baselines)
  {
    out << "baselines: ARAP flips " << deformation.Baselines->ARAP.FlippedTriangles << ", eigenvalue clamping flips "
        << deformation.Baselines->EigenvalueClamping.FlippedTriangles << "\n";
  }
  PrintWrittenFiles(out,
                    { { "deformed", settings.Output },
                      { "picture", settings.PNG },
                      { "report", settings.Report },
                      { "QC report", settings.QCReport } });
}

nlohmann::json
PathOrNull(const std::string & path)
{
  return path.empty() ? nlohmann::json() : nlohmann::json(path);
}

// The command's work once the options parsed: check, read the domain and the constraints, deform, write.
int
Deform2D(const Deform2DSettings & settings, std::ostream & out, std::ostream & err)
{
  const auto start = std::chrono::steady_clock::now();
  if (!settings.PNG.empty() && LowerCaseExtension(settings.PNG) != ".png")
  {
    throw InputError("--png '" + settings.PNG + "': the picture is a .png");
  }
  for (const auto & [path, option] : { std::pair<std::string, std::string>{ settings.Output, "--output" },
                                       { settings.PNG, "--png" },
                                       { settings.Report, "--report" } })
  {
    if (!path.empty())
    {
      CheckOutputPath(path, settings.Force, option);
    }
  }
#ifdef FOLDFREE_HAS_VISUALIZATION
  CheckQCReportPath(settings.QCReport, settings.Force);
#endif
  const std::string inputPath =
    !settings.Mesh.empty() ? settings.Mesh : (settings.Image.empty() ? settings.Shape : settings.Image);
  CheckDistinctPaths({ inputPath, settings.Constraints },
                     { settings.Output, settings.PNG, settings.Report, settings.QCReport });
  PlanarDeformationSettings deformation;
  deformation.Options = SolverOptions(settings);
  deformation.Tolerance = settings.Tolerance;
  const PlanarInterpolation interpolation = ParsePlanarInterpolation(
    settings.Interpolation.empty() ? (settings.Shape.empty() ? "bspline" : "nearest") : settings.Interpolation,
    "--interpolation");
  const Deform2DDomain domain = ReadDomain(settings);
  const PlanarConstraints constraints = ReadPlanarConstraints(settings.Constraints);
  deformation.CompareBaselines = settings.CompareBaselines;
  deformation.Unit = domain.Image ? "pixel" : "model";
  deformation.ConstraintContext = "--constraints '" + settings.Constraints + "'";
  if (!settings.Quiet)
  {
    deformation.Options.Observer = [&err](const ShapeIterationRecord & record)
    {
      std::ostringstream line;
      line << "  local/global " << std::setw(3) << record.Iteration << ": step " << std::fixed << std::setprecision(4)
           << record.StepFraction << ", constraint residual " << std::scientific << std::setprecision(3)
           << record.Residual;
      ProgressLine(err, line.str());
    };
  }
  const PlanarDeformationResult result = DeformPlanarDomain(domain.Mesh, constraints, deformation);

  StagedOutputs staged;
  const auto warpStart = std::chrono::steady_clock::now();
  const PlanarImage::Pointer warped = WriteDeformed(staged, settings, domain, result.Deformation, interpolation);
  const double warpSeconds = SecondsSince(warpStart);
  if (!settings.PNG.empty())
  {
    WriteDeform2DPicture(staged, settings.PNG, result, warped);
  }
  nlohmann::json report = ReportEnvelope("deform2d", VersionString());
  report.update(result.ToJSON());
  report["inputs"] = { { domain.Option.substr(2), domain.Path }, { "constraints", settings.Constraints } };
  report["outputs"] = { { "deformed", settings.Output },
                        { "picture", PathOrNull(settings.PNG) },
                        { "report", PathOrNull(settings.Report) } };
  report["seconds"] = { { "solve", result.SolveSeconds }, { "warp", warpSeconds }, { "total", SecondsSince(start) } };
  if (result.Baselines)
  {
    report["seconds"]["baselines"] = result.BaselineSeconds;
  }
  WriteDeform2DQCReport(settings, domain, result, warped.GetPointer(), report, staged);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintDeform2DSummary(out, settings, result);
  if (!result.Deformation.Converged)
  {
    err << "foldfree deform2d: the constraints were not all reached (largest residual " << result.Deformation.Residual
        << "); the outputs are written and have no flipped triangle\n";
    return ExitFailure;
  }
  return ExitSuccess;
}
} // namespace

int
RunDeform2DCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  Deform2DSettings settings;
  CLI::App app{ "Deform a 2-D image, triangle mesh or shape onto positional constraints with no flipped triangle "
                "(thesis Ch. 5): as-rigid-as-possible where that flips nothing, else the local/global scheme with\n"
                "bounded Jacobians and curl-free fields, finished by the foldover-free RBF iteration.",
                "foldfree deform2d" };
  auto * input = app.add_option_group("input", "What to deform (exactly one)");
  input->add_option("--image", settings.Image, "2-D image (.png .jpg .nii .mha ...), triangulated as a grid of --step");
  input->add_option("--mesh", settings.Mesh, "Planar triangle mesh (.obj .off .ply .vtp with z = 0)");
  input->add_option(
    "--shape", settings.Shape, "Binary 2-D image (> 0 inside): its outline triangulated, triangles about --step");
  input->require_option(1);
  app
    .add_option("--constraints",
                settings.Constraints,
                "CSV with header x,y,target_x,target_y (pixel coordinates: x = column, y = row; or mesh units)")
    ->required();
  app
    .add_option(
      "-o,--output", settings.Output, "Deformed image (--image, --shape: same grid and type) or mesh (--mesh)")
    ->required();
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report (schema foldfree-report/1): solve, constraints, quality, distortion, baselines (with "
                 "--compare-baselines), timings");
#ifdef FOLDFREE_HAS_VISUALIZATION
  app.add_option("--qc-report",
                 settings.QCReport,
                 QCReportHelp("the constraint table, the mesh before and after (over the image and the deformed image "
                              "for --image; flicker or side by side) and the histogram of each triangle's area ratio"));
#endif
  app.add_option("--png", settings.PNG, "Picture of the deformed mesh and the constraints (over the output image)");
  app.add_option("--step", settings.Step, "Grid step (--image) or largest triangle edge (--shape), in pixels")
    ->capture_default_str()
    ->check(CLI::Range(1.0, 1e6));
  app.add_option("--bound", settings.Bound, "Local step: rotation-stretch (Eq. 5.4) or alpha (Eq. 5.3)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "rotation-stretch", "alpha" }));
  app.add_option("--min-stretch", settings.MinimumStretch, "Smallest singular value (rotation-stretch), in (0, 1]")
    ->capture_default_str();
  app.add_option("--max-stretch", settings.MaximumStretch, "Largest singular value (rotation-stretch), >= 1")
    ->capture_default_str();
  app.add_option("--max-rotation", settings.MaximumRotation, "Largest rotation per triangle in degrees (0-180)")
    ->capture_default_str();
  app.add_option("--min-det", settings.MinimumDeterminant, "Smallest Jacobian determinant (alpha), in (0, 1]")
    ->capture_default_str();
  app.add_option("--max-det", settings.MaximumDeterminant, "Largest Jacobian determinant (alpha), >= 1")
    ->capture_default_str();
  app
    .add_option("--tolerance",
                settings.Tolerance,
                "Constraint tolerance (pixels or mesh units); default 1e-3 of the domain's larger side")
    ->check(PositiveNumber);
  app.add_option("--max-iterations", settings.MaximumIterations, "Local/global iteration limit")
    ->capture_default_str()
    ->check(CLI::Range(1u, 100000u));
  app.add_option("--interpolation",
                 settings.Interpolation,
                 "Image sampling: nearest, linear, bspline, sinc (default bspline; nearest for --shape)");
  app.add_option("--background", settings.Background, "Value of output pixels the deformed mesh does not cover")
    ->capture_default_str();
  app.add_flag("--compare-baselines",
               settings.CompareBaselines,
               "Also run the ARAP and eigenvalue-clamping baselines (Fig. 5-2) on the same mesh and constraints and "
               "report their flips under \"baselines\" (they fold; off by default)");
  app.add_flag("--no-finish",
               settings.NoFinish,
               "Stop after the local/global stage (no foldover-free RBF finishing of the constraints)");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress lines");
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "deform2d", err, [&]() -> int { return Deform2D(settings, out, err); }, settings.Constraints, settings.Constraints);
}

} // namespace foldfree
