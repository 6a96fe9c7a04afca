#include "ffSurfaceRendering.h"

#include "ffInputError.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace
{

using foldfree::InputError;
using foldfree::PointMatrix;
using foldfree::ScalarVolume;

/** A PNG read back with vtkPNGReader, addressed as (column, row from the top). */
struct Picture
{
  int Width{ 0 };
  int Height{ 0 };
  int Components{ 0 };
  std::vector<unsigned char> Bytes;

  std::array<int, 3>
  At(int column, int row) const
  {
    // vtkPNGReader puts the top row of the file at y = Height - 1.
    const std::size_t offset = (static_cast<std::size_t>(Height - 1 - row) * Width + column) * Components;
    return { Bytes[offset], Bytes[offset + 1], Bytes[offset + 2] };
  }
};

Picture
ReadPNG(const std::filesystem::path & path)
{
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.string().c_str());
  reader->Update();
  vtkImageData * image = reader->GetOutput();
  Picture picture;
  int dimensions[3];
  image->GetDimensions(dimensions);
  picture.Width = dimensions[0];
  picture.Height = dimensions[1];
  picture.Components = image->GetNumberOfScalarComponents();
  const auto * data = static_cast<const unsigned char *>(image->GetScalarPointer());
  if (data != nullptr)
  {
    picture.Bytes.assign(data, data + static_cast<std::size_t>(picture.Width) * picture.Height * picture.Components);
  }
  return picture;
}

bool
IsMagenta(const std::array<int, 3> & c)
{
  return c[0] > 100 && c[2] > 100 && c[1] < 60 && std::abs(c[0] - c[2]) < 50;
}

bool
IsGreen(const std::array<int, 3> & c)
{
  return c[1] > 200 && c[0] < 50 && c[2] < 50;
}

/** Files in `folder` (to check that a failure leaves neither the picture nor a staged file). */
std::size_t
FileCount(const std::filesystem::path & folder)
{
  std::size_t count = 0;
  for ([[maybe_unused]] const auto & entry : std::filesystem::directory_iterator(folder))
  {
    ++count;
  }
  return count;
}

/** The message starts with the path. */
template <typename TCall>
void
ExpectInputErrorNaming(const std::string & path, TCall && call)
{
  try
  {
    call();
    ADD_FAILURE() << "no InputError for " << path;
  }
  catch (const InputError & error)
  {
    EXPECT_EQ(std::string(error.what()).rfind(path, 0), 0u) << error.what();
  }
}

ScalarVolume
ConstantVolume(std::array<int, 3> size, Eigen::Vector3d origin, Eigen::Vector3d spacing, float value)
{
  ScalarVolume volume;
  volume.Size = size;
  volume.Origin = origin;
  volume.Spacing = spacing;
  volume.Values.assign(static_cast<std::size_t>(size[0]) * size[1] * size[2], value);
  return volume;
}

Eigen::Vector3d
VoxelCentre(const ScalarVolume & volume, int i, int j, int k)
{
  return volume.Origin + volume.Direction * volume.Spacing.asDiagonal() * Eigen::Vector3d(i, j, k);
}

