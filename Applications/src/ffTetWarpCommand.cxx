// foldfree tetwarp: TetGen tetrahedralization and foldover-free landmark deformation of a tetrahedral mesh.
#include "ffTetWarpCommand.h"
#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffReportJSON.h"
#include "ffScalarVolumeFromImage.h"
#include "ffSurfaceIO.h"
#include "ffTetrahedralMeshIO.h"
#include "ffTetrahedralMeshWarp.h"
#include "ffVersion.h"
#ifdef FOLDFREE_HAS_VISUALIZATION
#  include "ffMeshQCReport.h"
#  include "ffQCReportSupport.h"
#endif

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace foldfree
{
namespace
{
struct TetWarpSettings
{
  std::vector<std::string> Meshes;
  std::string LabelImage;
  double Label{ 1.0 };
  unsigned int SmoothIterations{ 0 };
  std::string MeshCoordinates{ "LPS" };
  std::string Landmarks;
  std::string FixedLandmarks;
  std::string MovingLandmarks;
  // The spellings before 0.2 of --fixed-landmarks and --moving-landmarks: deprecated, removed after 0.2.
  std::string SourceLandmarks;
  std::string TargetLandmarks;
  std::string Output;
  std::string Surfaces;
  std::string Tetrahedralization;
  std::string OneShotOutput;
  std::string Report;
  std::string QCReport;
  // The thin-plate spline, not warp's biharmonic: see itk::FoldoverFreeLandmarkWarpMeshFilter.
  std::string Kernel{ "tps" };
  double Tolerance{ 0.0 };
  double SafetyFactor{ 0.9 };
  unsigned int MaximumIterations{ 100 };
  bool NoReroute{ false };
  bool PairByOrder{ false };
  double RadiusEdgeRatio{ 1.5 };
  double MaximumVolume{ 0.0 };
  double MinimumDihedralAngle{ 0.0 };
  std::string Domain{ "winding" };
  bool CompareOneShot{ false };
  unsigned int Threads{ 0 };
  bool Force{ false };
  bool Quiet{ false };
};

using Clock = std::chrono::steady_clock;

/** A file of the report's inputs or outputs: its path, or null when the option was not given. */
nlohmann::json
OptionalPath(const std::string & path)
{
  return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
}

DomainRule
ParseDomain(const std::string & text)
{
  if (text == "winding")
  {
    return DomainRule::Winding;
  }
  if (text == "even-odd")
  {
    return DomainRule::EvenOdd;
  }
  return DomainRule::Filled;
}

/** The mesh to deform: a tetrahedral mesh file, TetGen's mesh of closed surfaces, or of a label region. */
TetrahedralMeshInput
ReadInputMesh(const TetWarpSettings & settings, std::ostream & out)
{
  const bool ras = settings.MeshCoordinates == "RAS";
  if (settings.Meshes.size() == 1 && IsTetrahedralMeshFile(settings.Meshes.front()))
  {
    TetrahedralMeshInput input;
    input.Mesh = ReadTetrahedralMesh(settings.Meshes.front());
    if (ras)
    {
      FlipRASAndLPS(input.Mesh.Vertices);
    }
    input.Description = "tetrahedral mesh '" + settings.Meshes.front() + "'";
    return input;
  }
  TetrahedralizationOptions options;
  options.RadiusEdgeRatio = settings.RadiusEdgeRatio;
  options.MaximumVolume = settings.MaximumVolume;
  options.MinimumDihedralAngle = settings.MinimumDihedralAngle;
  options.Domain = ParseDomain(settings.Domain);
  if (!settings.LabelImage.empty())
  {
    const ImageInformation information = ReadImageInformation(settings.LabelImage, "--label-image");
    if (information.Dimension != 3)
    {
      throw InputError("--label-image '" + settings.LabelImage + "' is " + std::to_string(information.Dimension) +
                       "-D; a label map for a tetrahedral mesh must be 3-D");
    }
    const auto image = ReadImage<itk::Image<float, 3>>(settings.LabelImage, "--label-image");
    std::ostringstream description;
    description << "--label-image '" << settings.LabelImage << "' label " << settings.Label;
    return TetrahedralizeLabelRegion(ScalarVolumeFromImage(image.GetPointer()),
                                     { settings.Label, settings.SmoothIterations, options },
                                     description.str(),
                                     out);
  }
  std::vector<TriangleSurface> surfaces;
  std::string source;
  for (const std::string & path : settings.Meshes)
  {
    if (IsTetrahedralMeshFile(path))
    {
      throw InputError("--mesh '" + path +
                       "': a tetrahedral mesh can only be given alone (several --mesh are closed surfaces)");
    }
    surfaces.push_back(ReadSurface(path));
    if (ras)
    {
      FlipRASAndLPS(surfaces.back().Vertices);
    }
    source += (source.empty() ? "--mesh '" : ", '") + path + "'";
  }
  return TetrahedralizeClosedSurfaces(surfaces, options, source);
}

/** The deformed mesh, and the other outputs asked for, in the coordinates of the input files. */
void
WriteTetWarpOutputs(const TetWarpSettings & settings,
                    const TetrahedralMesh & mesh,
                    const TetrahedralMeshWarpResult & result,
                    StagedOutputs & staged)
{
  const bool ras = settings.MeshCoordinates == "RAS";
  const auto inFileCoordinates = [ras](PointMatrix<3> points)
  {
    if (ras)
    {
      FlipRASAndLPS(points);
    }
    return points;
  };
  const PointMatrix<3> & positions = result.Deformed.Deformation.Positions;
  const PointMatrix<3> displacement = inFileCoordinates(positions - mesh.Vertices);
  TetrahedralMesh deformed = mesh;
  deformed.Vertices = inFileCoordinates(positions);
  WriteTetrahedralMesh(
    staged.Stage(settings.Output),
    deformed,
    { NamedArray{ "Displacement", displacement }, NamedArray{ "JacobianDeterminant", result.VertexJacobian } },
    { NamedArray{ "VolumeRatio", result.Deformed.VolumeRatios },
      NamedArray{ "JacobianDeterminant", result.Deformed.CentroidJacobianDeterminants } });
  if (!settings.Surfaces.empty())
  {
    TriangleSurface surface = result.Boundary;
    surface.Vertices = deformed.Vertices;
    surface.PointData.push_back(NamedArray{ "Displacement", displacement });
    WriteSurface(staged.Stage(settings.Surfaces), CompactSurface(surface));
  }
  if (!settings.Tetrahedralization.empty())
  {
    TetrahedralMesh original = mesh;
    original.Vertices = inFileCoordinates(mesh.Vertices);
    WriteTetrahedralMesh(staged.Stage(settings.Tetrahedralization), original);
  }
  if (!settings.OneShotOutput.empty() && result.OneShot)
  {
    TetrahedralMesh oneShotMesh = mesh;
    oneShotMesh.Vertices = inFileCoordinates(result.OneShot->Positions);
    WriteTetrahedralMesh(staged.Stage(settings.OneShotOutput),
                         oneShotMesh,
                         {},
                         { NamedArray{ "VolumeRatio", result.OneShot->VolumeRatios } });
  }
}

/** The report: the envelope, what was read, the result's own record, the TetGen run, what was written. */
nlohmann::json
TetWarpReport(const TetWarpSettings & settings,
              const TetrahedralMeshInput & input,
              const TetrahedralMeshWarpResult & result)
{
  nlohmann::json report = ReportEnvelope("tetwarp", VersionString());
  report["inputs"] = { { "meshes", settings.Meshes },
                       { "label_image", OptionalPath(settings.LabelImage) },
                       { "landmarks",
                         settings.Landmarks.empty()
                           ? nlohmann::json{ settings.FixedLandmarks, settings.MovingLandmarks }
                           : nlohmann::json(settings.Landmarks) } };
  report["label"] = settings.LabelImage.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Label);
  report["mesh_coordinates"] = settings.MeshCoordinates;
  report.update(result.ToJSON());
  report["tetgen"] = input.TetGenJSON();
  report["outputs"] = { { "mesh", settings.Output },
                        { "surfaces", OptionalPath(settings.Surfaces) },
                        { "tetrahedralization", OptionalPath(settings.Tetrahedralization) },
                        { "one_shot_mesh", OptionalPath(settings.OneShotOutput) },
                        { "report", OptionalPath(settings.Report) } };
  return report;
}

/** Per boundary triangle, the smallest volume ratio of the tetrahedra it is a face of (interfaces have two). */
Eigen::VectorXd
BoundaryFaceVolumeRatios(const TetrahedralMesh & mesh, const TriangleSurface & boundary, const Eigen::VectorXd & ratios)
{
  std::map<std::array<int, 3>, double> faces;
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    for (int skip = 0; skip < 4; ++skip)
    {
      std::array<int, 3> face{};
      for (int c = 0, k = 0; c < 4; ++c)
      {
        if (c != skip)
        {
          face[std::size_t(k++)] = mesh.Tetrahedra(t, c);
        }
      }
      std::sort(face.begin(), face.end());
      const auto [at, inserted] = faces.emplace(face, ratios[t]);
      if (!inserted)
      {
        at->second = std::min(at->second, ratios[t]);
      }
    }
  }
  Eigen::VectorXd values(boundary.Triangles.rows());
  for (Eigen::Index f = 0; f < boundary.Triangles.rows(); ++f)
  {
    std::array<int, 3> face{ boundary.Triangles(f, 0), boundary.Triangles(f, 1), boundary.Triangles(f, 2) };
    std::sort(face.begin(), face.end());
    const auto found = faces.find(face);
    values[f] = found == faces.end() ? std::nan("") : found->second;
  }
  return values;
}

