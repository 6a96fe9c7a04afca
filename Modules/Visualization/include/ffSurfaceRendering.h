#pragma once

#include "ffTriangleSurface.h"
#include "ffVolumeSurface.h"

#include <limits>
#include <string>
#include <vector>

namespace foldfree
{

/** Fixed viewpoints in patient space (LPS), so that before/after pictures line up: the camera looks at the centre
 * of the scene's bounding box from the named side, with the head (superior, +z) up for the side views and anterior
 * (-y) up for the superior/inferior views. */
enum class CameraPreset
{
  Anterior,
  Posterior,
  Left,
  Right,
  Superior,
  Inferior
};

/** Parses "anterior", "posterior", "left", "right", "superior", "inferior"; throws InputError naming `option`. */
CameraPreset
ParseCameraPreset(const std::string & text, const std::string & option);

/** The patient-space direction that points to the right of a picture taken from `preset` (to lay surfaces side by
 * side). */
Eigen::Vector3d
ScreenRightDirection(CameraPreset preset);

/** \class RenderedSurface
 * \brief One surface of a picture: a fixed colour, or per-vertex scalars mapped through a colour map.
 * \ingroup FoldFreeVisualization
 */
struct RenderedSurface
{
  TriangleSurface Surface;
  /** #V values (e.g. det J sampled at the vertices) or empty for the fixed colour. */
  Eigen::VectorXd Scalars;
  /** RGB in [0, 1], used when Scalars is empty. */
  Eigen::Vector3d Colour{ 0.85, 0.80, 0.72 };
  double Opacity{ 1.0 };
};

/** \class SurfaceRenderingOptions
 * \brief What a picture shows and how large it is.
 * \ingroup FoldFreeVisualization
 */
struct SurfaceRenderingOptions
{
  int Width{ 800 };
  int Height{ 600 };
  CameraPreset Camera{ CameraPreset::Left };
  /** The scalar range of the colour map; when Minimum >= Maximum, the range of the scalars. */
  double ScalarMinimum{ 0.0 };
  double ScalarMaximum{ 0.0 };
  /** Title of the colour bar (shown when a surface has scalars), e.g. "det J". */
  std::string ScalarTitle{ "det J" };
  /** Scalars at or below this value are drawn in a distinct highlight colour (folded regions: det J <= 0). */
  double HighlightBelow{ 0.0 };
  bool Highlight{ true };
  Eigen::Vector3d Background{ 1.0, 1.0, 1.0 };
};

/** True if an offscreen OpenGL render window can be made here (an X display, e.g. under `xvfb-run -a`). When false,
 * `reason` says why (for a clear message or a test skip). */
bool
CanRenderOffscreen(std::string & reason);

/** Renders `surfaces` offscreen and writes a PNG of Width x Height pixels to `path` (staged: written beside it and
 * renamed). Throws InputError naming `path`: no surfaces or triangles, scalar count not matching the vertices, no
 * display to render with (the message says to run under xvfb-run -a), an unwritable folder. */
void
RenderSurfacesToPNG(const std::vector<RenderedSurface> & surfaces,
                    const SurfaceRenderingOptions & options,
                    const std::string & path);

/** Trilinear interpolation of `volume` at physical points (LPS); points outside the volume get `outside`.
 * @param[in] points  #P by 3
 * @return            #P values */
Eigen::VectorXd
SampleVolume(const ScalarVolume & volume, const PointMatrix<3> & points, double outside = 0.0);

/** Orientation of a slice through a volume, by its normal axis in patient space. */
enum class SliceOrientation
{
  Axial,
  Coronal,
  Sagittal
};

/** \class SliceImageOptions
 * \brief A slice picture: the volume in grey, an optional overlay (e.g. det J) in colour, landmarks as crosses.
 * \ingroup FoldFreeVisualization
 */
struct SliceImageOptions
{
  SliceOrientation Orientation{ SliceOrientation::Axial };
  /** Physical position of the slice along its normal (LPS mm); NaN means the volume's centre. */
  double Position{ std::numeric_limits<double>::quiet_NaN() };
  /** Grey window; when Minimum >= Maximum, the 1st and 99th percentile of the slice. */
  double GreyMinimum{ 0.0 };
  double GreyMaximum{ 0.0 };
  /** Overlay colour range (blue = Minimum, red = Maximum) and opacity; overlay values <= HighlightBelow are drawn
   * in a saturated highlight colour (folded voxels). */
  double OverlayMinimum{ 0.0 };
  double OverlayMaximum{ 2.0 };
  double OverlayOpacity{ 0.5 };
  double HighlightBelow{ 0.0 };
  /** Pixels per mm. */
  double Zoom{ 2.0 };
};

/** Writes a PNG slice of `volume` (radiological display convention of 3D Slicer: patient left on the image right
 * for axial and coronal) with `overlay` (same geometry as the volume, or Size all 0 for none) blended on top and
 * `landmarks` (#L by 3, LPS) within one slice thickness drawn as crosses. No display needed. Throws InputError
 * naming `path` for an empty volume, an overlay on another grid, an unwritable folder. */
void
WriteSlicePNG(const ScalarVolume & volume,
              const ScalarVolume & overlay,
              const PointMatrix<3> & landmarks,
              const SliceImageOptions & options,
              const std::string & path);

} // namespace foldfree
