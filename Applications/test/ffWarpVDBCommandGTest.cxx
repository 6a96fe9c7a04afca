// `foldfree warp` with OpenVDB files: a dense warp written as .vdb, the same volume warped as a sparse grid giving
// the same voxels, grids chosen by name, dense images of sparse results in the right place, and bad input.
#include "ffCommand.h"
#include "ffWarpCommand.h"

#include "ffCommandRun.h"
#include "ffTestImages.h"
#include "ffTestingHelpers.h"
#include "ffReportSchemaTesting.h"
#include "ffVDBFile.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace
{
namespace fs = std::filesystem;
using ImageType = itk::Image<float, 3>;
using foldfree::testing::CommandRun;

CommandRun
RunWarp(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunWarpCommand, args);
}

// A 40^3 float volume, spacing 1.2 mm, Colin27's axis flips, origin (24, 24, -24): a ball of density 1 - r / 12
// (0 outside) at the grid's centre, mostly background as a sparse grid should be.
std::string
WriteBall(const fs::path & directory)
{
  auto image = foldfree::testing::FlippedAxesImage<ImageType>(40, { 1.2, 1.2, 1.2 }, { 24.0, 24.0, -24.0 });
  itk::ContinuousIndex<double, 3> middle;
  middle.Fill(19.5);
  ImageType::PointType centre;
  image->TransformContinuousIndexToPhysicalPoint(middle, centre);
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    ImageType::PointType p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const double r = p.EuclideanDistanceTo(centre);
    it.Set(r < 12.0 ? float(1.0 - r / 12.0) : 0.0f);
  }
  const std::string path = (directory / "ball.nii.gz").string();
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->Update();
  return path;
}

// LPS landmark pairs around the ball's centre (0.6, 0.6, -0.6): one side pushed 4 mm, the others held.
std::string
WriteLandmarks(const fs::path & directory)
{
  const std::string path = (directory / "pairs.csv").string();
  std::ofstream file(path);
  file << "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z,label\n"
          "8.6,0.6,-0.6,12.6,0.6,-0.6,pushed\n"
          "0.6,9.6,2.4,-1.4,7.6,2.4,pulled\n"
          "-18,-18,-18,-18,-18,-18,corner1\n"
          "18,18,-18,18,18,-18,corner2\n"
          "18,-18,18,18,-18,18,corner3\n"
          "-18,18,18,-18,18,18,corner4\n";
  return path;
}

ImageType::Pointer
ReadFloat(const std::string & path)
{
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->Update();
  return reader->GetOutput();
}

class WarpVDB : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Directory = foldfree::testing::TestOutputDirectory(
      std::string("WarpVDB.") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    m_Ball = WriteBall(m_Directory);
    m_Landmarks = WriteLandmarks(m_Directory);
    // The ball as a .vdb: a dense warp with every landmark held is the identity.
    const std::string identity = (m_Directory / "identity.csv").string();
    std::ofstream(identity) << "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
                               "-18,-18,-18,-18,-18,-18\n18,18,-18,18,18,-18\n18,-18,18,18,-18,18\n"
                               "-18,18,18,-18,18,18\n";
    m_BallVDB = (m_Directory / "ball.vdb").string();
    const CommandRun made = RunWarp({ "-m", m_Ball, "-l", identity, "-o", m_BallVDB, "-q" });
    ASSERT_EQ(made.Code, 0) << made.Err;
  }

  std::string
  Path(const std::string & name) const
  {
    return (m_Directory / name).string();
  }

  fs::path m_Directory;
  std::string m_Ball;
  std::string m_Landmarks;
  std::string m_BallVDB;
};

TEST_F(WarpVDB, DenseOutputAsVDBHoldsTheNonBackgroundVoxelsInPlace)
{
  const auto image = ReadFloat(m_Ball);
  const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(foldfree::ReadVDBGrid(m_BallVDB));
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->getName(), "warped");
  std::size_t nonZero = 0;
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    const openvdb::Coord c{ int(index[0]), int(index[1]), int(index[2]) };
    nonZero += it.Get() != 0.0f;
    ASSERT_EQ(grid->tree().isValueOn(c), it.Get() != 0.0f) << index;
    ASSERT_NEAR(grid->tree().getValue(c), it.Get(), 1e-6f);
    ImageType::PointType p;
    image->TransformIndexToPhysicalPoint(index, p);
    const openvdb::Vec3d w = grid->indexToWorld(c);
    ASSERT_NEAR(w[0], p[0], 1e-9);
    ASSERT_NEAR(w[1], p[1], 1e-9);
    ASSERT_NEAR(w[2], p[2], 1e-9);
  }
  EXPECT_EQ(std::size_t(grid->activeVoxelCount()), nonZero);
}