/** Sets every voxel to f(physical centre). */
template <typename TFunction>
void
Fill(ScalarVolume & volume, TFunction && f)
{
  std::size_t n = 0;
  for (int k = 0; k < volume.Size[2]; ++k)
  {
    for (int j = 0; j < volume.Size[1]; ++j)
    {
      for (int i = 0; i < volume.Size[0]; ++i)
      {
        volume.Values[n++] = static_cast<float>(f(VoxelCentre(volume, i, j, k)));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------- SampleVolume

TEST(SampleVolume, ExactForLinearFunctionOnRotatedAnisotropicGrid)
{
  ScalarVolume volume =
    ConstantVolume({ { 6, 5, 7 } }, Eigen::Vector3d(3.0, -2.0, 5.0), Eigen::Vector3d(0.7, 1.3, 2.1), 0);
  volume.Direction = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d a(0.8, -1.5, 0.4);
  const double b = 2.5;
  Fill(volume, [&](const Eigen::Vector3d & x) { return a.dot(x) + b; });

  // Random points inside (continuous index in [0, Size - 1]); trilinear interpolation reproduces a linear function.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PointMatrix<3> points(200, 3);
  for (int p = 0; p < points.rows(); ++p)
  {
    const Eigen::Vector3d index(unit(random) * 5.0, unit(random) * 4.0, unit(random) * 6.0);
    points.row(p) = (volume.Origin + volume.Direction * volume.Spacing.asDiagonal() * index).transpose();
  }
  const Eigen::VectorXd values = foldfree::SampleVolume(volume, points, -99.0);
  for (int p = 0; p < points.rows(); ++p)
  {
    // The voxels hold floats: about 1e-6 relative.
    EXPECT_NEAR(values[p], a.dot(points.row(p).transpose()) + b, 1e-4) << "point " << p;
  }

  // Outside: half a voxel before the first centre along each axis, and beyond the last one.
  PointMatrix<3> outside(4, 3);
  const Eigen::Matrix3d m = volume.Direction * volume.Spacing.asDiagonal();
  outside.row(0) = (volume.Origin + m * Eigen::Vector3d(-0.5, 2.0, 3.0)).transpose();
  outside.row(1) = (volume.Origin + m * Eigen::Vector3d(2.0, 4.3, 3.0)).transpose();
  outside.row(2) = (volume.Origin + m * Eigen::Vector3d(2.0, 2.0, 6.01)).transpose();
  outside.row(3) = (volume.Origin + m * Eigen::Vector3d(0.0, 0.0, 0.0)).transpose(); // the first centre: inside
  const Eigen::VectorXd outsideValues = foldfree::SampleVolume(volume, outside, -99.0);
  EXPECT_EQ(outsideValues[0], -99.0);
  EXPECT_EQ(outsideValues[1], -99.0);
  EXPECT_EQ(outsideValues[2], -99.0);
  EXPECT_NEAR(outsideValues[3], a.dot(volume.Origin) + b, 1e-4);
}

TEST(SampleVolume, RefusesAnInconsistentVolume)
{
  ScalarVolume volume = ConstantVolume({ { 3, 3, 3 } }, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1);
  volume.Values.pop_back();
  EXPECT_THROW(foldfree::SampleVolume(volume, PointMatrix<3>::Zero(1, 3)), InputError);
}

// ---------------------------------------------------------------------------------------------- WriteSlicePNG

TEST(WriteSlicePNG, SizeFollowsTheBoundingBoxAndZoom)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SlicePNGSize");
  // 20 x 30 x 10 voxels of 1 x 0.5 x 2 mm: 20 x 15 x 20 mm; at 2 pixels per mm.
  const ScalarVolume volume =
    ConstantVolume({ { 20, 30, 10 } }, Eigen::Vector3d(-5.0, 3.0, 1.0), Eigen::Vector3d(1.0, 0.5, 2.0), 1);
  const struct
  {
    foldfree::SliceOrientation Orientation;
    int Width;
    int Height;
  } cases[] = { { foldfree::SliceOrientation::Axial, 40, 30 },
                { foldfree::SliceOrientation::Coronal, 40, 40 },
                { foldfree::SliceOrientation::Sagittal, 30, 40 } };
  for (const auto & c : cases)
  {
    foldfree::SliceImageOptions options;
    options.Orientation = c.Orientation;
    const auto path = folder / "slice.png";
    foldfree::WriteSlicePNG(volume, ScalarVolume(), PointMatrix<3>(0, 3), options, path.string());
    const Picture picture = ReadPNG(path);
    EXPECT_EQ(picture.Width, c.Width);
    EXPECT_EQ(picture.Height, c.Height);
    EXPECT_EQ(picture.Components, 3);
  }
  EXPECT_EQ(FileCount(folder), 1u) << "no staged file is left behind";
}

TEST(WriteSlicePNG, LandmarkCrossAtTheDisplayConventionPixel)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SlicePNGLandmark");
  // Voxel centres at -20..19 mm in x and y, -10..9 in z: the box runs from -20.5 to 19.5 (x, y), -10.5 to 9.5 (z).
  const ScalarVolume volume =
    ConstantVolume({ { 40, 40, 20 } }, Eigen::Vector3d(-20.0, -20.0, -10.0), Eigen::Vector3d::Ones(), 0);
  const Eigen::Vector3d landmark(5.2, -7.3, 3.4);
  PointMatrix<3> landmarks(2, 3);
  landmarks.row(0) = landmark.transpose();
  landmarks.row(1) << -10.0, 10.0, 3.4 - 1.5; // 1.5 mm from the plane (one voxel is 1 mm): not drawn
  const double zoom = 2.0;
  // Expected pixel, from the convention: axial: column grows with +x (patient left on the right), row grows with +y
  // (anterior, -y, up); coronal: column +x, row -z (superior up); sagittal: column +y (anterior on the left), row -z.
  const struct
  {
    foldfree::SliceOrientation Orientation;
    double Position;
    double Column;
    double Row;
  } cases[] = { { foldfree::SliceOrientation::Axial, 3.4, (5.2 + 20.5) * zoom, (-7.3 + 20.5) * zoom },
                { foldfree::SliceOrientation::Coronal, -7.3, (5.2 + 20.5) * zoom, (9.5 - 3.4) * zoom },
                { foldfree::SliceOrientation::Sagittal, 5.2, (-7.3 + 20.5) * zoom, (9.5 - 3.4) * zoom } };
  for (const auto & c : cases)
  {
    foldfree::SliceImageOptions options;
    options.Orientation = c.Orientation;
    options.Position = c.Position;
    options.Zoom = zoom;
    landmarks.row(1) = landmark.transpose();
    landmarks(1,
              c.Orientation == foldfree::SliceOrientation::Axial     ? 2
              : c.Orientation == foldfree::SliceOrientation::Coronal ? 1
                                                                     : 0) += 1.5;
    landmarks(1, c.Orientation == foldfree::SliceOrientation::Sagittal ? 2 : 0) -= 8.0;
    const auto path = folder / "landmark.png";
    foldfree::WriteSlicePNG(volume, ScalarVolume(), landmarks, options, path.string());
    const Picture picture = ReadPNG(path);
    double sumColumn = 0.0;
    double sumRow = 0.0;
    int count = 0;
    for (int row = 0; row < picture.Height; ++row)
    {
      for (int column = 0; column < picture.Width; ++column)
      {
        if (IsGreen(picture.At(column, row)))
        {
          sumColumn += column;
          sumRow += row;
          ++count;
        }
      }
    }
    // One cross of 7 pixels each way (13 pixels); the landmark 1.5 mm off the plane is not drawn.
    ASSERT_EQ(count, 13) << "orientation " << static_cast<int>(c.Orientation);
    EXPECT_EQ(sumColumn / count, std::floor(c.Column)) << "orientation " << static_cast<int>(c.Orientation);
    EXPECT_EQ(sumRow / count, std::floor(c.Row)) << "orientation " << static_cast<int>(c.Orientation);
  }
}

/** Mean grey of the left/right (or top/bottom) halves of a picture. */
double
MeanGrey(const Picture & picture, int columnBegin, int columnEnd, int rowBegin, int rowEnd)
{
  double sum = 0.0;
  for (int row = rowBegin; row < rowEnd; ++row)
  {
    for (int column = columnBegin; column < columnEnd; ++column)
    {
      sum += picture.At(column, row)[0];
    }
  }
  return sum / ((columnEnd - columnBegin) * (rowEnd - rowBegin));
}

TEST(WriteSlicePNG, PatientLeftOnTheRightAnteriorUpSuperiorUp)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SlicePNGSides");
  ScalarVolume volume =
    ConstantVolume({ { 40, 40, 40 } }, Eigen::Vector3d(-19.5, -19.5, -19.5), Eigen::Vector3d::Ones(), 0);
  const auto path = folder / "sides.png";
  const auto halves = [&](const Picture & p)
  {
    const int w = p.Width;
    const int h = p.Height;
    return std::array<double, 4>{
      MeanGrey(p, 0, w / 2, 0, h), MeanGrey(p, w / 2, w, 0, h), MeanGrey(p, 0, w, 0, h / 2), MeanGrey(p, 0, w, h / 2, h)
    };
  };
  foldfree::SliceImageOptions options;
  options.GreyMinimum = 0.0;
  options.GreyMaximum = 1.0;

  // Bright at +x (patient left): the right half in axial and coronal views.
  Fill(volume, [](const Eigen::Vector3d & x) { return x[0] > 0.0 ? 1.0 : 0.0; });
  for (const auto orientation : { foldfree::SliceOrientation::Axial, foldfree::SliceOrientation::Coronal })
  {
    options.Orientation = orientation;
    foldfree::WriteSlicePNG(volume, ScalarVolume(), PointMatrix<3>(0, 3), options, path.string());
    const auto h = halves(ReadPNG(path));
    EXPECT_GT(h[1], 200.0);
    EXPECT_LT(h[0], 50.0);
  }
  // Bright at -y (anterior): the top half in axial, the left half in sagittal.
  Fill(volume, [](const Eigen::Vector3d & x) { return x[1] < 0.0 ? 1.0 : 0.0; });
  options.Orientation = foldfree::SliceOrientation::Axial;
  foldfree::WriteSlicePNG(volume, ScalarVolume(), PointMatrix<3>(0, 3), options, path.string());
  auto h = halves(ReadPNG(path));
  EXPECT_GT(h[2], 200.0);
  EXPECT_LT(h[3], 50.0);
  options.Orientation = foldfree::SliceOrientation::Sagittal;
  foldfree::WriteSlicePNG(volume, ScalarVolume(), PointMatrix<3>(0, 3), options, path.string());
  h = halves(ReadPNG(path));
  EXPECT_GT(h[0], 200.0);
  EXPECT_LT(h[1], 50.0);
  // Bright at +z (superior): the top half in coronal and sagittal.
  Fill(volume, [](const Eigen::Vector3d & x) { return x[2] > 0.0 ? 1.0 : 0.0; });
  for (const auto orientation : { foldfree::SliceOrientation::Coronal, foldfree::SliceOrientation::Sagittal })
  {
    options.Orientation = orientation;
    foldfree::WriteSlicePNG(volume, ScalarVolume(), PointMatrix<3>(0, 3), options, path.string());
    h = halves(ReadPNG(path));
    EXPECT_GT(h[2], 200.0);
    EXPECT_LT(h[3], 50.0);
  }
}

TEST(WriteSlicePNG, OverlayHighlightWhereFolded)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SlicePNGOverlay");
  const ScalarVolume volume =
    ConstantVolume({ { 30, 30, 5 } }, Eigen::Vector3d(-14.5, -14.5, -2.0), Eigen::Vector3d::Ones(), 0.5f);
  ScalarVolume overlay = volume;
  // det J 1 everywhere but a folded block at x < -5, y > 5 (image left, bottom in axial).
  Fill(overlay, [](const Eigen::Vector3d & x) { return x[0] < -5.0 && x[1] > 5.0 ? -0.3 : 1.0; });
  foldfree::SliceImageOptions options;
  options.Zoom = 1.0;
  const auto path = folder / "overlay.png";
  foldfree::WriteSlicePNG(volume, overlay, PointMatrix<3>(0, 3), options, path.string());
  const Picture picture = ReadPNG(path);
  ASSERT_EQ(picture.Width, 30);
  int inside = 0;
  int elsewhere = 0;
  for (int row = 0; row < picture.Height; ++row)
  {
    for (int column = 0; column < picture.Width; ++column)
    {
      const bool folded = column + 0.5 - 15.0 < -5.5 && row + 0.5 - 15.0 > 5.5; // away from the blended border
      const bool unfolded = column + 0.5 - 15.0 > -4.5 || row + 0.5 - 15.0 < 4.5;
      const bool magenta = IsMagenta(picture.At(column, row));
      inside += folded && magenta;
      elsewhere += unfolded && magenta;
    }
  }
  EXPECT_EQ(inside, 9 * 9);
  EXPECT_EQ(elsewhere, 0);
}

