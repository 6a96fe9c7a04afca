#include "ffWarpSnapshots.h"

#include "ffInputError.h"
#include "ffSurfaceRendering.h"
#include "ffVolumeQCReport.h"

#include <cmath>
#include <filesystem>

namespace foldfree
{

void
CheckSnapshotFolder(const std::string & directory, bool overwrite)
{
  const std::filesystem::path folder(directory);
  if (!std::filesystem::is_directory(folder))
  {
    throw InputError("--snapshots '" + directory + "': not a folder (create it first)");
  }
  for (const char * name :
       { "slice-axial.png", "slice-coronal.png", "slice-sagittal.png", "surface-left.png", "surface-superior.png" })
  {
    if (!overwrite && std::filesystem::exists(folder / name))
    {
      throw InputError("--snapshots '" + directory + "': " + name +
                       " exists already; pass --force to overwrite it, or choose another folder");
    }
  }
  std::string reason;
  if (!CanRenderOffscreen(reason))
  {
    throw InputError("--snapshots '" + directory + "': cannot render here (" + reason +
                     "); run under xvfb-run -a, or leave out --snapshots");
  }
}

std::vector<std::string>
WriteWarpSnapshots(const std::string & directory,
                   const ScalarVolume & warped,
                   const ScalarVolume & jacobian,
                   const PointMatrix<3> & landmarks,
                   const WarpSnapshotOptions & options,
                   StagedOutputs & staged)
{
  const std::filesystem::path folder(directory);
  std::vector<std::string> written;
  // The slices go through the centre of the landmarks, where the map does its work.
  const Eigen::RowVector3d centre =
    landmarks.rows() > 0 ? Eigen::RowVector3d(landmarks.colwise().mean()) : Eigen::RowVector3d::Constant(std::nan(""));
  const std::pair<SliceOrientation, const char *> slices[] = { { SliceOrientation::Axial, "slice-axial.png" },
                                                               { SliceOrientation::Coronal, "slice-coronal.png" },
                                                               { SliceOrientation::Sagittal, "slice-sagittal.png" } };
  for (const auto & [orientation, name] : slices)
  {
    SliceImageOptions slice;
    slice.Orientation = orientation;
    const int axis = orientation == SliceOrientation::Sagittal ? 0 : (orientation == SliceOrientation::Coronal ? 1 : 2);
    slice.Position = centre(axis);
    slice.OverlayMinimum = options.JacobianMinimum;
    slice.OverlayMaximum = options.JacobianMaximum;
    const std::string path = (folder / name).string();
    WriteSlicePNG(warped, jacobian, landmarks, slice, staged.Stage(path));
    written.push_back(path);
  }

  double threshold = options.Threshold;
  if (std::isnan(threshold))
  {
    double sum = 0.0;
    std::size_t count = 0;
    for (const float value : warped.Values)
    {
      if (value != 0.0f)
      {
        sum += value;
        ++count;
      }
    }
    threshold = count > 0 ? sum / double(count) : 0.5;
  }
  // The structure the map moved, not the skin: the det J = 1.1 and 0.9 isosurfaces inside the image's isosurface,
  // drawn translucent for context.
  RenderedSurface context;
  context.Surface = ExtractIsosurface(warped, threshold);
  context.Opacity = 0.2;
  std::vector<RenderedSurface> surfaces = DeformationSurfaces(jacobian, 0.1, nullptr);
  surfaces.push_back(context);
  const std::pair<CameraPreset, const char *> views[] = { { CameraPreset::Left, "surface-left.png" },
                                                          { CameraPreset::Superior, "surface-superior.png" } };
  for (const auto & [camera, name] : views)
  {
    SurfaceRenderingOptions rendering;
    rendering.Camera = camera;
    const std::string path = (folder / name).string();
    RenderSurfacesToPNG(surfaces, rendering, staged.Stage(path));
    written.push_back(path);
  }
  return written;
}

} // namespace foldfree