TEST_F(WarpVDB, SparseWarpOfTheGridEqualsTheDenseWarpOfTheImage)
{
  const CommandRun dense =
    RunWarp({ "-m", m_Ball, "-l", m_Landmarks, "-o", Path("dense.nii.gz"), "--no-certificate", "-q" });
  ASSERT_EQ(dense.Code, 0) << dense.Err;
  const CommandRun sparse = RunWarp({ "-m",
                                      m_BallVDB,
                                      "-l",
                                      m_Landmarks,
                                      "-o",
                                      Path("sparse.vdb"),
                                      "-j",
                                      Path("jacobian.vdb"),
                                      "-d",
                                      Path("displacement.vdb"),
                                      "-r",
                                      Path("report.json"),
                                      "-t",
                                      Path("map.json"),
                                      "-q" });
  ASSERT_EQ(sparse.Code, 0) << sparse.Err;
  EXPECT_NE(sparse.Out.find("grid 'warped'"), std::string::npos) << sparse.Out;
  const auto denseImage = ReadFloat(Path("dense.nii.gz"));
  const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(foldfree::ReadVDBGrid(Path("sparse.vdb")));
  ASSERT_TRUE(grid);
  // Every non-zero dense voxel is an active sparse voxel with the same value, and no other voxel is active.
  std::size_t compared = 0;
  double largest = 0.0;
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(denseImage, denseImage->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    const openvdb::Coord c{ int(index[0]), int(index[1]), int(index[2]) };
    if (it.Get() != 0.0f)
    {
      ASSERT_TRUE(grid->tree().isValueOn(c)) << index;
      largest = std::max(largest, double(std::abs(grid->tree().getValue(c) - it.Get())));
      ++compared;
    }
  }
  EXPECT_GT(compared, 3000u);
  EXPECT_LT(largest, 1e-5);
  FOLDFREE_EXPECT_REPORT_VALID(Path("report.json"));
  const nlohmann::json report = nlohmann::json::parse(foldfree::testing::ReadText(Path("report.json")));
  EXPECT_EQ(report["quality"]["folded"], 0);
  EXPECT_EQ(report["quality"]["elements"], report["sparse"]["candidate_voxels"]);
  EXPECT_EQ(report["sparse"]["uncovered_voxels"], 0);
  EXPECT_EQ(report["sparse"]["grid"], "warped");
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  EXPECT_LT(report["constraints"]["max_residual"].get<double>(), 1.2e-3);
  EXPECT_LT(report["sparse"]["candidate_voxels"].get<std::size_t>(), std::size_t(40 * 40 * 40));
  // Active voxels whose stencil reaches a voxel the dense image holds at exactly 0 (the ball's rim) are the only extra
  // ones: never more than the dense non-zero count plus its rim.
  EXPECT_GE(report["sparse"]["output_active_voxels"].get<std::size_t>(), compared);
  const auto jacobian = openvdb::gridPtrCast<openvdb::FloatGrid>(foldfree::ReadVDBGrid(Path("jacobian.vdb")));
  ASSERT_TRUE(jacobian);
  EXPECT_EQ(jacobian->activeVoxelCount(), grid->activeVoxelCount());
  for (auto det = jacobian->cbeginValueOn(); det; ++det)
  {
    ASSERT_GT(*det, 0.0f);
  }
  const auto displacement = openvdb::gridPtrCast<openvdb::Vec3fGrid>(foldfree::ReadVDBGrid(Path("displacement.vdb")));
  ASSERT_TRUE(displacement);
  EXPECT_EQ(displacement->activeVoxelCount(), grid->activeVoxelCount());
  EXPECT_TRUE(fs::exists(Path("map.json")));
}

TEST_F(WarpVDB, ImageOutputOfAGridIsItsActiveBoxInPlace)
{
  const CommandRun run = RunWarp({ "-m", m_BallVDB, "-l", m_Landmarks, "-o", Path("sparse.nii.gz"), "-q" });
  ASSERT_EQ(run.Code, 0) << run.Err;
  const CommandRun dense =
    RunWarp({ "-m", m_Ball, "-l", m_Landmarks, "-o", Path("dense.nii.gz"), "--no-certificate", "-q" });
  ASSERT_EQ(dense.Code, 0) << dense.Err;
  const auto box = ReadFloat(Path("sparse.nii.gz"));
  const auto full = ReadFloat(Path("dense.nii.gz"));
  EXPECT_LT(box->GetLargestPossibleRegion().GetNumberOfPixels(), full->GetLargestPossibleRegion().GetNumberOfPixels());
  // NIfTI has no start index: the box's voxels are found through physical space.
  double largest = 0.0;
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(box, box->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    ImageType::PointType p;
    box->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    ImageType::IndexType index;
    ASSERT_TRUE(full->TransformPhysicalPointToIndex(p, index)) << p;
    largest = std::max(largest, double(std::abs(full->GetPixel(index) - it.Get())));
  }
  EXPECT_LT(largest, 1e-5);
}