TEST(WriteSlicePNG, BadInputThrowsNamingThePathAndLeavesNoFile)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SlicePNGBad");
  const ScalarVolume volume = ConstantVolume({ { 5, 5, 5 } }, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1);
  ScalarVolume otherGrid = volume;
  otherGrid.Origin[0] = 1.0;
  const std::string path = (folder / "bad.png").string();
  ExpectInputErrorNaming(path, [&] { foldfree::WriteSlicePNG(volume, otherGrid, PointMatrix<3>(0, 3), {}, path); });
  ExpectInputErrorNaming(
    path, [&] { foldfree::WriteSlicePNG(ScalarVolume(), ScalarVolume(), PointMatrix<3>(0, 3), {}, path); });
  const std::string missing = (folder / "no-such-folder" / "bad.png").string();
  ExpectInputErrorNaming(missing,
                         [&] { foldfree::WriteSlicePNG(volume, ScalarVolume(), PointMatrix<3>(0, 3), {}, missing); });
  EXPECT_EQ(FileCount(folder), 0u);
}

// ---------------------------------------------------------------------------------------------- Surfaces

/** A UV sphere (or ellipsoid with semi-axes `radii`) of rings x segments quads split into triangles. */
foldfree::TriangleSurface
Ellipsoid(const Eigen::Vector3d & radii, int rings, int segments)
{
  foldfree::TriangleSurface surface;
  surface.Vertices.resize(2 + (rings - 1) * segments, 3);
  surface.Vertices.row(0) << 0.0, 0.0, radii[2];
  for (int r = 1; r < rings; ++r)
  {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s)
    {
      const double phi = 2.0 * M_PI * s / segments;
      surface.Vertices.row(1 + (r - 1) * segments + s) << radii[0] * std::sin(theta) * std::cos(phi),
        radii[1] * std::sin(theta) * std::sin(phi), radii[2] * std::cos(theta);
    }
  }
  const int south = 1 + (rings - 1) * segments;
  surface.Vertices.row(south) << 0.0, 0.0, -radii[2];
  std::vector<std::array<int, 3>> triangles;
  const auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s)
  {
    triangles.push_back({ 0, ring(1, s), ring(1, s + 1) });
    triangles.push_back({ south, ring(rings - 1, s + 1), ring(rings - 1, s) });
    for (int r = 1; r < rings - 1; ++r)
    {
      triangles.push_back({ ring(r, s), ring(r + 1, s), ring(r + 1, s + 1) });
      triangles.push_back({ ring(r, s), ring(r + 1, s + 1), ring(r, s + 1) });
    }
  }
  surface.Triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    surface.Triangles.row(static_cast<Eigen::Index>(t)) << triangles[t][0], triangles[t][1], triangles[t][2];
  }
  return surface;
}

