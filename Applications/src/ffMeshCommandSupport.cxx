#include "ffMeshCommandSupport.h"

#include "ffCommand.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"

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
  if (!pair.Deformation)
  {
    return;
  }
  out << "Md: --before under the foldover-free map of " << pair.Deformation->Landmarks << " landmark pairs ("
      << pair.Deformation->Iterations << " iterations, residual " << pair.Deformation->Residual
      << ", min det J at the vertices " << pair.Deformation->MinimumVertexDeterminant << ")\n";
}

nlohmann::json
MeshPairInputsJSON(const MeshPairSettings & settings)
{
  const auto path = [](const std::string & file)
  { return file.empty() ? nlohmann::json(nullptr) : nlohmann::json(file); };
  return { { "before", settings.Before },
           { "after", path(settings.After) },
           { "landmarks", path(settings.Landmarks) } };
}

} // namespace foldfree
