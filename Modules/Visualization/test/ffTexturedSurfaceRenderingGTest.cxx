#include "ffTexturedSurfaceRendering.h"

#include "ffInputErrorMessage.h"
#include "ffSurfaceRendering.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <vtkBMPWriter.h>
#include <vtkImageData.h>
#include <vtkImageWriter.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace
{

using foldfree::InputError;
using foldfree::PointMatrix;
using foldfree::TextureImage;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;
using RGB = std::array<int, 3>;

/** Pixel (column, row from the top) of a texture (or of a picture read back with ReadTextureImage). */
RGB
PixelOf(const TextureImage & texture, int column, int row)
{
  const std::size_t offset = (static_cast<std::size_t>(row) * texture.Width + column) * 3;
  return { texture.RGB[offset], texture.RGB[offset + 1], texture.RGB[offset + 2] };
}

bool
StartsWith(const std::string & text, const std::string & prefix)
{
  return text.compare(0, prefix.size(), prefix) == 0;
}

std::ptrdiff_t
FilesIn(const std::filesystem::path & folder)
{
  return std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator());
}

/** VTK image data of `width` x `height` pixels of `components` values of `type`, `values` from the bottom row up
 * (VTK's order). */
vtkSmartPointer<vtkImageData>
MakeImage(int width, int height, int components, int type, const std::vector<int> & values)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(type, components);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      for (int c = 0; c < components; ++c)
      {
        image->SetScalarComponentFromDouble(
          x, y, 0, c, values[(static_cast<std::size_t>(y) * width + x) * components + c]);
      }
    }
  }
  return image;
}

void
Write(vtkImageWriter * writer, vtkImageData * image, const std::filesystem::path & path)
{
  writer->SetInputData(image);
  writer->SetFileName(path.string().c_str());
  writer->Write();
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path;
}

// ---------------------------------------------------------------------------------------------- CheckerboardTexture

const RGB Dark{ 40, 40, 40 };
const RGB Light{ 230, 230, 230 };

TEST(TexturedCheckerboard, BottomLeftSquareDarkAndItsNeighboursLight)
{
  // 8 pixels, 4 squares: 2 x 2 pixels a square. Row 7 is the bottom row (texture coordinate v = 0).
  const TextureImage texture = foldfree::CheckerboardTexture(8, 4);
  ASSERT_EQ(texture.Width, 8);
  ASSERT_EQ(texture.Height, 8);
  ASSERT_EQ(texture.RGB.size(), 8u * 8u * 3u);
  EXPECT_EQ(PixelOf(texture, 0, 7), Dark);
  EXPECT_EQ(PixelOf(texture, 1, 6), Dark);  // the same square
  EXPECT_EQ(PixelOf(texture, 2, 7), Light); // its right neighbour
  EXPECT_EQ(PixelOf(texture, 0, 5), Light); // the one above it
  EXPECT_EQ(PixelOf(texture, 2, 5), Dark);  // diagonal
  EXPECT_EQ(PixelOf(texture, 3, 4), Dark);
}

TEST(TexturedCheckerboard, TopCornersFollowTheNumberOfSquares)
{
  // An even number of squares: the top-left square (u 0, v squares - 1) is light, the top-right one dark.
  const TextureImage even = foldfree::CheckerboardTexture(8, 4);
  EXPECT_EQ(PixelOf(even, 0, 0), Light);
  EXPECT_EQ(PixelOf(even, 7, 0), Dark);
  EXPECT_EQ(PixelOf(even, 7, 7), Light);
  // An odd number: all four corners dark.
  const TextureImage odd = foldfree::CheckerboardTexture(9, 3);
  EXPECT_EQ(PixelOf(odd, 0, 0), Dark);
  EXPECT_EQ(PixelOf(odd, 8, 0), Dark);
  EXPECT_EQ(PixelOf(odd, 0, 8), Dark);
  EXPECT_EQ(PixelOf(odd, 8, 8), Dark);
  EXPECT_EQ(PixelOf(odd, 4, 4), Dark); // the middle square (1, 1)
  EXPECT_EQ(PixelOf(odd, 4, 8), Light);
}