#define FF_SKIP_WITHOUT_DISPLAY()                                                                                      \
  do                                                                                                                   \
  {                                                                                                                    \
    std::string reason;                                                                                                \
    if (!foldfree::CanRenderOffscreen(reason))                                                                         \
    {                                                                                                                  \
      GTEST_SKIP() << reason;                                                                                          \
    }                                                                                                                  \
  } while (false)

/** Pixels that differ from the white background. */
int
NonBackground(const Picture & picture)
{
  int count = 0;
  for (int row = 0; row < picture.Height; ++row)
  {
    for (int column = 0; column < picture.Width; ++column)
    {
      const auto c = picture.At(column, row);
      count += c[0] < 250 || c[1] < 250 || c[2] < 250;
    }
  }
  return count;
}

TEST(ParseCameraPreset, NamesAndErrors)
{
  EXPECT_EQ(foldfree::ParseCameraPreset("left", "--camera"), foldfree::CameraPreset::Left);
  EXPECT_EQ(foldfree::ParseCameraPreset("Superior", "--camera"), foldfree::CameraPreset::Superior);
  EXPECT_EQ(foldfree::ParseCameraPreset("posterior", "--camera"), foldfree::CameraPreset::Posterior);
  try
  {
    foldfree::ParseCameraPreset("sideways", "--camera");
    ADD_FAILURE() << "no InputError";
  }
  catch (const InputError & error)
  {
    EXPECT_EQ(std::string(error.what()).rfind("--camera", 0), 0u) << error.what();
    EXPECT_NE(std::string(error.what()).find("sideways"), std::string::npos) << error.what();
  }
}

