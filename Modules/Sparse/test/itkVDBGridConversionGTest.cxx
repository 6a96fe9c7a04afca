// ITK <-> OpenVDB: values and world coordinates survive the round trip, and .vdb files keep grids as they were.
#include "itkVDBGridConversion.h"

#include "ffInputError.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace
{
namespace fs = std::filesystem;
using FloatImageType = itk::Image<float, 3>;
using LabelImageType = itk::Image<int, 3>;

// A 20 x 24 x 18 grid, spacing (0.7, 0.9, 1.3), Colin27's axis flips and a 20-degree rotation about z, a non-zero
// origin and start index: nothing about the geometry is the identity.
template <typename TImage>
typename TImage::Pointer
MakeImage(const std::function<typename TImage::PixelType(const typename TImage::PointType &)> & f)
{
  auto image = TImage::New();
  typename TImage::IndexType start;
  start[0] = 3, start[1] = -2, start[2] = 5;
  typename TImage::SizeType size;
  size[0] = 20, size[1] = 24, size[2] = 18;
  image->SetRegions(typename TImage::RegionType(start, size));
  typename TImage::SpacingType spacing;
  spacing[0] = 0.7, spacing[1] = 0.9, spacing[2] = 1.3;
  image->SetSpacing(spacing);
  typename TImage::PointType origin;
  origin[0] = 12.5, origin[1] = -7.25, origin[2] = 30.0;
  image->SetOrigin(origin);
  const double angle = 20.0 * M_PI / 180.0;
  typename TImage::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = -std::cos(angle), direction(0, 1) = std::sin(angle);
  direction(1, 0) = -std::sin(angle), direction(1, 1) = -std::cos(angle);
  image->SetDirection(direction);
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    typename TImage::PointType point;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    it.Set(f(point));
  }
  return image;
}

// A fog-volume-like ball: density 1 - r / 6 inside radius 6 about the grid's centre, 0 outside.
FloatImageType::Pointer
BallImage(FloatImageType::PointType & centre)
{
  auto probe = MakeImage<FloatImageType>([](const FloatImageType::PointType &) { return 0.0f; });
  itk::ContinuousIndex<double, 3> middle;
  for (unsigned int d = 0; d < 3; ++d)
  {
    middle[d] =
      probe->GetLargestPossibleRegion().GetIndex(d) + 0.5 * (probe->GetLargestPossibleRegion().GetSize(d) - 1);
  }
  probe->TransformContinuousIndexToPhysicalPoint(middle, centre);
  const FloatImageType::PointType c = centre;
  return MakeImage<FloatImageType>(
    [c](const FloatImageType::PointType & p)
    {
      const double r = p.EuclideanDistanceTo(c);
      return r < 6.0 ? static_cast<float>(1.0 - r / 6.0) : 0.0f;
    });
}

TEST(VDBGridConversion, WorldCoordinatesOfEveryVoxelAreITKsPhysicalPoints)
{
  FloatImageType::PointType centre;
  const FloatImageType::Pointer image = BallImage(centre);
  const openvdb::FloatGrid::Ptr grid = itk::ImageToVDBGrid<openvdb::FloatGrid>(image.GetPointer(), 0.0f);
  double largest = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<FloatImageType> it(image, image->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    FloatImageType::PointType point;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    const auto index = it.GetIndex();
    const openvdb::Vec3d world = grid->indexToWorld(openvdb::Coord(int(index[0]), int(index[1]), int(index[2])));
    for (unsigned int d = 0; d < 3; ++d)
    {
      largest = std::max(largest, std::abs(world[d] - point[d]));
    }
  }
  EXPECT_LT(largest, 1e-9);
  // And back: the ball's centre in world space is the continuous index ITK gives it.
  const openvdb::Vec3d index = grid->worldToIndex(openvdb::Vec3d(centre[0], centre[1], centre[2]));
  itk::ContinuousIndex<double, 3> expected;
  image->TransformPhysicalPointToContinuousIndex(centre, expected);
  for (unsigned int d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(index[d], expected[d], 1e-9);
  }
}

TEST(VDBGridConversion, FloatRoundTripKeepsValuesAndGeometry)
{
  FloatImageType::PointType centre;
  const FloatImageType::Pointer image = BallImage(centre);
  const openvdb::FloatGrid::Ptr grid =
    itk::ImageToVDBGrid<openvdb::FloatGrid>(image.GetPointer(), 0.0f, 0.0f, openvdb::GRID_FOG_VOLUME);
  // Active voxels: exactly the non-zero ones.
  std::size_t nonZero = 0;
  for (itk::ImageRegionConstIteratorWithIndex<FloatImageType> it(image, image->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    nonZero += it.Get() != 0.0f ? 1 : 0;
  }
  EXPECT_EQ(grid->activeVoxelCount(), nonZero);
  EXPECT_GT(nonZero, 100u);
  EXPECT_EQ(grid->getGridClass(), openvdb::GRID_FOG_VOLUME);

  const FloatImageType::Pointer back = itk::VDBGridToImage<FloatImageType>(*grid, "ball");
  // The image covers the active bounding box; every voxel has the original's value at the same physical point.
  for (itk::ImageRegionConstIteratorWithIndex<FloatImageType> it(back, back->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    FloatImageType::PointType point;
    back->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    FloatImageType::PointType original;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), original);
    ASSERT_LT(point.EuclideanDistanceTo(original), 1e-9);
    ASSERT_EQ(it.Get(), image->GetPixel(it.GetIndex()));
  }
  for (unsigned int d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(back->GetSpacing()[d], image->GetSpacing()[d], 1e-12);
    EXPECT_NEAR(back->GetOrigin()[d], image->GetOrigin()[d], 1e-9);
    for (unsigned int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(back->GetDirection()(d, c), image->GetDirection()(d, c), 1e-12);
    }
  }
}

