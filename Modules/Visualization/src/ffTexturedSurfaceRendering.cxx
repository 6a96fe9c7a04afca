// Offscreen pictures of texture-mapped surfaces (declared in ffTexturedSurfaceRendering.h): the check of a
// parameterization by eye, a checkerboard whose squares stay squares where the map does not stretch. The display
// checks, the window and the staged PNG are those of RenderSurfacesToPNG (ffDisplayConnection.h).
#include "ffImageFileChecks.h"
#include "ffInputError.h"
#include "ffTexturedSurfaceRendering.h"
#include "ffVTKMessages.h"

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkCommand.h>
#include <vtkImageReader2.h>
#include <vtkImageReader2Collection.h>
#include <vtkImageReader2Factory.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>

#include "ffDisplayConnection.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>

namespace foldfree
{

namespace
{

/** The two colours of CheckerboardTexture. */
constexpr std::array<unsigned char, 3> DarkSquare{ 40, 40, 40 };
constexpr std::array<unsigned char, 3> LightSquare{ 230, 230, 230 };

/** Square of pixel `p` (0 at texture coordinate 0) of `size` pixels split into `squares`: by the pixel's centre, so
 * that the squares of an uneven split are symmetric about the middle. */
int
SquareOf(int p, int size, int squares)
{
  return static_cast<int>((2 * static_cast<long long>(p) + 1) * squares / (2 * static_cast<long long>(size)));
}

void
ValidateTexturedInput(const TriangleSurface & surface,
                      const PointMatrix<2> & uv,
                      const TextureImage & texture,
                      const TexturedRenderingOptions & options,
                      const std::string & path)
{
  detail::CheckPictureSize(options.Width, options.Height, path);
  detail::CheckRenderedSurface(surface, path + ": the surface");
  if (uv.rows() != surface.Vertices.rows())
  {
    throw InputError(path + ": " + std::to_string(uv.rows()) + " texture coordinates for " +
                     std::to_string(surface.Vertices.rows()) + " vertices");
  }
  if (!uv.allFinite())
  {
    throw InputError(path + ": a texture coordinate is not finite");
  }
  if (texture.Width < 1 || texture.Height < 1)
  {
    throw InputError(path + ": the texture is empty (" + std::to_string(texture.Width) + " x " +
                     std::to_string(texture.Height) + " pixels)");
  }
  const std::size_t bytes = static_cast<std::size_t>(texture.Width) * texture.Height * 3;
  if (texture.RGB.size() != bytes)
  {
    throw InputError(path + ": the texture has " + std::to_string(texture.RGB.size()) + " bytes for " +
                     std::to_string(texture.Width) + " x " + std::to_string(texture.Height) + " RGB pixels (" +
                     std::to_string(bytes) + ")");
  }
  if (!options.ViewDirection.allFinite() || !options.Background.allFinite())
  {
    throw InputError(path + ": the view direction or the background colour is not finite");
  }
}

/** The texture as VTK image data: 3 unsigned char components, row 0 at the bottom (texture coordinate v = 0). */
vtkSmartPointer<vtkImageData>
ToImageData(const TextureImage & texture)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(texture.Width, texture.Height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto * pixels = static_cast<unsigned char *>(image->GetScalarPointer());
  const std::size_t rowBytes = static_cast<std::size_t>(texture.Width) * 3;
  for (int y = 0; y < texture.Height; ++y)
  {
    const auto source = texture.RGB.begin() + static_cast<std::ptrdiff_t>((texture.Height - 1 - y) * rowBytes);
    std::copy(source, source + static_cast<std::ptrdiff_t>(rowBytes), pixels + y * rowBytes);
  }
  return image;
}

/** The surface with its texture coordinates ("TCoords") and smooth per-vertex normals (no splitting at sharp edges,
 * the triangles' orientation kept as given). */
vtkSmartPointer<vtkPolyData>
TexturedPolyData(const TriangleSurface & surface, const PointMatrix<2> & uv)
{
  const vtkSmartPointer<vtkPolyData> polyData = detail::SurfacePolyData(surface);
  vtkNew<vtkFloatArray> coordinates;
  coordinates->SetName("TCoords");
  coordinates->SetNumberOfComponents(2);
  coordinates->SetNumberOfTuples(uv.rows());
  for (Eigen::Index v = 0; v < uv.rows(); ++v)
  {
    coordinates->SetTypedComponent(v, 0, static_cast<float>(uv(v, 0)));
    coordinates->SetTypedComponent(v, 1, static_cast<float>(uv(v, 1)));
  }
  polyData->GetPointData()->SetTCoords(coordinates);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(polyData);
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->AutoOrientNormalsOff();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  normals->Update();
  return normals->GetOutput();
}

/** A new reader for `path` or null: the one vtkImageReader2Factory::CreateImageReader2 would make (the first of the
 * registered readers that says it can read the file), asked with an observer on each, since some readers warn about
 * files that are not theirs (vtkTGAReader on any text) and VTK would print that to the terminal. */
vtkSmartPointer<vtkImageReader2>
ReaderFor(const std::string & path)
{
  vtkNew<vtkImageReader2Collection> readers;
  vtkImageReader2Factory::GetRegisteredReaders(readers);
  const auto quiet = vtkSmartPointer<detail::VTKMessages>::New();
  readers->InitTraversal();
  while (vtkImageReader2 * candidate = readers->GetNextItem())
  {
    // The registered readers are shared: the observers go again at once.
    const unsigned long errors = candidate->AddObserver(vtkCommand::ErrorEvent, quiet);
    const unsigned long warnings = candidate->AddObserver(vtkCommand::WarningEvent, quiet);
    const bool canRead = candidate->CanReadFile(path.c_str()) > 0;
    candidate->RemoveObserver(errors);
    candidate->RemoveObserver(warnings);
    if (canRead)
    {
      return vtkSmartPointer<vtkImageReader2>::Take(candidate->NewInstance());
    }
  }
  return nullptr;
}

/** From the focal point towards the camera: the options' direction, else the area-weighted mean normal, else +z. */
Eigen::Vector3d
ViewSide(const TriangleSurface & surface, const Eigen::Vector3d & requested)
{
  if (requested.norm() > 0.0)
  {
    return requested.normalized();
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = surface.Vertices.row(surface.Triangles(t, 0)).transpose();
    const Eigen::Vector3d b = surface.Vertices.row(surface.Triangles(t, 1)).transpose();
    const Eigen::Vector3d c = surface.Vertices.row(surface.Triangles(t, 2)).transpose();
    const Eigen::Vector3d twiceArea = (b - a).cross(c - a);
    sum += twiceArea;
    area += twiceArea.norm();
  }
  // A closed surface's normals cancel: no side to prefer.
  if (!(sum.norm() > 1e-9 * area))
  {
    return Eigen::Vector3d::UnitZ();
  }
  return sum.normalized();
}

/** A view-up perpendicular to `side`: +y projected onto the picture plane, or +z where +y is (nearly) along it. */
Eigen::Vector3d
ViewUp(const Eigen::Vector3d & side)
{
  for (const Eigen::Vector3d & candidate : { Eigen::Vector3d::UnitY().eval(), Eigen::Vector3d::UnitZ().eval() })
  {
    const Eigen::Vector3d up = candidate - candidate.dot(side) * side;
    if (up.norm() > 0.1)
    {
      return up.normalized();
    }
  }
  return Eigen::Vector3d::UnitX();
}

} // namespace

TextureImage
CheckerboardTexture(int size, int squares)
{
  if (size < 2)
  {
    throw InputError("checkerboard texture: the size must be at least 2 pixels, not " + std::to_string(size));
  }
  if (squares < 1 || squares > size)
  {
    throw InputError("checkerboard texture: the number of squares must be 1 to the size (" + std::to_string(size) +
                     "), not " + std::to_string(squares));
  }
  TextureImage texture;
  texture.Width = size;
  texture.Height = size;
  texture.RGB.resize(static_cast<std::size_t>(size) * size * 3);
  auto pixel = texture.RGB.begin();
  for (int row = 0; row < size; ++row)
  {
    // Row 0 is the top of the picture; squares count from the bottom (texture coordinate v = 0).
    const int squareV = SquareOf(size - 1 - row, size, squares);
    for (int column = 0; column < size; ++column)
    {
      const bool dark = (SquareOf(column, size, squares) + squareV) % 2 == 0;
      pixel = std::copy_n((dark ? DarkSquare : LightSquare).begin(), 3, pixel);
    }
  }
  return texture;
}

TextureImage
ReadTextureImage(const std::string & path)
{
  std::error_code error;
  if (!std::filesystem::exists(path, error))
  {
    throw InputError(path + ": cannot read the texture: no such file");
  }
  if (!std::filesystem::is_regular_file(path, error))
  {
    throw InputError(path + ": cannot read the texture: not a file");
  }
  // libpng (under VTK's reader) aborts the process on a truncated or damaged PNG.
  const std::string damaged = PNGStructureProblem(path);
  if (!damaged.empty())
  {
    throw InputError(path + ": cannot read the texture: " + damaged);
  }
  const vtkSmartPointer<vtkImageReader2> reader = ReaderFor(path);
  if (!reader)
  {
    throw InputError(path + ": cannot read the texture: not a picture VTK can read (.png, .jpg, .bmp, .tif, .pnm)");
  }
  const auto messages = vtkSmartPointer<detail::VTKMessages>::New();
  messages->Watch(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (messages->Failed())
  {
    throw InputError(path + ": cannot read the texture: " + messages->Summary());
  }
  vtkImageData * image = reader->GetOutput();
  int dimensions[3];
  image->GetDimensions(dimensions);
  if (image->GetPointData()->GetScalars() == nullptr || dimensions[0] < 1 || dimensions[1] < 1 || dimensions[2] < 1)
  {
    throw InputError(path + ": cannot read the texture: the picture is empty");
  }
  if (dimensions[2] != 1)
  {
    throw InputError(path + ": cannot read the texture: it has " + std::to_string(dimensions[2]) +
                     " slices; a texture is one 2-D picture");
  }
  if (image->GetScalarType() != VTK_UNSIGNED_CHAR)
  {
    throw InputError(path + ": cannot read the texture: its pixels are " + image->GetScalarTypeAsString() +
                     ", not 8-bit");
  }
  const int components = image->GetNumberOfScalarComponents();
  if (components < 1 || components > 4)
  {
    throw InputError(path + ": cannot read the texture: " + std::to_string(components) +
                     " components a pixel (expected 1 to 4)");
  }
  int extent[6];
  image->GetExtent(extent);
  TextureImage texture;
  texture.Width = dimensions[0];
  texture.Height = dimensions[1];
  texture.RGB.resize(static_cast<std::size_t>(texture.Width) * texture.Height * 3);
  // 1: grey, 2: grey and alpha, 3: RGB, 4: RGBA. VTK's row 0 is the bottom of the picture.
  const int colours = components < 3 ? 1 : 3;
  auto pixel = texture.RGB.begin();
  for (int row = 0; row < texture.Height; ++row)
  {
    const auto * source =
      static_cast<const unsigned char *>(image->GetScalarPointer(extent[0], extent[3] - row, extent[4]));
    for (int column = 0; column < texture.Width; ++column, source += components)
    {
      for (int c = 0; c < 3; ++c)
      {
        *pixel++ = source[colours == 1 ? 0 : c];
      }
    }
  }
  return texture;
}

void
RenderTexturedSurfaceToPNG(const TriangleSurface & surface,
                           const PointMatrix<2> & uv,
                           const TextureImage & texture,
                           const TexturedRenderingOptions & options,
                           const std::string & path)
{
  ValidateTexturedInput(surface, uv, texture, options, path);
  detail::CheckCanRenderTo(path);

  vtkNew<vtkTexture> map;
  map->SetInputData(ToImageData(texture));
  map->InterpolateOn();
  map->RepeatOff();
  map->EdgeClampOn();

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(TexturedPolyData(surface, uv));
  mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->SetTexture(map);
  // White, so that the lit surface shows the texture's own colours where it faces the light.
  actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
  actor->GetProperty()->SetAmbient(0.3);
  actor->GetProperty()->SetDiffuse(0.7);
  actor->GetProperty()->SetSpecular(0.0);

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(options.Background[0], options.Background[1], options.Background[2]);
  renderer->AddActor(actor);

  double bounds[6];
  mapper->GetInput()->GetBounds(bounds);
  const Eigen::Vector3d centre(
    0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]));
  const Eigen::Vector3d extent(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
  const Eigen::Vector3d side = ViewSide(surface, options.ViewDirection);
  const Eigen::Vector3d position = centre + side * 2.0 * std::max(1.0, extent.norm());
  const Eigen::Vector3d up = ViewUp(side);
  vtkCamera * camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  camera->SetPosition(position.data());
  camera->SetViewUp(up.data());
  renderer->ResetCamera(bounds);
  renderer->ResetCameraClippingRange(bounds);

  detail::RenderOffscreenToPNG(renderer, options.Width, options.Height, path);
}

} // namespace foldfree
