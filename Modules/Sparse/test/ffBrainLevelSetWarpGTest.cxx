// The brain of Colin27 (ch2bet.nii.gz, Debian mricron-data) as a narrow-band level set: warped as a sparse grid, it
// equals the dense ITK warp (FoldoverFreeLandmarkWarpImageFilter) of the same signed distance volume on the band, no
// active voxel folds, and renormalization keeps the zero level where the dense warp puts it.
#include "ffSparseGridWarp.h"
#include "itkVDBGridConversion.h"

#include "ffTestingHelpers.h"

#include "itkBinaryThresholdImageFilter.h"
#include "itkDiscreteGaussianImageFilter.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageRegionIterator.h"
#include "itkShrinkImageFilter.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <openvdb/tools/LevelSetRebuild.h>

#include <gtest/gtest.h>

#include <random>

namespace
{
using FloatImageType = itk::Image<float, 3>;
using MaskImageType = itk::Image<unsigned char, 3>;
using PointType = FloatImageType::PointType;
using foldfree::PointMatrix;

// Signed distance (mm, negative inside) of the brain mask at 2 mm (every second voxel): ch2bet > 0 smoothed with a
// 2 mm Gaussian and cut at one half, which drops speckle and one-voxel sheets a surface cannot represent.
FloatImageType::Pointer
BrainDistance(const std::string & path)
{
  auto reader = itk::ImageFileReader<FloatImageType>::New();
  reader->SetFileName(path);
  auto brain = itk::BinaryThresholdImageFilter<FloatImageType, FloatImageType>::New();
  brain->SetInput(reader->GetOutput());
  brain->SetLowerThreshold(0.5f);
  brain->SetInsideValue(1.0f);
  brain->SetOutsideValue(0.0f);
  auto smooth = itk::DiscreteGaussianImageFilter<FloatImageType, FloatImageType>::New();
  smooth->SetInput(brain->GetOutput());
  smooth->SetVariance(4.0);
  smooth->SetUseImageSpacing(true);
  auto threshold = itk::BinaryThresholdImageFilter<FloatImageType, MaskImageType>::New();
  threshold->SetInput(smooth->GetOutput());
  threshold->SetLowerThreshold(0.5f);
  threshold->SetInsideValue(1);
  threshold->SetOutsideValue(0);
  auto shrink = itk::ShrinkImageFilter<MaskImageType, MaskImageType>::New();
  shrink->SetInput(threshold->GetOutput());
  shrink->SetShrinkFactors(2);
  shrink->Update();
  // The brain stem leaves the box at the bottom: cleared 5 voxels deep at every face so that the surface and its band
  // close inside the box the dense warp works on.
  MaskImageType::Pointer mask = shrink->GetOutput();
  const auto region = mask->GetLargestPossibleRegion();
  for (itk::ImageRegionIteratorWithIndex<MaskImageType> it(mask, region); !it.IsAtEnd(); ++it)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      const auto i = it.GetIndex()[d] - region.GetIndex(d);
      if (i < 5 || i >= itk::IndexValueType(region.GetSize(d)) - 5)
      {
        it.Set(0);
      }
    }
  }
  auto distance = itk::SignedMaurerDistanceMapImageFilter<MaskImageType, FloatImageType>::New();
  distance->SetInput(mask);
  distance->SetUseImageSpacing(true);
  distance->SetSquaredDistance(false);
  distance->SetInsideIsPositive(false);
  distance->Update();
  // Maurer's distance is 0 at the mask's outermost voxels and one spacing at the first outside ones: shifted by half
  // a voxel, the surface lies between them (a one-voxel-thin part keeps a negative inside).
  FloatImageType::Pointer shifted = distance->GetOutput();
  const float half = 0.5f * float(shifted->GetSpacing()[0]);
  for (itk::ImageRegionIterator<FloatImageType> it(shifted, shifted->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(it.Get() - half);
  }
  return shifted;
}

