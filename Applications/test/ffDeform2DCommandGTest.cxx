// `foldfree deform2d` in-process: ITK's BrainProtonDensitySlice.png, a planar grid mesh (both orientations) and a
// binary arch shape end to end, every output read back and checked independently of the report (the PNG's type and
// size, pixels near a held corner, the value carried to each target, the identity, signed areas, binary values), and
// the bad-input cases exiting non-zero with a message and no output file at all.
#include "ffCommand.h"
#include "ffDeform2DCommand.h"

#include "ffCommandRun.h"
#include "ffPictureTesting.h"
#include "ffReportSchemaTesting.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkRGBPixel.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::CommandRun;
using GreyImage = itk::Image<unsigned char, 2>;
using RGBImage = foldfree::testing::RGBPicture;
using foldfree::testing::DistinctColours;
using foldfree::testing::ReadPicture;
using Constraint = std::array<double, 4>; // x, y, target_x, target_y

CommandRun
RunDeform2D(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunDeform2DCommand, args);
}

// What the file itself holds (not what a reader converts it to): dimension, size, component type and count.
struct FileHeader
{
  unsigned int Dimension{ 0 };
  std::vector<std::size_t> Size;
  itk::IOComponentEnum Component{ itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE };
  unsigned int Components{ 0 };
};

FileHeader
ReadHeader(const fs::path & path)
{
  FileHeader header;
  const itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    ADD_FAILURE() << "no ITK image IO reads " << path;
    return header;
  }
  io->SetFileName(path.string());
  io->ReadImageInformation();
  header.Dimension = io->GetNumberOfDimensions();
  for (unsigned int d = 0; d < header.Dimension; ++d)
  {
    header.Size.push_back(io->GetDimensions(d));
  }
  header.Component = io->GetComponentType();
  header.Components = io->GetNumberOfComponents();
  return header;
}

unsigned char
Pixel(const GreyImage * image, int x, int y)
{
  GreyImage::IndexType index;
  index[0] = x;
  index[1] = y;
  return image->GetPixel(index);
}

std::string
WriteConstraints(const fs::path & path, const std::vector<Constraint> & constraints)
{
  std::ofstream file(path);
  file << "x,y,target_x,target_y\n" << std::setprecision(17);
  for (const Constraint & c : constraints)
  {
    file << c[0] << "," << c[1] << "," << c[2] << "," << c[3] << "\n";
  }
  return path.string();
}

std::string
WriteText(const fs::path & path, const std::string & text)
{
  std::ofstream(path) << text;
  return path.string();
}

nlohmann::json
ReadReport(const fs::path & path)
{
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

// A binary 8-bit PNG: 255 where `inside(x, y)`, 0 elsewhere.
std::string
WriteBinaryPNG(const fs::path & path, int width, int height, const std::function<bool(int, int)> & inside)
{
  auto image = GreyImage::New();
  GreyImage::SizeType size;
  size[0] = itk::SizeValueType(width);
  size[1] = itk::SizeValueType(height);
  image->SetRegions(size);
  image->Allocate();
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      GreyImage::IndexType index;
      index[0] = x;
      index[1] = y;
      image->SetPixel(index, inside(x, y) ? 255 : 0);
    }
  }
  auto writer = itk::ImageFileWriter<GreyImage>::New();
  writer->SetFileName(path.string());
  writer->SetInput(image);
  writer->Update();
  return path.string();
}

