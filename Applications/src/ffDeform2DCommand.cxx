// foldfree deform2d: topology-preserving deformation of a 2-D image, mesh or shape (thesis Ch. 5).
#include "ffDeform2DCommand.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffDiskEmbedding.h"
#include "ffFileExtension.h"
#include "ffFoldoverFreeShapeDeformation.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffMeshOverlayPNG.h"
#include "ffPlanarConstraintFile.h"
#include "ffPlanarImageWarp.h"
#include "ffPlanarMeshes.h"
#include "ffShapeTriangulation.h"
#include "ffSurfaceIO.h"
#include "ffTriangleMeshBackwardMap.h"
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
struct Deform2DSettings
{
  std::string Image;
  std::string Mesh;
  std::string Shape;
  std::string Constraints;
  std::string Output;
  std::string Report;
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
  bool Force{ false };
  bool Quiet{ false };
};

nlohmann::json
DistortionJSON(const DeformationDistortion & distortion)
{
  return { { "flipped_triangles", distortion.FlippedTriangles },
           { "mean_condition_number", distortion.MeanConditionNumber },
           { "max_condition_number", distortion.MaximumConditionNumber },
           { "arap_energy", distortion.ARAPEnergy } };
}

// A planar mesh read from a surface file: z must be 0, the triangles consistently oriented (turned counter-clockwise
// if they all run the other way; `reversed` says so, so the output keeps the input's orientation).
PlanarMesh
ReadPlanarMesh(const std::string & path, bool & reversed)
{
  const TriangleSurface surface = ReadSurface(path);
  const double scale = (surface.Vertices.colwise().maxCoeff() - surface.Vertices.colwise().minCoeff()).maxCoeff();
  if (surface.Vertices.col(2).cwiseAbs().maxCoeff() > 1e-9 * std::max(scale, 1.0))
  {
    throw InputError("--mesh '" + path + "': the mesh is not planar (a 2-D mesh has z = 0 at every vertex)");
  }
  PlanarMesh mesh;
  mesh.Vertices = surface.Vertices.leftCols(2);
  mesh.Triangles = surface.Triangles;
  BoundaryLoops(mesh.Triangles, mesh.Vertices.rows(), "--mesh '" + path + "'");
  const Eigen::VectorXd areas = DoubleSignedAreas(mesh.Vertices, mesh.Triangles);
  reversed = areas.sum() < 0.0;
  if (reversed)
  {
    mesh.Triangles.col(1).swap(mesh.Triangles.col(2));
  }
  const Eigen::VectorXd oriented = DoubleSignedAreas(mesh.Vertices, mesh.Triangles);
  Eigen::Index worst = 0;
  if (oriented.minCoeff(&worst) <= 0.0)
  {
    throw InputError("--mesh '" + path + "': triangle " + std::to_string(worst) +
                     (oriented(worst) == 0.0 ? " is degenerate" : " is flipped against the others") +
                     " (the input must be a valid planar triangulation)");
  }
  return mesh;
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
                 "JSON report: flipped_triangles, max_constraint_residual, iterations, distortion, baselines, timings");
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
    "deform2d",
    err,
    [&]() -> int
    {
      using Clock = std::chrono::steady_clock;
      const auto start = Clock::now();
      const bool meshInput = !settings.Mesh.empty();
      const std::string inputPath =
        meshInput ? settings.Mesh : (settings.Image.empty() ? settings.Shape : settings.Image);
      const std::string inputOption = meshInput ? "--mesh" : (settings.Image.empty() ? "--shape" : "--image");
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
      CheckDistinctPaths({ inputPath, settings.Constraints }, { settings.Output, settings.PNG, settings.Report });
      ShapeDeformationOptions options;
      options.Bound = settings.Bound == "alpha" ? LocalStepBound::AlphaScaling : LocalStepBound::RotationAndStretch;
      options.RotationStretch.MinimumStretch = settings.MinimumStretch;
      options.RotationStretch.MaximumStretch = settings.MaximumStretch;
      options.RotationStretch.MaximumRotation = settings.MaximumRotation * M_PI / 180.0;
      options.MinimumDeterminant = settings.MinimumDeterminant;
      options.MaximumDeterminant = settings.MaximumDeterminant;
      options.MaximumIterations = settings.MaximumIterations;
      options.FinishWithRBF = !settings.NoFinish;
      // The bounds are checked on a matrix before any work, with the option names.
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
      const PlanarInterpolation interpolation = ParsePlanarInterpolation(
        settings.Interpolation.empty() ? (settings.Shape.empty() ? "bspline" : "nearest") : settings.Interpolation,
        "--interpolation");

      // The domain.
      PlanarMesh mesh;
      bool reversed = false;
      PlanarImage::Pointer image;
      ImageInformation information;
      if (meshInput)
      {
        const std::string extension = LowerCaseExtension(settings.Output);
        if (extension != ".obj" && extension != ".off" && extension != ".ply" && extension != ".vtp" &&
            extension != ".stl")
        {
          throw InputError("--output '" + settings.Output +
                           "': a --mesh deforms into a mesh (.obj .off .ply .vtp .stl)");
        }
        mesh = ReadPlanarMesh(settings.Mesh, reversed);
      }
      else
      {
        information = ReadImageInformation(inputPath, inputOption);
        if (information.Dimension != 2)
        {
          throw InputError(inputOption + " '" + inputPath + "': a 2-D image is needed, this one is " +
                           std::to_string(information.Dimension) + "-D");
        }
        image = ReadImage<PlanarImage>(inputPath, inputOption);
        const auto size = image->GetLargestPossibleRegion().GetSize();
        const double width = double(size[0]) - 1.0;
        const double height = double(size[1]) - 1.0;
        if (width < 1.0 || height < 1.0)
        {
          throw InputError(inputOption + " '" + inputPath + "': the image needs at least 2 x 2 pixels");
        }
        if (settings.Shape.empty())
        {
          mesh = TriangulateRectangle(width, height, settings.Step);
        }
        else
        {
          // The shape's boundary polygons, triangulated by constrained Delaunay refinement to --step (Sec. 5.1).
          const std::string context = "--shape '" + settings.Shape + "'";
          mesh = TriangulatePolygons(
            ShapeBoundaryPolygons(image, std::clamp(0.5 * settings.Step, 1.0, 4.0), context), settings.Step, context);
        }
      }
      const double domain = (mesh.Vertices.colwise().maxCoeff() - mesh.Vertices.colwise().minCoeff()).maxCoeff();
      options.Tolerance = settings.Tolerance > 0.0 ? settings.Tolerance : 1e-3 * domain;
      const PlanarConstraints constraints = ReadPlanarConstraints(settings.Constraints);
      const Eigen::Index inputVertices = mesh.Vertices.rows();
      const std::vector<int> vertices =
        InsertPoints(mesh, constraints.Sources, 1e-9 * domain, "--constraints '" + settings.Constraints + "'");

      // The deformation and the baselines.
      if (!settings.Quiet)
      {
        options.Observer = [&err](const ShapeIterationRecord & record)
        {
          std::ostringstream line;
          line << "  local/global " << std::setw(3) << record.Iteration << ": step " << std::fixed
               << std::setprecision(4) << record.StepFraction << ", constraint residual " << std::scientific
               << std::setprecision(3) << record.Residual;
          ProgressLine(err, line.str());
        };
      }
      const auto solveStart = Clock::now();
      const ShapeDeformationResult result =
        DeformShapeFoldoverFree(mesh.Vertices, mesh.Triangles, vertices, constraints.Targets, options);
      const double solveSeconds = SecondsSince(solveStart);
      const ShapeDeformationResult arap = DeformLocalGlobalBaseline(
        mesh.Vertices, mesh.Triangles, vertices, constraints.Targets, BaselineLocalStep::ClosestRotation);
      const ShapeDeformationResult clamping = DeformLocalGlobalBaseline(mesh.Vertices,
                                                                        mesh.Triangles,
                                                                        vertices,
                                                                        constraints.Targets,
                                                                        BaselineLocalStep::ClampedSingularValues,
                                                                        50,
                                                                        settings.MinimumStretch,
                                                                        settings.MaximumStretch);

      StagedOutputs staged;
      PlanarImage::Pointer warped;
      const auto warpStart = Clock::now();
      if (meshInput)
      {
        TriangleSurface deformed;
        deformed.Vertices = PointMatrix<3>::Zero(result.Positions.rows(), 3);
        deformed.Vertices.leftCols(2) = result.Positions;
        deformed.Triangles = result.Triangles;
        if (reversed)
        {
          deformed.Triangles.col(1).swap(deformed.Triangles.col(2));
        }
        WriteSurface(staged.Stage(settings.Output), deformed);
      }
      else
      {
        const auto size = image->GetLargestPossibleRegion().GetSize();
        const PointMatrix<2> sources =
          BackwardMapPixels(result.RestVertices, result.Positions, result.Triangles, int(size[0]), int(size[1]));
        warped = ResampleAtSources(image, sources, image, interpolation, settings.Background);
        WriteImage<2>(warped.GetPointer(), staged.Stage(settings.Output), information, settings.Output);
      }
      const double warpSeconds = SecondsSince(warpStart);
      if (!settings.PNG.empty())
      {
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
        content.ConstraintPositions.resize(Eigen::Index(vertices.size()), 2);
        for (std::size_t k = 0; k < vertices.size(); ++k)
        {
          content.ConstraintPositions.row(Eigen::Index(k)) = result.Positions.row(vertices[k]);
        }
        content.Targets = constraints.Targets;
        WriteMeshOverlayPNG(
          staged.Stage(settings.PNG), settings.PNG, view, result.Positions, result.Triangles, content);
      }
      nlohmann::json report;
      report["command"] = "deform2d";
      report["version"] = VersionString();
      report["input"] = { { "option", inputOption }, { "path", inputPath } };
      report["constraints"] = settings.Constraints;
      report["constraint_count"] = vertices.size();
      report["vertices"] = inputVertices;
      report["constraint_vertices_inserted"] = mesh.Vertices.rows() - inputVertices;
      report["triangles"] = mesh.Triangles.rows();
      report["bound"] = settings.Bound;
      report["tolerance"] = options.Tolerance;
      report["converged"] = result.Converged;
      report["stop_reason"] = result.StopReason;
      report["flipped_triangles"] = result.Distortion.FlippedTriangles;
      report["max_constraint_residual"] = result.Residual;
      report["iterations"] = result.LocalGlobalIterations + result.FinishingIterations;
      report["local_global_iterations"] = result.LocalGlobalIterations;
      report["local_global_residual"] = result.LocalGlobalResidual;
      report["finishing_iterations"] = result.FinishingIterations;
      report["added_vertices"] = result.AddedVertices;
      report["distortion"] = DistortionJSON(result.Distortion);
      report["baselines"] = { { "arap", DistortionJSON(arap.Distortion) },
                              { "eigenvalue_clamping", DistortionJSON(clamping.Distortion) } };
      report["seconds"] = { { "solve", solveSeconds }, { "warp", warpSeconds }, { "total", SecondsSince(start) } };
      if (!settings.Report.empty())
      {
        WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
      }
      staged.Commit();
      out << "foldfree deform2d: " << mesh.Vertices.rows() << " vertices, " << mesh.Triangles.rows() << " triangles, "
          << vertices.size() << " constraints\n"
          << (result.Converged ? "converged" : "NOT converged") << " after " << result.LocalGlobalIterations
          << " local/global + " << result.FinishingIterations << " RBF iterations; max constraint residual "
          << std::setprecision(3) << result.Residual << ", flipped triangles " << result.Distortion.FlippedTriangles
          << ", mean condition number " << result.Distortion.MeanConditionNumber << "\n"
          << "baselines: ARAP flips " << arap.Distortion.FlippedTriangles << ", eigenvalue clamping flips "
          << clamping.Distortion.FlippedTriangles << "\n";
      PrintWrittenFiles(
        out, { { "deformed", settings.Output }, { "picture", settings.PNG }, { "report", settings.Report } });
      if (!result.Converged)
      {
        err << "foldfree deform2d: the constraints were not all reached (largest residual " << result.Residual
            << "); the outputs are written and have no flipped triangle\n";
        return ExitFailure;
      }
      return ExitSuccess;
    },
    settings.Constraints,
    settings.Constraints);
}

} // namespace foldfree