/** The --qc-report page: verdict, summary, constraint table, the boundary before and after coloured by the volume
 * ratio of its tetrahedra, the histogram of every tetrahedron's volume ratio. */
void
WriteTetWarpQCReport(const TetWarpSettings & settings,
                     const TetrahedralMesh & mesh,
                     const LandmarkPairs & landmarks,
                     const TetrahedralMeshWarpResult & result,
                     nlohmann::json & report,
                     StagedOutputs & staged)
{
#ifdef FOLDFREE_HAS_VISUALIZATION
  if (settings.QCReport.empty())
  {
    return;
  }
  const auto start = Clock::now();
  QCReport page("tetwarp", "FoldFree tetwarp: " + (settings.Meshes.empty() ? settings.LabelImage : settings.Meshes[0]));
  const std::string unit = report.value(nlohmann::json::json_pointer("/solve/unit"), std::string());
  AddSolveSummary(page,
                  report,
                  unit,
                  { { "/mesh/vertices", "Vertices", "" },
                    { "/mesh/tetrahedra", "Tetrahedra", "" },
                    { "/mesh/regions", "Regions", "" },
                    { "/min_volume_ratio", "Smallest volume ratio", "" },
                    { "/max_volume_ratio", "Largest volume ratio", "" },
                    { "/boundary_self_intersecting_pairs", "Boundary self-intersecting triangle pairs", "" },
                    { "/limited_steps", "Steps shortened by the per-tetrahedron check", "" },
                    { "/step_halvings", "Halvings", "" },
                    { "/baselines/one_shot/quality/folded", "One-shot spline: inverted tetrahedra", "" },
                    { "/seconds/tetrahedralize", "Time: TetGen", "s" },
                    { "/seconds/deform", "Time: deformation", "s" } });
  page.BeginSection("Landmarks", "Where each fixed landmark is, where it must go, where the map sends it.");
  const PointMatrix<3> reached = result.Deformed.Deformation.Map.TransformPoints(landmarks.Fixed);
  AddConstraintTable(page,
                     result.Constraints.Residuals.size() == landmarks.Labels.size() ? landmarks.Labels
                                                                                    : std::vector<std::string>{},
                     landmarks.Fixed,
                     landmarks.Moving,
                     reached,
                     ReportResiduals(report),
                     unit);
  page.BeginSection("The mesh before and after",
                    "Its boundary and region interfaces, each triangle coloured by the smallest deformed/original "
                    "volume ratio of the tetrahedra it bounds (magenta: inverted).");
  TriangleSurface before;
  before.Vertices = mesh.Vertices;
  before.Triangles = result.Boundary.Triangles;
  TriangleSurface after = before;
  after.Vertices = result.Deformed.Deformation.Positions;
  const Eigen::VectorXd faceRatios = BoundaryFaceVolumeRatios(mesh, before, result.Deformed.VolumeRatios);
  QCColourBar bar;
  bar.Title = "volume ratio";
  AddFaceValueRenders(page,
                      { before, after },
                      { Eigen::VectorXd::Ones(faceRatios.size()), faceRatios },
                      { "before (left)", "after (right)" },
                      bar);
  AddValueHistogram(page,
                    result.Deformed.VolumeRatios,
                    "Volume ratio of every tetrahedron",
                    "deformed / original volume",
                    0.0,
                    "inverted below 0");
  WriteQCReport(page, settings.QCReport, report, start, staged);
#else
  (void)settings, (void)mesh, (void)landmarks, (void)result, (void)report, (void)staged;
#endif
}