// The k x k grid [0, k-1]^2 with unit spacing at z = 0 (vertex j * k + i at (i, j)), each cell split along the same
// diagonal, counter-clockwise or clockwise; and its triangles (0-based) for the test.
std::vector<std::array<int, 3>>
WriteGridOBJ(const fs::path & path, int k, bool clockwise, double z = 0.0)
{
  std::vector<std::array<int, 3>> triangles;
  std::ofstream file(path);
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      file << "v " << i << " " << j << " " << ((i == k / 2 && j == k / 2) ? z : 0.0) << "\n";
    }
  }
  for (int j = 0; j + 1 < k; ++j)
  {
    for (int i = 0; i + 1 < k; ++i)
    {
      const int a = j * k + i;
      std::array<int, 3> lower{ a, a + 1, a + k + 1 };
      std::array<int, 3> upper{ a, a + k + 1, a + k };
      if (clockwise)
      {
        std::swap(lower[1], lower[2]);
        std::swap(upper[1], upper[2]);
      }
      for (const auto & t : { lower, upper })
      {
        file << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
        triangles.push_back(t);
      }
    }
  }
  return triangles;
}

double
DoubleSignedArea(const foldfree::TriangleSurface & surface, Eigen::Index t)
{
  const Eigen::RowVector3d a = surface.Vertices.row(surface.Triangles(t, 0));
  const Eigen::RowVector3d b = surface.Vertices.row(surface.Triangles(t, 1));
  const Eigen::RowVector3d c = surface.Vertices.row(surface.Triangles(t, 2));
  return (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
}

void
ExpectNoStagedLeftovers(const fs::path & folder)
{
  for (const auto & entry : fs::directory_iterator(folder))
  {
    EXPECT_EQ(entry.path().filename().string().find("foldfree-partial"), std::string::npos) << entry.path();
  }
}

class Deform2DCommand : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Folder = foldfree::testing::TestOutputDirectory(std::string("Deform2DCommand.") +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    m_Brain = foldfree::testing::PackageFile("insighttoolkit5-examples", "BrainProtonDensitySlice.png");
  }

  void
  RequireBrain()
  {
    if (m_Brain.empty())
    {
      GTEST_SKIP() << "Debian package insighttoolkit5-examples is not installed";
    }
  }

  // The four corners of the 181 x 217 slice held in place.
  static std::vector<Constraint>
  HeldCorners()
  {
    return { { 0, 0, 0, 0 }, { 180, 0, 180, 0 }, { 0, 216, 0, 216 }, { 180, 216, 180, 216 } };
  }

  fs::path m_Folder;
  std::string m_Brain;
};

