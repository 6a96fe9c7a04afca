// foldfree tetwarp: TetGen tetrahedralization and foldover-free landmark deformation of a tetrahedral mesh.
#include "ffTetWarpCommand.h"
#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffIterationReport.h"
#include "ffScalarVolumeFromImage.h"
#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffTetrahedralMeshIO.h"
#include "ffTetrahedralize.h"
#include "ffVersion.h"
#include "ffVolumeSurface.h"

#include "itkFoldoverFreeLandmarkWarpMeshFilter.h"
#include "itkMesh.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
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
// itk::Mesh with the region of each tetrahedron as cell data: what the ITK filter warps.
using ITKTetrahedralMeshType = itk::Mesh<double, 3>;

// RAS <-> LPS: x and y change sign (an involution with determinant +1, so orientation is kept).
void
FlipRAS(PointMatrix<3> & points)
{
  points.col(0) *= -1.0;
  points.col(1) *= -1.0;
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

/** The mesh to deform and where it came from. */
struct InputMesh
{
  TetrahedralMesh Mesh;
  bool Tetrahedralized{ false };
  TetrahedralizationReport TetGen;
  std::string Description;
};

InputMesh
ReadInputMesh(const TetWarpSettings & settings, std::ostream & out)
{
  InputMesh input;
  const bool ras = settings.MeshCoordinates == "RAS";
  if (settings.Meshes.size() == 1 && IsTetrahedralMeshFile(settings.Meshes.front()))
  {
    input.Mesh = ReadTetrahedralMesh(settings.Meshes.front());
    if (ras)
    {
      FlipRAS(input.Mesh.Vertices);
    }
    input.Description = "tetrahedral mesh '" + settings.Meshes.front() + "'";
    return input;
  }
  std::vector<TriangleSurface> surfaces;
  std::string source;
  if (!settings.LabelImage.empty())
  {
    using ImageType = itk::Image<float, 3>;
    const ImageInformation information = ReadImageInformation(settings.LabelImage, "--label-image");
    if (information.Dimension != 3)
    {
      throw InputError("--label-image '" + settings.LabelImage + "' is " + std::to_string(information.Dimension) +
                       "-D; a label map for a tetrahedral mesh must be 3-D");
    }
    const ImageType::Pointer image = ReadImage<ImageType>(settings.LabelImage, "--label-image");
    const ScalarVolume volume = ScalarVolumeFromImage(image.GetPointer());
    std::ostringstream description;
    description << "--label-image '" << settings.LabelImage << "' label " << settings.Label;
    source = description.str();
    try
    {
      TriangleSurface surface = ExtractLabelSurface(volume, settings.Label);
      if (settings.SmoothIterations > 0)
      {
        surface = SmoothSurface(surface, static_cast<int>(settings.SmoothIterations));
      }
      surfaces.push_back(std::move(surface));
    }
    catch (const InputError & error)
    {
      throw InputError(source + ": " + error.what());
    }
    out << "label surface: " << surfaces.back().Vertices.rows() << " vertices, " << surfaces.back().Triangles.rows()
        << " triangles (marching cubes" << (settings.SmoothIterations > 0 ? ", smoothed" : "") << ")\n";
  }
  else
  {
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
        FlipRAS(surfaces.back().Vertices);
      }
      source += (source.empty() ? "--mesh '" : ", '") + path + "'";
    }
  }
  TetrahedralizationOptions options;
  options.RadiusEdgeRatio = settings.RadiusEdgeRatio;
  options.MaximumVolume = settings.MaximumVolume;
  options.MinimumDihedralAngle = settings.MinimumDihedralAngle;
  options.Domain = ParseDomain(settings.Domain);
  input.Mesh = Tetrahedralize(surfaces, options, source, &input.TetGen);
  input.Tetrahedralized = true;
  input.Description = source;
  return input;
}

nlohmann::json
IterationsJSON(const std::vector<IterationRecord> & iterations)
{
  return IterationRecordsJSON(iterations, "residual");
}

