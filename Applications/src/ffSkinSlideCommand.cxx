// foldfree skinslide: skin sliding of a deformed mesh pair (thesis Ch. 6 Sec. 6.2).
#include "ffMeshProcessingCommands.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffImageCommandSupport.h"
#include "ffFaceValuePictures.h"
#include "ffInputError.h"
#include "ffMeshCommandSupport.h"
#include "ffReportJSON.h"
#include "ffSkinSliding.h"
#include "ffSurfaceIO.h"
#include "ffTriangleMeshTopology.h"
#include "ffVersion.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <iomanip>

namespace foldfree
{
namespace
{
struct SkinSlideSettings
{
  MeshPairSettings Pair;
  MeshPictureSettings Picture;
  std::string Output;
  std::string Report;
  std::string Method{ "graph-laplacian" };
  int SmoothingIterations{ SkinSlidingOptions::DefaultSmoothing().MaximumIterations };
  bool RegionsTogether{ false };
  std::string Resample{ "identity" };
  bool FullDetail{ false };
  bool Force{ false };
};

/** A file of the report's outputs: its path, or null when the option was not given. */
nlohmann::json
OptionalPath(const std::string & path)
{
  return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
}

void
AddSkinSlideOptions(CLI::App & app, SkinSlideSettings & settings)
{
  AddMeshPairOptions(app, settings.Pair);
  app
    .add_option("-o,--output",
                settings.Output,
                "Result mesh (.off .obj .ply .stl .vtp; a .vtp also gets the cell arrays Region and Label)")
    ->required();
  app
    .add_option("--method",
                settings.Method,
                "Detail restoration: graph-laplacian (rotated and scaled detail, the thesis' method) or "
                "linear-interpolation (detail added unchanged, the Yang et al. 2009 baseline)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "graph-laplacian", "linear-interpolation" }));
  app
    .add_option("--smoothing-iterations",
                settings.SmoothingIterations,
                "Maximum tangent-plane smoothing sweeps of the deformed patches")
    ->capture_default_str()
    ->check(CLI::Range(0, 100000));
  app.add_flag("--regions-together",
               settings.RegionsTogether,
               "Smooth all deformed faces as one patch instead of each deformed region with its own fixed boundary");
  app
    .add_option("--resample",
                settings.Resample,
                "Correspondence between the smoothed patches of M0 and Md: identity (vertex i to vertex i, exact for "
                "one connectivity) or embedding (the thesis' resampling mesh: both patches on the unit square, Md "
                "sampled where M0's vertices lie; patches with holes get their holes filled virtually)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "identity", "embedding" }));
  app.add_flag("--full-detail",
               settings.FullDetail,
               "graph-laplacian: carry M0's whole detail (Eq. 6.17 as printed) instead of its normal part; the "
               "tangential part is M0's own spacing and brings skinny triangles back");
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: triangle quality of the deformed faces before and after, detail error, volume change, "
                 "surface distance, flipped faces, regions, timings per step");
  AddMeshPictureOptions(app,
                        settings.Picture,
                        "Render Md and the result side by side, each face coloured by its smallest angle (0-60 "
                        "degrees; under 15 highlighted)");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
}

void
PrintSkinSlideSummary(const SkinSlideSettings & settings,
                      const MeshPair & meshes,
                      const SkinSlidingReport & sliding,
                      std::ostream & out)
{
  const TriangleMatrix & triangles = meshes.Before.Triangles;
  out << "foldfree skinslide: " << meshes.Before.Vertices.rows() << " vertices, " << triangles.rows() << " triangles, "
      << settings.Method << "\n"
      << sliding.Regions << " regions (" << sliding.DeformedRegions << " deformed), " << sliding.DeformedFaces
      << " deformed faces, " << sliding.MovedVertices << " moved vertices\n"
      << std::setprecision(4) << "deformed faces: min angle " << sliding.Before.MinimumAngle << " -> "
      << sliding.After.MinimumAngle << " deg, share under 15 deg " << sliding.Before.ShareBelow15Degrees << " -> "
      << sliding.After.ShareBelow15Degrees << "\n"
      << "detail error " << sliding.DetailError << " (mean edges), volume change " << sliding.VolumeChange
      << ", flipped faces " << sliding.FlippedFaces << "\n";
}

int
RunSkinSlide(const SkinSlideSettings & settings, std::ostream & out)
{
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SurfaceRenderingOptions picture =
    CheckMeshCommandOutputs(settings.Pair, settings.Picture, settings.Output, settings.Report, settings.Force);
  const MeshPair meshes = ReadMeshPair(settings.Pair);
  const TriangleMatrix & triangles = meshes.Before.Triangles;
  const double readSeconds = SecondsSince(start);
  SkinSlidingOptions options;
  options.Smoothing.MaximumIterations = settings.SmoothingIterations;
  options.SmoothRegionsSeparately = !settings.RegionsTogether;
  options.ResampleByEmbedding = settings.Resample == "embedding";
  options.NormalDetailOnly = !settings.FullDetail;
  const MeshPairSkinSliding result = SkinSlideMeshPair(
    meshes,
    settings.Method == "graph-laplacian" ? SkinSlidingMethod::GraphLaplacian : SkinSlidingMethod::LinearInterpolation,
    options);
  const SkinSlidingReport & sliding = result.Report;
  const auto writeStart = Clock::now();
  StagedOutputs staged;
  const TriangleSurface slid = result.SlidSurface(triangles);
  WriteSurface(staged.Stage(settings.Output), slid);
  if (!settings.Pair.WriteAfter.empty())
  {
    WriteSurface(staged.Stage(settings.Pair.WriteAfter), meshes.After);
  }
  if (!settings.Picture.PNG.empty())
  {
    picture.ScalarMinimum = 0.0;
    picture.ScalarMaximum = 60.0;
    picture.ScalarTitle = "smallest angle";
    picture.HighlightBelow = 15.0;
    RenderFaceValuesToPNG({ { meshes.After, SmallestAngles(meshes.After.Vertices, triangles) },
                            { slid, SmallestAngles(result.Positions, triangles) } },
                          picture,
                          staged.Stage(settings.Picture.PNG));
  }
  nlohmann::json report = ReportEnvelope("skinslide", VersionString());
  report["inputs"] = MeshPairInputsJSON(settings.Pair);
  if (meshes.Deformation)
  {
    report["deformation"] = meshes.Deformation->ToJSON();
  }
  report["vertices"] = meshes.Before.Vertices.rows();
  report["triangles"] = triangles.rows();
  report["boundary_loops"] = meshes.BoundaryLoops;
  report.update(result.ToJSON());
  report["outputs"] = { { "mesh", settings.Output },
                        { "after", OptionalPath(settings.Pair.WriteAfter) },
                        { "png", OptionalPath(settings.Picture.PNG) },
                        { "report", OptionalPath(settings.Report) } };
  report["seconds"] = { { "reading", readSeconds }, { "writing", SecondsSince(writeStart) } };
  for (const auto & [step, value] : sliding.Seconds)
  {
    report["seconds"][step] = value;
  }
  report["seconds"]["total"] = SecondsSince(start);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintSkinSlideSummary(settings, meshes, sliding, out);
  PrintMeshPairDeformation(out, meshes);
  PrintWrittenFiles(out,
                    { { "result mesh", settings.Output },
                      { "deformed mesh Md", settings.Pair.WriteAfter },
                      { "report", settings.Report } });
  return ExitSuccess;
}

} // namespace

int
RunSkinSlideCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  SkinSlideSettings settings;
  CLI::App app{ "Skin sliding of a deformed triangle mesh pair (thesis Ch. 6 Sec. 6.2): partition into stretch / "
                "compression regions, tangent-plane smoothing of the deformed patches so the skinny triangles become "
                "well-shaped, then the detail of --before restored on the smoothed --after, the patch boundaries "
                "fixed.",
                "foldfree skinslide" };
  AddSkinSlideOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors("skinslide", err, [&]() -> int { return RunSkinSlide(settings, out); });
}

} // namespace foldfree