void
PrintTetWarpSummary(const TetWarpSettings & settings,
                    const TetrahedralMeshWarpResult & result,
                    const TetrahedralMeshInput & input,
                    double totalSeconds,
                    std::ostream & out)
{
  const double largestResidual = result.Constraints.MaximumResidual();
  const TetrahedralMeshDeformationResult & deformed = result.Deformed;
  out << std::setprecision(6) << "foldfree tetwarp: " << result.Constraints.Residuals.size()
      << " landmark pairs, kernel " << result.Solve.Kernel << "\n"
      << (result.Solve.Converged ? "converged" : "NOT converged") << " after " << result.Solve.Iterations.size()
      << " iterations (" << result.Solve.StopReason << "); max landmark residual " << std::setprecision(3)
      << largestResidual << " (tolerance " << result.Solve.Tolerance << ")\n"
      << "tetrahedra: inverted " << deformed.InvertedTetrahedra << ", volume ratio min " << deformed.MinimumVolumeRatio
      << ", max " << deformed.MaximumVolumeRatio << "; steps shortened by the per-tetrahedron check "
      << deformed.LimitedSteps << " (" << deformed.Halvings << " halvings); boundary self-intersections "
      << result.BoundaryIntersections << "\n";
  if (result.OneShot)
  {
    out << "one-shot " << result.Solve.Kernel << ": inverted tetrahedra " << result.OneShot->InvertedTetrahedra
        << " of " << result.Tetrahedra << ", volume ratio min " << result.OneShot->MinimumVolumeRatio
        << ", boundary self-intersections " << result.OneShotBoundaryIntersections << "\n";
  }
  out << "time: tetrahedralize " << input.TetGen.Seconds << " s, deform " << result.DeformSeconds << " s, total "
      << totalSeconds << " s\n"
      << "wrote:\n";
  for (const auto & [what, path] : { std::pair<const char *, std::string>{ "deformed mesh     ", settings.Output },
                                     { "boundary surfaces ", settings.Surfaces },
                                     { "tetrahedralization", settings.Tetrahedralization },
                                     { "one-shot mesh     ", settings.OneShotOutput },
                                     { "report            ", settings.Report },
                                     { "QC report         ", settings.QCReport } })
  {
    if (!path.empty())
    {
      out << "  " << what << " '" << path << "'\n";
    }
  }
}