TEST(TexturedCheckerboard, UnevenSplitIsSymmetric)
{
  // 10 pixels in 3 squares, by pixel centres: 3, 4 and 3 pixels.
  const TextureImage texture = foldfree::CheckerboardTexture(10, 3);
  const std::vector<RGB> expected{ Dark, Dark, Dark, Light, Light, Light, Light, Dark, Dark, Dark };
  for (int column = 0; column < 10; ++column)
  {
    EXPECT_EQ(PixelOf(texture, column, 9), expected[column]) << "column " << column;
    // Rows from the bottom split the same way.
    EXPECT_EQ(PixelOf(texture, 0, 9 - column), expected[column]) << "row " << 9 - column;
  }
}

TEST(TexturedCheckerboard, DefaultIs512PixelsOf16Squares)
{
  const TextureImage texture = foldfree::CheckerboardTexture();
  ASSERT_EQ(texture.Width, 512);
  ASSERT_EQ(texture.Height, 512);
  // 32 pixels a square.
  EXPECT_EQ(PixelOf(texture, 31, 511), Dark);
  EXPECT_EQ(PixelOf(texture, 32, 511), Light);
  EXPECT_EQ(PixelOf(texture, 31, 480), Dark);
  EXPECT_EQ(PixelOf(texture, 31, 479), Light);
}

TEST(TexturedCheckerboard, RefusesBadSizes)
{
  EXPECT_THROW(foldfree::CheckerboardTexture(1, 1), InputError);
  EXPECT_THROW(foldfree::CheckerboardTexture(0, 1), InputError);
  EXPECT_THROW(foldfree::CheckerboardTexture(8, 0), InputError);
  EXPECT_THROW(foldfree::CheckerboardTexture(8, 9), InputError);
  EXPECT_NO_THROW(foldfree::CheckerboardTexture(2, 1));
}

// ---------------------------------------------------------------------------------------------- ReadTextureImage

/** 3 x 2 RGB pixels, bottom row first (VTK's order): every byte differs. */
const std::vector<int> BottomFirstRGB{
  10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160, 170, 180
};
/** The same, top row first (TextureImage's order). */
const std::vector<unsigned char> TopFirstRGB{ 100, 110, 120, 130, 140, 150, 160, 170, 180,
                                              10,  20,  30,  40,  50,  60,  70,  80,  90 };

TEST(TexturedReadImage, RGBRoundTripTopRowFirstFromPNGAndBMP)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedReadRGB");
  vtkNew<vtkPNGWriter> png;
  vtkNew<vtkBMPWriter> bmp;
  const std::pair<vtkImageWriter *, std::string> formats[] = { { png, "rgb.png" }, { bmp, "rgb.bmp" } };
  for (const auto & [writer, name] : formats)
  {
    const auto path = folder / name;
    Write(writer, MakeImage(3, 2, 3, VTK_UNSIGNED_CHAR, BottomFirstRGB), path);
    const TextureImage texture = foldfree::ReadTextureImage(path.string());
    EXPECT_EQ(texture.Width, 3) << name;
    EXPECT_EQ(texture.Height, 2) << name;
    EXPECT_EQ(texture.RGB, TopFirstRGB) << name;
  }
}

TEST(TexturedReadImage, GreyAndAlphaSpreadToRGB)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedReadGrey");
  vtkNew<vtkPNGWriter> writer;
  // Grey, 2 x 2, bottom row first: 10 20 / 30 40; read top first: 30 40 / 10 20.
  Write(writer, MakeImage(2, 2, 1, VTK_UNSIGNED_CHAR, { 10, 20, 30, 40 }), folder / "grey.png");
  TextureImage texture = foldfree::ReadTextureImage((folder / "grey.png").string());
  EXPECT_EQ(texture.RGB, (std::vector<unsigned char>{ 30, 30, 30, 40, 40, 40, 10, 10, 10, 20, 20, 20 }));
  // Grey and alpha: the alpha is dropped.
  Write(writer, MakeImage(2, 1, 2, VTK_UNSIGNED_CHAR, { 50, 255, 60, 0 }), folder / "grey-alpha.png");
  texture = foldfree::ReadTextureImage((folder / "grey-alpha.png").string());
  EXPECT_EQ(texture.RGB, (std::vector<unsigned char>{ 50, 50, 50, 60, 60, 60 }));
  // RGBA: likewise.
  Write(writer, MakeImage(2, 1, 4, VTK_UNSIGNED_CHAR, { 1, 2, 3, 255, 4, 5, 6, 0 }), folder / "rgba.png");
  texture = foldfree::ReadTextureImage((folder / "rgba.png").string());
  EXPECT_EQ(texture.Width, 2);
  EXPECT_EQ(texture.Height, 1);
  EXPECT_EQ(texture.RGB, (std::vector<unsigned char>{ 1, 2, 3, 4, 5, 6 }));
}