// `count` points of the brain's surface (|distance| < 1 mm) spread over it, pushed by up to `push` mm in seeded
// random directions, and the 8 corners of the box held: the dense and the sparse warp get the same landmarks.
void
SurfaceLandmarks(const FloatImageType * distance,
                 int count,
                 double push,
                 PointMatrix<3> & fixed,
                 PointMatrix<3> & moving)
{
  std::vector<PointType> surface;
  for (itk::ImageRegionConstIteratorWithIndex<FloatImageType> it(distance, distance->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    if (std::abs(it.Get()) < 1.0f)
    {
      PointType p;
      distance->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      surface.push_back(p);
    }
  }
  std::mt19937 random(20261214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<PointType> chosen;
  // Farthest-point choice: landmarks spread over the whole surface, never close together.
  chosen.push_back(surface[surface.size() / 2]);
  while (int(chosen.size()) < count)
  {
    double best = -1.0;
    std::size_t bestIndex = 0;
    for (std::size_t k = 0; k < surface.size(); k += 7)
    {
      double nearest = 1e300;
      for (const PointType & c : chosen)
      {
        nearest = std::min(nearest, surface[k].EuclideanDistanceTo(c));
      }
      if (nearest > best)
      {
        best = nearest;
        bestIndex = k;
      }
    }
    chosen.push_back(surface[bestIndex]);
  }
  const auto region = distance->GetLargestPossibleRegion();
  fixed.resize(count + 8, 3);
  moving.resize(count + 8, 3);
  for (int k = 0; k < count; ++k)
  {
    Eigen::RowVector3d direction(unit(random), unit(random), unit(random));
    direction.normalize();
    for (int d = 0; d < 3; ++d)
    {
      fixed(k, d) = chosen[std::size_t(k)][d];
    }
    moving.row(k) = fixed.row(k) + push * direction;
  }
  for (int c = 0; c < 8; ++c)
  {
    itk::Index<3> corner;
    for (unsigned int d = 0; d < 3; ++d)
    {
      corner[d] = region.GetIndex(d) + ((c >> d) & 1 ? itk::IndexValueType(region.GetSize(d)) - 1 : 0);
    }
    PointType p;
    distance->TransformIndexToPhysicalPoint(corner, p);
    for (unsigned int d = 0; d < 3; ++d)
    {
      fixed(count + c, d) = moving(count + c, d) = p[d];
    }
  }
}

struct Comparison
{
  std::size_t Voxels{ 0 };
  std::size_t OutsideTheBox{ 0 };
  double LargestDifference{ 0.0 };
  double MeanDifference{ 0.0 };
};

// The sparse result against the dense image at every active voxel of the sparse grid (same index space).
Comparison
CompareOnBand(const openvdb::FloatGrid & sparse, const FloatImageType * dense, double nearZero = -1.0)
{
  Comparison comparison;
  double sum = 0.0;
  for (auto value = sparse.cbeginValueOn(); value; ++value)
  {
    const openvdb::Coord c = value.getCoord();
    itk::Index<3> index;
    index[0] = c.x(), index[1] = c.y(), index[2] = c.z();
    if (!dense->GetLargestPossibleRegion().IsInside(index))
    {
      ++comparison.OutsideTheBox;
      continue;
    }
    const double denseValue = dense->GetPixel(index);
    if (nearZero > 0.0 && std::abs(denseValue) > nearZero)
    {
      continue;
    }
    const double difference = std::abs(double(*value) - denseValue);
    comparison.LargestDifference = std::max(comparison.LargestDifference, difference);
    sum += difference;
    ++comparison.Voxels;
  }
  comparison.MeanDifference = comparison.Voxels ? sum / double(comparison.Voxels) : 0.0;
  return comparison;
}

class BrainLevelSetWarp : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    const std::string path = foldfree::testing::PackageFile("mricron-data", "ch2bet.nii.gz");
    if (path.empty())
    {
      return;
    }
    s_Maurer = BrainDistance(path);
    s_Converted = itk::ImageToVDBLevelSet<openvdb::FloatGrid>(s_Maurer.GetPointer(), 3.0);
    // Maurer's distances run between voxel centres, not to the surface between them: rebuilt into a true signed
    // distance first, so that renormalizing after the warp has something exact to keep.
    s_LevelSet = openvdb::tools::levelSetRebuild(*s_Converted, 0.0f, 3.0f);
    // The dense volume the ITK filter warps: that level set on the whole box, +-background off the band.
    s_Distance = FloatImageType::New();
    s_Distance->CopyInformation(s_Maurer);
    s_Distance->SetRegions(s_Maurer->GetLargestPossibleRegion());
    s_Distance->Allocate();
    auto accessor = s_LevelSet->getConstAccessor();
    for (itk::ImageRegionIteratorWithIndex<FloatImageType> it(s_Distance, s_Distance->GetBufferedRegion());
         !it.IsAtEnd();
         ++it)
    {
      const auto index = it.GetIndex();
      it.Set(accessor.getValue(openvdb::Coord{ int(index[0]), int(index[1]), int(index[2]) }));
    }
  }

  static void
  TearDownTestSuite()
  {
    s_Maurer = nullptr;
    s_Distance = nullptr;
    s_Converted = nullptr;
    s_LevelSet = nullptr;
  }

  void
  SetUp() override
  {
    if (!s_Maurer)
    {
      GTEST_SKIP() << "Debian package mricron-data (ch2bet.nii.gz) is not installed";
    }
  }

  // The dense ITK warp of the distance volume onto the same landmarks.
  static FloatImageType::Pointer
  DenseWarp(const PointMatrix<3> & fixed, const PointMatrix<3> & moving, std::vector<double> & steps)
  {
    using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<FloatImageType, FloatImageType, float>;
    auto filter = FilterType::New();
    filter->SetMovingImage(s_Distance);
    FilterType::LandmarkContainer fixedPoints(std::size_t(fixed.rows()));
    FilterType::LandmarkContainer movingPoints(std::size_t(moving.rows()));
    for (Eigen::Index k = 0; k < fixed.rows(); ++k)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        fixedPoints[std::size_t(k)][d] = fixed(k, d);
        movingPoints[std::size_t(k)][d] = moving(k, d);
      }
    }
    filter->SetFixedLandmarks(fixedPoints);
    filter->SetMovingLandmarks(movingPoints);
    filter->SetDefaultPixelValue(100.0f);
    // The sparse warp checks its candidate voxels as samples (wave 1): compare it with the dense warp that does the
    // same.
    auto options = filter->GetOptions();
    options.Certificate.Enabled = false;
    filter->SetOptions(options);
    filter->RepairDigitalFoldsOff();
    filter->Update();
    EXPECT_TRUE(filter->GetConverged()) << filter->GetStopReason();
    EXPECT_EQ(filter->GetFoldedVoxels(), 0u);
    for (const auto & record : filter->GetIterations())
    {
      steps.push_back(record.StepLength);
    }
    return filter->GetOutput();
  }

  static FloatImageType::Pointer s_Maurer;
  static FloatImageType::Pointer s_Distance;
  static openvdb::FloatGrid::Ptr s_Converted;
  static openvdb::FloatGrid::Ptr s_LevelSet;
};