int
RunTetWarp(const TetWarpSettings & settings, std::ostream & out, std::ostream & err)
{
  const auto start = Clock::now();
  StagedOutputs staged;
  const LandmarkPairs landmarks =
    settings.Landmarks.empty()
      ? ReadLandmarkPairs(settings.FixedLandmarks,
                          settings.MovingLandmarks,
                          nullptr,
                          settings.PairByOrder ? LandmarkPairing::ByOrder : LandmarkPairing::Automatic)
      : ReadLandmarkPairs(settings.Landmarks);
  CheckLandmarkFitCost(std::size_t(landmarks.Fixed.rows()), 3, out, "tetwarp");
  const TetrahedralMeshInput input = ReadInputMesh(settings, out);
  const double readSeconds = SecondsSince(start) - input.TetGen.Seconds;
  const TetrahedralMesh & mesh = input.Mesh;
  out << std::setprecision(6) << "mesh: " << mesh.Vertices.rows() << " vertices, " << mesh.Tetrahedra.rows()
      << " tetrahedra";
  if (input.Tetrahedralized)
  {
    out << " (TetGen -" << input.TetGen.Switches << ", " << input.TetGen.MaterialRegions << " of "
        << input.TetGen.EnclosedRegions << " enclosed regions meshed, " << std::setprecision(3) << input.TetGen.Seconds
        << " s)";
  }
  out << std::setprecision(6) << "; mean edge " << MeanEdgeLength(mesh) << "\n";

  TetrahedralMeshWarpSettings warp;
  warp.Deformation.Kernel = ParseKernelOption(settings.Kernel, "--kernel");
  warp.Deformation.SafetyFactor = settings.SafetyFactor;
  warp.Deformation.MaximumIterations = settings.MaximumIterations;
  warp.Deformation.RerouteCrossingPaths = !settings.NoReroute;
  warp.Deformation.Tolerance = settings.Tolerance > 0.0 ? settings.Tolerance : 1e-3 * MeanEdgeLength(mesh);
  warp.Deformation.Validate();
  warp.Unit = settings.LabelImage.empty() ? "model" : "mm";
  warp.CompareOneShot = settings.CompareOneShot;
  std::unique_ptr<ProgressBar> progress;
  if (!settings.Quiet)
  {
    progress = std::make_unique<ProgressBar>(err, "foldfree tetwarp");
    warp.Deformation.Observer = [&out, &progress](const IterationRecord & record)
    {
      std::ostringstream line;
      line << std::setprecision(4) << "iteration " << record.Iteration << ": delta " << record.StepLength
           << ", residual " << record.Residual;
      ProgressLine(out, line.str(), progress.get());
    };
    warp.Progress = [&progress](double fraction) { progress->Update(fraction); };
  }
  const TetrahedralMeshWarpResult result = WarpTetrahedralMesh(mesh, landmarks.Fixed, landmarks.Moving, warp);
  progress.reset();

  const auto writeStart = Clock::now();
  WriteTetWarpOutputs(settings, mesh, result, staged);
  nlohmann::json report = TetWarpReport(settings, input, result);
  report["seconds"] = { { "read", readSeconds },
                        { "tetrahedralize", input.TetGen.Seconds },
                        { "deform", result.DeformSeconds },
                        { "one_shot", result.OneShotSeconds },
                        { "write", SecondsSince(writeStart) },
                        { "total", SecondsSince(start) } };
  WriteTetWarpQCReport(settings, mesh, landmarks, result, report, staged);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintTetWarpSummary(settings, result, input, SecondsSince(start), out);
  if (!result.Solve.Converged)
  {
    err << "foldfree tetwarp: the landmarks were not all reached (largest residual "
        << result.Constraints.MaximumResidual()
        << "); the outputs are written and no tetrahedron is inverted, but see the report\n";
    return ExitFailure;
  }
  return ExitSuccess;
}
/** The options read after parsing: the landmark spellings that need each other or exclude each other. */
struct TetWarpLandmarkOptions
{
  CLI::Option * Pairs{ nullptr };
  CLI::Option * Fixed{ nullptr };
  CLI::Option * Moving{ nullptr };
  CLI::Option * Source{ nullptr };
  CLI::Option * Target{ nullptr };
  CLI::Option * PairByOrder{ nullptr };
};

