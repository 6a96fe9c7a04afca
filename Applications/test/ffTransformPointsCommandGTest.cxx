#include "ffTransformPointsCommand.h"
#include "ffCommand.h"
#include "ffCompositeMapJSON.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffLandmarkFileIO.h"
#include "ffITKTransformInput.h"

#include "ffCommandRun.h"
#include "ffTestingHelpers.h"
#include "ffReportSchemaTesting.h"

#include "itkAffineTransform.h"
#include "itkCompositeTransform.h"
#include "itkDisplacementFieldTransform.h"
#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkFoldoverFreeRBFTransform.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkTransformFileWriter.h"

#include <Eigen/LU>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace
{
namespace fs = std::filesystem;

using foldfree::testing::CommandRun;

CommandRun
RunTransformPoints(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunTransformPointsCommand, args);
}

/** A 3-D foldover-free map that moves 5 landmarks by a few mm (several steps), computed on a small grid. */
foldfree::CompositeMap<3>
MakeMap3D()
{
  foldfree::PointMatrix<3> samples(6 * 6 * 6, 3);
  Eigen::Index row = 0;
  for (int i = 0; i < 6; ++i)
  {
    for (int j = 0; j < 6; ++j)
    {
      for (int k = 0; k < 6; ++k)
      {
        samples.row(row++) << -10.0 + 4.0 * i, -10.0 + 4.0 * j, -10.0 + 4.0 * k;
      }
    }
  }
  foldfree::PointMatrix<3> source(5, 3);
  source << -5, -5, -5, 5, -5, -4, 0, 6, -3, -4, 2, 6, 4, 4, 5;
  foldfree::PointMatrix<3> target = source;
  target.row(0) += Eigen::RowVector3d(5.0, 3.0, -2.0);
  target.row(1) += Eigen::RowVector3d(-4.0, 5.0, 1.0);
  target.row(3) += Eigen::RowVector3d(1.5, -6.0, 3.0);
  const auto result = foldfree::DeformFoldoverFree<3>(samples, source, target);
  EXPECT_TRUE(result.Converged);
  // Large enough that the step-length bound cuts the first step: the file holds a composition of several steps.
  EXPECT_GE(result.Map.GetNumberOfSteps(), 2u);
  return result.Map;
}

foldfree::CompositeMap<2>
MakeMap2D()
{
  foldfree::PointMatrix<2> samples(8 * 8, 2);
  for (int i = 0; i < 8; ++i)
  {
    for (int j = 0; j < 8; ++j)
    {
      samples.row(8 * i + j) << -10.0 + 3.0 * i, -10.0 + 3.0 * j;
    }
  }
  foldfree::PointMatrix<2> source(4, 2);
  source << -5, -5, 5, -5, 5, 5, -5, 5;
  foldfree::PointMatrix<2> target = source;
  target.row(0) += Eigen::RowVector2d(1.5, 1.0);
  target.row(2) += Eigen::RowVector2d(-1.0, 0.5);
  return foldfree::DeformFoldoverFree<2>(samples, source, target).Map;
}

/** The points the tests map, LPS, with labels (one with a comma, so quoting is exercised). */
foldfree::LandmarkSet
TestPoints()
{
  foldfree::LandmarkSet set;
  set.Points.resize(4, 3);
  set.Points << -5, -5, -5, 1.25, -2.5, 3.75, 7.5, 0.5, -6.25, 0.1, 0.2, 0.3;
  set.Labels = { "first", "second, with comma", "third", "" };
  return set;
}

Eigen::Vector3d
Forward(const foldfree::CompositeMap<3> & map, const Eigen::Vector3d & x)
{
  return map.TransformPoint(x);
}

void
WriteFile(const fs::path & path, const std::string & text)
{
  std::ofstream file(path);
  file << text;
}

std::string
Number(double value)
{
  std::ostringstream text;
  text << std::setprecision(std::numeric_limits<double>::max_digits10) << value;
  return text.str();
}

/** A Slicer 4.11 .fcsv written by hand, holding `lps` converted to RAS (x and y negated). */
std::string
FcsvInRAS(const Eigen::MatrixXd & lps, const std::vector<std::string> & labels)
{
  std::string text = "# Markups fiducial file version = 4.11\n# CoordinateSystem = RAS\n"
                     "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
  for (Eigen::Index r = 0; r < lps.rows(); ++r)
  {
    text += "vtkMRMLMarkupsFiducialNode_" + std::to_string(r) + "," + Number(-lps(r, 0)) + "," + Number(-lps(r, 1)) +
            "," + Number(lps(r, 2)) + ",0,0,0,1,1,1,0," + labels[std::size_t(r)] + ",,\n";
  }
  return text;
}

/** Splits a CSV line on commas outside double quotes. */
std::vector<std::string>
SplitCsv(const std::string & line)
{
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (c == '"')
    {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"')
      {
        fields.back() += '"';
        ++i;
      }
      else
      {
        quoted = !quoted;
      }
    }
    else if (c == ',' && !quoted)
    {
      fields.emplace_back();
    }
    else
    {
      fields.back() += c;
    }
  }
  return fields;
}