FloatImageType::Pointer BrainLevelSetWarp::s_Maurer;
FloatImageType::Pointer BrainLevelSetWarp::s_Distance;
openvdb::FloatGrid::Ptr BrainLevelSetWarp::s_Converted;
openvdb::FloatGrid::Ptr BrainLevelSetWarp::s_LevelSet;

TEST_F(BrainLevelSetWarp, ConversionKeepsTheBandAndTheSides)
{
  // Active: exactly the voxels closer than 3 voxels (6 mm) to the surface; inactive ones keep their side.
  std::size_t band = 0;
  for (itk::ImageRegionConstIteratorWithIndex<FloatImageType> it(s_Maurer, s_Maurer->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    const openvdb::Coord c{ int(index[0]), int(index[1]), int(index[2]) };
    const bool inBand = std::abs(it.Get()) < 6.0f;
    band += inBand;
    ASSERT_EQ(s_Converted->tree().isValueOn(c), inBand) << index;
    const float value = s_Converted->tree().getValue(c);
    if (inBand)
    {
      ASSERT_EQ(value, it.Get());
    }
    else
    {
      ASSERT_EQ(value, it.Get() < 0.0f ? -6.0f : 6.0f) << index;
    }
  }
  EXPECT_EQ(std::size_t(s_Converted->activeVoxelCount()), band);
  EXPECT_EQ(s_Converted->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_FLOAT_EQ(s_Converted->background(), 6.0f);
}

TEST_F(BrainLevelSetWarp, SparseWarpEqualsTheDenseWarpOnTheBand)
{
  for (const auto & [count, push] : { std::pair<int, double>{ 16, 3.0 }, std::pair<int, double>{ 40, 10.0 } })
  {
    PointMatrix<3> fixed;
    PointMatrix<3> moving;
    SurfaceLandmarks(s_Distance, count, push, fixed, moving);
    std::vector<double> denseSteps;
    const FloatImageType::Pointer dense = DenseWarp(fixed, moving, denseSteps);

    foldfree::SparseWarpOptions options;
    options.RenormalizeLevelSet = false;
    const auto result = foldfree::WarpSparseGrid(*s_LevelSet, fixed, moving, options);
    ASSERT_TRUE(result.Converged) << result.StopReason;
    EXPECT_EQ(result.FoldedVoxels, 0u);
    EXPECT_EQ(result.UncoveredVoxels, 0u);
    EXPECT_GT(result.MinimumJacobianDeterminant, 0.0);
    const auto & sparse = static_cast<const openvdb::FloatGrid &>(*result.Output);
    for (auto det = result.JacobianDeterminant->cbeginValueOn(); det; ++det)
    {
      ASSERT_GT(*det, 0.0f);
    }
    // Where the band has room for the interpolation stencil: the dense warp reads distances beyond the band there.
    const Comparison band = CompareOnBand(sparse, dense, 2.5);
    std::cout << "push " << push << " mm: dense " << s_Distance->GetLargestPossibleRegion().GetNumberOfPixels()
              << " voxels, " << denseSteps.size() << " iterations; sparse " << result.InputActiveVoxels << " -> "
              << result.OutputActiveVoxels << " active, " << result.CandidateVoxels << " candidates, "
              << result.Iterations.size() << " iterations, " << result.RegionRounds << " rounds; band difference max "
              << band.LargestDifference << " mm, mean " << band.MeanDifference << " mm over " << band.Voxels
              << " voxels (" << band.OutsideTheBox << " active voxels moved beyond the dense box)\n";
    ASSERT_GT(band.Voxels, 50000u);
    bool sameSteps = denseSteps.size() == result.Iterations.size();
    for (std::size_t k = 0; sameSteps && k < denseSteps.size(); ++k)
    {
      sameSteps = std::abs(denseSteps[k] - result.Iterations[k].StepLength) < 1e-12;
    }
    if (sameSteps)
    {
      // The same step lengths (here the bound is set at the landmarks, or delta = 1): the same composite map, so the
      // same values up to float rounding.
      EXPECT_LT(band.LargestDifference, 1e-4);
    }
    else
    {
      // Step lengths are minima over different samples (every voxel of the box vs the band's candidates): two maps
      // that meet the same landmarks along slightly different paths. Well under the 2 mm voxel.
      EXPECT_LT(band.LargestDifference, 0.2);
      EXPECT_LT(band.MeanDifference, 0.02);
    }

    // Renormalized: the zero level stays where the dense warp has it: near the surface within a quarter of the 2 mm
    // voxel everywhere and a fortieth on average, and on the same side wherever the dense value is a voxel from zero.
    options.RenormalizeLevelSet = true;
    const auto renormalized = foldfree::WarpSparseGrid(*s_LevelSet, fixed, moving, options);
    ASSERT_TRUE(renormalized.LevelSetRenormalized);
    EXPECT_EQ(renormalized.UncoveredVoxels, 0u);
    EXPECT_EQ(renormalized.FoldedVoxels, 0u);
    const auto & rebuilt = static_cast<const openvdb::FloatGrid &>(*renormalized.Output);
    const Comparison surface = CompareOnBand(rebuilt, dense, 0.5);
    std::cout << "  renormalized: " << renormalized.OutputActiveVoxels << " active, " << renormalized.RegionRounds
              << " rounds; near the surface max " << surface.LargestDifference << " mm, mean " << surface.MeanDifference
              << " mm over " << surface.Voxels << " voxels\n";
    EXPECT_GT(surface.Voxels, 5000u);
    EXPECT_LT(surface.MeanDifference, 0.05);
    EXPECT_LT(surface.LargestDifference, 1.0);
    std::size_t compared = 0;
    std::size_t otherSide = 0;
    for (auto value = rebuilt.cbeginValueOn(); value; ++value)
    {
      const openvdb::Coord c = value.getCoord();
      itk::Index<3> index;
      index[0] = c.x(), index[1] = c.y(), index[2] = c.z();
      if (dense->GetLargestPossibleRegion().IsInside(index) && std::abs(dense->GetPixel(index)) > 2.0f)
      {
        ++compared;
        otherSide += (*value < 0.0f) != (dense->GetPixel(index) < 0.0f);
      }
    }
    std::cout << "  sides: " << otherSide << " of " << compared
              << " voxels more than a voxel from the surface differ\n";
    EXPECT_GT(compared, 10000u);
    EXPECT_EQ(otherSide, 0u);
  }
}

} // namespace