TetWarpLandmarkOptions
AddTetWarpOptions(CLI::App & app, TetWarpSettings & settings)
{
  TetWarpLandmarkOptions options;
  auto * meshes = app.add_option("--mesh",
                                 settings.Meshes,
                                 "Closed triangle surface(s) to tetrahedralize (.off .stl .ply .obj .vtp; repeat for "
                                 "nested surfaces), or one tetrahedral mesh (.vtu, .node with its .ele)");
  auto * labelImage = app.add_option(
    "--label-image", settings.LabelImage, "Label map (3-D image) whose region --label is tetrahedralized");
  app.add_option("--label", settings.Label, "Label value of the region in --label-image")->capture_default_str();
  app.add_option("--smooth", settings.SmoothIterations, "Windowed-sinc smoothing iterations of the label surface")
    ->capture_default_str();
  meshes->excludes(labelImage);
  app.add_option("--mesh-coordinates", settings.MeshCoordinates, "Coordinate system of the mesh files: LPS or RAS")
    ->check(CLI::IsMember({ "LPS", "RAS" }))
    ->capture_default_str();
  options.Pairs = app.add_option(
    "-l,--landmarks",
    settings.Landmarks,
    "Landmark pair CSV, header fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z[,label]: fixed = where a mesh "
    "point is, moving = where it must go");
  options.Fixed = app.add_option(
    "--fixed-landmarks",
    settings.FixedLandmarks,
    "Landmarks in the fixed space, the mesh's: Slicer .fcsv/.mrk.json, CSV with header x,y,z, elastix .pts");
  options.Moving = app.add_option("--moving-landmarks",
                                  settings.MovingLandmarks,
                                  "Where each fixed landmark must go, in the moving space (same formats; "
                                  "paired by label or order, see --pair-by-order)");
  // The spellings before 0.2, hidden from --help; a deprecation line is printed below when they are used.
  options.Source = app.add_option("--source-landmarks", settings.SourceLandmarks)->group("");
  options.Target = app.add_option("--target-landmarks", settings.TargetLandmarks)->group("");
  // The hidden spellings are checked against --landmarks after parsing (CLI11 names a hidden option ""), and
  // --fixed-/--moving-landmarks need each other once the spellings are merged.
  options.Pairs->excludes(options.Fixed)->excludes(options.Moving);
  options.PairByOrder = app.add_flag(
    "--pair-by-order",
    settings.PairByOrder,
    "Pair the fixed and moving landmarks by their order in the files, whatever their labels (with --fixed-landmarks; "
    "default: by label when both files label every point with the same unique labels, by order when they share no "
    "label; labels that match only in part are an error naming them)");
  app
    .add_option("-o,--output",
                settings.Output,
                "Deformed mesh (.vtu): cell data Region, VolumeRatio, JacobianDeterminant (smooth map at the "
                "centroid); point data Displacement, JacobianDeterminant")
    ->required();
  app.add_option("--surfaces",
                 settings.Surfaces,
                 "Deformed boundary and region-interface surfaces (.vtp with RegionInside/RegionOutside, .stl, .ply, "
                 ".obj, .off)");
  app.add_option("--tetrahedralization", settings.Tetrahedralization, "The undeformed mesh (.vtu), e.g. TetGen's");
  app.add_option("-r,--report", settings.Report, "JSON report: mesh, iterations, residuals, volume ratios, timings");
#ifdef FOLDFREE_HAS_VISUALIZATION
  app.add_option("--qc-report",
                 settings.QCReport,
                 QCReportHelp("the landmark table, renders of the boundary before and after coloured by each "
                              "tetrahedron's volume ratio (needs an X display, xvfb-run -a) and the volume-ratio "
                              "histogram"));
#endif
  app.add_option("-k,--kernel", settings.Kernel, "tps, biharmonic, gaussian:SIGMA or wendland:RADIUS")
    ->capture_default_str();
  app
    .add_option(
      "--tolerance", settings.Tolerance, "Landmark tolerance, mesh units (default 1e-3 of the mean edge length)")
    ->check(PositiveNumber);
  app.add_option("--safety-factor", settings.SafetyFactor, "s in delta = min(1, s * bound) (Eq. 4.15), in (0, 1)")
    ->check(CLI::Range(1e-6, 0.999999))
    ->capture_default_str();
  app.add_option("--max-iterations", settings.MaximumIterations, "Iteration limit")
    ->check(CLI::Range(1u, 100000u))
    ->capture_default_str();
  app.add_flag("--no-reroute", settings.NoReroute, "Do not reroute crossing landmark paths (may stop short)");
  app
    .add_option("--radius-edge-ratio",
                settings.RadiusEdgeRatio,
                "TetGen quality -q: maximum radius-edge ratio (>= 1.1), 0 for none")
    ->capture_default_str();
  app
    .add_option("--min-dihedral-angle",
                settings.MinimumDihedralAngle,
                "TetGen -q/: minimum dihedral angle (degrees) refinement aims for; removes slivers, whose volume a "
                "small motion of their corners inverts")
    ->capture_default_str();
  app.add_option("--max-volume", settings.MaximumVolume, "TetGen -a: maximum tetrahedron volume, 0 for none")
    ->check(NonNegativeNumber)
    ->capture_default_str();
  app
    .add_option("--domain",
                settings.Domain,
                "Which enclosed regions are meshed: winding (by surface orientation: an inward-facing inner wall is a "
                "cavity), even-odd (nesting depth 1, 3, ...), filled (all, each its own region)")
    ->check(CLI::IsMember({ "winding", "even-odd", "filled" }))
    ->capture_default_str();
  auto * compare =
    app.add_flag("--compare-one-shot,--compare-baselines",
                 settings.CompareOneShot,
                 "Also apply the baseline, the single-solve RBF (as ITK's thin-plate spline), and count its "
                 "inverted tetrahedra (report: baselines.one_shot; off by default, the production path "
                 "does not run it)");
  app.add_option("--one-shot-output", settings.OneShotOutput, "Write the one-shot mesh (.vtu, cell data VolumeRatio)")
    ->needs(compare);
  app.add_option("--threads", settings.Threads, "Number of threads (default: all cores)")->check(CLI::Range(1u, 1024u));
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress bar or per-iteration lines");
  return options;
}