TEST_F(Deform2DCommand, BrainSliceEndToEnd)
{
  RequireBrain();
  if (IsSkipped())
  {
    return;
  }
  std::vector<Constraint> constraints = HeldCorners();
  constraints.push_back({ 90, 108, 140, 60 });
  constraints.push_back({ 60, 160, 100, 200 });
  const double tolerance = 0.01;
  const CommandRun run = RunDeform2D({ "--image",
                                       m_Brain,
                                       "--constraints",
                                       WriteConstraints(m_Folder / "c.csv", constraints),
                                       "--output",
                                       (m_Folder / "out.png").string(),
                                       "--png",
                                       (m_Folder / "overlay.png").string(),
                                       "--report",
                                       (m_Folder / "report.json").string(),
                                       "--tolerance",
                                       std::to_string(tolerance),
                                       "--background",
                                       "255",
                                       "--compare-baselines",
                                       "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  EXPECT_NE(run.Out.find("baselines: ARAP flips"), std::string::npos) << run.Out;
  EXPECT_NE(run.Out.find("converged after"), std::string::npos) << run.Out;
  EXPECT_TRUE(run.Err.empty()) << "--quiet: " << run.Err;

  const nlohmann::json report = ReadReport(m_Folder / "report.json");
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "report.json").string());
  for (const char * key : { "solve", "constraints", "quality", "distortion", "baselines", "seconds" })
  {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  EXPECT_EQ(report["solve"]["unit"], "pixel");
  EXPECT_EQ(report["quality"]["element"], "triangle");
  EXPECT_GT(report["quality"]["min_det_j"].get<double>(), 0.0);
  EXPECT_EQ(report["constraints"]["count"], constraints.size());
  EXPECT_EQ(report["solve"]["iteration_count"].get<unsigned>(),
            report["local_global_iterations"].get<unsigned>() + report["finishing_iterations"].get<unsigned>());
  EXPECT_EQ(report["inputs"]["image"], m_Brain);
  EXPECT_EQ(report["command"], "deform2d");
  EXPECT_EQ(report["constraint_count"], constraints.size());
  EXPECT_EQ(report["quality"]["folded"], 0);
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  EXPECT_NEAR(report["solve"]["tolerance"].get<double>(), tolerance, 1e-12);
  EXPECT_LT(report["constraints"]["max_residual"].get<double>(), tolerance);
  EXPECT_GT(report["baselines"]["arap"]["flipped_triangles"].get<int>(), 0) << "the ARAP baseline folds";
  EXPECT_EQ(report["distortion"]["flipped_triangles"], 0);
  std::cout << "brain slice: " << report["vertices"] << " vertices, " << report["triangles"]
            << " triangles; flips: ours " << report["quality"]["folded"] << ", ARAP "
            << report["baselines"]["arap"]["flipped_triangles"] << ", eigenvalue clamping "
            << report["baselines"]["eigenvalue_clamping"]["flipped_triangles"] << "; residual "
            << report["constraints"]["max_residual"] << " after " << report["local_global_iterations"]
            << " local/global + " << report["finishing_iterations"]
            << " RBF iterations (stop: " << report["solve"]["stop_reason"] << "); mean condition number "
            << report["distortion"]["mean_condition_number"] << "; seconds " << report["seconds"].dump() << "\n";

  // The output, read back: the input's size and 8-bit grey type.
  const FileHeader header = ReadHeader(m_Folder / "out.png");
  EXPECT_EQ(header.Dimension, 2u);
  EXPECT_EQ(header.Size, (std::vector<std::size_t>{ 181, 217 }));
  EXPECT_EQ(header.Component, itk::IOComponentEnum::UCHAR);
  EXPECT_EQ(header.Components, 1u);
  const GreyImage::Pointer input = ReadPicture<GreyImage>(m_Brain);
  const GreyImage::Pointer output = ReadPicture<GreyImage>(m_Folder / "out.png");
  ASSERT_EQ(input->GetLargestPossibleRegion().GetSize(), output->GetLargestPossibleRegion().GetSize());

  // Near each held corner, far from the moving points, the output still shows the corner's background noise: 2 pixels
  // in along the diagonal it is covered by the mesh (not the --background 255) and has a value within the range of the
  // input's 7 x 7 neighbourhood there. (Only the corner points are held: the finishing stage moves their
  // surroundings by a few pixels, so the noise itself is not kept pixel for pixel.)
  for (const auto & [cx, cy] : { std::pair{ 0, 0 }, { 180, 0 }, { 0, 216 }, { 180, 216 } })
  {
    const int x = cx == 0 ? 2 : cx - 2, y = cy == 0 ? 2 : cy - 2;
    int low = 255, high = 0;
    for (int dy = -3; dy <= 3; ++dy)
    {
      for (int dx = -3; dx <= 3; ++dx)
      {
        const unsigned char value = Pixel(input, std::clamp(x + dx, 0, 180), std::clamp(y + dy, 0, 216));
        low = std::min(low, int(value));
        high = std::max(high, int(value));
      }
    }
    ASSERT_LT(high, 64) << "the corners of the slice are dark";
    const int value = Pixel(output, x, y);
    EXPECT_GE(value, low) << "near corner (" << cx << ", " << cy << ")";
    EXPECT_LE(value, high) << "near corner (" << cx << ", " << cy << ")";
  }
  int uncovered = 0;
  for (int y = 0; y < 217; ++y)
  {
    for (int x = 0; x < 181; ++x)
    {
      uncovered += Pixel(output, x, y) == 255;
    }
  }
  std::cout << "pixels the deformed mesh does not cover (--background 255): " << uncovered << "\n";

  // Backward mapping: the output at each target shows what the input had at its source (within its 3 x 3
  // neighbourhood's range, the constraint being reached within the tolerance).
  for (std::size_t m = 4; m < constraints.size(); ++m)
  {
    const Constraint & c = constraints[m];
    int low = 255, high = 0;
    for (int dy = -1; dy <= 1; ++dy)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        const int x = std::clamp(int(c[0]) + dx, 0, 180), y = std::clamp(int(c[1]) + dy, 0, 216);
        low = std::min(low, int(Pixel(input, x, y)));
        high = std::max(high, int(Pixel(input, x, y)));
      }
    }
    const int value = Pixel(output, int(c[2]), int(c[3]));
    EXPECT_GE(value, low - 1) << "target (" << c[2] << ", " << c[3] << ")";
    EXPECT_LE(value, high + 1) << "target (" << c[2] << ", " << c[3] << ")";
  }
  // ...and the image really changed there (the moving points carry different grey values to the targets).
  EXPECT_NE(Pixel(output, 140, 60), Pixel(input, 140, 60));

  // The overlay: the image's size, the grey picture with the mesh and the constraints drawn over it.
  const FileHeader overlayHeader = ReadHeader(m_Folder / "overlay.png");
  EXPECT_EQ(overlayHeader.Size, (std::vector<std::size_t>{ 181, 217 }));
  const RGBImage::Pointer overlay = ReadPicture<RGBImage>(m_Folder / "overlay.png");
  const std::size_t colours = DistinctColours(overlay);
  std::cout << "overlay: " << colours << " colours\n";
  EXPECT_GT(colours, 10u);
  ExpectNoStagedLeftovers(m_Folder);
}