TEST(RenderSurfacesToPNG, SizeAndSomethingDrawn)
{
  FF_SKIP_WITHOUT_DISPLAY();
  const auto folder = foldfree::testing::TestOutputDirectory("RenderSize");
  foldfree::RenderedSurface rendered;
  rendered.Surface = Ellipsoid(Eigen::Vector3d(40.0, 40.0, 40.0), 30, 60);
  foldfree::SurfaceRenderingOptions options;
  options.Width = 320;
  options.Height = 240;
  const auto path = folder / "sphere.png";
  foldfree::RenderSurfacesToPNG({ rendered }, options, path.string());
  const Picture picture = ReadPNG(path);
  EXPECT_EQ(picture.Width, 320);
  EXPECT_EQ(picture.Height, 240);
  const int drawn = NonBackground(picture);
  // The sphere fills a good part of the picture but not all of it.
  EXPECT_GT(drawn, 320 * 240 / 10);
  EXPECT_LT(drawn, 320 * 240 * 9 / 10);
  // The fixed colour (0.85, 0.80, 0.72), shaded: red >= green >= blue at the centre.
  const auto centre = picture.At(160, 120);
  EXPECT_GT(centre[0], centre[2]) << centre[0] << " " << centre[1] << " " << centre[2];
  EXPECT_EQ(FileCount(folder), 1u);
}