/** The landmark options after parsing: the deprecated spellings merged (with a line on `err`), and the options that
 * need one another. Returns the exit status of a usage error, or nothing. */
std::optional<int>
ResolveLandmarkOptions(CLI::App & app,
                       const TetWarpLandmarkOptions & options,
                       TetWarpSettings & settings,
                       std::ostream & out,
                       std::ostream & err)
{
  // The deprecated spellings: one line each on stderr, then the same as the new ones; both spellings is an error.
  // (CLI11's get_name() is empty for a hidden option, so the names are spelled out.)
  struct Spelling
  {
    const char * Current;
    const char * Deprecated;
    const CLI::Option * CurrentOption;
    const CLI::Option * DeprecatedOption;
    std::string * Value;
    const std::string * DeprecatedValue;
  };
  for (const Spelling & spelling : { Spelling{ "--fixed-landmarks",
                                               "--source-landmarks",
                                               options.Fixed,
                                               options.Source,
                                               &settings.FixedLandmarks,
                                               &settings.SourceLandmarks },
                                     Spelling{ "--moving-landmarks",
                                               "--target-landmarks",
                                               options.Moving,
                                               options.Target,
                                               &settings.MovingLandmarks,
                                               &settings.TargetLandmarks } })
  {
    if (spelling.DeprecatedOption->count() == 0)
    {
      continue;
    }
    if (options.Pairs->count() > 0)
    {
      app.exit(CLI::ExcludesError("--landmarks", spelling.Deprecated), out, err);
      return ExitUsage;
    }
    if (spelling.CurrentOption->count() > 0)
    {
      app.exit(CLI::ExcludesError(std::string(spelling.Deprecated) + " is the deprecated spelling of " +
                                    spelling.Current + "; give only " + spelling.Current,
                                  CLI::ExitCodes::ExcludesError),
               out,
               err);
      return ExitUsage;
    }
    err << "foldfree tetwarp: " << spelling.Deprecated << " is deprecated, use " << spelling.Current
        << " (it will be removed after 0.2)\n";
    *spelling.Value = *spelling.DeprecatedValue;
  }
  const bool fixedGiven = options.Fixed->count() > 0 || options.Source->count() > 0;
  const bool movingGiven = options.Moving->count() > 0 || options.Target->count() > 0;
  if (fixedGiven != movingGiven)
  {
    app.exit(fixedGiven ? CLI::RequiresError("--fixed-landmarks", "--moving-landmarks")
                        : CLI::RequiresError("--moving-landmarks", "--fixed-landmarks"),
             out,
             err);
    return ExitUsage;
  }
  if (options.PairByOrder->count() > 0 && !fixedGiven)
  {
    app.exit(CLI::RequiresError("--pair-by-order", "--fixed-landmarks"), out, err);
    return ExitUsage;
  }
  if (settings.Meshes.empty() && settings.LabelImage.empty())
  {
    app.exit(CLI::RequiredError("--mesh or --label-image"), out, err);
    return ExitUsage;
  }
  if (settings.Landmarks.empty() && !fixedGiven)
  {
    app.exit(CLI::RequiredError("--landmarks or --fixed-landmarks with --moving-landmarks"), out, err);
    return ExitUsage;
  }
  return std::nullopt;
}