// Every target on its source: the map is the identity and a B-spline sampled at the pixel centres gives the image
// back (within one grey level: float interpolation rounded to 8 bits) everywhere, the borders included.
TEST_F(Deform2DCommand, IdentityConstraintsReproduceTheImage)
{
  RequireBrain();
  if (IsSkipped())
  {
    return;
  }
  const std::vector<Constraint> constraints{ { 30, 40, 30, 40 }, { 150, 50, 150, 50 }, { 90, 190, 90, 190 } };
  const CommandRun run = RunDeform2D({ "--image",
                                       m_Brain,
                                       "--constraints",
                                       WriteConstraints(m_Folder / "c.csv", constraints),
                                       "--output",
                                       (m_Folder / "out.png").string(),
                                       "--report",
                                       (m_Folder / "report.json").string(),
                                       "--background",
                                       "255",
                                       "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const nlohmann::json report = ReadReport(m_Folder / "report.json");
  EXPECT_EQ(report["quality"]["folded"], 0);
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "report.json").string());
  EXPECT_FALSE(report.contains("baselines")) << "the baselines run only with --compare-baselines";
  EXPECT_EQ(run.Out.find("baselines"), std::string::npos) << run.Out;
  EXPECT_NEAR(report["constraints"]["max_residual"].get<double>(), 0.0, 1e-9);
  const GreyImage::Pointer input = ReadPicture<GreyImage>(m_Brain);
  const GreyImage::Pointer output = ReadPicture<GreyImage>(m_Folder / "out.png");
  ASSERT_EQ(input->GetLargestPossibleRegion().GetSize(), output->GetLargestPossibleRegion().GetSize());
  // The interior and the border rows and columns apart: an uncovered border pixel gets the --background 255.
  int largest[2] = { 0, 0 }, exact = 0, uncovered = 0;
  std::string where[2];
  for (int y = 0; y < 217; ++y)
  {
    for (int x = 0; x < 181; ++x)
    {
      const int border = x == 0 || y == 0 || x == 180 || y == 216;
      const int d = std::abs(int(Pixel(output, x, y)) - int(Pixel(input, x, y)));
      exact += d == 0;
      uncovered += Pixel(output, x, y) == 255;
      if (d > largest[border])
      {
        largest[border] = d;
        where[border] = "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
      }
    }
  }
  std::cout << "identity: " << exact << " of " << 181 * 217 << " pixels exact, largest difference inside " << largest[0]
            << " " << where[0] << ", on the border " << largest[1] << " " << where[1] << "; " << uncovered
            << " pixels uncovered; residual " << report["constraints"]["max_residual"] << "\n";
  EXPECT_LE(largest[0], 1) << "inside, at " << where[0];
  EXPECT_LE(largest[1], 1) << "on the image border, at " << where[1];
  EXPECT_EQ(uncovered, 0) << "the identity map covers every pixel centre";
}