/** Rows of a .fcsv as written (no conversion): x, y, z from columns 1-3 and the label from column 11. */
void
ReadFcsvRows(const fs::path & path, Eigen::MatrixXd & points, std::vector<std::string> & labels, std::string & header)
{
  std::ifstream file(path);
  std::string line;
  std::vector<Eigen::Vector3d> rows;
  labels.clear();
  header.clear();
  while (std::getline(file, line))
  {
    if (line.rfind('#', 0) == 0)
    {
      header += line + "\n";
      continue;
    }
    const auto fields = SplitCsv(line);
    EXPECT_GE(fields.size(), 12u) << line;
    rows.emplace_back(std::stod(fields[1]), std::stod(fields[2]), std::stod(fields[3]));
    labels.push_back(fields[11]);
  }
  points.resize(Eigen::Index(rows.size()), 3);
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    points.row(Eigen::Index(r)) = rows[r].transpose();
  }
}

class TransformPointsCommand : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Map = new foldfree::CompositeMap<3>(MakeMap3D());
    s_Map2D = new foldfree::CompositeMap<2>(MakeMap2D());
  }
  static void
  TearDownTestSuite()
  {
    delete s_Map;
    delete s_Map2D;
  }

  void
  SetUp() override
  {
    m_Directory = foldfree::testing::TestOutputDirectory(
      std::string("TransformPointsCommand.") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    m_Transform = (m_Directory / "T.json").string();
    foldfree::WriteCompositeMap<3>(m_Transform, *s_Map, "test");
  }

  /** Files in the test folder, for checking that a failure left nothing behind. */
  std::vector<std::string>
  Files() const
  {
    std::vector<std::string> names;
    for (const auto & entry : fs::directory_iterator(m_Directory))
    {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  static foldfree::CompositeMap<3> * s_Map;
  static foldfree::CompositeMap<2> * s_Map2D;
  fs::path m_Directory;
  std::string m_Transform;
};

foldfree::CompositeMap<3> * TransformPointsCommand::s_Map = nullptr;
foldfree::CompositeMap<2> * TransformPointsCommand::s_Map2D = nullptr;

TEST_F(TransformPointsCommand, MapsCsvPointsForwardLikeTheMapWithLabels)
{
  const foldfree::LandmarkSet input = TestPoints();
  const std::string in = (m_Directory / "in.csv").string();
  const std::string out = (m_Directory / "out.csv").string();
  foldfree::WriteLandmarkSet(in, input);
  const CommandRun run = RunTransformPoints({ "--transform", m_Transform, "--points", in, "--output", out });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NE(run.Out.find("4 points mapped forward (fixed -> moving)"), std::string::npos) << run.Out;

  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  ASSERT_EQ(mapped.Points.rows(), 4);
  double largest = 0.0;
  for (Eigen::Index r = 0; r < 4; ++r)
  {
    const Eigen::Vector3d x = input.Points.row(r).transpose();
    const Eigen::Vector3d expected = Forward(*s_Map, x);
    // The command evaluates in blocks (vectorised), TransformPoint one point at a time: rounding only.
    EXPECT_LT((mapped.Points.row(r).transpose() - expected).norm(), 1e-9) << "point " << r;
    largest = std::max(largest, (expected - x).norm());
  }
  // The landmarks moved by up to 6.9 mm, so the map displaces the first point (a landmark) visibly.
  EXPECT_GT(largest, 1.0);
  EXPECT_EQ(mapped.Labels, input.Labels);
  std::ostringstream displacement;
  displacement << std::setprecision(4) << largest << " mm";
  EXPECT_NE(run.Out.find("max displacement " + displacement.str()), std::string::npos) << run.Out;
}

TEST_F(TransformPointsCommand, ConvertsSlicerRASInputAndWritesRASByDefault)
{
  const foldfree::LandmarkSet input = TestPoints();
  const std::string in = (m_Directory / "in.fcsv").string();
  const std::string out = (m_Directory / "out.fcsv").string();
  WriteFile(in, FcsvInRAS(input.Points, { "first", "\"second, with comma\"", "third", "" }));
  const CommandRun run = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", out, "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_TRUE(run.Out.empty()) << run.Out;

  Eigen::MatrixXd written;
  std::vector<std::string> labels;
  std::string header;
  ReadFcsvRows(out, written, labels, header);
  EXPECT_NE(header.find("CoordinateSystem = RAS"), std::string::npos) << header;
  ASSERT_EQ(written.rows(), 4);
  for (Eigen::Index r = 0; r < 4; ++r)
  {
    const Eigen::Vector3d image = Forward(*s_Map, input.Points.row(r).transpose());
    // RAS = (-L, -P, S) of the LPS image.
    const Eigen::Vector3d expected(-image(0), -image(1), image(2));
    EXPECT_LT((written.row(r).transpose() - expected).norm(), 1e-9) << "point " << r;
  }
  EXPECT_EQ(labels, input.Labels);
}

TEST_F(TransformPointsCommand, WritesLPSWhenAskedAndRefusesRASInCsv)
{
  const foldfree::LandmarkSet input = TestPoints();
  const std::string in = (m_Directory / "in.csv").string();
  const std::string out = (m_Directory / "out.mrk.json").string();
  foldfree::WriteLandmarkSet(in, input);
  CommandRun run =
    RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", out, "--coordinate-system", "LPS", "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  std::ifstream file(out);
  const nlohmann::json json = nlohmann::json::parse(file);
  const auto & markup = json.at("markups").at(0);
  EXPECT_EQ(markup.at("coordinateSystem").get<std::string>(), "LPS");
  const auto & points = markup.at("controlPoints");
  ASSERT_EQ(points.size(), 4u);
  for (std::size_t r = 0; r < 4; ++r)
  {
    const Eigen::Vector3d image = Forward(*s_Map, input.Points.row(Eigen::Index(r)).transpose());
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(points[r].at("position")[std::size_t(d)].get<double>(), image(d), 1e-9);
    }
    EXPECT_EQ(points[r].at("label").get<std::string>(), input.Labels[r]);
  }

  const std::string csv = (m_Directory / "out.csv").string();
  run = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", csv, "--coordinate-system", "ras" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("out.csv"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(csv));
}

TEST_F(TransformPointsCommand, InverseReturnsTheOriginalPoints)
{
  const foldfree::LandmarkSet input = TestPoints();
  const std::string in = (m_Directory / "in.pts").string();
  const std::string forward = (m_Directory / "forward.csv").string();
  const std::string back = (m_Directory / "back.pts").string();
  WriteFile(in,
            "point\n4\n-5 -5 -5\n1.25 -2.5 3.75\n7.5 0.5 -6.25\n0.1 0.2 0.3\n"); // TestPoints() as elastix writes them
  CommandRun run = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", forward });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  const std::string report = (m_Directory / "inverse.json").string();
  run = RunTransformPoints({ "-t", m_Transform, "-p", forward, "-o", back, "--inverse", "--report", report });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(run.Out.find("through the inverse (moving -> fixed)"), std::string::npos) << run.Out;
  // The report: the envelope, the direction, the points and what they went through.
  FOLDFREE_EXPECT_REPORT_VALID(report);
  std::ifstream reportFile(report);
  const nlohmann::json json = nlohmann::json::parse(reportFile);
  EXPECT_EQ(json.at("command").get<std::string>(), "transform-points");
  EXPECT_EQ(json.at("inputs").at("transform").get<std::string>(), m_Transform);
  EXPECT_EQ(json.at("outputs").at("points").get<std::string>(), back);
  EXPECT_EQ(json.at("direction").get<std::string>(), "inverse");
  EXPECT_EQ(json.at("points").get<int>(), 4);
  EXPECT_EQ(json.at("transform_kind").get<std::string>(), "FoldFree JSON map");
  EXPECT_DOUBLE_EQ(json.at("inverse_tolerance").get<double>(), 1e-10);
  EXPECT_GT(json.at("max_displacement").get<double>(), 1e-3);

  const foldfree::LandmarkSet moved = foldfree::ReadLandmarkSet(forward);
  const foldfree::LandmarkSet returned = foldfree::ReadLandmarkSet(back);
  ASSERT_EQ(returned.Points.rows(), 4);
  for (Eigen::Index r = 0; r < 4; ++r)
  {
    EXPECT_GT((moved.Points.row(r) - input.Points.row(r)).norm(), 1e-3) << "point " << r << " did not move";
    // Each step is inverted to 1e-10 mm; a few steps with Lipschitz constant < 1 keep the total far below 1e-8.
    EXPECT_LT((returned.Points.row(r) - input.Points.row(r)).norm(), 1e-8) << "point " << r;
  }
  // The inverse maps moving points to fixed: T^-1(T(x)) = x also holds pointwise through the map itself.
  Eigen::Vector3d preimage;
  ASSERT_TRUE(s_Map->InverseTransformPoint(moved.Points.row(1).transpose(), preimage));
  EXPECT_LT((preimage - input.Points.row(1).transpose()).norm(), 1e-8);
}

TEST_F(TransformPointsCommand, ReadsPtsIndexFilesThroughTheReferenceGrid)
{
  using ImageType = itk::Image<float, 3>;
  auto image = ImageType::New();
  ImageType::RegionType region;
  region.SetSize({ { 4, 5, 6 } });
  image->SetRegions(region);
  image->Allocate(true);
  const double origin[3] = { 10.0, -20.0, 5.0 };
  const double spacing[3] = { 0.5, 2.0, 1.5 };
  image->SetOrigin(origin);
  image->SetSpacing(spacing);
  ImageType::DirectionType direction;
  direction.Fill(0.0);
  direction(0, 0) = -1.0;
  direction(1, 1) = -1.0;
  direction(2, 2) = 1.0;
  image->SetDirection(direction);
  const std::string reference = (m_Directory / "reference.mha").string();
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(reference);
  writer->Update();

  const std::string in = (m_Directory / "in.pts").string();
  const std::string out = (m_Directory / "out.csv").string();
  WriteFile(in, "index\n2\n1 2 3\n0.5 4 2.25\n");
  CommandRun run = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", out });
  EXPECT_EQ(run.Code, foldfree::ExitFailure) << "index points without --reference";
  EXPECT_NE(run.Err.find("in.pts"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(out));

  run = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", out, "--reference", reference });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  ASSERT_EQ(mapped.Points.rows(), 2);
  const double indices[2][3] = { { 1, 2, 3 }, { 0.5, 4, 2.25 } };
  for (int r = 0; r < 2; ++r)
  {
    // physical = origin + direction * diag(spacing) * index
    const Eigen::Vector3d x(origin[0] - spacing[0] * indices[r][0],
                            origin[1] - spacing[1] * indices[r][1],
                            origin[2] + spacing[2] * indices[r][2]);
    EXPECT_LT((mapped.Points.row(r).transpose() - Forward(*s_Map, x)).norm(), 1e-9) << "point " << r;
  }
}

TEST_F(TransformPointsCommand, TwoDimensionalMapTakesPointsInThePlaneZEqualsZero)
{
  const std::string transform = (m_Directory / "T2.json").string();
  foldfree::WriteCompositeMap<2>(transform, *s_Map2D, "test");
  const std::string in = (m_Directory / "in.csv").string();
  const std::string out = (m_Directory / "out.csv").string();
  WriteFile(in, "x,y\n-5,-5\n2.5,1\n");
  CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  ASSERT_EQ(mapped.Points.rows(), 2);
  const Eigen::Vector2d expected[2] = { s_Map2D->TransformPoint(Eigen::Vector2d(-5, -5)),
                                        s_Map2D->TransformPoint(Eigen::Vector2d(2.5, 1)) };
  for (int r = 0; r < 2; ++r)
  {
    EXPECT_LT((mapped.Points.row(r).head<2>().transpose() - expected[r]).norm(), 1e-9);
    EXPECT_EQ(mapped.Points(r, 2), 0.0);
  }

  const std::string in3 = (m_Directory / "in3.csv").string();
  const std::string out3 = (m_Directory / "out3.csv").string();
  WriteFile(in3, "x,y,z\n-5,-5,0\n2.5,1,0.75\n");
  run = RunTransformPoints({ "-t", transform, "-p", in3, "-o", out3 });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find(in3), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("point 2"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("2-D"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(out3));
}

TEST_F(TransformPointsCommand, InverseThatDoesNotConvergeIsAnErrorWithoutOutput)
{
  // One affine step S(x) = x + (-I x + b) = b: every point maps to b, so no other point has a preimage.
  foldfree::RBFInterpolant<3> collapse;
  foldfree::RadialKernel kernel;
  kernel.Type = foldfree::KernelType::Biharmonic;
  collapse.SetCoefficients(kernel,
                           foldfree::PointMatrix<3>(0, 3),
                           foldfree::PointMatrix<3>(0, 3),
                           -Eigen::Matrix3d::Identity(),
                           Eigen::Vector3d(1.0, 2.0, 3.0));
  foldfree::CompositeMap<3> map;
  map.AppendStep(collapse, 1.0);
  const std::string transform = (m_Directory / "collapse.json").string();
  foldfree::WriteCompositeMap<3>(transform, map, "test");
  const std::string in = (m_Directory / "in.csv").string();
  const std::string out = (m_Directory / "out.csv").string();
  foldfree::WriteLandmarkSet(in, TestPoints());
  const CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out, "--inverse" });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("4 of 4 points"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find(in), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(TransformPointsCommand, BadInputFailsNamingTheFileAndWritesNothing)
{
  const std::string in = (m_Directory / "in.csv").string();
  foldfree::WriteLandmarkSet(in, TestPoints());
  const std::string out = (m_Directory / "out.csv").string();
  const auto before = Files();

  const auto expectFailure = [&](const std::vector<std::string> & args, const std::string & named)
  {
    const CommandRun run = RunTransformPoints(args);
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out << run.Err;
    EXPECT_NE(run.Err.find(named), std::string::npos) << "expected '" << named << "' in\n" << run.Err;
    EXPECT_EQ(run.Err.rfind("foldfree transform-points: ", 0), 0u) << run.Err;
    EXPECT_EQ(Files(), before) << run.Err;
  };

  const std::string missingTransform = (m_Directory / "missing.json").string();
  expectFailure({ "-t", missingTransform, "-p", in, "-o", out }, missingTransform);

  const std::string malformed = (m_Directory / "malformed.json").string();
  WriteFile(malformed, "{ \"format\": \"foldfree-composite-map\", \"formatVersion\": 1, ");
  const auto withMalformed = Files();
  {
    const CommandRun run = RunTransformPoints({ "-t", malformed, "-p", in, "-o", out });
    EXPECT_EQ(run.Code, foldfree::ExitFailure);
    EXPECT_NE(run.Err.find(malformed), std::string::npos) << run.Err;
    EXPECT_EQ(Files(), withMalformed);
  }
  fs::remove(malformed);

  const std::string notAMap = (m_Directory / "other.json").string();
  WriteFile(notAMap, "{\"format\": \"something-else\"}\n");
  {
    const CommandRun run = RunTransformPoints({ "-t", notAMap, "-p", in, "-o", out });
    EXPECT_EQ(run.Code, foldfree::ExitFailure);
    EXPECT_NE(run.Err.find(notAMap), std::string::npos) << run.Err;
    EXPECT_FALSE(fs::exists(out));
  }
  fs::remove(notAMap);

  const std::string missingPoints = (m_Directory / "missing.fcsv").string();
  expectFailure({ "-t", m_Transform, "-p", missingPoints, "-o", out }, missingPoints);

  const std::string badExtension = (m_Directory / "out.xyz").string();
  expectFailure({ "-t", m_Transform, "-p", in, "-o", badExtension }, badExtension);

  const std::string noFolder = (m_Directory / "no-such-folder" / "out.csv").string();
  expectFailure({ "-t", m_Transform, "-p", in, "-o", noFolder }, noFolder);

  expectFailure({ "-t", m_Transform, "-p", in, "-o", in, "--force" }, in);

  // An existing output is kept as it was unless --force is given.
  WriteFile(out, "keep me\n");
  const auto withOutput = Files();
  {
    const CommandRun run = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", out });
    EXPECT_EQ(run.Code, foldfree::ExitFailure);
    EXPECT_NE(run.Err.find(out), std::string::npos) << run.Err;
    EXPECT_NE(run.Err.find("--force"), std::string::npos) << run.Err;
    EXPECT_EQ(foldfree::testing::ReadText(out), "keep me\n");
    EXPECT_EQ(Files(), withOutput);
  }
  const CommandRun forced = RunTransformPoints({ "-t", m_Transform, "-p", in, "-o", out, "--force" });
  EXPECT_EQ(forced.Code, foldfree::ExitSuccess) << forced.Err;
  EXPECT_EQ(foldfree::ReadLandmarkSet(out).Points.rows(), 4);
}

TEST_F(TransformPointsCommand, UsageErrorsExitWithTwo)
{
  EXPECT_EQ(RunTransformPoints({}).Code, foldfree::ExitUsage);
  EXPECT_EQ(RunTransformPoints({ "-t", m_Transform, "-p", "in.csv" }).Code, foldfree::ExitUsage);
  const CommandRun run =
    RunTransformPoints({ "-t", m_Transform, "-p", "in.csv", "-o", "out.csv", "--coordinate-system", "ijk" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("ijk"), std::string::npos) << run.Err;
  EXPECT_EQ(RunTransformPoints({ "-t", m_Transform, "-p", "in.csv", "-o", "out.csv", "--tolerance", "0" }).Code,
            foldfree::ExitUsage);
}

TEST(TransformPointsCommandHelp, ExplainsEveryOptionAndTheDirection)
{
  const CommandRun run = RunTransformPoints({ "--help" });
  EXPECT_EQ(run.Code, foldfree::ExitSuccess);
  for (const char * option : { "--transform",
                               "--points",
                               "--output",
                               "--inverse",
                               "--reference",
                               "--coordinate-system",
                               "--tolerance",
                               "--force",
                               "--quiet" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option << " missing from\n" << run.Out;
  }
  EXPECT_NE(run.Out.find("fixed-space (output-grid) points to moving-space points"), std::string::npos) << run.Out;
  EXPECT_NE(run.Out.find("--inverse maps moving-space points back to fixed space"), std::string::npos) << run.Out;
}

/** A known affine map T(x) = A x + b (det A = 1.1 * 0.9 * 1.2 with a rotation about z), as ITK writes it. */
Eigen::Matrix3d
KnownMatrix()
{
  const double angle = 0.3;
  Eigen::Matrix3d rotation;
  rotation << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  return rotation * Eigen::Vector3d(1.1, 0.9, 1.2).asDiagonal();
}

const Eigen::Vector3d KnownTranslation(4.0, -2.5, 1.25);

itk::AffineTransform<double, 3>::Pointer
KnownAffine()
{
  auto affine = itk::AffineTransform<double, 3>::New();
  itk::AffineTransform<double, 3>::MatrixType matrix;
  itk::AffineTransform<double, 3>::OutputVectorType translation;
  const Eigen::Matrix3d a = KnownMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      matrix(r, c) = a(r, c);
    }
    translation[r] = KnownTranslation[r];
  }
  affine->SetMatrix(matrix);
  affine->SetTranslation(translation);
  return affine;
}

void
WriteTransform(const itk::TransformBaseTemplate<double> * transform, const std::string & path)
{
  foldfree::RegisterTransformFileFormats();
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetInput(transform);
  writer->SetFileName(path);
  writer->Update();
}

using FieldType = itk::Image<itk::Vector<double, 3>, 3>;

/** The linear displacement u(x) = B x + c, so that T(x) = (I + B) x + c exactly under linear interpolation inside
 * the grid: 11 x 12 x 13 voxels, spacing 2 x 1.5 x 1, origin (-10, -8, -6), direction diag(-1, -1, 1) (Colin27's). */
const Eigen::Matrix3d FieldGradient =
  (Eigen::Matrix3d() << 0.05, -0.02, 0.01, 0.03, 0.04, -0.01, 0.0, 0.02, -0.03).finished();
const Eigen::Vector3d FieldOffset(0.5, -1.0, 0.75);

FieldType::Pointer
LinearField()
{
  auto field = FieldType::New();
  FieldType::RegionType region;
  region.SetSize({ { 11, 12, 13 } });
  field->SetRegions(region);
  const double origin[3] = { 10.0, 8.0, -6.0 };
  const double spacing[3] = { 2.0, 1.5, 1.0 };
  field->SetOrigin(origin);
  field->SetSpacing(spacing);
  FieldType::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = -1.0;
  direction(1, 1) = -1.0;
  field->SetDirection(direction);
  field->Allocate();
  for (itk::ImageRegionIteratorWithIndex<FieldType> it(field, region); !it.IsAtEnd(); ++it)
  {
    FieldType::PointType x;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    const Eigen::Vector3d u = FieldGradient * Eigen::Vector3d(x[0], x[1], x[2]) + FieldOffset;
    it.Set(FieldType::PixelType(u.data()));
  }
  return field;
}

/** Points inside LinearField()'s grid (x in [-10, 10], y in [-8.5, 8], z in [-6, 6]). */
foldfree::LandmarkSet
FieldPoints()
{
  foldfree::LandmarkSet set;
  set.Points.resize(3, 3);
  set.Points << 1.25, -2.5, 3.75, -7.5, 5.0, -4.0, 0.1, 0.2, 0.3;
  set.Labels = { "a", "b", "c" };
  return set;
}

TEST_F(TransformPointsCommand, MapsPointsThroughITKAffineFilesOfEveryFormatAndBack)
{
  const foldfree::LandmarkSet input = TestPoints();
  const std::string in = (m_Directory / "in.csv").string();
  foldfree::WriteLandmarkSet(in, input);
  const Eigen::Matrix3d a = KnownMatrix();
  for (const char * name : { "affine.tfm", "affine.txt", "affine.h5", "0GenericAffine.mat" })
  {
    const std::string transform = (m_Directory / name).string();
    WriteTransform(KnownAffine(), transform);
    const std::string out = (m_Directory / (std::string(name) + ".csv")).string();
    CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << name << run.Err;
    EXPECT_NE(run.Out.find("3-D AffineTransform_double_3_3"), std::string::npos) << run.Out;
    const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
    ASSERT_EQ(mapped.Points.rows(), input.Points.rows());
    for (Eigen::Index r = 0; r < input.Points.rows(); ++r)
    {
      // T(x) = A x + b with ITK's centre 0.
      const Eigen::Vector3d expected = a * input.Points.row(r).transpose() + KnownTranslation;
      EXPECT_LT((mapped.Points.row(r).transpose() - expected).norm(), 1e-9) << name << " point " << r;
    }
    EXPECT_EQ(mapped.Labels, input.Labels);

    // ITK's own inverse of an affine: x = A^-1 (y - b), no iteration.
    const std::string back = (m_Directory / (std::string(name) + ".back.csv")).string();
    run = RunTransformPoints({ "-t", transform, "-p", out, "-o", back, "--inverse" });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << name << run.Err;
    EXPECT_EQ(run.Out.find("Newton"), std::string::npos) << run.Out;
    const foldfree::LandmarkSet returned = foldfree::ReadLandmarkSet(back);
    EXPECT_LT((returned.Points - input.Points).cwiseAbs().maxCoeff(), 1e-9) << name;
  }
}

TEST_F(TransformPointsCommand, MapsPointsThroughDisplacementFieldImagesAndInvertsThemByNewton)
{
  const foldfree::LandmarkSet input = FieldPoints();
  const std::string in = (m_Directory / "in.csv").string();
  foldfree::WriteLandmarkSet(in, input);
  const Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity() + FieldGradient;
  // ITK writes a vector image to NIfTI as ANTs does (5-D, intent vector); MetaImage and NRRD as vector images.
  for (const char * name : { "warp.nii.gz", "warp.nii", "warp.mha", "warp.nrrd" })
  {
    const std::string field = (m_Directory / name).string();
    auto writer = itk::ImageFileWriter<FieldType>::New();
    writer->SetInput(LinearField());
    writer->SetFileName(field);
    writer->Update();
    const std::string out = (m_Directory / (std::string(name) + ".csv")).string();
    CommandRun run = RunTransformPoints({ "-t", field, "-p", in, "-o", out });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << name << run.Err;
    EXPECT_NE(run.Out.find("3-D displacement field 11 x 12 x 13"), std::string::npos) << run.Out;
    EXPECT_EQ(run.Err.find("outside"), std::string::npos) << run.Err;
    const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
    for (Eigen::Index r = 0; r < input.Points.rows(); ++r)
    {
      // Linear interpolation reproduces a linear field exactly: T(x) = (I + B) x + c.
      const Eigen::Vector3d expected = jacobian * input.Points.row(r).transpose() + FieldOffset;
      EXPECT_LT((mapped.Points.row(r).transpose() - expected).norm(), 1e-9) << name << " point " << r;
    }

    // The inverse, by Newton per point: x = (I + B)^-1 (y - c).
    const std::string back = (m_Directory / (std::string(name) + ".back.csv")).string();
    run = RunTransformPoints({ "-t", field, "-p", out, "-o", back, "--inverse" });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << name << run.Err;
    EXPECT_NE(run.Out.find("inverted per point by Newton's method"), std::string::npos) << run.Out;
    const foldfree::LandmarkSet returned = foldfree::ReadLandmarkSet(back);
    EXPECT_LT((returned.Points - input.Points).cwiseAbs().maxCoeff(), 1e-9) << name;
  }
}

TEST_F(TransformPointsCommand, PointsOutsideTheFieldStayAndAreReported)
{
  const std::string field = (m_Directory / "warp.mha").string();
  auto writer = itk::ImageFileWriter<FieldType>::New();
  writer->SetInput(LinearField());
  writer->SetFileName(field);
  writer->Update();
  const std::string in = (m_Directory / "in.csv").string();
  WriteFile(in, "x,y,z\n0,0,0\n100,0,0\n");
  const std::string out = (m_Directory / "out.csv").string();
  const CommandRun run = RunTransformPoints({ "-t", field, "-p", in, "-o", out, "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(run.Err.find("note: 1 of 2 points"), std::string::npos) << run.Err;
  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  EXPECT_LT((mapped.Points.row(0).transpose() - FieldOffset).norm(), 1e-9);
  // ITK's (and ANTs') DisplacementFieldTransform: no displacement outside the grid.
  EXPECT_EQ(mapped.Points.row(1), Eigen::RowVector3d(100, 0, 0));
}

TEST_F(TransformPointsCommand, CompositeH5AppliesItsPartsInITKOrder)
{
  // CompositeTransform applies the last added transform first: T(x) = affine(field(x)).
  auto composite = itk::CompositeTransform<double, 3>::New();
  composite->AddTransform(KnownAffine());
  auto fieldTransform = itk::DisplacementFieldTransform<double, 3>::New();
  fieldTransform->SetDisplacementField(LinearField());
  composite->AddTransform(fieldTransform);
  const std::string transform = (m_Directory / "Composite.h5").string();
  WriteTransform(composite, transform);

  const foldfree::LandmarkSet input = FieldPoints();
  const std::string in = (m_Directory / "in.csv").string();
  const std::string out = (m_Directory / "out.csv").string();
  const std::string back = (m_Directory / "back.csv").string();
  foldfree::WriteLandmarkSet(in, input);
  CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(run.Out.find("CompositeTransform_double_3_3 of 2"), std::string::npos) << run.Out;
  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  const Eigen::Matrix3d a = KnownMatrix();
  for (Eigen::Index r = 0; r < input.Points.rows(); ++r)
  {
    const Eigen::Vector3d x = input.Points.row(r).transpose();
    const Eigen::Vector3d expected =
      a * ((Eigen::Matrix3d::Identity() + FieldGradient) * x + FieldOffset) + KnownTranslation;
    EXPECT_LT((mapped.Points.row(r).transpose() - expected).norm(), 1e-9) << "point " << r;
  }
  // No closed-form inverse (the field has none): Newton on the composite.
  run = RunTransformPoints({ "-t", transform, "-p", out, "-o", back, "--inverse" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(run.Out.find("Newton"), std::string::npos) << run.Out;
  EXPECT_LT((foldfree::ReadLandmarkSet(back).Points - input.Points).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(TransformPointsCommand, FoldedFieldInverseThatDoesNotConvergeNamesThePoints)
{
  // u(x) = (-x, 0, 0) on the grid: T collapses the grid onto the plane x = 0 (and is the identity outside the grid,
  // beyond |x| = 11), so a point with 0 < |y_x| < 11 has no preimage at all.
  auto field = LinearField();
  for (itk::ImageRegionIteratorWithIndex<FieldType> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    FieldType::PointType x;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    it.Set(FieldType::PixelType(Eigen::Vector3d(-x[0], 0.0, 0.0).data()));
  }
  const std::string transform = (m_Directory / "collapse.nrrd").string();
  auto writer = itk::ImageFileWriter<FieldType>::New();
  writer->SetInput(field);
  writer->SetFileName(transform);
  writer->Update();
  const std::string in = (m_Directory / "in.csv").string();
  WriteFile(in, "x,y,z\n0,1,2\n3,1,2\n-4,0,0\n");
  const std::string out = (m_Directory / "out.csv").string();
  const CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out, "--inverse" });
  EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out;
  // Point 1 has x = 0, whose preimages are all of the plane; points 2 and 3 have none.
  EXPECT_NE(run.Err.find("2 of 3 points"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("points 2, 3"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find(in), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(TransformPointsCommand, ReadsTransformixOutputPointsInputOrOutput)
{
  const std::string transform = (m_Directory / "affine.tfm").string();
  WriteTransform(KnownAffine(), transform);
  const std::string in = (m_Directory / "outputpoints.txt").string();
  WriteFile(in,
            "Point\t0\t; InputIndex = [ 1 2 3 ]\t; InputPoint = [ 1.5 -2.25 3 ]\t; OutputIndexFixed = [ 2 2 4 ]\t; "
            "OutputPoint = [ 2 -1.75 4.125 ]\t; Deformation = [ 0.5 0.5 1.125 ]\n");
  const Eigen::Matrix3d a = KnownMatrix();
  for (const char * which : { "input", "output" })
  {
    const std::string out = (m_Directory / (std::string(which) + ".csv")).string();
    const CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out, "--transformix-point", which });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
    const Eigen::Vector3d x =
      std::string(which) == "input" ? Eigen::Vector3d(1.5, -2.25, 3) : Eigen::Vector3d(2, -1.75, 4.125);
    EXPECT_LT((foldfree::ReadLandmarkSet(out).Points.row(0).transpose() - (a * x + KnownTranslation)).norm(), 1e-9)
      << which;
  }
}

TEST_F(TransformPointsCommand, WritesAntsCsvWithTheTColumn)
{
  const std::string transform = (m_Directory / "affine.tfm").string();
  WriteTransform(KnownAffine(), transform);
  const Eigen::Matrix3d a = KnownMatrix();
  // An ANTs CSV in: the layout and t go through.
  const std::string in = (m_Directory / "ants.csv").string();
  WriteFile(in, "x,y,z,t,label\n1,2,3,0,7\n-4,5,-6,1.5,8\n");
  const std::string out = (m_Directory / "out.csv").string();
  CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  const std::string text = foldfree::testing::ReadText(out);
  EXPECT_EQ(text.rfind("x,y,z,t,label\n", 0), 0u) << text;
  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  EXPECT_LT((mapped.Points.row(1).transpose() - (a * Eigen::Vector3d(-4, 5, -6) + KnownTranslation)).norm(), 1e-9);
  EXPECT_EQ(mapped.Times, (Eigen::VectorXd(2) << 0.0, 1.5).finished());
  EXPECT_EQ(mapped.Labels, (std::vector<std::string>{ "7", "8" }));

  // --ants-csv from a Slicer file with text labels: x,y,z,t = 0, the labels left out with a note.
  const std::string fcsv = (m_Directory / "in.fcsv").string();
  const foldfree::LandmarkSet points = TestPoints();
  WriteFile(fcsv, FcsvInRAS(points.Points, { "first", "\"second, with comma\"", "third", "" }));
  const std::string antsOut = (m_Directory / "for-ants.csv").string();
  run = RunTransformPoints({ "-t", transform, "-p", fcsv, "-o", antsOut, "--ants-csv" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(run.Err.find("labels were left out"), std::string::npos) << run.Err;
  const std::string antsText = foldfree::testing::ReadText(antsOut);
  EXPECT_EQ(antsText.rfind("x,y,z,t\n", 0), 0u) << antsText;
  const foldfree::LandmarkSet antsMapped = foldfree::ReadLandmarkSet(antsOut);
  EXPECT_EQ(antsMapped.Times, Eigen::VectorXd::Zero(4));
  EXPECT_LT((antsMapped.Points.row(0).transpose() - (a * points.Points.row(0).transpose() + KnownTranslation)).norm(),
            1e-9);

  run = RunTransformPoints({ "-t", transform, "-p", fcsv, "-o", (m_Directory / "x.fcsv").string(), "--ants-csv" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("--ants-csv"), std::string::npos) << run.Err;
}

TEST_F(TransformPointsCommand, DamagedTransformInputsNameTheFileAndWriteNothing)
{
  const std::string in = (m_Directory / "in.csv").string();
  foldfree::WriteLandmarkSet(in, TestPoints());
  const std::string out = (m_Directory / "out.csv").string();
  const auto expectFailure = [&](const std::string & transform, const std::vector<std::string> & named)
  {
    const CommandRun run = RunTransformPoints({ "-t", transform, "-p", in, "-o", out });
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out << run.Err;
    EXPECT_EQ(run.Err.rfind("foldfree transform-points: --transform '" + transform + "'", 0), 0u) << run.Err;
    for (const std::string & text : named)
    {
      EXPECT_NE(run.Err.find(text), std::string::npos) << "expected '" << text << "' in\n" << run.Err;
    }
    EXPECT_EQ(run.Err.find("not valid JSON"), std::string::npos) << run.Err;
    EXPECT_FALSE(fs::exists(out)) << transform;
  };
  const auto path = [&](const char * name, const std::string & text)
  {
    const std::string file = (m_Directory / name).string();
    WriteFile(file, text);
    return file;
  };
  expectFailure(path("garbage.nii.gz", "not an image"), { "no ITK image reader" });
  expectFailure(path("garbage.h5", "\x89HDF\r\n\x1a\n and then nothing"), { "cannot read the ITK transform file" });
  expectFailure(path("garbage.tfm", "hello\n"), { "not an ITK transform file" });
  expectFailure(path("TransformParameters.0.txt", "(Transform \"BSplineTransform\")\n(NumberOfParameters 3)\n"),
                { "elastix TransformParameters", "transformix -def all" });
  expectFailure(
    path("truncated.tfm",
         "#Insight Transform File V1.0\n#Transform 0\nTransform: AffineTransform_double_3_3\nParameters: 1 0 0\n"),
    { "AffineTransform_double_3_3", "3 numbers on its Parameters line, but needs 12" });
  expectFailure(path("unknown.xfm", "MNI Transform File\n"), { "unknown transform file kind", ".h5", ".nii.gz" });

  // A scalar image is not a field.
  using ScalarType = itk::Image<float, 3>;
  auto scalar = ScalarType::New();
  ScalarType::RegionType region;
  region.SetSize({ { 3, 3, 3 } });
  scalar->SetRegions(region);
  scalar->Allocate(true);
  const std::string scalarPath = (m_Directory / "scalar.mha").string();
  auto writer = itk::ImageFileWriter<ScalarType>::New();
  writer->SetInput(scalar);
  writer->SetFileName(scalarPath);
  writer->Update();
  expectFailure(scalarPath, { "scalar image", "not a displacement field" });
}

TEST_F(TransformPointsCommand, FoldoverFreeRBFTransformH5MapsLikeItsJsonMap)
{
  // FoldFree's own ITK transform, written by ITK's TransformFileWriter (its map travels in the FixedParameters).
  auto transform = itk::FoldoverFreeRBFTransform<double, 3>::New();
  transform->SetCompositeMap(*s_Map);
  const std::string h5 = (m_Directory / "FoldoverFree.h5").string();
  WriteTransform(transform, h5);
  const std::string in = (m_Directory / "in.csv").string();
  const std::string out = (m_Directory / "out.csv").string();
  const std::string back = (m_Directory / "back.csv").string();
  const foldfree::LandmarkSet input = TestPoints();
  foldfree::WriteLandmarkSet(in, input);
  CommandRun run = RunTransformPoints({ "-t", h5, "-p", in, "-o", out });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(run.Out.find("FoldoverFreeRBFTransform_double_3_3"), std::string::npos) << run.Out;
  const foldfree::LandmarkSet mapped = foldfree::ReadLandmarkSet(out);
  for (Eigen::Index r = 0; r < input.Points.rows(); ++r)
  {
    EXPECT_LT((mapped.Points.row(r).transpose() - Forward(*s_Map, input.Points.row(r).transpose())).norm(), 1e-9)
      << "point " << r;
  }
  run = RunTransformPoints({ "-t", h5, "-p", out, "-o", back, "--inverse" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_LT((foldfree::ReadLandmarkSet(back).Points - input.Points).cwiseAbs().maxCoeff(), 1e-8);
}

} // namespace
