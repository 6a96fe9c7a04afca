// foldfree isosurface: a label region or a threshold surface of a volume, the numbers that show a fold, a picture.
#include "ffIsosurfaceCommand.h"
#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffIsosurfaceAnalysis.h"
#include "ffLandmarkFileIO.h"
#include "ffReportJSON.h"
#include "ffScalarVolumeFromImage.h"
#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"
#include "ffMeshQCReport.h"
#include "ffQCReportSupport.h"
#include "ffVersion.h"
#include "ffVolumeQCReport.h"
#include "ffVolumeSurface.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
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
struct IsosurfaceCommandSettings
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
  std::string QCReport;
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

/** A 3-D float volume of --image or --color-by (named `option` in errors). */
ScalarVolume
ReadVolume(const std::string & path, const std::string & option)
{
  const ImageInformation information = ReadImageInformation(path, option);
  if (information.Dimension != 3)
  {
    throw InputError(option == "--image" ? "--image '" + path + "' is " + std::to_string(information.Dimension) +
                                             "-D; isosurfaces are extracted from 3-D volumes"
                                         : option + " '" + path + "' is not a 3-D scalar image");
  }
  const FloatImageType::Pointer image = ReadImage<FloatImageType>(path, option);
  return ScalarVolumeFromImage(image.GetPointer());
}

/** The three slices into --slices; returns their paths. */
std::vector<std::string>
WriteIsosurfaceSlices(const IsosurfaceCommandSettings & settings,
                      const ScalarVolume & volume,
                      const ScalarVolume & colour,
                      StagedOutputs & staged)
{
  PointMatrix<3> landmarks(0, 3);
  if (!settings.Landmarks.empty())
  {
    landmarks = ReadLandmarkSet(settings.Landmarks).Points;
  }
  if (!settings.ColorBy.empty() && !SameVolumeGrid(colour, volume))
  {
    throw InputError("--slices: the --color-by image '" + settings.ColorBy + "' lies on another grid than '" +
                     settings.Image + "'; an overlay must share the image's grid");
  }
  SliceImageOptions slice;
  if (!settings.Range.empty())
  {
    std::tie(slice.OverlayMinimum, slice.OverlayMaximum) = ParseRange(settings.Range);
  }
  std::vector<std::string> slices;
  std::array<std::string, 3> staging;
  for (const char * name : { "slice-axial.png", "slice-coronal.png", "slice-sagittal.png" })
  {
    slices.push_back((std::filesystem::path(settings.Slices) / name).string());
    staging[slices.size() - 1] = staged.Stage(slices.back());
  }
  WriteOrthogonalSlicePNGs(volume, colour, landmarks, slice, staging);
  return slices;
}