/** Before any work: every output may be written, has a known type, and is neither an input nor another output. */
void
CheckTetWarpFiles(const TetWarpSettings & settings)
{
  const std::vector<std::string> outputs{ settings.Output,        settings.Surfaces, settings.Tetrahedralization,
                                          settings.OneShotOutput, settings.Report,   settings.QCReport };
  const std::vector<std::string> options{ "--output",          "--surfaces", "--tetrahedralization",
                                          "--one-shot-output", "--report",   "--qc-report" };
  for (std::size_t k = 0; k < outputs.size(); ++k)
  {
    if (!outputs[k].empty())
    {
      CheckOutputPath(outputs[k], settings.Force, options[k]);
    }
  }
  for (std::size_t k = 0; k < outputs.size(); ++k)
  {
    const std::string & path = outputs[k];
    if (path.empty() || options[k] == "--report")
    {
      continue;
    }
    if (options[k] == "--qc-report")
    {
#ifdef FOLDFREE_HAS_VISUALIZATION
      CheckQCReportPath(path, settings.Force);
#endif
      continue;
    }
    const std::string type = LowerCaseExtension(path);
    const bool surface = options[k] == "--surfaces";
    const bool valid = surface
                         ? (type == ".vtp" || type == ".stl" || type == ".ply" || type == ".obj" || type == ".off")
                         : type == ".vtu";
    if (!valid)
    {
      throw InputError(options[k] + " '" + path + "': " +
                       (surface ? "surfaces are written as .vtp, .stl, .ply, .obj or .off"
                                : "tetrahedral meshes are written as .vtu (VTK XML UnstructuredGrid)"));
    }
  }
  std::vector<std::string> inputs = settings.Meshes;
  inputs.insert(inputs.end(),
                { settings.LabelImage, settings.Landmarks, settings.FixedLandmarks, settings.MovingLandmarks });
  CheckDistinctPaths(inputs, outputs);
}
} // namespace

