#pragma once
// Private to FoldFreeVisualization: the X display connection and the offscreen-picture plumbing that the rendering
// sources share (ffSurfaceRendering.cxx, ffTexturedSurfaceRendering.cxx). Include it after the Eigen and VTK headers:
// Xlib defines macros (Success, Status, None, Bool) that clash with names in them.
#include "ffTriangleSurface.h"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <X11/Xlib.h>

#include <chrono>
#include <string>
#include <thread>

class vtkImageData;
class vtkRenderer;

namespace foldfree::detail
{

/** A connection to `display`, retried for about a second: a virtual X server that has just started (xvfb-run)
 * refused a second connection now and then while the machine was loaded ("bad X server connection", after which
 * VTK aborts the process), so the render windows get this connection instead of opening their own. */
inline Display *
OpenDisplay(const std::string & display)
{
  for (int attempt = 0; attempt < 20; ++attempt)
  {
    if (Display * connection = XOpenDisplay(display.c_str()))
    {
      return connection;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return nullptr;
}

/** Closes the connection after the window that uses it is gone (declared before the window). */
struct DisplayConnection
{
  explicit DisplayConnection(const std::string & display) : Connection(OpenDisplay(display)) {}
  ~DisplayConnection()
  {
    if (Connection)
    {
      XCloseDisplay(Connection);
    }
  }
  DisplayConnection(const DisplayConnection &) = delete;
  DisplayConnection &
  operator=(const DisplayConnection &) = delete;
  Display * Connection;
};

/** Encodes `image` as PNG and writes it staged (beside `path`, then renamed). Defined in ffSliceImage.cxx. */
void
WritePNGStaged(vtkImageData * image, const std::string & path);

// Defined in ffSurfaceRendering.cxx.

/** Throws InputError naming `path` unless the picture is 1 to 16384 pixels a side. */
void
CheckPictureSize(int width, int height, const std::string & path);

/** Throws InputError starting with `which` (e.g. "<path>: surface 1 of 2") for a surface without triangles, with a
 * vertex that is not finite or with a triangle index outside the vertices. */
void
CheckRenderedSurface(const TriangleSurface & surface, const std::string & which);

/** Throws InputError naming `path` unless its folder exists and CanRenderOffscreen says yes: called before any VTK
 * window is made. */
void
CheckCanRenderTo(const std::string & path);

/** The vertices (as doubles) and triangles of `surface`, without arrays. */
vtkSmartPointer<vtkPolyData>
SurfacePolyData(const TriangleSurface & surface);

/** Renders `renderer` (camera already placed) in an offscreen window of `width` x `height` pixels on the display
 * that DISPLAY names and writes the picture to `path` with WritePNGStaged. Throws InputError naming `path`. */
void
RenderOffscreenToPNG(vtkRenderer * renderer, int width, int height, const std::string & path);

} // namespace foldfree::detail