void
PrintIsosurfaceSummary(const IsosurfaceCommandSettings & settings,
                       const IsosurfaceAnalysis & analysis,
                       const std::vector<std::string> & slices,
                       std::ostream & out)
{
  const SurfaceCheckReport & check = analysis.Check;
  out << std::setprecision(6) << "foldfree isosurface: '" << settings.Image << "', " << analysis.What << ": "
      << check.Vertices << " vertices, " << check.Triangles << " triangles\n"
      << "components " << check.Components << ", Euler characteristic " << check.EulerCharacteristic
      << ", boundary edges " << check.BoundaryEdges << ", non-manifold edges " << check.NonManifoldEdges
      << ", self-intersecting triangle pairs " << check.SelfIntersectingPairs << "\n";
  if (analysis.Scalars.size() > 0)
  {
    out << "'" << settings.ColorBy << "' at the vertices: min " << analysis.Scalars.minCoeff() << ", max "
        << analysis.Scalars.maxCoeff() << "\n";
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
  if (!settings.QCReport.empty())
  {
    out << "  QC report '" << settings.QCReport << "'\n";
  }
}

nlohmann::json
OptionalPath(const std::string & path)
{
  return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
}

/** The --qc-report page: the verdict (a surface that is not a closed manifold, intersects itself or, coloured by det J,
 * has vertices at det J <= 0 says so), the checks, renders, the colour-by histogram and slices through its minimum. */
void
WriteIsosurfaceQCReport(const IsosurfaceCommandSettings & settings,
                        const ScalarVolume & volume,
                        const ScalarVolume & colour,
                        const IsosurfaceAnalysis & analysis,
                        nlohmann::json & report,
                        StagedOutputs & staged)
{
  if (settings.QCReport.empty())
  {
    return;
  }
  const auto start = Clock::now();
  QCReport page("isosurface", "FoldFree isosurface: " + settings.Image);
  const SurfaceCheckReport & check = analysis.Check;
  const long below = analysis.Scalars.size() > 0 ? long((analysis.Scalars.array() <= 0.0).count()) : 0;
  const std::string shape = std::to_string(check.Components) + " component(s), Euler characteristic " +
                            std::to_string(check.EulerCharacteristic);
  if (!check.Closed || check.NonManifoldEdges > 0 || check.SelfIntersectingPairs > 0)
  {
    page.SetVerdict(false,
                    "FAILED: the surface is not a closed manifold without self-intersections (" +
                      std::to_string(check.BoundaryEdges) + " boundary edges, " +
                      std::to_string(check.NonManifoldEdges) + " non-manifold edges, " +
                      std::to_string(check.SelfIntersectingPairs) + " self-intersecting pairs); " + shape);
  }
  else if (below > 0)
  {
    page.SetVerdict(false,
                    "FOLDS: " + std::to_string(below) + " vertices where '" + settings.ColorBy + "' <= 0; " + shape);
  }
  else
  {
    page.SetVerdict(true, "Closed manifold surface without self-intersections: " + shape);
  }
  AddSummaryFromReport(page,
                       report,
                       { { "/components", "Components", "" },
                         { "/euler_characteristic", "Euler characteristic", "" },
                         { "/closed", "Closed", "" },
                         { "/consistently_oriented", "Consistently oriented", "" },
                         { "/boundary_edges", "Boundary edges", "" },
                         { "/non_manifold_edges", "Non-manifold edges", "" },
                         { "/self_intersecting_pairs", "Self-intersecting triangle pairs", "" },
                         { "/degenerate_triangles", "Degenerate triangles", "" },
                         { "/vertices", "Vertices", "" },
                         { "/triangles", "Triangles", "" },
                         { "/enclosed_volume", "Enclosed volume", "mm^3" },
                         { "/label", "Label", "" },
                         { "/threshold", "Threshold", "" },
                         { "/color_by/min", "Colour-by value: smallest at a vertex", "" },
                         { "/color_by/max", "Colour-by value: largest at a vertex", "" },
                         { "/color_by/vertices_at_or_below_0", "Vertices with colour-by value <= 0", "" },
                         { "/seconds/total", "Time: total before this page", "s" },
                         { "/inputs/image", "Image", "" },
                         { "/inputs/color_by", "Colour by", "" },
                         { "/version", "FoldFree version", "" } });
  page.BeginSection("The surface");
  SurfaceRenderingOptions options;
  options.ScalarTitle = settings.ColorBy.empty() ? "" : std::filesystem::path(settings.ColorBy).stem().stem().string();
  if (!settings.Range.empty())
  {
    std::tie(options.ScalarMinimum, options.ScalarMaximum) = ParseRange(settings.Range);
  }
  AddSurfaceRenders(page, { RenderedSurface{ analysis.Surface, analysis.Scalars } }, "the surface", options);
  if (analysis.Scalars.size() > 0)
  {
    AddValueHistogram(
      page, analysis.Scalars, "'" + settings.ColorBy + "' at the surface's vertices", "value", 0.0, "0");
    const VolumeQCOptions slices;
    AddSmallestJacobianSlices(page, nullptr, &volume, colour, VolumeQCLandmarks{}, slices);
  }
  WriteQCReport(page, settings.QCReport, report, start, staged);
}

int
RunIsosurface(const IsosurfaceCommandSettings & settings, std::ostream & out)
{
  const auto start = Clock::now();
  StagedOutputs staged;
  const ScalarVolume volume = ReadVolume(settings.Image, "--image");
  ScalarVolume colour;
  const std::string colourName = std::filesystem::path(settings.ColorBy).stem().stem().string();
  if (!settings.ColorBy.empty())
  {
    colour = ReadVolume(settings.ColorBy, "--color-by");
  }
  const IsosurfaceAnalysis analysis =
    AnalyzeIsosurface(volume,
                      colour,
                      colourName,
                      { settings.Label, settings.Threshold, settings.SmoothIterations },
                      "--image '" + settings.Image + "'");
  WriteSurface(staged.Stage(settings.Output), analysis.Surface);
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
    options.ScalarTitle = settings.ColorBy.empty() ? "" : colourName;
    RenderSurfacesToPNG({ RenderedSurface{ analysis.Surface, analysis.Scalars } }, options, staged.Stage(settings.PNG));
    renderSeconds = SecondsSince(renderStart);
  }
  const std::vector<std::string> slices =
    settings.Slices.empty() ? std::vector<std::string>() : WriteIsosurfaceSlices(settings, volume, colour, staged);

  nlohmann::json report = ReportEnvelope("isosurface", VersionString());
  report["inputs"] = { { "image", settings.Image },
                       { "color_by", OptionalPath(settings.ColorBy) },
                       { "landmarks", OptionalPath(settings.Landmarks) } };
  report.update(analysis.ToJSON());
  if (!settings.ColorBy.empty())
  {
    report["color_by"]["image"] = settings.ColorBy;
  }
  report["outputs"] = { { "surface", settings.Output },
                        { "png", OptionalPath(settings.PNG) },
                        { "slices", slices },
                        { "report", OptionalPath(settings.Report) } };
  report["seconds"] = { { "extract", analysis.ExtractSeconds },
                        { "checks", analysis.CheckSeconds },
                        { "render", renderSeconds },
                        { "total", SecondsSince(start) } };
  WriteIsosurfaceQCReport(settings, volume, colour, analysis, report, staged);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintIsosurfaceSummary(settings, analysis, slices, out);
  return ExitSuccess;
}
void
AddIsosurfaceOptions(CLI::App & app, IsosurfaceCommandSettings & settings)
{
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
  app.add_option("--qc-report",
                 settings.QCReport,
                 QCReportHelp("the surface checks, renders from the front and the left (needs an X display), and with "
                              "--color-by the histogram of its values at the vertices and slices through its smallest "
                              "value"));
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
}