TEST(VDBGridConversion, LabelGridRoundTripThroughAFile)
{
  // Labels 0 (background), 1 in a slab, 7 in a smaller slab: integer grid, every label kept.
  const LabelImageType::Pointer labels = MakeImage<LabelImageType>(
    [](const LabelImageType::PointType & p)
    {
      if (p[2] > 40.0 && p[2] < 45.0)
      {
        return p[0] < 5.0 ? 7 : 1;
      }
      return 0;
    });
  const openvdb::Int32Grid::Ptr grid = itk::ImageToVDBGrid<openvdb::Int32Grid>(labels.GetPointer(), 0);
  grid->setName("labels");
  const fs::path directory = foldfree::testing::TestOutputDirectory("VDBGridConversion_Labels");
  const std::string path = (directory / "labels.vdb").string();
  foldfree::WriteVDBGrids(path, { grid });

  const std::vector<foldfree::VDBGridInformation> listed = foldfree::ListVDBGrids(path);
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0].Name, "labels");

  // The same file cut short: OpenVDB's reader asked for gigabytes (and sometimes hung) on the first 64 bytes.
  std::ifstream whole(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(whole)), std::istreambuf_iterator<char>());
  for (const std::size_t keep : { std::size_t(64), std::size_t(8), bytes.size() / 2, bytes.size() - 1 })
  {
    const std::string cut = (directory / "cut.vdb").string();
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    try
    {
      foldfree::ListVDBGrids(cut);
      ADD_FAILURE() << "a file cut to " << keep << " of " << bytes.size() << " bytes was read";
    }
    catch (const foldfree::InputError & error)
    {
      EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos) << keep << ": " << error.what();
    }
    fs::remove(cut);
  }
  EXPECT_EQ(listed[0].Type, openvdb::Int32Grid::gridType());
  EXPECT_EQ(listed[0].ActiveVoxels, static_cast<long long>(grid->activeVoxelCount()));

  const auto read = openvdb::gridPtrCast<openvdb::Int32Grid>(foldfree::ReadVDBGrid(path));
  ASSERT_TRUE(read);
  const LabelImageType::Pointer back = itk::VDBGridToImage<LabelImageType>(*read, path);
  std::size_t sevens = 0;
  for (itk::ImageRegionConstIteratorWithIndex<LabelImageType> it(back, back->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    ASSERT_EQ(it.Get(), labels->GetPixel(it.GetIndex()));
    sevens += it.Get() == 7 ? 1 : 0;
  }
  EXPECT_GT(sevens, 0u);
  // The file keeps the transform exactly.
  EXPECT_TRUE(read->transform() == grid->transform());
  // No temporary file is left beside the written one.
  EXPECT_EQ(std::distance(fs::directory_iterator(directory), fs::directory_iterator()), 1);
}

TEST(VDBFile, BadInputNamesTheFileAndTheGrid)
{
  const fs::path directory = foldfree::testing::TestOutputDirectory("VDBFile_BadInput");
  const auto message = [](const std::function<void()> & action)
  {
    try
    {
      action();
    }
    catch (const foldfree::InputError & error)
    {
      return std::string(error.what());
    }
    return std::string();
  };
  const std::string missing = (directory / "absent.vdb").string();
  EXPECT_NE(message([&] { foldfree::ReadVDBGrid(missing); }).find(missing), std::string::npos);
  const std::string text = (directory / "text.vdb").string();
  std::ofstream(text) << "not a vdb file\n";
  EXPECT_NE(message([&] { foldfree::ListVDBGrids(text); }).find("not a readable OpenVDB file"), std::string::npos);

  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->getAccessor().setValue(openvdb::Coord(1, 2, 3), 1.0f);
  const std::string path = (directory / "one.vdb").string();
  foldfree::WriteVDBGrids(path, { grid });
  const std::string wrongName = message([&] { foldfree::ReadVDBGrid(path, "sdf"); });
  EXPECT_NE(wrongName.find("'sdf'"), std::string::npos) << wrongName;
  EXPECT_NE(wrongName.find("'density'"), std::string::npos) << wrongName;
  EXPECT_NE(message([&] { foldfree::WriteVDBGrids((directory / "one.nii").string(), { grid }); }).find(".vdb"),
            std::string::npos);
  EXPECT_NE(message([&] { foldfree::WriteVDBGrids((directory / "missing" / "a.vdb").string(), { grid }); })
              .find("does not exist"),
            std::string::npos);
  const auto empty = openvdb::FloatGrid::create(0.0f);
  EXPECT_NE(message([&] { itk::VDBGridToImage<FloatImageType>(*empty, "empty"); }).find("no active voxels"),
            std::string::npos);
}

} // namespace