/** Self-intersections of the deformed region boundary: where one wall would have passed through another. */
Eigen::Index
BoundaryIntersections(const TriangleSurface & boundary, const PointMatrix<3> & positions)
{
  TriangleSurface deformed = boundary;
  deformed.Vertices = positions;
  return CheckSurface(CompactSurface(deformed), true).SelfIntersectingPairs;
}

int
RunTetWarp(const TetWarpSettings & settings, std::ostream & out, std::ostream & err)
{
  const auto start = Clock::now();
  StagedOutputs staged;
  const auto readStart = Clock::now();
  const LandmarkPairs landmarks =
    settings.Landmarks.empty()
      ? ReadLandmarkPairs(settings.FixedLandmarks,
                          settings.MovingLandmarks,
                          nullptr,
                          settings.PairByOrder ? LandmarkPairing::ByOrder : LandmarkPairing::Automatic)
      : ReadLandmarkPairs(settings.Landmarks);
  CheckLandmarkFitCost(std::size_t(landmarks.Fixed.rows()), 3, out, "tetwarp");
  InputMesh input = ReadInputMesh(settings, out);
  const double readSeconds = SecondsSince(readStart) - input.TetGen.Seconds;
  const TetrahedralMesh & mesh = input.Mesh;
  const double meanEdge = MeanEdgeLength(mesh);
  const double tolerance = settings.Tolerance > 0.0 ? settings.Tolerance : 1e-3 * meanEdge;
  out << std::setprecision(6) << "mesh: " << mesh.Vertices.rows() << " vertices, " << mesh.Tetrahedra.rows()
      << " tetrahedra";
  if (input.Tetrahedralized)
  {
    out << " (TetGen -" << input.TetGen.Switches << ", " << input.TetGen.MaterialRegions << " of "
        << input.TetGen.EnclosedRegions << " enclosed regions meshed, " << std::setprecision(3) << input.TetGen.Seconds
        << " s)";
  }
  out << std::setprecision(6) << "; mean edge " << meanEdge << "\n";

  FoldoverFreeDeformationOptions options;
  options.Kernel = ParseKernelOption(settings.Kernel, "--kernel");
  options.SafetyFactor = settings.SafetyFactor;
  options.MaximumIterations = settings.MaximumIterations;
  options.RerouteCrossingPaths = !settings.NoReroute;
  options.Tolerance = tolerance;
  options.Validate();

  std::unique_ptr<ProgressBar> progress;
  if (!settings.Quiet)
  {
    progress = std::make_unique<ProgressBar>(err, "foldfree tetwarp");
    options.Observer = [&out, &progress](const IterationRecord & record)
    {
      std::ostringstream line;
      line << std::setprecision(4) << "iteration " << record.Iteration << ": delta " << record.StepLength
           << ", residual " << record.Residual;
      ProgressLine(out, line.str(), progress.get());
    };
  }

  const ITKTetrahedralMeshType::Pointer itkMesh = itk::TetrahedralMeshToITKMesh<ITKTetrahedralMeshType>(mesh);
  using FilterType = itk::FoldoverFreeLandmarkWarpMeshFilter<ITKTetrahedralMeshType>;
  auto filter = FilterType::New();
  filter->SetInput(itkMesh);
  FilterType::LandmarkContainer fixed(static_cast<std::size_t>(landmarks.Fixed.rows()));
  FilterType::LandmarkContainer moving(fixed.size());
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      fixed[k][d] = landmarks.Fixed(Eigen::Index(k), d);
      moving[k][d] = landmarks.Moving(Eigen::Index(k), d);
    }
  }
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->SetOptions(options);
  if (progress)
  {
    ObserveProgress(*progress, filter);
  }
  const auto deformStart = Clock::now();
  try
  {
    filter->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError(error.GetDescription());
  }
  const double deformSeconds = SecondsSince(deformStart);
  progress.reset();
  const TetrahedralMeshDeformationResult & result = filter->GetResult();
  const DeformationResult<3> & deformation = result.Deformation;
  double largestResidual = 0.0;
  const PointMatrix<3> reached = deformation.Map.TransformPoints(landmarks.Fixed);
  for (Eigen::Index k = 0; k < reached.rows(); ++k)
  {
    largestResidual = std::max(largestResidual, (reached.row(k) - landmarks.Moving.row(k)).norm());
  }
  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  const Eigen::Index boundaryIntersections = BoundaryIntersections(boundary, deformation.Positions);

  nlohmann::json oneShot = nullptr;
  double oneShotSeconds = 0.0;
  OneShotMeshDeformation oneShotResult;
  if (settings.CompareOneShot)
  {
    const auto oneShotStart = Clock::now();
    oneShotResult = DeformTetrahedralMeshOneShot(mesh, landmarks.Fixed, landmarks.Moving, options.Kernel);
    oneShotSeconds = SecondsSince(oneShotStart);
    oneShot = { { "kernel", options.Kernel.Describe() },
                { "inverted_tets", oneShotResult.InvertedTetrahedra },
                { "min_volume_ratio", oneShotResult.MinimumVolumeRatio },
                { "max_landmark_residual", oneShotResult.LandmarkResidual },
                { "boundary_self_intersecting_pairs", BoundaryIntersections(boundary, oneShotResult.Positions) },
                { "seconds", oneShotSeconds } };
  }

  // Outputs, in the coordinates of the input files.
  const auto writeStart = Clock::now();
  const bool ras = settings.MeshCoordinates == "RAS";
  const auto inFileCoordinates = [ras](PointMatrix<3> points)
  {
    if (ras)
    {
      FlipRAS(points);
    }
    return points;
  };
  PointMatrix<3> displacement = deformation.Positions - mesh.Vertices;
  if (ras)
  {
    FlipRAS(displacement);
  }
  const Eigen::VectorXd vertexJacobian = deformation.LogJacobianDeterminant.array().exp();
  {
    TetrahedralMesh deformed = mesh;
    deformed.Vertices = inFileCoordinates(deformation.Positions);
    WriteTetrahedralMesh(
      staged.Stage(settings.Output),
      deformed,
      { NamedArray{ "Displacement", displacement }, NamedArray{ "JacobianDeterminant", vertexJacobian } },
      { NamedArray{ "VolumeRatio", result.VolumeRatios },
        NamedArray{ "JacobianDeterminant", result.CentroidJacobianDeterminants } });
  }
  if (!settings.Surfaces.empty())
  {
    TriangleSurface surface = boundary;
    surface.Vertices = inFileCoordinates(deformation.Positions);
    surface.PointData.push_back(NamedArray{ "Displacement", displacement });
    WriteSurface(staged.Stage(settings.Surfaces), CompactSurface(surface));
  }
  if (!settings.Tetrahedralization.empty())
  {
    TetrahedralMesh original = mesh;
    original.Vertices = inFileCoordinates(mesh.Vertices);
    WriteTetrahedralMesh(staged.Stage(settings.Tetrahedralization), original);
  }
  if (!settings.OneShotOutput.empty())
  {
    TetrahedralMesh oneShotMesh = mesh;
    oneShotMesh.Vertices = inFileCoordinates(oneShotResult.Positions);
    WriteTetrahedralMesh(staged.Stage(settings.OneShotOutput),
                         oneShotMesh,
                         {},
                         { NamedArray{ "VolumeRatio", oneShotResult.VolumeRatios } });
  }

  nlohmann::json report;
  report["command"] = "tetwarp";
  report["version"] = VersionString();
  report["input"] = {
    { "meshes", settings.Meshes },
    { "label_image", settings.LabelImage.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.LabelImage) },
    { "label", settings.LabelImage.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Label) },
    { "mesh_coordinates", settings.MeshCoordinates },
    { "landmarks",
      settings.Landmarks.empty() ? nlohmann::json{ settings.FixedLandmarks, settings.MovingLandmarks }
                                 : nlohmann::json(settings.Landmarks) }
  };
  report["mesh"] = { { "vertices", mesh.Vertices.rows() },
                     { "tetrahedra", mesh.Tetrahedra.rows() },
                     { "regions", mesh.Regions.size() ? mesh.Regions.maxCoeff() : 1 },
                     { "mean_edge_length", meanEdge },
                     { "boundary_triangles", boundary.Triangles.rows() } };
  if (input.Tetrahedralized)
  {
    report["tetgen"] = { { "switches", "-" + input.TetGen.Switches },
                         { "input_components", input.TetGen.InputComponents },
                         { "enclosed_regions", input.TetGen.EnclosedRegions },
                         { "material_regions", input.TetGen.MaterialRegions },
                         { "seconds", input.TetGen.Seconds } };
  }
  else
  {
    report["tetgen"] = nullptr;
  }
  report["landmarks"] = landmarks.Fixed.rows();
  report["kernel"] = options.Kernel.Describe();
  report["safety_factor"] = options.SafetyFactor;
  report["tolerance"] = tolerance;
  report["converged"] = deformation.Converged;
  report["stop_reason"] = deformation.StopReason;
  report["iterations"] = deformation.Iterations.size();
  report["iteration_records"] = IterationsJSON(deformation.Iterations);
  report["max_landmark_residual"] = largestResidual;
  report["inverted_tets"] = result.InvertedTetrahedra;
  report["min_volume_ratio"] = result.MinimumVolumeRatio;
  report["max_volume_ratio"] = result.MaximumVolumeRatio;
  report["min_det_j_vertices"] = vertexJacobian.minCoeff();
  report["min_det_j_centroids"] = result.CentroidJacobianDeterminants.minCoeff();
  report["limited_steps"] = result.LimitedSteps;
  report["step_halvings"] = result.Halvings;
  report["boundary_self_intersecting_pairs"] = boundaryIntersections;
  report["one_shot"] = oneShot;
  report["outputs"] = { { "mesh", settings.Output },
                        { "surfaces", settings.Surfaces },
                        { "tetrahedralization", settings.Tetrahedralization },
                        { "one_shot_mesh", settings.OneShotOutput },
                        { "report", settings.Report } };
  report["seconds"] = {
    { "read", readSeconds },        { "tetrahedralize", input.TetGen.Seconds }, { "deform", deformSeconds },
    { "one_shot", oneShotSeconds }, { "write", SecondsSince(writeStart) },      { "total", SecondsSince(start) }
  };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();

  out << std::setprecision(6) << "foldfree tetwarp: " << landmarks.Fixed.rows() << " landmark pairs, kernel "
      << options.Kernel.Describe() << "\n"
      << (deformation.Converged ? "converged" : "NOT converged") << " after " << deformation.Iterations.size()
      << " iterations (" << deformation.StopReason << "); max landmark residual " << std::setprecision(3)
      << largestResidual << " (tolerance " << tolerance << ")\n"
      << "tetrahedra: inverted " << result.InvertedTetrahedra << ", volume ratio min " << result.MinimumVolumeRatio
      << ", max " << result.MaximumVolumeRatio << "; steps shortened by the per-tetrahedron check "
      << result.LimitedSteps << " (" << result.Halvings << " halvings); boundary self-intersections "
      << boundaryIntersections << "\n";
  if (settings.CompareOneShot)
  {
    out << "one-shot " << options.Kernel.Describe() << ": inverted tetrahedra " << oneShotResult.InvertedTetrahedra
        << " of " << mesh.Tetrahedra.rows() << ", volume ratio min " << oneShotResult.MinimumVolumeRatio
        << ", boundary self-intersections " << oneShot["boundary_self_intersecting_pairs"].get<Eigen::Index>() << "\n";
  }
  out << "time: tetrahedralize " << input.TetGen.Seconds << " s, deform " << deformSeconds << " s, total "
      << SecondsSince(start) << " s\n"
      << "wrote:\n";
  for (const auto & [what, path] : { std::pair<const char *, std::string>{ "deformed mesh     ", settings.Output },
                                     { "boundary surfaces ", settings.Surfaces },
                                     { "tetrahedralization", settings.Tetrahedralization },
                                     { "one-shot mesh     ", settings.OneShotOutput },
                                     { "report            ", settings.Report } })
  {
    if (!path.empty())
    {
      out << "  " << what << " '" << path << "'\n";
    }
  }
  if (!deformation.Converged)
  {
    err << "foldfree tetwarp: the landmarks were not all reached (largest residual " << largestResidual
        << "); the outputs are written and no tetrahedron is inverted, but see the report\n";
    return ExitFailure;
  }
  return ExitSuccess;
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
  auto * pairs = app.add_option(
    "-l,--landmarks",
    settings.Landmarks,
    "Landmark pair CSV, header fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z[,label]: fixed = where a mesh "
    "point is, moving = where it must go");
  auto * fixedLandmarks = app.add_option(
    "--fixed-landmarks",
    settings.FixedLandmarks,
    "Landmarks in the fixed space, the mesh's: Slicer .fcsv/.mrk.json, CSV with header x,y,z, elastix .pts");
  auto * movingLandmarks = app.add_option("--moving-landmarks",
                                          settings.MovingLandmarks,
                                          "Where each fixed landmark must go, in the moving space (same formats; "
                                          "paired by label or order, see --pair-by-order)");
  // The spellings before 0.2, hidden from --help; a deprecation line is printed below when they are used.
  auto * sourceLandmarks = app.add_option("--source-landmarks", settings.SourceLandmarks)->group("");
  auto * targetLandmarks = app.add_option("--target-landmarks", settings.TargetLandmarks)->group("");
  // The hidden spellings are checked against --landmarks after parsing (CLI11 names a hidden option ""), and
  // --fixed-/--moving-landmarks need each other once the spellings are merged.
  pairs->excludes(fixedLandmarks)->excludes(movingLandmarks);
  auto * pairByOrder = app.add_flag(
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
  auto * compare = app.add_flag("--compare-one-shot",
                                settings.CompareOneShot,
                                "Also apply the single-solve RBF (as ITK's thin-plate spline) and count its inverted "
                                "tetrahedra");
  app.add_option("--one-shot-output", settings.OneShotOutput, "Write the one-shot mesh (.vtu, cell data VolumeRatio)")
    ->needs(compare);
  app.add_option("--threads", settings.Threads, "Number of threads (default: all cores)")->check(CLI::Range(1u, 1024u));
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress bar or per-iteration lines");
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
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
                                               fixedLandmarks,
                                               sourceLandmarks,
                                               &settings.FixedLandmarks,
                                               &settings.SourceLandmarks },
                                     Spelling{ "--moving-landmarks",
                                               "--target-landmarks",
                                               movingLandmarks,
                                               targetLandmarks,
                                               &settings.MovingLandmarks,
                                               &settings.TargetLandmarks } })
  {
    if (spelling.DeprecatedOption->count() == 0)
    {
      continue;
    }
    if (pairs->count() > 0)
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
  const bool fixedGiven = fixedLandmarks->count() > 0 || sourceLandmarks->count() > 0;
  const bool movingGiven = movingLandmarks->count() > 0 || targetLandmarks->count() > 0;
  if (fixedGiven != movingGiven)
  {
    app.exit(fixedGiven ? CLI::RequiresError("--fixed-landmarks", "--moving-landmarks")
                        : CLI::RequiresError("--moving-landmarks", "--fixed-landmarks"),
             out,
             err);
    return ExitUsage;
  }
  if (pairByOrder->count() > 0 && !fixedGiven)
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
  return RunReportingErrors(
    "tetwarp",
    err,
    [&]() -> int
    {
      const std::vector<std::string> outputs{
        settings.Output, settings.Surfaces, settings.Tetrahedralization, settings.OneShotOutput, settings.Report
      };
      const std::vector<std::string> options{
        "--output", "--surfaces", "--tetrahedralization", "--one-shot-output", "--report"
      };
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