/** Counts pixels of a kind in the top and bottom halves, left of the colour bar (the right eighth). */
template <typename TPredicate>
std::array<int, 2>
CountHalves(const Picture & picture, TPredicate && predicate)
{
  std::array<int, 2> counts{ 0, 0 };
  for (int row = 0; row < picture.Height; ++row)
  {
    for (int column = 0; column < picture.Width * 7 / 8; ++column)
    {
      counts[row < picture.Height / 2 ? 0 : 1] += predicate(picture.At(column, row));
    }
  }
  return counts;
}

TEST(RenderSurfacesToPNG, ScalarsColouredAndHighlighted)
{
  FF_SKIP_WITHOUT_DISPLAY();
  const auto folder = foldfree::testing::TestOutputDirectory("RenderScalars");
  foldfree::RenderedSurface rendered;
  rendered.Surface = Ellipsoid(Eigen::Vector3d(40.0, 40.0, 40.0), 40, 80);
  // det J-like scalars from 0.5 (bottom) to 1.5 (top); seen from the left, superior is up.
  rendered.Scalars = rendered.Surface.Vertices.col(2).array() / 40.0 * 0.5 + 1.0;
  foldfree::SurfaceRenderingOptions options;
  options.Width = 400;
  options.Height = 400;
  const auto isRed = [](const std::array<int, 3> & c) { return c[0] > c[1] + 60 && c[0] > c[2] + 60; };
  const auto isBlue = [](const std::array<int, 3> & c) { return c[2] > c[0] + 40 && c[2] > c[1] + 20; };

  const auto path = folder / "scalars.png";
  foldfree::RenderSurfacesToPNG({ rendered }, options, path.string());
  Picture picture = ReadPNG(path);
  const auto red = CountHalves(picture, isRed);
  const auto blue = CountHalves(picture, isBlue);
  EXPECT_GT(red[0], 1000);
  EXPECT_GT(red[0], 10 * red[1] + 10);
  EXPECT_GT(blue[1], 1000);
  EXPECT_GT(blue[1], 10 * blue[0] + 10);
  EXPECT_EQ(CountHalves(picture, IsMagenta)[0] + CountHalves(picture, IsMagenta)[1], 0);

  // Scalars from -0.5 to 1.5: the bottom quarter (z < -20, scalar <= 0) in the highlight colour, in the bottom half.
  rendered.Scalars = rendered.Surface.Vertices.col(2).array() / 40.0 + 0.5;
  foldfree::RenderSurfacesToPNG({ rendered }, options, path.string());
  picture = ReadPNG(path);
  const auto magenta = CountHalves(picture, IsMagenta);
  EXPECT_GT(magenta[1], 1000);
  EXPECT_EQ(magenta[0], 0);
  // Without highlighting, no magenta.
  options.Highlight = false;
  foldfree::RenderSurfacesToPNG({ rendered }, options, path.string());
  picture = ReadPNG(path);
  EXPECT_EQ(CountHalves(picture, IsMagenta)[1], 0);
}