int
RunTetWarpCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  TetWarpSettings settings;
  CLI::App app{
    "Deform a tetrahedral mesh onto landmarks without inverting any tetrahedron (thesis Ch. 4).\n"
    "The mesh is a tetrahedral mesh file (.vtu, TetGen .node/.ele), or is made by TetGen from closed triangle\n"
    "surfaces (.off .stl .ply .obj .vtp; several --mesh for nested walls or layers) or from one region of a label\n"
    "map (marching cubes). ITK's vocabulary: the mesh is in the fixed space, and the map takes each fixed landmark\n"
    "(--fixed-landmarks, the fixed_* columns of a pair CSV) to its moving landmark (--moving-landmarks, moving_*),\n"
    "and every mesh point with it; landmarks may be mesh vertices or any points. The iteration of\n"
    "foldfree warp moves the vertices, and every step is shortened until no tetrahedron has a non-positive volume.\n"
    "Coordinates: landmark CSV files are used as they are; Slicer .fcsv/.mrk.json are converted to LPS; mesh files\n"
    "are LPS unless --mesh-coordinates RAS (outputs are written in the coordinates of the mesh files).\n"
    "Exit status 0 when every landmark is reached, 1 when not (outputs are still written) or on bad input.",
    "foldfree tetwarp"
  };
  const TetWarpLandmarkOptions landmarkOptions = AddTetWarpOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  if (const auto done = ResolveLandmarkOptions(app, landmarkOptions, settings, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "tetwarp",
    err,
    [&]() -> int
    {
      CheckTetWarpFiles(settings);
      std::unique_ptr<tbb::global_control> threads;
      if (settings.Threads > 0)
      {
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, settings.Threads);
      }
      return RunTetWarp(settings, out, err);
    },
    settings.Landmarks.empty() ? settings.FixedLandmarks : settings.Landmarks,
    settings.Landmarks.empty() ? settings.MovingLandmarks : settings.Landmarks);
}

} // namespace foldfree
