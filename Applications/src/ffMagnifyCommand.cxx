// foldfree magnify: enlarge a region of interest inside its image without a fold, and blend the enlarged patch in
// by Poisson cloning (thesis Sec. 5.3); frame by frame for a video.
#include "ffMagnifyCommand.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffFileExtension.h"
#include "ffFoldoverFreeMagnifier.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffMeshOverlayPNG.h"
#include "ffReportJSON.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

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

struct MagnifyFiles
{
  bool Video{ false };
  std::vector<std::string> Inputs;
  std::vector<std::string> Outputs;
};

// The frames and where each goes, every output checked before any work.
MagnifyFiles
CheckMagnifyFiles(const MagnifySettings & settings)
{
  if (!settings.PNG.empty() && LowerCaseExtension(settings.PNG) != ".png")
  {
    throw InputError("--png '" + settings.PNG + "': the picture is a .png");
  }
  MagnifyFiles files;
  files.Video = !settings.Frames.empty();
  files.Inputs = files.Video ? ExpandFrames(settings.Frames) : std::vector{ settings.Image };
  if (files.Video)
  {
    std::error_code error;
    if (!fs::is_directory(settings.Output, error))
    {
      throw InputError("--output '" + settings.Output + "': with --frames the output is an existing folder");
    }
    for (const std::string & frame : files.Inputs)
    {
      files.Outputs.push_back((fs::path(settings.Output) / fs::path(frame).filename()).string());
    }
  }
  else
  {
    files.Outputs.push_back(settings.Output);
  }
  for (const std::string & path : files.Outputs)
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
  std::vector<std::string> allOutputs = files.Outputs;
  allOutputs.push_back(settings.PNG);
  allOutputs.push_back(settings.Report);
  CheckDistinctPaths(files.Inputs, allOutputs);
  return files;
}