TEST(RenderSurfacesToPNG, CameraPresetsGiveDifferentPictures)
{
  FF_SKIP_WITHOUT_DISPLAY();
  const auto folder = foldfree::testing::TestOutputDirectory("RenderCameras");
  foldfree::RenderedSurface rendered;
  rendered.Surface = Ellipsoid(Eigen::Vector3d(30.0, 45.0, 60.0), 30, 60);
  // Increasing towards left, posterior and superior: every side shows another part of the colour map.
  rendered.Scalars = rendered.Surface.Vertices.rowwise().sum() / 135.0;
  foldfree::SurfaceRenderingOptions options;
  options.Highlight = false;
  options.Width = 200;
  options.Height = 200;
  const foldfree::CameraPreset presets[] = { foldfree::CameraPreset::Anterior, foldfree::CameraPreset::Posterior,
                                             foldfree::CameraPreset::Left,     foldfree::CameraPreset::Right,
                                             foldfree::CameraPreset::Superior, foldfree::CameraPreset::Inferior };
  std::vector<Picture> pictures;
  for (const auto preset : presets)
  {
    options.Camera = preset;
    const auto path = folder / "camera.png";
    foldfree::RenderSurfacesToPNG({ rendered }, options, path.string());
    pictures.push_back(ReadPNG(path));
  }
  for (std::size_t a = 0; a < pictures.size(); ++a)
  {
    for (std::size_t b = a + 1; b < pictures.size(); ++b)
    {
      int different = 0;
      for (int row = 0; row < 200; ++row)
      {
        for (int column = 0; column < 175; ++column)
        {
          const auto pa = pictures[a].At(column, row);
          const auto pb = pictures[b].At(column, row);
          different += std::abs(pa[0] - pb[0]) + std::abs(pa[1] - pb[1]) + std::abs(pa[2] - pb[2]) > 30;
        }
      }
      EXPECT_GT(different, 200 * 200 / 20) << "presets " << a << " and " << b;
    }
  }
}

