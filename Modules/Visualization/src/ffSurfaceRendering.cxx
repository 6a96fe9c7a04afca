// Offscreen OpenGL pictures of surfaces (declared in ffSurfaceRendering.h). VTK's X render window aborts the process
// when it cannot reach an X server, so CanRenderOffscreen asks Xlib first and nothing here makes a window before it
// has said yes.
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffSurfaceRendering.h"

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include "ffDisplayConnection.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace foldfree
{

namespace
{

/** Entries of the colour table: fine enough that the highlight boundary is within 1/1024 of the range of the true
 * HighlightBelow crossing (the table is sampled per fragment, InterpolateScalarsBeforeMapping). */
constexpr int TableSize = 1024;

struct PresetView
{
  /** From the focal point towards the camera. */
  Eigen::Vector3d Side;
  Eigen::Vector3d Up;
};

PresetView
ViewOf(CameraPreset preset)
{
  switch (preset)
  {
    case CameraPreset::Anterior:
      return { -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ() };
    case CameraPreset::Posterior:
      return { Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ() };
    case CameraPreset::Left:
      return { Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ() };
    case CameraPreset::Right:
      return { -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ() };
    case CameraPreset::Superior:
      return { Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY() };
    case CameraPreset::Inferior:
      return { -Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY() };
  }
  return { Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ() };
}

/** Moreland's cool-to-warm map (blue, light grey, red) through VTK's diverging colour space. */
vtkSmartPointer<vtkColorTransferFunction>
CoolWarmMap()
{
  auto map = vtkSmartPointer<vtkColorTransferFunction>::New();
  map->SetColorSpaceToDiverging();
  map->AddRGBPoint(0.0, 59.0 / 255.0, 76.0 / 255.0, 192.0 / 255.0);
  map->AddRGBPoint(1.0, 180.0 / 255.0, 4.0 / 255.0, 38.0 / 255.0);
  return map;
}

/** A table over [tableMinimum, maximum] whose colours follow the map over [minimum, maximum] (clamped below it), with
 * the entries at or below `highlightBelow` in magenta when `highlight`. */
vtkSmartPointer<vtkLookupTable>
MakeTable(double tableMinimum, double minimum, double maximum, bool highlight, double highlightBelow)
{
  const vtkSmartPointer<vtkColorTransferFunction> map = CoolWarmMap();
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  table->SetNumberOfTableValues(TableSize);
  table->SetTableRange(tableMinimum, maximum);
  const double step = (maximum - tableMinimum) / TableSize;
  for (int b = 0; b < TableSize; ++b)
  {
    const double lowerEdge = tableMinimum + b * step;
    if (highlight && lowerEdge <= highlightBelow)
    {
      table->SetTableValue(b, 1.0, 0.0, 1.0, 1.0);
      continue;
    }
    const double centre = lowerEdge + 0.5 * step;
    double rgb[3];
    map->GetColor(std::clamp((centre - minimum) / (maximum - minimum), 0.0, 1.0), rgb);
    table->SetTableValue(b, rgb[0], rgb[1], rgb[2], 1.0);
  }
  return table;
}

vtkSmartPointer<vtkPolyData>
ToPolyData(const RenderedSurface & rendered)
{
  const vtkSmartPointer<vtkPolyData> polyData = detail::SurfacePolyData(rendered.Surface);
  if (rendered.Scalars.size() > 0)
  {
    vtkNew<vtkDoubleArray> scalars;
    scalars->SetName("Scalars");
    scalars->SetNumberOfValues(rendered.Scalars.size());
    for (Eigen::Index v = 0; v < rendered.Scalars.size(); ++v)
    {
      scalars->SetValue(v, rendered.Scalars[v]);
    }
    polyData->GetPointData()->SetScalars(scalars);
  }
  return polyData;
}

void
ValidateSurfaces(const std::vector<RenderedSurface> & surfaces,
                 const SurfaceRenderingOptions & options,
                 const std::string & path)
{
  if (surfaces.empty())
  {
    throw InputError(path + ": no surfaces to render");
  }
  detail::CheckPictureSize(options.Width, options.Height, path);
  for (std::size_t s = 0; s < surfaces.size(); ++s)
  {
    const RenderedSurface & rendered = surfaces[s];
    const std::string which = path + ": surface " + std::to_string(s + 1) + " of " + std::to_string(surfaces.size());
    const Eigen::Index vertices = rendered.Surface.Vertices.rows();
    detail::CheckRenderedSurface(rendered.Surface, which);
    if (rendered.Scalars.size() != 0 && rendered.Scalars.size() != vertices)
    {
      throw InputError(which + " has " + std::to_string(rendered.Scalars.size()) + " scalars for " +
                       std::to_string(vertices) + " vertices");
    }
    if (rendered.Scalars.size() != 0 && !rendered.Scalars.allFinite())
    {
      throw InputError(which + " has a scalar that is not finite");
    }
  }
}

/** The answer of CanRenderOffscreen for one value of DISPLAY: trying a window costs tens of milliseconds. */
std::pair<bool, std::string>
ProbeDisplay(const std::string & display)
{
  const detail::DisplayConnection connection(display);
  if (connection.Connection == nullptr)
  {
    return { false, "cannot connect to the X display '" + display + "'; run under xvfb-run -a" };
  }
  vtkNew<vtkRenderWindow> window;
  window->SetDisplayId(connection.Connection);
  window->SetOffScreenRendering(1);
  window->SetSize(8, 8);
  if (std::string(window->GetClassName()) == "vtkRenderWindow")
  {
    return { false, "VTK has no OpenGL render window (the OpenGL2 module was not initialized)" };
  }
  if (!window->SupportsOpenGL())
  {
    return { false, "the X display '" + display + "' has no usable OpenGL 3.2 context; run under xvfb-run -a" };
  }
  return { true, "" };
}

} // namespace

namespace detail
{

void
CheckPictureSize(int width, int height, const std::string & path)
{
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
  {
    throw InputError(path + ": the picture size must be 1 to 16384 pixels a side, not " + std::to_string(width) +
                     " x " + std::to_string(height));
  }
}

void
CheckRenderedSurface(const TriangleSurface & surface, const std::string & which)
{
  const Eigen::Index vertices = surface.Vertices.rows();
  if (surface.Triangles.rows() == 0 || vertices == 0)
  {
    throw InputError(which + " has no triangles");
  }
  if (!surface.Vertices.allFinite())
  {
    throw InputError(which + " has a vertex that is not finite");
  }
  if (surface.Triangles.minCoeff() < 0 || surface.Triangles.maxCoeff() >= vertices)
  {
    throw InputError(which + " has a triangle index outside 0.." + std::to_string(vertices - 1));
  }
}

void
CheckCanRenderTo(const std::string & path)
{
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
  {
    throw InputError(path + ": cannot write the picture: the folder '" + folder.string() + "' does not exist");
  }
  std::string reason;
  if (!CanRenderOffscreen(reason))
  {
    throw InputError(path + ": cannot render: " + reason);
  }
}

vtkSmartPointer<vtkPolyData>
SurfacePolyData(const TriangleSurface & surface)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(surface.Vertices.rows());
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    points->SetPoint(v, surface.Vertices(v, 0), surface.Vertices(v, 1), surface.Vertices(v, 2));
  }
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact(surface.Triangles.rows(), 3 * surface.Triangles.rows());
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const vtkIdType ids[3] = { surface.Triangles(t, 0), surface.Triangles(t, 1), surface.Triangles(t, 2) };
    triangles->InsertNextCell(3, ids);
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetPolys(triangles);
  return polyData;
}