TEST_F(Deform2DCommand, PlanarMeshKeepsItsOrientationWithoutAFlip)
{
  const int k = 11;
  // Corners held, the centre pulled up and right past its neighbours, and a point inside a triangle (a vertex is
  // inserted for it) pulled the other way.
  const std::vector<Constraint> constraints{ { 0, 0, 0, 0 },     { 10, 0, 10, 0 },   { 0, 10, 0, 10 },
                                             { 10, 10, 10, 10 }, { 5, 5, 7.5, 6.5 }, { 2.75, 7.25, 2.0, 8.0 } };
  const std::vector<int> gridVertex{ 0, k - 1, (k - 1) * k, k * k - 1, (k / 2) * k + k / 2 };
  const std::string csv = WriteConstraints(m_Folder / "c.csv", constraints);
  for (const bool clockwise : { false, true })
  {
    const std::string name = clockwise ? "cw" : "ccw";
    const fs::path input = m_Folder / (name + ".obj");
    const std::vector<std::array<int, 3>> inputTriangles = WriteGridOBJ(input, k, clockwise);
    const fs::path output = m_Folder / (name + "-out.obj");
    const fs::path reportPath = m_Folder / (name + "-report.json");
    const CommandRun run = RunDeform2D({ "--mesh",
                                         input.string(),
                                         "--constraints",
                                         csv,
                                         "--output",
                                         output.string(),
                                         "--png",
                                         (m_Folder / (name + ".png")).string(),
                                         "--report",
                                         reportPath.string(),
                                         "--quiet" });
    ASSERT_EQ(run.Code, 0) << name << ": " << run.Err << run.Out;
    const nlohmann::json report = ReadReport(reportPath);
    const double tolerance = report["solve"]["tolerance"].get<double>();
    EXPECT_NEAR(tolerance, 1e-3 * (k - 1), 1e-12) << "default: 1e-3 of the domain";
    EXPECT_EQ(report["quality"]["folded"], 0) << name;
    EXPECT_TRUE(report["solve"]["converged"].get<bool>()) << name;
    EXPECT_EQ(report["vertices"], k * k);
    EXPECT_EQ(report["constraint_vertices_inserted"], 1);
    FOLDFREE_EXPECT_REPORT_VALID(reportPath.string());
    EXPECT_EQ(report["solve"]["unit"], "model");
    EXPECT_EQ(report["inputs"]["mesh"], input.string());
    std::cout << name << " grid: residual " << report["constraints"]["max_residual"] << ", added vertices "
              << report["added_vertices"] << ", seconds " << report["seconds"].dump() << "\n";

    const foldfree::TriangleSurface surface = foldfree::ReadSurface(output.string());
    ASSERT_GE(surface.Vertices.rows(), k * k + 1) << name;
    EXPECT_EQ(surface.Vertices.col(2).cwiseAbs().maxCoeff(), 0.0) << name << ": z = 0";
    // The input's vertices first and in order: the constraint vertices are at their targets, and the input's
    // triangles that nothing split are still there with the same indices.
    double residual = 0.0;
    for (std::size_t c = 0; c < gridVertex.size(); ++c)
    {
      const Eigen::RowVector2d target(constraints[c][2], constraints[c][3]);
      residual = std::max(residual, (surface.Vertices.row(gridVertex[c]).head<2>() - target).norm());
    }
    // The inserted vertex comes right after the input's.
    residual = std::max(
      residual,
      (surface.Vertices.row(k * k).head<2>() - Eigen::RowVector2d(constraints[5][2], constraints[5][3])).norm());
    EXPECT_LT(residual, tolerance) << name;
    std::set<std::array<int, 3>> outputTriangles;
    for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
    {
      outputTriangles.insert({ surface.Triangles(t, 0), surface.Triangles(t, 1), surface.Triangles(t, 2) });
    }
    std::size_t kept = 0;
    for (const auto & t : inputTriangles)
    {
      kept += outputTriangles.count(t);
    }
    EXPECT_GE(kept, inputTriangles.size() * 9 / 10) << name << ": input triangles kept as they were";
    // Every triangle keeps the input's orientation: no flip, measured here.
    int wrong = 0;
    double smallest = INFINITY;
    for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
    {
      const double area = (clockwise ? -1.0 : 1.0) * DoubleSignedArea(surface, t);
      wrong += !(area > 0.0);
      smallest = std::min(smallest, area);
    }
    EXPECT_EQ(wrong, 0) << name << ": smallest oriented double area " << smallest;
    EXPECT_TRUE(fs::exists(m_Folder / (name + ".png")));
  }
  ExpectNoStagedLeftovers(m_Folder);
}