TEST(TexturedReadImage, RefusesSixteenBitNamingThePath)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRead16");
  const auto path = folder / "deep.png";
  vtkNew<vtkPNGWriter> writer;
  Write(writer, MakeImage(2, 2, 1, VTK_UNSIGNED_SHORT, { 1000, 2000, 3000, 60000 }), path);
  const std::string message = InputErrorMessage([&] { foldfree::ReadTextureImage(path.string()); });
  EXPECT_TRUE(StartsWith(message, path.string())) << message;
  EXPECT_TRUE(Contains(message, "8-bit")) << message;
}

TEST(TexturedReadImage, MissingOrNonImageFileNamesThePath)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedReadBad");
  const std::string missing = (folder / "missing.png").string();
  std::string message = InputErrorMessage([&] { foldfree::ReadTextureImage(missing); });
  EXPECT_TRUE(StartsWith(message, missing)) << message;
  EXPECT_TRUE(Contains(message, "no such file")) << message;
  // Text, named as text and named as a PNG.
  for (const std::string name : { "notes.txt", "fake.png" })
  {
    const std::string path = (folder / name).string();
    std::ofstream(path) << "not a picture\n";
    message = InputErrorMessage([&] { foldfree::ReadTextureImage(path); });
    EXPECT_TRUE(StartsWith(message, path)) << message;
    EXPECT_TRUE(Contains(message, "not a picture")) << message;
  }
  // A folder is not a file.
  message = InputErrorMessage([&] { foldfree::ReadTextureImage(folder.string()); });
  EXPECT_TRUE(StartsWith(message, folder.string())) << message;
  EXPECT_TRUE(Contains(message, "not a file")) << message;
}

// ---------------------------------------------------------------------------------------------- Rendering

/** The unit square in the plane z = 0 as two triangles, counter-clockwise seen from +z (normal +z). */
foldfree::TriangleSurface
UnitSquare()
{
  foldfree::TriangleSurface square;
  square.Vertices.resize(4, 3);
  square.Vertices << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0;
  square.Triangles.resize(2, 3);
  square.Triangles << 0, 1, 2, 0, 2, 3;
  return square;
}

/** Texture coordinates u = x (or 1 - x), v = y. */
PointMatrix<2>
PlanarUV(const foldfree::TriangleSurface & surface, bool swapU)
{
  PointMatrix<2> uv(surface.Vertices.rows(), 2);
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    uv(v, 0) = swapU ? 1.0 - surface.Vertices(v, 0) : surface.Vertices(v, 0);
    uv(v, 1) = surface.Vertices(v, 1);
  }
  return uv;
}

/** 8 x 8 pixels in quadrants: bottom-left red, bottom-right blue, top-left green, top-right yellow. */
TextureImage
QuadrantTexture()
{
  const RGB red{ 220, 0, 0 };
  const RGB blue{ 0, 0, 220 };
  const RGB green{ 0, 200, 0 };
  const RGB yellow{ 220, 220, 0 };
  TextureImage texture;
  texture.Width = 8;
  texture.Height = 8;
  for (int row = 0; row < 8; ++row) // from the top
  {
    for (int column = 0; column < 8; ++column)
    {
      const RGB & colour = row < 4 ? (column < 4 ? green : yellow) : (column < 4 ? red : blue);
      texture.RGB.insert(texture.RGB.end(), colour.begin(), colour.end());
    }
  }
  return texture;
}

bool
IsRed(const RGB & c)
{
  return c[0] > c[1] + 50 && c[0] > c[2] + 50;
}

bool
IsBlue(const RGB & c)
{
  return c[2] > c[0] + 50 && c[2] > c[1] + 50;
}

bool
IsGreen(const RGB & c)
{
  return c[1] > c[0] + 50 && c[1] > c[2] + 50;
}

bool
IsYellow(const RGB & c)
{
  return c[0] > c[2] + 50 && c[1] > c[2] + 50 && std::abs(c[0] - c[1]) < 60;
}