void
RenderOffscreenToPNG(vtkRenderer * renderer, int width, int height, const std::string & path)
{
  const char * displayName = std::getenv("DISPLAY");
  const DisplayConnection connection(displayName ? displayName : "");
  if (connection.Connection == nullptr)
  {
    throw InputError(path + ": cannot connect to the X display '" + std::string(displayName ? displayName : "") +
                     "'; run under xvfb-run -a");
  }
  vtkNew<vtkRenderWindow> window;
  window->SetDisplayId(connection.Connection);
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkImageData * image = grab->GetOutput();
  int dimensions[3];
  image->GetDimensions(dimensions);
  if (dimensions[0] != width || dimensions[1] != height)
  {
    throw InputError(path + ": the render window gave " + std::to_string(dimensions[0]) + " x " +
                     std::to_string(dimensions[1]) + " pixels instead of " + std::to_string(width) + " x " +
                     std::to_string(height));
  }
  WritePNGStaged(image, path);
}

} // namespace detail

Eigen::Vector3d
ScreenRightDirection(CameraPreset preset)
{
  const PresetView view = ViewOf(preset);
  // The camera looks along -Side; right = looking direction x up.
  return (-view.Side).cross(view.Up);
}

CameraPreset
ParseCameraPreset(const std::string & text, const std::string & option)
{
  const std::string lower = LowerCase(text);
  static const std::map<std::string, CameraPreset> presets{
    { "anterior", CameraPreset::Anterior }, { "posterior", CameraPreset::Posterior },
    { "left", CameraPreset::Left },         { "right", CameraPreset::Right },
    { "superior", CameraPreset::Superior }, { "inferior", CameraPreset::Inferior }
  };
  const auto found = presets.find(lower);
  if (found == presets.end())
  {
    throw InputError(option + ": unknown camera '" + text +
                     "' (expected anterior, posterior, left, right, superior or inferior)");
  }
  return found->second;
}