// An arch (Fig. 5-2's kind of shape) on 0: the feet held, the top pulled sideways; nearest sampling keeps it binary.
TEST_F(Deform2DCommand, BinaryArchStaysBinary)
{
  const int width = 121, height = 97;
  // Foreground [16, 104] x [16, 80] minus the opening x in [41, 79], y >= 41: the step-8 grid cells cover it exactly.
  const auto inside = [](int x, int y)
  { return x >= 16 && x <= 104 && y >= 16 && y <= 80 && !(x >= 41 && x <= 79 && y >= 41); };
  const std::string shape = WriteBinaryPNG(m_Folder / "arch.png", width, height, inside);
  const std::vector<Constraint> constraints{
    { 16, 80, 16, 80 }, { 40, 80, 40, 80 }, { 80, 80, 80, 80 }, { 104, 80, 104, 80 }, { 60, 28, 70, 34 }
  };
  const CommandRun run = RunDeform2D({ "--shape",
                                       shape,
                                       "--constraints",
                                       WriteConstraints(m_Folder / "c.csv", constraints),
                                       "--output",
                                       (m_Folder / "out.png").string(),
                                       "--report",
                                       (m_Folder / "report.json").string(),
                                       "--png",
                                       (m_Folder / "overlay.png").string(),
                                       "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const nlohmann::json report = ReadReport(m_Folder / "report.json");
  EXPECT_EQ(report["quality"]["folded"], 0);
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "report.json").string());
  EXPECT_EQ(report["inputs"]["shape"], shape);
  std::cout << "arch: " << report["vertices"] << " vertices; residual " << report["constraints"]["max_residual"]
            << ", seconds " << report["seconds"].dump() << "\n";

  const FileHeader header = ReadHeader(m_Folder / "out.png");
  EXPECT_EQ(header.Size, (std::vector<std::size_t>{ std::size_t(width), std::size_t(height) }));
  EXPECT_EQ(header.Component, itk::IOComponentEnum::UCHAR);
  const GreyImage::Pointer output = ReadPicture<GreyImage>(m_Folder / "out.png");
  std::size_t before = 0, after = 0, other = 0;
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      before += inside(x, y);
      const unsigned char value = Pixel(output, x, y);
      after += value == 255;
      other += value != 255 && value != 0;
    }
  }
  std::cout << "arch: " << before << " foreground pixels before, " << after << " after\n";
  EXPECT_EQ(other, 0u) << "only the input's two values";
  EXPECT_GT(double(after), 0.75 * double(before));
  EXPECT_LT(double(after), 1.25 * double(before));
  EXPECT_EQ(Pixel(output, 70, 34), 255) << "the pulled point is in the shape at its target";
  EXPECT_EQ(Pixel(output, 18, 78), 255) << "a held foot";
  EXPECT_EQ(Pixel(output, 60, 70), 0) << "the opening stays open";
  EXPECT_EQ(Pixel(output, 5, 5), 0);
}