// Every frame is read before any work, so a bad one leaves nothing behind.
std::vector<PlanarImage::Pointer>
ReadFrames(const MagnifyFiles & files, std::vector<ImageInformation> & informations)
{
  std::vector<PlanarImage::Pointer> images;
  for (const std::string & path : files.Inputs)
  {
    const std::string option = files.Video ? "--frames" : "--image";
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
  return images;
}

void
WriteMagnifierPicture(StagedOutputs & staged,
                      const std::string & path,
                      const MagnifierPlan & plan,
                      const PlanarImage * first)
{
  const auto size = first->GetLargestPossibleRegion().GetSize();
  OverlayView view;
  view.Width = int(size[0]);
  view.Height = int(size[1]);
  OverlayContent content;
  content.Background = GreyBytes(first);
  content.Frame.resize(4, 2);
  content.Frame << plan.Low.x(), plan.Low.y(), plan.High.x(), plan.Low.y(), plan.High.x(), plan.High.y(), plan.Low.x(),
    plan.High.y();
  WriteMeshOverlayPNG(staged.Stage(path), path, view, plan.Deformation.Positions, plan.Deformation.Triangles, content);
}

void
PrintMagnifySummary(std::ostream & out,
                    const MagnifySettings & settings,
                    std::size_t frames,
                    const nlohmann::json & report)
{
  const nlohmann::json & first = report["frames"][0];
  out << "foldfree magnify: ROI " << settings.ROI[2] << " x " << settings.ROI[3] << " at (" << settings.ROI[0] << ", "
      << settings.ROI[1] << ") enlarged " << settings.Zoom << "x in " << frames << " frame(s); measured zoom "
      << std::setprecision(4) << report["measured_zoom"][0].get<double>() << " x "
      << report["measured_zoom"][1].get<double>() << ", flipped triangles " << report["distortion"]["flipped_triangles"]
      << ", mean condition outside the ROI " << report["distortion_outside_roi"]["mean_condition_number"].get<double>()
      << "\n"
      << "seam jump across the ROI border: view field alone " << first["seam_jump_view_field"].get<double>()
      << ", pasted " << first["seam_jump_pasted"].get<double>() << ", blended " << first["seam_jump"].get<double>()
      << "\n";
  PrintWrittenFiles(out,
                    { { settings.Frames.empty() ? "magnified" : "frames in", settings.Output },
                      { "picture", settings.PNG },
                      { "report", settings.Report } });
}

// The command's work once the options parsed: check, read, plan the magnification, magnify every frame, write.
int
Magnify(const MagnifySettings & settings, std::ostream & out, std::ostream & err)
{
  const auto start = std::chrono::steady_clock::now();
  MagnifierSettings magnifier;
  magnifier.Interpolation = ParsePlanarInterpolation(settings.Interpolation, "--interpolation");
  magnifier.FieldInterpolation = ParsePlanarInterpolation(settings.FieldInterpolation, "--field-interpolation");
  CheckMagnifierZoom(settings.Zoom);
  const MagnifyFiles files = CheckMagnifyFiles(settings);
  std::vector<ImageInformation> informations;
  const std::vector<PlanarImage::Pointer> images = ReadFrames(files, informations);
  const auto size = images.front()->GetLargestPossibleRegion().GetSize();
  magnifier.ROI = settings.ROI;
  magnifier.Zoom = settings.Zoom;
  magnifier.Step = settings.Step;
  magnifier.Blend = !settings.NoBlend;
  const MagnifierPlan plan = PlanMagnification(int(size[0]), int(size[1]), magnifier);

  StagedOutputs staged;
  nlohmann::json report = ReportEnvelope("magnify", VersionString());
  report.update(plan.ToJSON());
  report["frames"] = nlohmann::json::array();
  PlanarImage::Pointer first;
  const auto warpStart = std::chrono::steady_clock::now();
  for (std::size_t f = 0; f < images.size(); ++f)
  {
    const MagnifiedFrame frame = MagnifyFrame(images[f], plan);
    WriteImage<2>(frame.Image.GetPointer(), staged.Stage(files.Outputs[f]), informations[f], files.Outputs[f]);
    report["frames"].push_back({ { "input", files.Inputs[f] }, { "output", files.Outputs[f] } });
    report["frames"].back().update(frame.ToJSON());
    first = first ? first : frame.Image;
    if (!settings.Quiet && files.Video)
    {
      ProgressLine(err, "  frame " + std::to_string(f + 1) + " of " + std::to_string(images.size()));
    }
  }
  const double warpSeconds = SecondsSince(warpStart);
  if (!settings.PNG.empty())
  {
    WriteMagnifierPicture(staged, settings.PNG, plan, first);
  }
  report["inputs"][files.Video ? "frames" : "image"] =
    files.Video ? nlohmann::json(files.Inputs) : nlohmann::json(files.Inputs.front());
  report["outputs"] = { { files.Video ? "frames" : "magnified",
                          files.Video ? nlohmann::json(files.Outputs) : nlohmann::json(files.Outputs.front()) },
                        { "picture", settings.PNG.empty() ? nlohmann::json() : nlohmann::json(settings.PNG) },
                        { "report", settings.Report.empty() ? nlohmann::json() : nlohmann::json(settings.Report) } };
  report["seconds"] = { { "deformation", plan.SolveSeconds },
                        { "frames", warpSeconds },
                        { "total", SecondsSince(start) } };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintMagnifySummary(out, settings, images.size(), report);
  if (!plan.Deformation.Converged)
  {
    err << "foldfree magnify: the ROI boundary did not reach its enlarged place (residual " << plan.Deformation.Residual
        << ")\n";
    return ExitFailure;
  }
  return ExitSuccess;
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
                 "JSON report (schema foldfree-report/1): solve, constraints, quality, measured zoom, distortion "
                 "outside the ROI, seam jumps, timings");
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
  return RunReportingErrors("magnify", err, [&]() -> int { return Magnify(settings, out, err); });
}

} // namespace foldfree