bool
CanRenderOffscreen(std::string & reason)
{
  const char * value = std::getenv("DISPLAY");
  const std::string display = value ? value : "";
  if (display.empty())
  {
    reason = "no X display (DISPLAY is not set); run under xvfb-run -a";
    return false;
  }
  static std::mutex mutex;
  static std::map<std::string, std::pair<bool, std::string>> answers;
  const std::lock_guard<std::mutex> lock(mutex);
  auto found = answers.find(display);
  if (found == answers.end())
  {
    found = answers.emplace(display, ProbeDisplay(display)).first;
  }
  reason = found->second.second;
  return found->second.first;
}

void
RenderSurfacesToPNG(const std::vector<RenderedSurface> & surfaces,
                    const SurfaceRenderingOptions & options,
                    const std::string & path)
{
  ValidateSurfaces(surfaces, options, path);
  detail::CheckCanRenderTo(path);

  // The colour range: the options' range, else that of all the scalars. With highlighting, the table reaches down to
  // the lowest scalar, so that values below the range but above HighlightBelow get the lowest colour and those at or
  // below it the highlight.
  double scalarLow = INFINITY;
  double scalarHigh = -INFINITY;
  for (const RenderedSurface & rendered : surfaces)
  {
    if (rendered.Scalars.size() > 0)
    {
      scalarLow = std::min(scalarLow, rendered.Scalars.minCoeff());
      scalarHigh = std::max(scalarHigh, rendered.Scalars.maxCoeff());
    }
  }
  const bool anyScalars = scalarLow <= scalarHigh;
  double minimum = options.ScalarMinimum;
  double maximum = options.ScalarMaximum;
  if (!(minimum < maximum) && anyScalars)
  {
    minimum = scalarLow;
    maximum = scalarHigh;
  }
  if (!(minimum < maximum))
  {
    maximum = minimum + 1.0;
  }
  const double tableMinimum = options.Highlight && anyScalars ? std::min(minimum, scalarLow) : minimum;
  const vtkSmartPointer<vtkLookupTable> table =
    MakeTable(tableMinimum, minimum, maximum, options.Highlight, options.HighlightBelow);

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(options.Background[0], options.Background[1], options.Background[2]);
  for (const RenderedSurface & rendered : surfaces)
  {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(ToPolyData(rendered));
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    if (rendered.Scalars.size() > 0)
    {
      mapper->SetLookupTable(table);
      mapper->SetScalarRange(table->GetRange());
      mapper->SetScalarModeToUsePointData();
      mapper->ScalarVisibilityOn();
      // Per-fragment lookup: the highlight boundary follows the scalar's crossing instead of blending across triangles.
      mapper->InterpolateScalarsBeforeMappingOn();
    }
    else
    {
      mapper->ScalarVisibilityOff();
      actor->GetProperty()->SetColor(rendered.Colour[0], rendered.Colour[1], rendered.Colour[2]);
    }
    actor->GetProperty()->SetOpacity(std::clamp(rendered.Opacity, 0.0, 1.0));
    actor->GetProperty()->SetAmbient(0.15);
    actor->GetProperty()->SetDiffuse(0.85);
    renderer->AddActor(actor);
  }

  if (anyScalars)
  {
    const bool darkBackground = options.Background.mean() < 0.5;
    const double text = darkBackground ? 1.0 : 0.0;
    vtkNew<vtkScalarBarActor> bar;
    bar->SetLookupTable(table);
    bar->SetTitle(options.ScalarTitle.c_str());
    bar->SetNumberOfLabels(5);
    bar->SetMaximumNumberOfColors(TableSize);
    bar->GetTitleTextProperty()->SetColor(text, text, text);
    bar->GetLabelTextProperty()->SetColor(text, text, text);
    bar->GetTitleTextProperty()->ShadowOff();
    bar->GetLabelTextProperty()->ShadowOff();
    bar->SetPosition(0.88, 0.1);
    bar->SetWidth(0.1);
    bar->SetHeight(0.8);
    renderer->AddActor2D(bar);
  }

  double bounds[6];
  renderer->ComputeVisiblePropBounds(bounds);
  const Eigen::Vector3d centre(
    0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]));
  const Eigen::Vector3d extent(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
  const PresetView view = ViewOf(options.Camera);
  const Eigen::Vector3d position = centre + view.Side * std::max(1.0, extent.norm()) * 2.0;
  vtkCamera * camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  camera->SetPosition(position.data());
  camera->SetViewUp(view.Up.data());
  // ResetCamera fits the bounding sphere; the box is smaller than the sphere, so zoom in a little (the colour bar
  // takes the right tenth of the picture).
  renderer->ResetCamera(bounds);
  camera->Zoom(1.3);
  renderer->ResetCameraClippingRange(bounds);

  detail::RenderOffscreenToPNG(renderer, options.Width, options.Height, path);
}

} // namespace foldfree