/** Before any work: the outputs may be written and are not inputs, and the picture options and display are usable. */
void
CheckIsosurfaceFiles(const IsosurfaceCommandSettings & settings)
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
  CheckQCReportPath(settings.QCReport, settings.Force);
  CheckDistinctPaths({ settings.Image, settings.ColorBy, settings.Landmarks },
                     { settings.Output, settings.PNG, settings.Report, settings.QCReport });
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
}
} // namespace

int
RunIsosurfaceCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  IsosurfaceCommandSettings settings;
  CLI::App app{ "Extract the surface of a label region or a threshold of a volume (flying edges, in the image's\n"
                "physical LPS space, so it overlays ITK results and 3D Slicer models), and measure it: connected\n"
                "components, Euler characteristic, boundary and non-manifold edges, self-intersecting triangle\n"
                "pairs. Compared before and after a warp, these numbers show a fold (thesis Fig. 4-5). Optionally\n"
                "colour it by a scalar volume (e.g. foldfree warp --jacobian) and render a PNG offscreen (needs an X\n"
                "display: run under xvfb-run -a on a server).",
                "foldfree isosurface" };
  AddIsosurfaceOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  if (!settings.Label && !settings.Threshold)
  {
    app.exit(CLI::RequiredError("--label or --threshold"), out, err);
    return ExitUsage;
  }
  return RunReportingErrors("isosurface",
                            err,
                            [&]() -> int
                            {
                              CheckIsosurfaceFiles(settings);
                              return RunIsosurface(settings, out);
                            });
}

} // namespace foldfree