/** Renders and reads the picture back (top row first). */
TextureImage
RenderAndRead(const foldfree::TriangleSurface & surface,
              const PointMatrix<2> & uv,
              const foldfree::TexturedRenderingOptions & options,
              const std::filesystem::path & path)
{
  foldfree::RenderTexturedSurfaceToPNG(surface, uv, QuadrantTexture(), options, path.string());
  return foldfree::ReadTextureImage(path.string());
}

std::string
Describe(const RGB & c)
{
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}

/** Checks the quadrant colours at (60, 60), (140, 60), (60, 140) and (140, 140) of a 200 x 200 picture of the unit
 * square textured with QuadrantTexture: the square fills about the middle 68% (ResetCamera fits the bounding sphere,
 * radius 0.71, in a 30 degree view), so these pixels see (u, v) about 0.2 or 0.8, the middle of a quadrant of the
 * texture. `mirrored`: red and blue, green and yellow change sides (top and bottom stay). */
void
ExpectQuadrants(const TextureImage & picture, bool mirrored)
{
  ASSERT_EQ(picture.Width, 200);
  ASSERT_EQ(picture.Height, 200);
  const struct
  {
    int Column;
    int Row;
    bool (*Expected)(const RGB &);
    const char * Name;
  } samples[] = { { 60, 140, mirrored ? IsBlue : IsRed, mirrored ? "blue" : "red" },
                  { 140, 140, mirrored ? IsRed : IsBlue, mirrored ? "red" : "blue" },
                  { 60, 60, mirrored ? IsYellow : IsGreen, mirrored ? "yellow" : "green" },
                  { 140, 60, mirrored ? IsGreen : IsYellow, mirrored ? "green" : "yellow" } };
  for (const auto & sample : samples)
  {
    const RGB colour = PixelOf(picture, sample.Column, sample.Row);
    EXPECT_TRUE(sample.Expected(colour)) << "pixel (" << sample.Column << ", " << sample.Row << ") is "
                                         << Describe(colour) << ", expected " << sample.Name;
  }
}

/** Skips each test when no offscreen window can be made here (the reason says why). */
class TexturedRender : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    std::string reason;
    if (!foldfree::CanRenderOffscreen(reason))
    {
      GTEST_SKIP() << reason;
    }
  }

  static foldfree::TexturedRenderingOptions
  Options(const Eigen::Vector3d & viewDirection)
  {
    foldfree::TexturedRenderingOptions options;
    options.Width = 200;
    options.Height = 200;
    options.ViewDirection = viewDirection;
    options.Background = Eigen::Vector3d(0.2, 0.4, 0.6);
    return options;
  }
};

TEST_F(TexturedRender, QuadrantsFollowTheTextureCoordinates)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRenderQuadrants");
  const foldfree::TriangleSurface square = UnitSquare();
  // Seen from +z with +y up, +x is to the right: u = x runs left to right, v = y bottom to top.
  const TextureImage picture =
    RenderAndRead(square, PlanarUV(square, false), Options(Eigen::Vector3d::UnitZ()), folder / "square.png");
  ExpectQuadrants(picture, false);
  // Facing the headlight, the white material shows the texture's own colour (220, 0, 0): ambient 0.3 + diffuse 0.7.
  EXPECT_GT(PixelOf(picture, 60, 140)[0], 180) << Describe(PixelOf(picture, 60, 140));
  // The corners are background (0.2, 0.4, 0.6): 51, 102, 153.
  for (const RGB & corner :
       { PixelOf(picture, 0, 0), PixelOf(picture, 199, 0), PixelOf(picture, 0, 199), PixelOf(picture, 199, 199) })
  {
    EXPECT_NEAR(corner[0], 51, 2) << Describe(corner);
    EXPECT_NEAR(corner[1], 102, 2) << Describe(corner);
    EXPECT_NEAR(corner[2], 153, 2) << Describe(corner);
  }
  EXPECT_EQ(FilesIn(folder), 1) << "no staged file is left behind";
}

TEST_F(TexturedRender, SwappedUSwapsLeftAndRight)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRenderSwapped");
  const foldfree::TriangleSurface square = UnitSquare();
  // The same geometry and camera; only the texture coordinates differ (u = 1 - x).
  ExpectQuadrants(
    RenderAndRead(square, PlanarUV(square, true), Options(Eigen::Vector3d::UnitZ()), folder / "swapped.png"), true);
}