TEST(RenderSurfacesToPNG, BadInputThrowsNamingThePathAndLeavesNoFile)
{
  // Checked before any window is made: runs without a display too.
  const auto folder = foldfree::testing::TestOutputDirectory("RenderBad");
  foldfree::RenderedSurface rendered;
  rendered.Surface = Ellipsoid(Eigen::Vector3d(10.0, 10.0, 10.0), 6, 8);
  rendered.Scalars = Eigen::VectorXd::Ones(rendered.Surface.Vertices.rows() - 1);
  const std::string path = (folder / "bad.png").string();
  ExpectInputErrorNaming(path, [&] { foldfree::RenderSurfacesToPNG({ rendered }, {}, path); });
  ExpectInputErrorNaming(path, [&] { foldfree::RenderSurfacesToPNG({}, {}, path); });
  rendered.Scalars.resize(0);
  foldfree::SurfaceRenderingOptions tiny;
  tiny.Width = 0;
  ExpectInputErrorNaming(path, [&] { foldfree::RenderSurfacesToPNG({ rendered }, tiny, path); });
  const std::string missing = (folder / "no-such-folder" / "bad.png").string();
  ExpectInputErrorNaming(missing, [&] { foldfree::RenderSurfacesToPNG({ rendered }, {}, missing); });
  EXPECT_EQ(FileCount(folder), 0u);
}

TEST(RenderSurfacesToPNG, UnwritableFolderLeavesNoFile)
{
  FF_SKIP_WITHOUT_DISPLAY();
  // A folder without write permission; root may write anywhere, so then /proc (no new files, even for root).
  const auto folder =
    geteuid() == 0 ? std::filesystem::path("/proc") : foldfree::testing::TestOutputDirectory("RenderReadOnly");
  const std::size_t filesBefore = FileCount(folder);
  if (geteuid() != 0)
  {
    std::filesystem::permissions(folder, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  }
  foldfree::RenderedSurface rendered;
  rendered.Surface = Ellipsoid(Eigen::Vector3d(10.0, 10.0, 10.0), 6, 8);
  const std::string path = (folder / "foldfree-readonly.png").string();
  bool threw = false;
  try
  {
    foldfree::RenderSurfacesToPNG({ rendered }, {}, path);
  }
  catch (const InputError & error)
  {
    threw = true;
    EXPECT_EQ(std::string(error.what()).rfind(path, 0), 0u) << error.what();
  }
  if (geteuid() != 0)
  {
    std::filesystem::permissions(folder, std::filesystem::perms::owner_all);
  }
  EXPECT_TRUE(threw);
  EXPECT_FALSE(std::filesystem::exists(path));
  if (geteuid() != 0)
  {
    EXPECT_EQ(FileCount(folder), filesBefore);
  }
}

TEST(RenderSurfacesToPNG, Time100kTrianglesAt800x600)
{
  FF_SKIP_WITHOUT_DISPLAY();
  const auto folder = foldfree::testing::TestOutputDirectory("RenderTime");
  foldfree::RenderedSurface rendered;
  rendered.Surface = Ellipsoid(Eigen::Vector3d(60.0, 70.0, 50.0), 160, 320);
  ASSERT_GE(rendered.Surface.Triangles.rows(), 100000);
  rendered.Scalars = rendered.Surface.Vertices.col(2).array() / 50.0 + 0.5;
  const auto path = folder / "large.png";
  const auto start = std::chrono::steady_clock::now();
  foldfree::RenderSurfacesToPNG({ rendered }, {}, path.string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "rendered " << rendered.Surface.Triangles.rows() << " triangles at 800 x 600 in " << seconds << " s"
            << std::endl;
  RecordProperty("RenderSeconds", std::to_string(seconds));
  const Picture picture = ReadPNG(path);
  EXPECT_EQ(picture.Width, 800);
  EXPECT_EQ(picture.Height, 600);
  EXPECT_LT(seconds, 30.0);
}

} // namespace
