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
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  return RunReportingErrors(
    "partition",
    err,
    [&]() -> int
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
      const TriangleSurface & before = meshes.Before;
      const TriangleSurface & after = meshes.After;
      const TriangleMatrix & triangles = before.Triangles;
      const std::size_t loops = meshes.BoundaryLoops;
      const double readSeconds = SecondsSince(start);

      PartitionOptions options;
      options.StopRatio = settings.StopRatio;
      options.MinimumRegionFaces = settings.MinimumRegionFaces;
      options.NoDeformationBand = settings.NoDeformationBand;
      options.RefinementRings = settings.RefinementRings;
      const auto partitionStart = Clock::now();
      const MeshPartition partition = PartitionAndRefine(before.Vertices, after.Vertices, triangles, options);
      const double partitionSeconds = SecondsSince(partitionStart);

      TriangleSurface labelled;
      labelled.Vertices = before.Vertices;
      labelled.Triangles = before.Triangles;
      labelled.CellData.push_back({ "Region", partition.Region.cast<double>() });
      labelled.CellData.push_back({ "Label", partition.Label.cast<double>() });
      labelled.CellData.push_back({ "DetA", partition.Attribute });

      std::vector<int> regionFaces(std::size_t(partition.Regions), 0);
      std::vector<int> regionLabel(std::size_t(partition.Regions), 0);
      std::vector<double> regionSum(std::size_t(partition.Regions), 0.0);
      int stretched = 0;
      int compressed = 0;
      for (Eigen::Index f = 0; f < triangles.rows(); ++f)
      {
        const auto r = std::size_t(partition.Region(f));
        ++regionFaces[r];
        regionLabel[r] = partition.Label(f);
        regionSum[r] += partition.Attribute(f);
        stretched += partition.Label(f) > 0;
        compressed += partition.Label(f) < 0;
      }
      nlohmann::json regions = nlohmann::json::array();
      for (std::size_t r = 0; r < regionFaces.size(); ++r)
      {
        regions.push_back({ { "region", r },
                            { "faces", regionFaces[r] },
                            { "label", regionLabel[r] },
                            { "mean_det_a", regionFaces[r] > 0 ? regionSum[r] / regionFaces[r] : 0.0 } });
      }
      nlohmann::json refinements = nlohmann::json::array();
      for (const RegionPairRefinement & pair : partition.Refinements)
      {
        refinements.push_back({ { "a", pair.A },
                                { "b", pair.B },
                                { "applied", pair.Applied },
                                { "length_before", pair.LengthBefore },
                                { "length_after", pair.LengthAfter },
                                { "edges_before", pair.EdgesBefore },
                                { "edges_after", pair.EdgesAfter } });
      }
      StagedOutputs staged;
      WriteSurface(staged.Stage(settings.Output), labelled);
      if (!settings.Pair.WriteAfter.empty())
      {
        WriteSurface(staged.Stage(settings.Pair.WriteAfter), after);
      }
      if (!settings.Picture.PNG.empty())
      {
        const Eigen::VectorXd labels = partition.Label.cast<double>();
        picture.ScalarMinimum = -1.0;
        picture.ScalarMaximum = 1.0;
        picture.ScalarTitle = "label";
        picture.Highlight = false;
        RenderFaceValuesToPNG({ { before, labels }, { after, labels } }, picture, staged.Stage(settings.Picture.PNG));
      }
      nlohmann::json report;
      report["command"] = "partition";
      report["version"] = VersionString();
      report["before"] = settings.Pair.Before;
      report["after"] = settings.Pair.After.empty() ? settings.Pair.WriteAfter : settings.Pair.After;
      if (!meshes.Deformation.is_null())
      {
        report["deformation"] = meshes.Deformation;
        report["deformation"]["landmark_file"] = settings.Pair.Landmarks;
      }
      report["vertices"] = before.Vertices.rows();
      report["triangles"] = triangles.rows();
      report["boundary_loops"] = loops;
      report["regions"] = partition.Regions;
      report["stretch_faces"] = stretched;
      report["compression_faces"] = compressed;
      report["undeformed_faces"] = triangles.rows() - stretched - compressed;
      report["min_det_a"] = partition.Attribute.minCoeff();
      report["max_det_a"] = partition.Attribute.maxCoeff();
      report["options"] = { { "stop_ratio", settings.StopRatio },
                            { "min_region_faces", settings.MinimumRegionFaces },
                            { "band", settings.NoDeformationBand },
                            { "refinement_rings", settings.RefinementRings } };
      report["region_records"] = regions;
      report["refinements"] = refinements;
      report["seconds"] = { { "reading", readSeconds },
                            { "partition", partitionSeconds },
                            { "total", SecondsSince(start) } };
      if (!settings.Report.empty())
      {
        WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
      }
      staged.Commit();
      out << "foldfree partition: " << before.Vertices.rows() << " vertices, " << triangles.rows() << " triangles, "
          << loops << " boundary loop(s)\n"
          << partition.Regions << " regions; faces: " << stretched << " stretch, " << compressed << " compression, "
          << triangles.rows() - stretched - compressed << " undeformed; det(A) " << std::setprecision(4)
          << partition.Attribute.minCoeff() << " .. " << partition.Attribute.maxCoeff() << "\n";
      PrintMeshPairDeformation(out, meshes);
      PrintWrittenFiles(out,
                        { { "labelled mesh", settings.Output },
                          { "deformed mesh Md", settings.Pair.WriteAfter },
                          { "report", settings.Report } });
      return ExitSuccess;
    });
}

} // namespace foldfree