TEST_F(TexturedRender, DefaultViewFacesTheMeanNormal)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRenderDefaultView");
  foldfree::TriangleSurface square = UnitSquare();
  const PointMatrix<2> uv = PlanarUV(square, false);
  // Normal +z: the default view is the one from +z.
  ExpectQuadrants(RenderAndRead(square, uv, Options(Eigen::Vector3d::Zero()), folder / "up.png"), false);
  // Triangles turned over (normal -z): seen from -z with +y up, +x is on the left, so red and blue change sides,
  // green and yellow too; top and bottom stay.
  square.Triangles << 0, 2, 1, 0, 3, 2;
  ExpectQuadrants(RenderAndRead(square, uv, Options(Eigen::Vector3d::Zero()), folder / "down.png"), true);
}

TEST_F(TexturedRender, ExplicitViewFromBelowMirrors)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRenderBelow");
  const foldfree::TriangleSurface square = UnitSquare();
  // The back of the +z-facing square (two-sided lighting keeps it lit), direction not normalized.
  ExpectQuadrants(
    RenderAndRead(square, PlanarUV(square, false), Options(Eigen::Vector3d(0.0, 0.0, -3.0)), folder / "below.png"),
    true);
}

TEST_F(TexturedRender, PictureSizeFollowsTheOptions)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRenderSize");
  const foldfree::TriangleSurface square = UnitSquare();
  foldfree::TexturedRenderingOptions options = Options(Eigen::Vector3d::UnitZ());
  options.Width = 240;
  options.Height = 160;
  const TextureImage picture = RenderAndRead(square, PlanarUV(square, false), options, folder / "wide.png");
  EXPECT_EQ(picture.Width, 240);
  EXPECT_EQ(picture.Height, 160);
  // The centre sees (u, v) = (0.5, 0.5), where the quadrants blend; a little left and below it, red.
  EXPECT_TRUE(IsRed(PixelOf(picture, 100, 100))) << Describe(PixelOf(picture, 100, 100));
}

TEST(TexturedRenderInput, BadInputNamesThePathAndLeavesNoFile)
{
  // Checked before any window is made: runs without a display too.
  const auto folder = foldfree::testing::TestOutputDirectory("TexturedRenderBad");
  const std::string path = (folder / "bad.png").string();
  const foldfree::TriangleSurface square = UnitSquare();
  const PointMatrix<2> uv = PlanarUV(square, false);
  const TextureImage texture = QuadrantTexture();
  const foldfree::TexturedRenderingOptions options;
  const auto render = [&](const foldfree::TriangleSurface & s,
                          const PointMatrix<2> & u,
                          const TextureImage & t,
                          const foldfree::TexturedRenderingOptions & o,
                          const std::string & p)
  { return InputErrorMessage([&] { foldfree::RenderTexturedSurfaceToPNG(s, u, t, o, p); }); };

  std::string message = render(square, uv.topRows(3), texture, options, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;
  EXPECT_TRUE(Contains(message, "3 texture coordinates for 4 vertices")) << message;

  PointMatrix<2> notFinite = uv;
  notFinite(2, 1) = std::numeric_limits<double>::quiet_NaN();
  message = render(square, notFinite, texture, options, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;
  EXPECT_TRUE(Contains(message, "not finite")) << message;

  message = render(square, uv, TextureImage(), options, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;
  EXPECT_TRUE(Contains(message, "texture is empty")) << message;

  TextureImage truncated = texture;
  truncated.RGB.pop_back();
  message = render(square, uv, truncated, options, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;
  EXPECT_TRUE(Contains(message, "bytes")) << message;

  message = render(foldfree::TriangleSurface(), PointMatrix<2>(0, 2), texture, options, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;
  EXPECT_TRUE(Contains(message, "no triangles")) << message;

  foldfree::TriangleSurface badIndex = square;
  badIndex.Triangles(1, 2) = 4;
  message = render(badIndex, uv, texture, options, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;

  foldfree::TexturedRenderingOptions empty;
  empty.Width = 0;
  message = render(square, uv, texture, empty, path);
  EXPECT_TRUE(StartsWith(message, path)) << message;

  const std::string missing = (folder / "no-such-folder" / "bad.png").string();
  message = render(square, uv, texture, options, missing);
  EXPECT_TRUE(StartsWith(message, missing)) << message;
  EXPECT_TRUE(Contains(message, "does not exist")) << message;

  EXPECT_EQ(FilesIn(folder), 0);
}

} // namespace
