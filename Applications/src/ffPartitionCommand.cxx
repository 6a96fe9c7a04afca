// foldfree partition: stretch / compression regions of a deformed mesh pair (thesis Sec. 6.3).
#include "ffMeshProcessingCommands.h"

#include "ffCommand.h"
#include "ffCommandLine.h"
#include "ffFileExtension.h"
#include "ffImageCommandSupport.h"
#include "ffFaceValuePictures.h"
#include "ffInputError.h"
#include "ffMeshCommandSupport.h"
#include "ffNormalizedCutPartition.h"
#include "ffReportJSON.h"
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
struct PartitionSettings
{
  MeshPairSettings Pair;
  MeshPictureSettings Picture;
  std::string Output;
  std::string Report;
  double StopRatio{ 0.25 };
  int MinimumRegionFaces{ 20 };
  double NoDeformationBand{ 0.05 };
  int RefinementRings{ 4 };
  bool Force{ false };
};

void
AddPartitionOptions(CLI::App & app, PartitionSettings & settings)
{
  AddMeshPairOptions(app, settings.Pair);
  app
    .add_option("-o,--output",
                settings.Output,
                "VTK .vtp of --before with the cell arrays Region, Label (+1 stretch, -1 compression, 0 none), DetA")
    ->required();
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: regions, faces per label, per-region faces/label/mean det(A), the boundary refinement "
                 "of every pair of regions, timings");
  app
    .add_option("--stop-ratio",
                settings.StopRatio,
                "A region is split while the smallest / largest singular value of its spectral embedding is below "
                "this")
    ->capture_default_str()
    ->check(CLI::Range(1e-9, 1.0));
  app
    .add_option("--min-region-faces",
                settings.MinimumRegionFaces,
                "Smallest region: smaller fragments are merged into their most-connected neighbour")
    ->capture_default_str()
    ->check(CLI::Range(1, 1000000));
  app
    .add_option("--band",
                settings.NoDeformationBand,
                "epsilon: a region is stretched when its mean det(A) exceeds 1 + epsilon, compressed below "
                "1 - epsilon")
    ->capture_default_str()
    ->check(CLI::Range(0.0, 0.999999));
  app.add_option("--refinement-rings", settings.RefinementRings, "Dual rings of the band refined around each boundary")
    ->capture_default_str()
    ->check(CLI::Range(1, 1000));
  AddMeshPictureOptions(
    app,
    settings.Picture,
    "Render --before and Md side by side, each face coloured by its label (-1 compression, 0 none, +1 stretch)");
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
}

int
RunPartition(const PartitionSettings & settings, std::ostream & out)
{
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (LowerCaseExtension(settings.Output) != ".vtp")
  {
    throw InputError("--output '" + settings.Output + "': the output is a VTK .vtp (it holds the cell data)");
  }
  SurfaceRenderingOptions picture =
    CheckMeshCommandOutputs(settings.Pair, settings.Picture, settings.Output, settings.Report, settings.Force);
  const MeshPair meshes = ReadMeshPair(settings.Pair);
  const double readSeconds = SecondsSince(start);
  PartitionOptions options;
  options.StopRatio = settings.StopRatio;
  options.MinimumRegionFaces = settings.MinimumRegionFaces;
  options.NoDeformationBand = settings.NoDeformationBand;
  options.RefinementRings = settings.RefinementRings;
  const MeshPairPartition result = PartitionMeshPair(meshes, options);

  StagedOutputs staged;
  WriteSurface(staged.Stage(settings.Output), result.LabelledSurface(meshes.Before));
  if (!settings.Pair.WriteAfter.empty())
  {
    WriteSurface(staged.Stage(settings.Pair.WriteAfter), meshes.After);
  }
  if (!settings.Picture.PNG.empty())
  {
    const Eigen::VectorXd labels = result.Partition.Label.cast<double>();
    picture.ScalarMinimum = -1.0;
    picture.ScalarMaximum = 1.0;
    picture.ScalarTitle = "label";
    picture.Highlight = false;
    RenderFaceValuesToPNG(
      { { meshes.Before, labels }, { meshes.After, labels } }, picture, staged.Stage(settings.Picture.PNG));
  }
  nlohmann::json report = ReportEnvelope("partition", VersionString());
  report["inputs"] = MeshPairInputsJSON(settings.Pair);
  if (meshes.Deformation)
  {
    report["deformation"] = meshes.Deformation->ToJSON();
  }
  report["vertices"] = meshes.Before.Vertices.rows();
  report["triangles"] = meshes.Before.Triangles.rows();
  report["boundary_loops"] = meshes.BoundaryLoops;
  report.update(result.ToJSON());
  report["outputs"] = {
    { "labelled_mesh", settings.Output },
    { "after", settings.Pair.WriteAfter.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Pair.WriteAfter) },
    { "png", settings.Picture.PNG.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Picture.PNG) },
    { "report", settings.Report.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Report) }
  };
  report["seconds"] = { { "reading", readSeconds }, { "partition", result.Seconds }, { "total", SecondsSince(start) } };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  out << "foldfree partition: " << meshes.Before.Vertices.rows() << " vertices, " << meshes.Before.Triangles.rows()
      << " triangles, " << meshes.BoundaryLoops << " boundary loop(s)\n"
      << result.Partition.Regions << " regions; faces: " << result.StretchFaces << " stretch, "
      << result.CompressionFaces << " compression, " << result.UndeformedFaces << " undeformed; det(A) "
      << std::setprecision(4) << result.Partition.Attribute.minCoeff() << " .. "
      << result.Partition.Attribute.maxCoeff() << "\n";
  PrintMeshPairDeformation(out, meshes);
  PrintWrittenFiles(out,
                    { { "labelled mesh", settings.Output },
                      { "deformed mesh Md", settings.Pair.WriteAfter },
                      { "report", settings.Report } });
  return ExitSuccess;
}

} // namespace

int
RunPartitionCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  PartitionSettings settings;
  CLI::App app{ "Partition a deformed triangle mesh pair into stretch, compression and undeformed regions (thesis "
                "Sec. 6.3): normalized cuts on the per-face det(A) of the deformation, then min-cut refinement of "
                "the region boundaries. Writes per-face cell data Region, Label (+1 stretch, -1 compression, 0 none) "
                "and DetA.",
                "foldfree partition" };
  AddPartitionOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors("partition", err, [&]() -> int { return RunPartition(settings, out); });
}

} // namespace foldfree