TEST_F(Deform2DCommand, ExistingOutputIsNotOverwrittenWithoutForce)
{
  const std::string shape = WriteBinaryPNG(
    m_Folder / "square.png", 40, 40, [](int x, int y) { return x >= 8 && x <= 32 && y >= 8 && y <= 32; });
  const fs::path output = m_Folder / "out.png";
  WriteText(output, "mine\n");
  const std::vector<std::string> args{
    "--shape",       shape,
    "--constraints", WriteConstraints(m_Folder / "c.csv", { { 8, 8, 8, 8 }, { 32, 32, 32, 32 }, { 16, 16, 18, 15 } }),
    "--output",      output.string(),
    "--report",      (m_Folder / "report.json").string(),
    "--quiet"
  };
  CommandRun run = RunDeform2D(args);
  EXPECT_NE(run.Code, 0);
  EXPECT_NE(run.Err.find("--output"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("already exists"), std::string::npos) << run.Err;
  EXPECT_EQ(foldfree::testing::ReadText(output), "mine\n");
  EXPECT_FALSE(fs::exists(m_Folder / "report.json")) << "nothing written when one output is refused";
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  run = RunDeform2D(forced);
  ASSERT_EQ(run.Code, 0) << run.Err;
  EXPECT_EQ(ReadHeader(output).Size, (std::vector<std::size_t>{ 40, 40 })) << "overwritten with --force";
  EXPECT_TRUE(fs::exists(m_Folder / "report.json"));
}

// Each bad input: a non-zero exit, a message naming the file, option or field, and no output file at all.
TEST_F(Deform2DCommand, BadInputExitsNonZeroWithAMessageAndNoOutput)
{
  RequireBrain();
  if (IsSkipped())
  {
    return;
  }
  const std::string good =
    WriteConstraints(m_Folder / "good.csv", { { 0, 0, 0, 0 }, { 2, 0, 2, 0 }, { 1, 1, 1.2, 1.3 } });
  const std::string goodImage =
    WriteConstraints(m_Folder / "good-image.csv", { { 20, 20, 20, 20 }, { 160, 200, 160, 200 }, { 90, 100, 95, 103 } });
  const std::string outside =
    WriteConstraints(m_Folder / "outside.csv", { { 20, 20, 20, 20 }, { 190, 100, 150, 100 } });
  const std::string duplicate =
    WriteConstraints(m_Folder / "duplicate.csv", { { 50, 50, 60, 60 }, { 50, 50, 40, 40 } });
  const std::string header = WriteText(m_Folder / "header.csv", "x,y,u,v\n20,20,20,20\n");
  const std::string quad = WriteText(m_Folder / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  // A fan around the centre of the unit square with its last triangle turned the other way.
  const std::string mixed = WriteText(
    m_Folder / "mixed.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 1 4 5\n");
  WriteGridOBJ(m_Folder / "bent.obj", 3, false, 0.25);
  const std::string bent = (m_Folder / "bent.obj").string();
  const std::string fake = WriteText(m_Folder / "fake.png", "not a png\n");
  std::string volume;
  {
    using VolumeType = itk::Image<float, 3>;
    auto image = VolumeType::New();
    VolumeType::SizeType size;
    size.Fill(4);
    image->SetRegions(size);
    image->Allocate();
    image->FillBuffer(1.0f);
    auto writer = itk::ImageFileWriter<VolumeType>::New();
    volume = (m_Folder / "volume.mha").string();
    writer->SetFileName(volume);
    writer->SetInput(image);
    writer->Update();
  }
  struct Case
  {
    std::string Name;
    std::vector<std::string> Args;
    std::vector<std::vector<std::string>> Expected; // each inner list: one of these
  };
  const std::string out = (m_Folder / "out.png").string();
  const std::string outMesh = (m_Folder / "out.obj").string();
  const std::vector<Case> cases{
    { "constraint outside the image",
      { "--image", m_Brain, "--constraints", outside, "--output", out },
      { { "outside.csv" }, { "point 2" }, { "outside" } } },
    { "two constraints on one point",
      { "--image", m_Brain, "--constraints", duplicate, "--output", out },
      { { "duplicate.csv" }, { "duplicate", "same mesh vertex" } } },
    { "quad mesh",
      { "--mesh", quad, "--constraints", good, "--output", outMesh },
      { { "quad.obj" }, { "corners", "triangle" } } },
    { "non-planar mesh",
      { "--mesh", bent, "--constraints", good, "--output", outMesh },
      { { "bent.obj" }, { "planar" } } },
    { "inconsistently oriented mesh",
      { "--mesh", mixed, "--constraints", good, "--output", outMesh },
      { { "mixed.obj" }, { "flipped", "orient" } } },
    { "unreadable image", { "--image", fake, "--constraints", goodImage, "--output", out }, { { "fake.png" } } },
    { "wrong CSV header",
      { "--image", m_Brain, "--constraints", header, "--output", out },
      { { "header.csv" }, { "target_x" } } },
    { "--png not .png",
      { "--image", m_Brain, "--constraints", goodImage, "--output", out, "--png", (m_Folder / "overlay.jpg").string() },
      { { "--png" }, { "overlay.jpg" } } },
    { "3-D image",
      { "--image", volume, "--constraints", goodImage, "--output", out },
      { { "volume.mha" }, { "3-D" } } },
    { "missing constraints",
      { "--image", m_Brain, "--constraints", (m_Folder / "none.csv").string(), "--output", out },
      { { "none.csv" } } },
    { "mesh into an image",
      { "--mesh", bent, "--constraints", good, "--output", out },
      { { "--output" }, { "out.png" } } },
    { "bad interpolation",
      { "--image", m_Brain, "--constraints", goodImage, "--output", out, "--interpolation", "cubic" },
      { { "--interpolation" }, { "cubic" } } },
    { "bad stretch bound",
      { "--image", m_Brain, "--constraints", goodImage, "--output", out, "--min-stretch", "1.5" },
      { { "--min-stretch" } } },
  };
  for (const Case & c : cases)
  {
    std::vector<std::string> args = c.Args;
    if (std::find(args.begin(), args.end(), "--png") == args.end())
    {
      args.insert(args.end(), { "--png", (m_Folder / "overlay.png").string() });
    }
    args.insert(args.end(), { "--report", (m_Folder / "report.json").string(), "--quiet" });
    const CommandRun run = RunDeform2D(args);
    EXPECT_NE(run.Code, 0) << c.Name;
    for (const auto & anyOf : c.Expected)
    {
      const bool found = std::any_of(
        anyOf.begin(), anyOf.end(), [&](const std::string & e) { return run.Err.find(e) != std::string::npos; });
      EXPECT_TRUE(found) << c.Name << ": '" << anyOf.front() << "' not in: " << run.Err;
    }
    for (const char * output : { "out.png", "out.obj", "overlay.png", "overlay.jpg", "report.json" })
    {
      EXPECT_FALSE(fs::exists(m_Folder / output)) << c.Name << " left " << output;
    }
  }
  ExpectNoStagedLeftovers(m_Folder);
}

TEST(Deform2DCommandHelp, ExplainsEveryOption)
{
  const CommandRun run = RunDeform2D({ "--help" });
  EXPECT_EQ(run.Code, 0);
  for (const char * option :
       { "--image",     "--mesh",    "--shape",     "--constraints",        "--output",        "--report",
         "--png",       "--step",    "--bound",     "--min-stretch",        "--max-stretch",   "--max-rotation",
         "--min-det",   "--max-det", "--tolerance", "--max-iterations",     "--interpolation", "--background",
         "--no-finish", "--force",   "--quiet",     "x,y,target_x,target_y" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option;
  }
}
} // namespace
