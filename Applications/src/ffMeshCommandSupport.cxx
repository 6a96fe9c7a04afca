#include "ffMeshCommandSupport.h"

#include "ffCommand.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"
#include "ffLandmarkFileIO.h"
#include "ffTriangleMeshTopology.h"

namespace foldfree
{

void
AddMeshPairOptions(CLI::App & app, MeshPairSettings & settings)
{
  app.add_option("--before", settings.Before, "Undeformed mesh M0 (.off .obj .ply .stl .vtp), closed meshes allowed")
    ->required();
  CLI::Option * after =
    app.add_option("--after",
                   settings.After,
                   "Deformed mesh Md: the same vertices (count and order) and the same triangles as --before");
  CLI::Option * landmarks = app.add_option(
    "-l,--landmarks",
    settings.Landmarks,
    "Instead of --after: a landmark pair CSV (header fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z[,label], in "
    "the mesh's coordinates); Md is M0 under FoldFree's foldover-free map of the fixed onto the moving points");
  after->excludes(landmarks);
  app.add_option("--write-after", settings.WriteAfter, "With --landmarks: also write Md (.off .obj .ply .stl .vtp)");
}

std::vector<std::string>
MeshPairInputs(const MeshPairSettings & settings)
{
  std::vector<std::string> inputs{ settings.Before };
  for (const std::string & path : { settings.After, settings.Landmarks })
  {
    if (!path.empty())
    {
      inputs.push_back(path);
    }
  }
  return inputs;
}

void
AddMeshPictureOptions(CLI::App & app, MeshPictureSettings & settings, const std::string & what)
{
  app.add_option("--png", settings.PNG, what + ", offscreen to this PNG (needs an X display, e.g. xvfb-run -a)");
  app
    .add_option("--camera",
                settings.Camera,
                "View for --png: anterior, posterior, left, right, superior or inferior (patient-space sides of the "
                "mesh's coordinates)")
    ->capture_default_str();
}

SurfaceRenderingOptions
CheckMeshCommandOutputs(const MeshPairSettings & pair,
                        const MeshPictureSettings & picture,
                        const std::string & output,
                        const std::string & report,
                        bool overwrite)
{
  for (const auto & [path, option] : { std::pair<std::string, std::string>{ output, "--output" },
                                       { report, "--report" },
                                       { pair.WriteAfter, "--write-after" },
                                       { picture.PNG, "--png" } })
  {
    if (!path.empty())
    {
      CheckOutputPath(path, overwrite, option);
    }
  }
  if (!pair.WriteAfter.empty() && pair.Landmarks.empty())
  {
    throw InputError("--write-after '" + pair.WriteAfter + "': Md is only made (and written) with --landmarks");
  }
  SurfaceRenderingOptions options;
  if (!picture.PNG.empty())
  {
    options.Camera = ParseCameraPreset(picture.Camera, "--camera");
    std::string reason;
    if (!CanRenderOffscreen(reason))
    {
      throw InputError("--png '" + picture.PNG + "': cannot render here (" + reason +
                       "); run under xvfb-run -a, or leave out --png");
    }
  }
  CheckDistinctPaths(MeshPairInputs(pair), { output, report, pair.WriteAfter, picture.PNG });
  return options;
}

void
PrintMeshPairDeformation(std::ostream & out, const MeshPair & pair)
{
  if (pair.Deformation.is_null())
  {
    return;
  }
  out << "Md: --before under the foldover-free map of " << pair.Deformation["landmarks"].get<int>()
      << " landmark pairs (" << pair.Deformation["iterations"].get<std::size_t>() << " iterations, residual "
      << pair.Deformation["max_landmark_residual"].get<double>() << ", min det J at the vertices "
      << pair.Deformation["min_det_j_at_vertices"].get<double>() << ")\n";
}

nlohmann::json
TriangleQualityJSON(const TriangleQuality & quality)
{
  return { { "min_angle_degrees", quality.MinimumAngle },
           { "share_below_15_degrees", quality.ShareBelow15Degrees },
           { "mean_aspect_ratio", quality.MeanAspectRatio },
           { "max_aspect_ratio", quality.MaximumAspectRatio } };
}

MeshPair
ReadMeshPair(const MeshPairSettings & settings)
{
  if (settings.After.empty() == settings.Landmarks.empty())
  {
    throw InputError("give the deformed mesh with --after, or the landmarks that make it with --landmarks");
  }
  MeshPair pair;
  pair.Before = ReadSurface(settings.Before);
  const TriangleMatrix & triangles = pair.Before.Triangles;
  pair.BoundaryLoops =
    BoundaryLoops(triangles, pair.Before.Vertices.rows(), "--before '" + settings.Before + "'").size();
  pair.After.Triangles = triangles;
  if (!settings.After.empty())
  {
    const TriangleSurface after = ReadSurface(settings.After);
    if (pair.Before.Vertices.rows() != after.Vertices.rows() || triangles.rows() != after.Triangles.rows() ||
        triangles != after.Triangles)
    {
      throw InputError("--before '" + settings.Before + "' and --after '" + settings.After +
                       "': different connectivity (" + std::to_string(pair.Before.Vertices.rows()) + " vs " +
                       std::to_string(after.Vertices.rows()) + " vertices, " + std::to_string(triangles.rows()) +
                       " vs " + std::to_string(after.Triangles.rows()) +
                       " triangles; the triangles must be the same, in the same order)");
    }
    pair.After.Vertices = after.Vertices;
    return pair;
  }
  const LandmarkPairs landmarks = ReadLandmarkPairs(settings.Landmarks);
  if (landmarks.Fixed.cols() != 3)
  {
    throw InputError("--landmarks '" + settings.Landmarks + "': the mesh is 3-D, the landmarks are not");
  }
  const PointMatrix<3> source = landmarks.Fixed;
  const PointMatrix<3> target = landmarks.Moving;
  const DeformationResult<3> deformation = DeformFoldoverFree<3>(pair.Before.Vertices, source, target);
  if (!deformation.Converged || !deformation.LogJacobianDeterminant.allFinite())
  {
    throw InputError("--landmarks '" + settings.Landmarks + "': the foldover-free map of --before '" + settings.Before +
                     "' did not reach the landmarks (" + deformation.StopReason + ", largest residual " +
                     std::to_string(deformation.Residual) + ")");
  }
  pair.After.Vertices = deformation.Positions;
  pair.Deformation = { { "landmarks", landmarks.Fixed.rows() },
                       { "iterations", deformation.Iterations.size() },
                       { "max_landmark_residual", deformation.Residual },
                       { "min_det_j_at_vertices", deformation.MinimumJacobianDeterminant() },
                       { "rerouted_pairs", deformation.ReroutedPairs } };
  return pair;
}

} // namespace foldfree
