// foldfree magnify: enlarge a region of interest inside its image without a fold, and blend the enlarged patch in
// by Poisson cloning (thesis Sec. 5.3); frame by frame for a video.
#include "ffMagnifyCommand.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffDiskEmbedding.h"
#include "ffFileExtension.h"
#include "ffFoldoverFreeShapeDeformation.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffMeshOverlayPNG.h"
#include "ffPlanarImageWarp.h"
#include "ffPlanarMeshes.h"
#include "ffPoissonCloning.h"
#include "ffTriangleMeshBackwardMap.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <regex>

namespace foldfree
{
namespace
{
namespace fs = std::filesystem;

struct MagnifySettings
{
  std::string Image;
  std::string Frames;
  std::vector<double> ROI;
  double Zoom{ 2.0 };
  std::string Output;
  std::string Report;
  std::string PNG;
  double Step{ 8.0 };
  std::string Interpolation{ "bspline" };
  std::string FieldInterpolation{ "linear" };
  bool NoBlend{ false };
  bool Force{ false };
  bool Quiet{ false };
};

// The files a glob names: the pattern's folder, and the file names matching its last part (* and ?), sorted.
std::vector<std::string>
ExpandFrames(const std::string & pattern)
{
  const fs::path path(pattern);
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::string expression;
  for (const char c : path.filename().string())
  {
    if (c == '*')
    {
      expression += ".*";
    }
    else if (c == '?')
    {
      expression += '.';
    }
    else if (std::isalnum(static_cast<unsigned char>(c)))
    {
      expression += c;
    }
    else
    {
      expression += std::string("\\") + c;
    }
  }
  std::error_code error;
  if (!fs::is_directory(folder, error))
  {
    throw InputError("--frames '" + pattern + "': the folder '" + folder.string() + "' does not exist");
  }
  const std::regex matcher(expression);
  std::vector<std::string> files;
  for (const auto & entry : fs::directory_iterator(folder))
  {
    if (entry.is_regular_file() && std::regex_match(entry.path().filename().string(), matcher))
    {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
  {
    throw InputError("--frames '" + pattern + "': no file matches");
  }
  return files;
}

Eigen::ArrayXXd
ToArray(const PlanarImage * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  Eigen::ArrayXXd array = Eigen::ArrayXXd::Zero(Eigen::Index(size[1]), Eigen::Index(size[0]));
  const float * buffer = image->GetBufferPointer();
  for (Eigen::Index r = 0; r < array.rows(); ++r)
  {
    for (Eigen::Index c = 0; c < array.cols(); ++c)
    {
      array(r, c) = buffer[r * array.cols() + c];
    }
  }
  return array;
}

void
FromArray(const Eigen::ArrayXXd & array, PlanarImage * image)
{
  float * buffer = image->GetBufferPointer();
  for (Eigen::Index r = 0; r < array.rows(); ++r)
  {
    for (Eigen::Index c = 0; c < array.cols(); ++c)
    {
      buffer[r * array.cols() + c] = float(array(r, c));
    }
  }
}

// The magnification of one picture, given the deformation shared by all frames.
struct Magnifier
{
  PointMatrix<2> WarpSources;  // per output pixel, where it comes from (the deformed view field)
  PointMatrix<2> PatchSources; // per patch pixel, where it comes from in the ROI (the enlarged patch)
  int PatchRow{ 0 }, PatchColumn{ 0 }, PatchHeight{ 0 }, PatchWidth{ 0 };
};

struct MagnifiedFrame
{
  PlanarImage::Pointer Image;
  /** The seam measure of the deformed view field alone (no patch): the image's own structure across the border. */
  double FieldSeam{ 0.0 };
  double NaiveSeam{ 0.0 };
  double BlendedSeam{ 0.0 };
};

MagnifiedFrame
MagnifyFrame(const PlanarImage * input,
             const Magnifier & magnifier,
             PlanarInterpolation fieldInterpolation,
             PlanarInterpolation interpolation,
             bool blend)
{
  MagnifiedFrame frame;
  const PlanarImage::Pointer warped = ResampleAtSources(input, magnifier.WarpSources, input, fieldInterpolation, 0.0);
  auto patchGrid = PlanarImage::New();
  PlanarImage::SizeType patchSize;
  patchSize[0] = itk::SizeValueType(magnifier.PatchWidth);
  patchSize[1] = itk::SizeValueType(magnifier.PatchHeight);
  patchGrid->SetRegions(patchSize);
  const PlanarImage::Pointer patch = ResampleAtSources(input, magnifier.PatchSources, patchGrid, interpolation, 0.0);
  const Eigen::ArrayXXd background = ToArray(warped);
  const Eigen::ArrayXXd patchArray = ToArray(patch);
  Eigen::ArrayXXd naive = background;
  naive.block(magnifier.PatchRow, magnifier.PatchColumn, magnifier.PatchHeight, magnifier.PatchWidth) = patchArray;
  const Eigen::ArrayXXd blended =
    blend ? PoissonClone(background, patchArray, magnifier.PatchRow, magnifier.PatchColumn) : naive;
  frame.FieldSeam = SeamGradientJump(
    background, magnifier.PatchRow, magnifier.PatchColumn, magnifier.PatchHeight, magnifier.PatchWidth);
  frame.NaiveSeam =
    SeamGradientJump(naive, magnifier.PatchRow, magnifier.PatchColumn, magnifier.PatchHeight, magnifier.PatchWidth);
  frame.BlendedSeam =
    SeamGradientJump(blended, magnifier.PatchRow, magnifier.PatchColumn, magnifier.PatchHeight, magnifier.PatchWidth);
  frame.Image = warped;
  FromArray(blended, frame.Image);
  return frame;
}
} // namespace

int
RunMagnifyCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  MagnifySettings settings;
  CLI::App app{ "Magnify a square region of an image (or of every frame of a video) inside its view field (thesis "
                "Sec. 5.3): the ROI's boundary is enlarged by --zoom about its centre, the image border\n"
                "holds, the view field between them is deformed without a fold, and the enlarged ROI (interpolated "
                "by B-spline or windowed sinc) is blended in by Poisson cloning.",
                "foldfree magnify" };
  auto * input = app.add_option_group("input", "What to magnify (exactly one)");
  input->add_option("--image", settings.Image, "2-D image (.png .jpg .nii .mha ...)");
  input->add_option("--frames", settings.Frames, "Frames of a video: 'folder/*.png' (quoted), processed in name order");
  input->require_option(1);
  app.add_option("--roi", settings.ROI, "X,Y,W,H: the region of interest in pixels (x = column, y = row)")
    ->required()
    ->delimiter(',')
    ->expected(4);
  app.add_option("--zoom", settings.Zoom, "Enlargement of the ROI, > 1")->capture_default_str();
  app
    .add_option("-o,--output",
                settings.Output,
                "Magnified image (--image; same grid and type), or an existing folder for the frames (same names)")
    ->required();
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: measured zoom, flipped_triangles, distortion outside the ROI, seam jumps, timings");
  app.add_option("--png", settings.PNG, "Picture of the deformed view field's mesh over the (first) result");
  app.add_option("--step", settings.Step, "Grid step of the view field's mesh in pixels")
    ->capture_default_str()
    ->check(CLI::Range(2.0, 1e6));
  app
    .add_option("--interpolation",
                settings.Interpolation,
                "Upsampler of the enlarged ROI (the stand-in for the thesis' super-resolution): linear, bspline "
                "(cubic), sinc (windowed, radius 4)")
    ->capture_default_str();
  app
    .add_option("--field-interpolation",
                settings.FieldInterpolation,
                "Sampling of the deformed view field around it: nearest, linear, bspline, sinc")
    ->capture_default_str();
  app.add_flag("--no-blend", settings.NoBlend, "Paste the enlarged patch without Poisson cloning (to compare)");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress lines");
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "magnify",
    err,
    [&]() -> int
    {
      using Clock = std::chrono::steady_clock;
      const auto start = Clock::now();
      const PlanarInterpolation interpolation = ParsePlanarInterpolation(settings.Interpolation, "--interpolation");
      const PlanarInterpolation fieldInterpolation =
        ParsePlanarInterpolation(settings.FieldInterpolation, "--field-interpolation");
      if (!(settings.Zoom > 1.0) || !std::isfinite(settings.Zoom))
      {
        throw InputError("--zoom " + std::to_string(settings.Zoom) + ": the magnifier enlarges, the zoom must be > 1");
      }
      if (!settings.PNG.empty() && LowerCaseExtension(settings.PNG) != ".png")
      {
        throw InputError("--png '" + settings.PNG + "': the picture is a .png");
      }
      const bool video = !settings.Frames.empty();
      const std::vector<std::string> inputs = video ? ExpandFrames(settings.Frames) : std::vector{ settings.Image };
      std::vector<std::string> outputs;
      if (video)
      {
        std::error_code error;
        if (!fs::is_directory(settings.Output, error))
        {
          throw InputError("--output '" + settings.Output + "': with --frames the output is an existing folder");
        }
        for (const std::string & frame : inputs)
        {
          outputs.push_back((fs::path(settings.Output) / fs::path(frame).filename()).string());
        }
      }
      else
      {
        outputs.push_back(settings.Output);
      }
      for (const std::string & path : outputs)
      {
        CheckOutputPath(path, settings.Force, "--output");
        CheckImageOutputFormat(path, "--output");
      }
      for (const auto & [path, option] :
           { std::pair<std::string, std::string>{ settings.PNG, "--png" }, { settings.Report, "--report" } })
      {
        if (!path.empty())
        {
          CheckOutputPath(path, settings.Force, option);
        }
      }
      std::vector<std::string> allOutputs = outputs;
      allOutputs.push_back(settings.PNG);
      allOutputs.push_back(settings.Report);
      CheckDistinctPaths(inputs, allOutputs);

      // Every frame is read before any work, so a bad one leaves nothing behind.
      std::vector<ImageInformation> informations;
      std::vector<PlanarImage::Pointer> images;
      for (const std::string & path : inputs)
      {
        const std::string option = video ? "--frames" : "--image";
        informations.push_back(ReadImageInformation(path, option));
        if (informations.back().Dimension != 2)
        {
          throw InputError(option + " '" + path + "': a 2-D image is needed");
        }
        images.push_back(ReadImage<PlanarImage>(path, option));
        if (images.back()->GetLargestPossibleRegion().GetSize() != images.front()->GetLargestPossibleRegion().GetSize())
        {
          throw InputError("--frames '" + path + "': its size differs from the first frame's");
        }
      }
      const auto size = images.front()->GetLargestPossibleRegion().GetSize();
      const int width = int(size[0]);
      const int height = int(size[1]);
      const double x = settings.ROI[0], y = settings.ROI[1], w = settings.ROI[2], h = settings.ROI[3];
      if (!(w >= 4.0 && h >= 4.0) || !(x >= 0.0 && y >= 0.0 && x + w <= width - 1 && y + h <= height - 1))
      {
        throw InputError("--roi " + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(w) + "," +
                         std::to_string(h) + ": the region must be at least 4 x 4 pixels and lie inside the " +
                         std::to_string(width) + " x " + std::to_string(height) + " image");
      }
      const Eigen::RowVector2d centre(x + 0.5 * w, y + 0.5 * h);
      const double zoomedWidth = settings.Zoom * w, zoomedHeight = settings.Zoom * h;
      const Eigen::RowVector2d low = centre - 0.5 * Eigen::RowVector2d(zoomedWidth, zoomedHeight);
      const Eigen::RowVector2d high = centre + 0.5 * Eigen::RowVector2d(zoomedWidth, zoomedHeight);
      // The enlarged ROI must leave a band of at least two grid cells to the image border for the view field to
      // absorb the enlargement.
      if (!(low.minCoeff() >= 2.0 * settings.Step && high.x() <= width - 1 - 2.0 * settings.Step &&
            high.y() <= height - 1 - 2.0 * settings.Step))
      {
        throw InputError("--zoom " + std::to_string(settings.Zoom) + ": the enlarged ROI (" +
                         std::to_string(zoomedWidth) + " x " + std::to_string(zoomedHeight) +
                         " pixels) must stay two --step cells inside the image");
      }

      // The view field's mesh, with the ROI's boundary (every ~step pixels) and the image border as constraints.
      PlanarMesh mesh = TriangulateRectangle(width - 1.0, height - 1.0, settings.Step);
      std::vector<Eigen::RowVector2d> roiPoints;
      const int alongX = std::max(2, int(std::ceil(w / settings.Step)));
      const int alongY = std::max(2, int(std::ceil(h / settings.Step)));
      for (int i = 0; i < alongX; ++i)
      {
        roiPoints.emplace_back(x + w * i / alongX, y);
        roiPoints.emplace_back(x + w * (alongX - i) / alongX, y + h);
      }
      for (int j = 0; j < alongY; ++j)
      {
        roiPoints.emplace_back(x + w, y + h * j / alongY);
        roiPoints.emplace_back(x, y + h * (alongY - j) / alongY);
      }
      PointMatrix<2> roi(Eigen::Index(roiPoints.size()), 2);
      for (std::size_t k = 0; k < roiPoints.size(); ++k)
      {
        roi.row(Eigen::Index(k)) = roiPoints[k];
      }
      std::vector<int> constraints = InsertPoints(mesh, roi, 1e-9, "--roi");
      PointMatrix<2> targets(Eigen::Index(constraints.size()), 2);
      for (std::size_t k = 0; k < constraints.size(); ++k)
      {
        targets.row(Eigen::Index(k)) = centre + settings.Zoom * (roi.row(Eigen::Index(k)) - centre);
      }
      const Eigen::Index roiConstraints = Eigen::Index(constraints.size());
      for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
      {
        const Eigen::RowVector2d p = mesh.Vertices.row(v);
        if (p.x() <= 0.0 || p.y() <= 0.0 || p.x() >= width - 1.0 || p.y() >= height - 1.0)
        {
          constraints.push_back(int(v));
          targets.conservativeResize(targets.rows() + 1, 2);
          targets.row(targets.rows() - 1) = p;
        }
      }
      ShapeDeformationOptions options;
      options.Tolerance = 1e-3;
      const auto solveStart = Clock::now();
      const ShapeDeformationResult deformation =
        DeformShapeFoldoverFree(mesh.Vertices, mesh.Triangles, constraints, targets, options);
      const double solveSeconds = SecondsSince(solveStart);

      // The zoom measured on the deformed mesh: the ROI boundary's extent after against before.
      Eigen::RowVector2d before = Eigen::RowVector2d::Constant(INFINITY), beforeHigh = -before;
      Eigen::RowVector2d after = before, afterHigh = -before;
      for (Eigen::Index k = 0; k < roiConstraints; ++k)
      {
        before = before.cwiseMin(deformation.RestVertices.row(constraints[std::size_t(k)]));
        beforeHigh = beforeHigh.cwiseMax(deformation.RestVertices.row(constraints[std::size_t(k)]));
        after = after.cwiseMin(deformation.Positions.row(constraints[std::size_t(k)]));
        afterHigh = afterHigh.cwiseMax(deformation.Positions.row(constraints[std::size_t(k)]));
      }
      const Eigen::RowVector2d measuredZoom = (afterHigh - after).cwiseQuotient(beforeHigh - before);
      // Distortion of the view field outside the enlarged ROI.
      std::vector<int> outside;
      for (Eigen::Index t = 0; t < deformation.Triangles.rows(); ++t)
      {
        Eigen::RowVector2d centroid = Eigen::RowVector2d::Zero();
        for (int c = 0; c < 3; ++c)
        {
          centroid += deformation.Positions.row(deformation.Triangles(t, c)) / 3.0;
        }
        if ((centroid.array() < low.array()).any() || (centroid.array() > high.array()).any())
        {
          outside.push_back(int(t));
        }
      }
      TriangleMatrix outsideTriangles(Eigen::Index(outside.size()), 3);
      for (std::size_t k = 0; k < outside.size(); ++k)
      {
        outsideTriangles.row(Eigen::Index(k)) = deformation.Triangles.row(outside[k]);
      }
      const DeformationDistortion outsideDistortion =
        MeasureDistortion(deformation.RestVertices, deformation.Positions, outsideTriangles);

      Magnifier magnifier;
      magnifier.WarpSources =
        BackwardMapPixels(deformation.RestVertices, deformation.Positions, deformation.Triangles, width, height);
      magnifier.PatchColumn = int(std::ceil(low.x()));
      magnifier.PatchRow = int(std::ceil(low.y()));
      magnifier.PatchWidth = int(std::floor(high.x())) - magnifier.PatchColumn + 1;
      magnifier.PatchHeight = int(std::floor(high.y())) - magnifier.PatchRow + 1;
      magnifier.PatchSources.resize(Eigen::Index(magnifier.PatchWidth) * magnifier.PatchHeight, 2);
      for (int r = 0; r < magnifier.PatchHeight; ++r)
      {
        for (int c = 0; c < magnifier.PatchWidth; ++c)
        {
          const Eigen::RowVector2d pixel(magnifier.PatchColumn + c, magnifier.PatchRow + r);
          magnifier.PatchSources.row(Eigen::Index(r) * magnifier.PatchWidth + c) =
            centre + (pixel - centre) / settings.Zoom;
        }
      }

      StagedOutputs staged;
      nlohmann::json frames = nlohmann::json::array();
      PlanarImage::Pointer first;
      const auto warpStart = Clock::now();
      for (std::size_t f = 0; f < images.size(); ++f)
      {
        const MagnifiedFrame frame =
          MagnifyFrame(images[f], magnifier, fieldInterpolation, interpolation, !settings.NoBlend);
        WriteImage<2>(frame.Image.GetPointer(), staged.Stage(outputs[f]), informations[f], outputs[f]);
        frames.push_back({ { "input", inputs[f] },
                           { "output", outputs[f] },
                           { "seam_jump_view_field", frame.FieldSeam },
                           { "seam_jump_pasted", frame.NaiveSeam },
                           { "seam_jump", frame.BlendedSeam } });
        if (!first)
        {
          first = frame.Image;
        }
        if (!settings.Quiet && video)
        {
          ProgressLine(err, "  frame " + std::to_string(f + 1) + " of " + std::to_string(images.size()));
        }
      }
      const double warpSeconds = SecondsSince(warpStart);
      if (!settings.PNG.empty())
      {
        OverlayView view;
        view.Width = width;
        view.Height = height;
        OverlayContent content;
        content.Background = GreyBytes(first);
        content.Frame.resize(4, 2);
        content.Frame << low.x(), low.y(), high.x(), low.y(), high.x(), high.y(), low.x(), high.y();
        WriteMeshOverlayPNG(
          staged.Stage(settings.PNG), settings.PNG, view, deformation.Positions, deformation.Triangles, content);
      }
      nlohmann::json report;
      report["command"] = "magnify";
      report["version"] = VersionString();
      report["roi"] = settings.ROI;
      report["zoom"] = settings.Zoom;
      report["measured_zoom"] = { measuredZoom.x(), measuredZoom.y() };
      report["enlarged_roi"] = {
        magnifier.PatchColumn, magnifier.PatchRow, magnifier.PatchWidth, magnifier.PatchHeight
      };
      report["interpolation"] = settings.Interpolation;
      report["field_interpolation"] = settings.FieldInterpolation;
      report["blend"] = settings.NoBlend ? "none (pasted)" : "Poisson cloning (Eq. 5.11)";
      report["vertices"] = deformation.RestVertices.rows();
      report["triangles"] = deformation.Triangles.rows();
      report["roi_constraints"] = roiConstraints;
      report["border_constraints"] = Eigen::Index(constraints.size()) - roiConstraints;
      report["converged"] = deformation.Converged;
      report["stop_reason"] = deformation.StopReason;
      report["flipped_triangles"] = deformation.Distortion.FlippedTriangles;
      report["max_constraint_residual"] = deformation.Residual;
      report["iterations"] = deformation.LocalGlobalIterations + deformation.FinishingIterations;
      report["distortion"] = { { "mean_condition_number", deformation.Distortion.MeanConditionNumber },
                               { "max_condition_number", deformation.Distortion.MaximumConditionNumber },
                               { "arap_energy", deformation.Distortion.ARAPEnergy } };
      report["distortion_outside_roi"] = { { "triangles", outside.size() },
                                           { "mean_condition_number", outsideDistortion.MeanConditionNumber },
                                           { "max_condition_number", outsideDistortion.MaximumConditionNumber } };
      report["frames"] = frames;
      report["seconds"] = { { "deformation", solveSeconds },
                            { "frames", warpSeconds },
                            { "total", SecondsSince(start) } };
      if (!settings.Report.empty())
      {
        WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
      }
      staged.Commit();
      out << "foldfree magnify: ROI " << w << " x " << h << " at (" << x << ", " << y << ") enlarged " << settings.Zoom
          << "x in " << images.size() << " frame(s); measured zoom " << std::setprecision(4) << measuredZoom.x()
          << " x " << measuredZoom.y() << ", flipped triangles " << deformation.Distortion.FlippedTriangles
          << ", mean condition outside the ROI " << outsideDistortion.MeanConditionNumber << "\n"
          << "seam jump across the ROI border: view field alone " << frames[0]["seam_jump_view_field"].get<double>()
          << ", pasted " << frames[0]["seam_jump_pasted"].get<double>() << ", blended "
          << frames[0]["seam_jump"].get<double>() << "\n";
      PrintWrittenFiles(out,
                        { { video ? "frames in" : "magnified", settings.Output },
                          { "picture", settings.PNG },
                          { "report", settings.Report } });
      if (!deformation.Converged)
      {
        err << "foldfree magnify: the ROI boundary did not reach its enlarged place (residual " << deformation.Residual
            << ")\n";
        return ExitFailure;
      }
      return ExitSuccess;
    });
}

} // namespace foldfree
