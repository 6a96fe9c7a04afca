// foldfree isosurface: a label region or a threshold surface of a volume, the numbers that show a fold, a picture.
#include "ffIsosurfaceCommand.h"
#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffLandmarkFileIO.h"
#include "ffScalarVolumeFromImage.h"
#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"
#include "ffVersion.h"
#include "ffVolumeSurface.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>

namespace foldfree
{
namespace
{
struct IsosurfaceSettings
{
  std::string Image;
  std::optional<double> Label;
  std::optional<double> Threshold;
  std::string Output;
  unsigned int SmoothIterations{ 0 };
  std::string PNG;
  std::string ColorBy;
  std::string Slices;
  std::string Landmarks;
  std::string Camera{ "left" };
  std::string Size{ "800x600" };
  std::string Range;
  std::string Report;
  bool Force{ false };
};

using Clock = std::chrono::steady_clock;
using FloatImageType = itk::Image<float, 3>;


/** "WxH" -> (W, H); throws InputError naming --size. */
std::pair<int, int>
ParseSize(const std::string & text)
{
  int width = 0;
  int height = 0;
  char separator = 0;
  std::istringstream stream(text);
  if (!(stream >> width >> separator >> height) || separator != 'x' || !stream.eof() || width < 16 || height < 16 ||
      width > 8192 || height > 8192)
  {
    throw InputError("--size '" + text + "': expected WIDTHxHEIGHT in pixels, each 16 to 8192 (e.g. 800x600)");
  }
  return { width, height };
}

/** "MIN:MAX" -> (MIN, MAX); throws InputError naming --range. */
std::pair<double, double>
ParseRange(const std::string & text)
{
  double minimum = 0.0;
  double maximum = 0.0;
  char separator = 0;
  std::istringstream stream(text);
  if (!(stream >> minimum >> separator >> maximum) || separator != ':' || !stream.eof() || !(minimum < maximum))
  {
    throw InputError("--range '" + text + "': expected MIN:MAX with MIN < MAX (e.g. 0:2)");
  }
  return { minimum, maximum };
}

nlohmann::json
CheckJSON(const SurfaceCheckReport & check)
{
  return { { "vertices", check.Vertices },
           { "triangles", check.Triangles },
           { "edges", check.Edges },
           { "components", check.Components },
           { "euler_characteristic", check.EulerCharacteristic },
           { "boundary_edges", check.BoundaryEdges },
           { "non_manifold_edges", check.NonManifoldEdges },
           { "degenerate_triangles", check.DegenerateTriangles },
           { "closed", check.Closed },
           { "consistently_oriented", check.ConsistentlyOriented },
           { "self_intersecting_pairs", check.SelfIntersectingPairs } };
}

int
RunIsosurface(const IsosurfaceSettings & settings, std::ostream & out)
{
  const auto start = Clock::now();
  StagedOutputs staged;
  const ImageInformation information = ReadImageInformation(settings.Image, "--image");
  if (information.Dimension != 3)
  {
    throw InputError("--image '" + settings.Image + "' is " + std::to_string(information.Dimension) +
                     "-D; isosurfaces are extracted from 3-D volumes");
  }
  const FloatImageType::Pointer image = ReadImage<FloatImageType>(settings.Image, "--image");
  const ScalarVolume volume = ScalarVolumeFromImage(image.GetPointer());
  const auto extractStart = Clock::now();
  TriangleSurface surface;
  std::ostringstream what;
  try
  {
    if (settings.Label)
    {
      what << "label " << *settings.Label;
      surface = ExtractLabelSurface(volume, *settings.Label);
    }
    else
    {
      what << "threshold " << *settings.Threshold;
      surface = ExtractIsosurface(volume, *settings.Threshold);
    }
    if (settings.SmoothIterations > 0)
    {
      surface = SmoothSurface(surface, static_cast<int>(settings.SmoothIterations));
    }
  }
  catch (const InputError & error)
  {
    throw InputError("--image '" + settings.Image + "' (" + what.str() + "): " + error.what());
  }
  const double extractSeconds = SecondsSince(extractStart);

  Eigen::VectorXd scalars;
  ScalarVolume colourVolume;
  if (!settings.ColorBy.empty())
  {
    const ImageInformation colourInformation = ReadImageInformation(settings.ColorBy, "--color-by");
    if (colourInformation.Dimension != 3)
    {
      throw InputError("--color-by '" + settings.ColorBy + "' is not a 3-D scalar image");
    }
    const FloatImageType::Pointer colour = ReadImage<FloatImageType>(settings.ColorBy, "--color-by");
    colourVolume = ScalarVolumeFromImage(colour.GetPointer());
    scalars = SampleVolume(colourVolume, surface.Vertices, 0.0);
    surface.PointData.push_back(NamedArray{ std::filesystem::path(settings.ColorBy).stem().stem().string(), scalars });
  }

  const auto checkStart = Clock::now();
  const SurfaceCheckReport check = CheckSurface(surface, true);
  const double checkSeconds = SecondsSince(checkStart);
  WriteSurface(staged.Stage(settings.Output), surface);

  double renderSeconds = 0.0;
  if (!settings.PNG.empty())
  {
    const auto renderStart = Clock::now();
    SurfaceRenderingOptions options;
    std::tie(options.Width, options.Height) = ParseSize(settings.Size);
    options.Camera = ParseCameraPreset(settings.Camera, "--camera");
    if (!settings.Range.empty())
    {
      std::tie(options.ScalarMinimum, options.ScalarMaximum) = ParseRange(settings.Range);
    }
    options.ScalarTitle =
      settings.ColorBy.empty() ? "" : std::filesystem::path(settings.ColorBy).stem().stem().string();
    RenderedSurface rendered;
    rendered.Surface = surface;
    rendered.Scalars = scalars;
    RenderSurfacesToPNG({ rendered }, options, staged.Stage(settings.PNG));
    renderSeconds = SecondsSince(renderStart);
  }

  std::vector<std::string> slices;
  if (!settings.Slices.empty())
  {
    PointMatrix<3> landmarks(0, 3);
    if (!settings.Landmarks.empty())
    {
      landmarks = ReadLandmarkSet(settings.Landmarks).Points;
    }
    if (!settings.ColorBy.empty() &&
        (colourVolume.Size != volume.Size || !colourVolume.Origin.isApprox(volume.Origin, 1e-6) ||
         !colourVolume.Spacing.isApprox(volume.Spacing, 1e-6) ||
         !colourVolume.Direction.isApprox(volume.Direction, 1e-6)))
    {
      throw InputError("--slices: the --color-by image '" + settings.ColorBy + "' lies on another grid than '" +
                       settings.Image + "'; an overlay must share the image's grid");
    }
    const Eigen::RowVector3d centre = landmarks.rows() > 0 ? Eigen::RowVector3d(landmarks.colwise().mean())
                                                           : Eigen::RowVector3d::Constant(std::nan(""));
    const std::pair<SliceOrientation, const char *> views[] = { { SliceOrientation::Axial, "slice-axial.png" },
                                                                { SliceOrientation::Coronal, "slice-coronal.png" },
                                                                { SliceOrientation::Sagittal, "slice-sagittal.png" } };
    for (const auto & [orientation, name] : views)
    {
      SliceImageOptions slice;
      slice.Orientation = orientation;
      slice.Position =
        centre(orientation == SliceOrientation::Sagittal ? 0 : (orientation == SliceOrientation::Coronal ? 1 : 2));
      if (!settings.Range.empty())
      {
        std::tie(slice.OverlayMinimum, slice.OverlayMaximum) = ParseRange(settings.Range);
      }
      const std::string path = (std::filesystem::path(settings.Slices) / name).string();
      WriteSlicePNG(volume, colourVolume, landmarks, slice, staged.Stage(path));
      slices.push_back(path);
    }
  }

  nlohmann::json report = CheckJSON(check);
  report["command"] = "isosurface";
  report["version"] = VersionString();
  report["image"] = settings.Image;
  report["label"] = settings.Label ? nlohmann::json(*settings.Label) : nlohmann::json(nullptr);
  report["threshold"] = settings.Threshold ? nlohmann::json(*settings.Threshold) : nlohmann::json(nullptr);
  report["smooth_iterations"] = settings.SmoothIterations;
  report["enclosed_volume"] = SignedVolume(surface);
  if (scalars.size() > 0)
  {
    report["color_by"] = { { "image", settings.ColorBy },
                           { "min", scalars.minCoeff() },
                           { "max", scalars.maxCoeff() },
                           { "vertices_at_or_below_0", (scalars.array() <= 0.0).count() } };
  }
  else
  {
    report["color_by"] = nullptr;
  }
  report["outputs"] = {
    { "surface", settings.Output }, { "png", settings.PNG }, { "slices", slices }, { "report", settings.Report }
  };
  report["seconds"] = { { "extract", extractSeconds },
                        { "checks", checkSeconds },
                        { "render", renderSeconds },
                        { "total", SecondsSince(start) } };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();

  out << std::setprecision(6) << "foldfree isosurface: '" << settings.Image << "', " << what.str() << ": "
      << check.Vertices << " vertices, " << check.Triangles << " triangles\n"
      << "components " << check.Components << ", Euler characteristic " << check.EulerCharacteristic
      << ", boundary edges " << check.BoundaryEdges << ", non-manifold edges " << check.NonManifoldEdges
      << ", self-intersecting triangle pairs " << check.SelfIntersectingPairs << "\n";
  if (scalars.size() > 0)
  {
    out << "'" << settings.ColorBy << "' at the vertices: min " << scalars.minCoeff() << ", max " << scalars.maxCoeff()
        << "\n";
  }
  out << "wrote:\n  surface '" << settings.Output << "'\n";
  if (!settings.PNG.empty())
  {
    out << "  picture '" << settings.PNG << "'\n";
  }
  for (const std::string & slice : slices)
  {
    out << "  slice   '" << slice << "'\n";
  }
  if (!settings.Report.empty())
  {
    out << "  report  '" << settings.Report << "'\n";
  }
  return ExitSuccess;
}
} // namespace

int
RunIsosurfaceCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  IsosurfaceSettings settings;
  CLI::App app{ "Extract the surface of a label region or a threshold of a volume (flying edges, in the image's\n"
                "physical LPS space, so it overlays ITK results and 3D Slicer models), and measure it: connected\n"
                "components, Euler characteristic, boundary and non-manifold edges, self-intersecting triangle\n"
                "pairs. Compared before and after a warp, these numbers show a fold (thesis Fig. 4-5). Optionally\n"
                "colour it by a scalar volume (e.g. foldfree warp --jacobian) and render a PNG offscreen (needs an X\n"
                "display: run under xvfb-run -a on a server).",
                "foldfree isosurface" };
  app.add_option("-i,--image", settings.Image, "3-D volume or label map (NIfTI, MetaImage, NRRD)")->required();
  auto * label = app.add_option("--label", settings.Label, "Extract the region whose value is this label");
  auto * threshold =
    app.add_option("--threshold", settings.Threshold, "Extract the isosurface at this value (the region above it)");
  label->excludes(threshold);
  app
    .add_option(
      "-o,--output", settings.Output, "Surface file: .vtp (with the --color-by values), .stl, .ply, .obj, .off")
    ->required();
  app.add_option("--smooth", settings.SmoothIterations, "Windowed-sinc smoothing iterations (0: none)")
    ->capture_default_str();
  app.add_option("--png", settings.PNG, "Render the surface offscreen to this PNG");
  app.add_option("--color-by", settings.ColorBy, "Scalar volume sampled (trilinear) at the vertices to colour them");
  app
    .add_option("--camera",
                settings.Camera,
                "View for --png: anterior, posterior, left, right, superior or inferior (fixed presets, so before "
                "and after pictures line up)")
    ->capture_default_str();
  app.add_option("--size", settings.Size, "Picture size WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--slices",
                 settings.Slices,
                 "Also write slice-{axial,coronal,sagittal}.png of --image into this existing folder (no display "
                 "needed): grey image, --color-by as a colour overlay (on the image's grid; values <= 0 magenta), "
                 "--landmarks as crosses; through the centre of the landmarks, or of the volume");
  app.add_option("--landmarks",
                 settings.Landmarks,
                 "Points drawn on the slices: Slicer .fcsv/.mrk.json (converted to LPS), CSV x,y,z, elastix .pts");
  app.add_option("--range",
                 settings.Range,
                 "Colour map range MIN:MAX (default: the range of the values; for the slice overlay 0:2)");
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: components, euler_characteristic, non_manifold_edges, self_intersecting_pairs, "
                 "triangles, ...");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  if (!settings.Label && !settings.Threshold)
  {
    app.exit(CLI::RequiredError("--label or --threshold"), out, err);
    return ExitUsage;
  }
  return RunReportingErrors(
    "isosurface",
    err,
    [&]() -> int
    {
      for (const auto & [path, option] : { std::pair<std::string, std::string>{ settings.Output, "--output" },
                                           { settings.PNG, "--png" },
                                           { settings.Report, "--report" } })
      {
        if (!path.empty())
        {
          CheckOutputPath(path, settings.Force, option);
        }
      }
      CheckDistinctPaths({ settings.Image, settings.ColorBy, settings.Landmarks },
                         { settings.Output, settings.PNG, settings.Report });
      if (!settings.Slices.empty())
      {
        if (!std::filesystem::is_directory(settings.Slices))
        {
          throw InputError("--slices '" + settings.Slices + "': not a folder (create it first)");
        }
        for (const char * name : { "slice-axial.png", "slice-coronal.png", "slice-sagittal.png" })
        {
          CheckOutputPath((std::filesystem::path(settings.Slices) / name).string(), settings.Force, "--slices");
        }
        if (!settings.Range.empty())
        {
          ParseRange(settings.Range);
        }
      }
      if (!settings.Landmarks.empty() && settings.Slices.empty())
      {
        throw InputError("--landmarks '" + settings.Landmarks + "': landmarks are drawn on --slices only");
      }
      const std::string type = LowerCaseExtension(settings.Output);
      if (type != ".vtp" && type != ".stl" && type != ".ply" && type != ".obj" && type != ".off")
      {
        throw InputError("--output '" + settings.Output + "': surfaces are written as .vtp, .stl, .ply, .obj or .off");
      }
      if (!settings.PNG.empty())
      {
        if (LowerCaseExtension(settings.PNG) != ".png")
        {
          throw InputError("--png '" + settings.PNG + "': the picture is written as .png");
        }
        ParseSize(settings.Size);
        ParseCameraPreset(settings.Camera, "--camera");
        if (!settings.Range.empty())
        {
          ParseRange(settings.Range);
        }
        std::string reason;
        if (!CanRenderOffscreen(reason))
        {
          throw InputError("--png '" + settings.PNG + "': cannot render here (" + reason +
                           "); run under xvfb-run -a, or leave out --png");
        }
      }
      return RunIsosurface(settings, out);
    });
}

} // namespace foldfree