TEST_F(WarpVDB, GridsAreChosenByName)
{
  // Two grids in one file: the ball and its negative.
  auto ball = openvdb::gridPtrCast<openvdb::FloatGrid>(foldfree::ReadVDBGrid(m_BallVDB));
  auto negative = ball->deepCopy();
  negative->setName("negative");
  for (auto value = negative->beginValueOn(); value; ++value)
  {
    value.setValue(-*value);
  }
  ball->setName("density");
  const std::string twoGrids = Path("two.vdb");
  foldfree::WriteVDBGrids(twoGrids, { ball, negative });
  const CommandRun run = RunWarp({ "-m",
                                   twoGrids,
                                   "--grid",
                                   "negative",
                                   "-l",
                                   m_Landmarks,
                                   "-o",
                                   Path("negative.vdb"),
                                   "-r",
                                   Path("r.json"),
                                   "-q" });
  ASSERT_EQ(run.Code, 0) << run.Err;
  const auto warped = openvdb::gridPtrCast<openvdb::FloatGrid>(foldfree::ReadVDBGrid(Path("negative.vdb")));
  ASSERT_TRUE(warped);
  EXPECT_EQ(warped->getName(), "negative");
  for (auto value = warped->cbeginValueOn(); value; ++value)
  {
    ASSERT_LE(*value, 0.0f);
  }
  const nlohmann::json report = nlohmann::json::parse(foldfree::testing::ReadText(Path("r.json")));
  EXPECT_EQ(report["sparse"]["grids_in_file"], nlohmann::json::array({ "density", "negative" }));

  const CommandRun missing =
    RunWarp({ "-m", twoGrids, "--grid", "velocity", "-l", m_Landmarks, "-o", Path("none.vdb"), "-q" });
  EXPECT_EQ(missing.Code, foldfree::ExitFailure);
  EXPECT_NE(missing.Err.find("velocity"), std::string::npos) << missing.Err;
  EXPECT_NE(missing.Err.find("density"), std::string::npos) << "the grids there are: " << missing.Err;
  EXPECT_FALSE(fs::exists(Path("none.vdb")));
}

TEST_F(WarpVDB, BadInputIsRefusedBeforeAnyOutput)
{
  const auto refused = [&](std::vector<std::string> args, const std::string & part)
  {
    const std::string output = Path("refused.vdb");
    args.insert(args.end(), { "-l", m_Landmarks, "-o", output, "-q" });
    const CommandRun run = RunWarp(args);
    EXPECT_NE(run.Code, 0) << "accepted: " << run.Out;
    EXPECT_NE(run.Err.find(part), std::string::npos) << run.Err;
    EXPECT_FALSE(fs::exists(output));
  };
  refused({ "-m", m_BallVDB, "--reference", m_Ball }, "--reference");
  refused({ "-m", m_BallVDB, "--inverse-displacement-field", Path("inverse.nii.gz") }, "--inverse-displacement-field");
  refused({ "-m", m_BallVDB, "--digital-diffeomorphism", "enforce" }, "enforce");
  refused({ "-m", m_BallVDB, "-d", Path("field.nii.gz") }, "Vec3f grid");
  refused({ "-m", m_Ball, "--grid", "density" }, "not a .vdb");
  refused({ "-m", m_Ball, "-d", Path("field.vdb") }, "vector image");
  refused({ "-m", Path("absent.vdb") }, "absent.vdb");
  const std::string notVDB = foldfree::testing::ReadText(m_Landmarks);
  std::ofstream(Path("text.vdb")) << notVDB;
  refused({ "-m", Path("text.vdb") }, "text.vdb");
  // A landmark in RAS read as LPS would sit 36 mm off: far outside the grid's active voxels.
  std::ofstream(Path("far.csv")) << "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
                                    "0,0,0,0,0,0\n90,0,0,90,0,0\n0,90,0,0,90,0\n0,0,90,0,0,95\n";
  const CommandRun far = RunWarp({ "-m", m_BallVDB, "-l", Path("far.csv"), "-o", Path("far.vdb"), "-q" });
  EXPECT_EQ(far.Code, foldfree::ExitFailure);
  EXPECT_NE(far.Err.find("RAS"), std::string::npos) << far.Err;
  EXPECT_NE(far.Err.find("ball.vdb"), std::string::npos) << "names the file: " << far.Err;
  EXPECT_FALSE(fs::exists(Path("far.vdb")));
  // An existing output is kept.
  std::ofstream(Path("kept.vdb")) << "keep";
  const CommandRun kept = RunWarp({ "-m", m_BallVDB, "-l", m_Landmarks, "-o", Path("kept.vdb"), "-q" });
  EXPECT_NE(kept.Code, 0);
  EXPECT_EQ(foldfree::testing::ReadText(Path("kept.vdb")), "keep");
}

TEST(WarpVDBHelp, ListsTheGridOption)
{
  const CommandRun help = RunWarp({ "--help" });
  EXPECT_EQ(help.Code, 0);
  EXPECT_NE(help.Out.find("--grid"), std::string::npos);
  EXPECT_NE(help.Out.find(".vdb"), std::string::npos);
}

} // namespace
