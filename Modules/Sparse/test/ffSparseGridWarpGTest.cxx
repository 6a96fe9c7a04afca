// Warping sparse grids: exact results for maps known in closed form, the output region checked against a brute-force
// scan of the whole box, det J at every active voxel against the map's own chain rule, and bad input.
#include "ffSparseGridWarp.h"

#include "ffInputError.h"

#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using foldfree::PointMatrix;
using openvdb::Coord;
using openvdb::Vec3d;

// A 20-degree rotation about z, anisotropic spacing and an offset origin: nothing about the index-to-world
// transform is the identity.
openvdb::math::Transform::Ptr
TiltedTransform(const Vec3d & spacing)
{
  openvdb::Mat3d direction = openvdb::math::rotation<openvdb::Mat3d>(openvdb::math::Z_AXIS, 20.0 * M_PI / 180.0);
  return foldfree::LinearTransformFromGeometry(Vec3d(12.5, -7.25, 30.0), spacing, direction);
}

// A fog ball: density 1 - r / radius inside, 0 outside (inactive), in index space around `centre`.
openvdb::FloatGrid::Ptr
FogBall(const Vec3d & centre, double radius, const openvdb::math::Transform::Ptr & transform)
{
  foldfree::InitializeOpenVDB();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(transform);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->setName("density");
  auto accessor = grid->getAccessor();
  const int r = int(std::ceil(radius)) + 1;
  for (int k = -r; k <= r; ++k)
  {
    for (int j = -r; j <= r; ++j)
    {
      for (int i = -r; i <= r; ++i)
      {
        const Coord c = Coord::round(centre) + Coord(i, j, k);
        const double distance = (c.asVec3d() - centre).length();
        if (distance < radius)
        {
          accessor.setValue(c, float(1.0 - distance / radius));
        }
      }
    }
  }
  return grid;
}

PointMatrix<3>
WorldPoints(const openvdb::math::Transform & transform, const std::vector<Vec3d> & indices)
{
  PointMatrix<3> points(Eigen::Index(indices.size()), 3);
  for (std::size_t k = 0; k < indices.size(); ++k)
  {
    const Vec3d world = transform.indexToWorld(indices[k]);
    points.row(Eigen::Index(k)) << world[0], world[1], world[2];
  }
  return points;
}

// Landmarks around and on a ball of radius ~12 voxels at `centre` (index space), the ones on one side pushed by
// `push` voxels along +x and the others held: several steps with delta < 1 when the push is large.
void
PushLandmarks(const openvdb::math::Transform & transform,
              const Vec3d & centre,
              double push,
              PointMatrix<3> & fixed,
              PointMatrix<3> & moving)
{
  std::vector<Vec3d> source;
  std::vector<Vec3d> target;
  const double far = 22.0;
  for (int sx : { -1, 1 })
  {
    for (int sy : { -1, 1 })
    {
      for (int sz : { -1, 1 })
      {
        source.push_back(centre + Vec3d(sx * far, sy * far, sz * far));
        target.push_back(source.back());
      }
    }
  }
  source.push_back(centre + Vec3d(10.0, 0.0, 0.0));
  target.push_back(source.back() + Vec3d(push, 0.0, 0.0));
  source.push_back(centre + Vec3d(0.0, 10.0, 3.0));
  target.push_back(source.back() + Vec3d(0.3 * push, -0.5 * push, 0.0));
  source.push_back(centre + Vec3d(-4.0, -3.0, 9.0));
  target.push_back(source.back() + Vec3d(-0.4 * push, 0.0, 0.4 * push));
  fixed = WorldPoints(transform, source);
  moving = WorldPoints(transform, target);
}

// The semantics WarpSparseGrid promises, written out independently: the output voxel at x is active when a
// trilinear stencil voxel with weight above 1e-6 at T(x) is active in the input.
bool
TouchesActive(const openvdb::FloatGrid & input, const Vec3d & p, float & value)
{
  const Coord base(int(std::floor(p[0])), int(std::floor(p[1])), int(std::floor(p[2])));
  bool touches = false;
  double sum = 0.0;
  for (int dz = 0; dz < 2; ++dz)
  {
    for (int dy = 0; dy < 2; ++dy)
    {
      for (int dx = 0; dx < 2; ++dx)
      {
        const double w = (dx ? p[0] - base[0] : 1.0 - (p[0] - base[0])) *
                         (dy ? p[1] - base[1] : 1.0 - (p[1] - base[1])) *
                         (dz ? p[2] - base[2] : 1.0 - (p[2] - base[2]));
        const Coord c = base.offsetBy(dx, dy, dz);
        sum += w * double(input.tree().getValue(c));
        touches = touches || (w > 1e-6 && input.tree().isValueOn(c));
      }
    }
  }
  value = float(sum);
  return touches;
}

TEST(SparseGridWarp, TranslationByWholeVoxelsShiftsTheGridExactly)
{
  // Every landmark moved by the same vector: the RBF's affine part reproduces it and its radial part vanishes, so
  // T(x) = x + t exactly and output(i) = input(i + t) voxel for voxel.
  const auto transform = TiltedTransform(Vec3d(0.8, 1.1, 1.3));
  const Vec3d centre(40.0, -12.0, 7.0);
  const auto input = FogBall(centre, 9.5, transform);
  const Coord shift(3, -2, 5);
  std::vector<Vec3d> source{ centre + Vec3d(-15, -15, -15), centre + Vec3d(15, -15, -15), centre + Vec3d(-15, 15, -15),
                             centre + Vec3d(-15, -15, 15),  centre + Vec3d(15, 15, 15),   centre + Vec3d(2, 3, -4) };
  std::vector<Vec3d> target;
  for (const Vec3d & s : source)
  {
    target.push_back(s + shift.asVec3d());
  }
  const auto result =
    foldfree::WarpSparseGrid(*input, WorldPoints(*transform, source), WorldPoints(*transform, target));
  ASSERT_TRUE(result.Converged) << result.StopReason;
  const auto & output = static_cast<const openvdb::FloatGrid &>(*result.Output);
  EXPECT_EQ(output.activeVoxelCount(), input->activeVoxelCount());
  EXPECT_EQ(output.getName(), "density");
  EXPECT_EQ(output.getGridClass(), openvdb::GRID_FOG_VOLUME);
  EXPECT_EQ(result.UncoveredVoxels, 0u);
  double largest = 0.0;
  for (auto value = input->cbeginValueOn(); value; ++value)
  {
    const Coord shifted = value.getCoord() - shift;
    ASSERT_TRUE(output.tree().isValueOn(shifted)) << shifted;
    largest = std::max(largest, double(std::abs(output.tree().getValue(shifted) - *value)));
  }
  EXPECT_LT(largest, 1e-5);
  for (auto det = result.JacobianDeterminant->cbeginValueOn(); det; ++det)
  {
    ASSERT_NEAR(*det, 1.0f, 1e-5f);
  }
  EXPECT_EQ(result.JacobianDeterminant->activeVoxelCount(), output.activeVoxelCount());
}

TEST(SparseGridWarp, OutputRegionEqualsABruteForceScanOfTheWholeBox)
{
  const auto transform = TiltedTransform(Vec3d(1.0, 1.0, 1.0));
  const Vec3d centre(10.0, 20.0, -5.0);
  const auto input = FogBall(centre, 12.0, transform);
  PointMatrix<3> fixed;
  PointMatrix<3> moving;
  PushLandmarks(*transform, centre, 9.0, fixed, moving);
  foldfree::SparseWarpOptions options;
  options.ComputeDisplacement = true;
  const auto result = foldfree::WarpSparseGrid(*input, fixed, moving, options);
  ASSERT_TRUE(result.Converged) << result.StopReason;
  EXPECT_GT(result.Iterations.size(), 1u) << "the push should take several steps";
  EXPECT_EQ(result.UncoveredVoxels, 0u);
  EXPECT_EQ(result.FoldedVoxels, 0u);
  EXPECT_GT(result.MinimumJacobianDeterminant, 0.0);
  const auto & output = static_cast<const openvdb::FloatGrid &>(*result.Output);

  // Every voxel of a box well beyond both the input and the output: active exactly where the definition says.
  openvdb::CoordBBox box = output.evalActiveVoxelBoundingBox();
  box.expand(input->evalActiveVoxelBoundingBox());
  box.expand(8);
  std::vector<Coord> voxels;
  for (auto it = box.begin(); it; ++it)
  {
    voxels.push_back(*it);
  }
  PointMatrix<3> points(Eigen::Index(voxels.size()), 3);
  for (std::size_t k = 0; k < voxels.size(); ++k)
  {
    const Vec3d w = transform->indexToWorld(voxels[k]);
    points.row(Eigen::Index(k)) << w[0], w[1], w[2];
  }
  const PointMatrix<3> images = result.Map.TransformPoints(points);
  std::size_t expectedActive = 0;
  std::size_t mismatches = 0;
  double largestValueError = 0.0;
  for (std::size_t k = 0; k < voxels.size(); ++k)
  {
    float value = 0.0f;
    const Vec3d p = transform->worldToIndex(
      Vec3d(images(Eigen::Index(k), 0), images(Eigen::Index(k), 1), images(Eigen::Index(k), 2)));
    const bool active = TouchesActive(*input, p, value);
    expectedActive += active;
    mismatches += active != output.tree().isValueOn(voxels[k]);
    if (active)
    {
      largestValueError = std::max(largestValueError, double(std::abs(value - output.tree().getValue(voxels[k]))));
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(std::size_t(output.activeVoxelCount()), expectedActive);
  EXPECT_LT(largestValueError, 1e-6);
  std::cout << "fog ball: " << input->activeVoxelCount() << " input, " << output.activeVoxelCount() << " output, "
            << result.CandidateVoxels << " candidate voxels, " << result.RegionRounds << " rounds, "
            << result.Iterations.size() << " iterations, scanned " << voxels.size() << " voxels\n";

  // det J and the displacement at every active voxel: the map's own chain rule and images.
  std::vector<Vec3d> activeIndices;
  for (auto value = output.cbeginValueOn(); value; ++value)
  {
    activeIndices.push_back(value.getCoord().asVec3d());
  }
  const PointMatrix<3> activePoints = WorldPoints(*transform, activeIndices);
  const Eigen::VectorXd determinants = result.Map.JacobianDeterminants(activePoints);
  const PointMatrix<3> activeImages = result.Map.TransformPoints(activePoints);
  ASSERT_TRUE(result.Displacement);
  for (std::size_t k = 0; k < activeIndices.size(); ++k)
  {
    const Coord c = Coord::round(activeIndices[k]);
    ASSERT_TRUE(result.JacobianDeterminant->tree().isValueOn(c));
    const double det = result.JacobianDeterminant->tree().getValue(c);
    ASSERT_GT(det, 0.0);
    ASSERT_NEAR(det, determinants(Eigen::Index(k)), 1e-5 * determinants(Eigen::Index(k)));
    const openvdb::Vec3f u = result.Displacement->tree().getValue(c);
    for (int d = 0; d < 3; ++d)
    {
      ASSERT_NEAR(u[d], activeImages(Eigen::Index(k), d) - activePoints(Eigen::Index(k), d), 1e-4);
    }
  }
  // The landmarks themselves.
  for (Eigen::Index k = 0; k < fixed.rows(); ++k)
  {
    EXPECT_LT((result.Map.TransformPoint(fixed.row(k).transpose()) - moving.row(k).transpose()).norm(),
              result.Tolerance * 1.0001);
  }
}

TEST(SparseGridWarp, LabelGridsWithNearestKeepTheirLabels)
{
  const auto transform = TiltedTransform(Vec3d(1.0, 1.0, 1.0));
  const Vec3d centre(0.0, 0.0, 0.0);
  foldfree::InitializeOpenVDB();
  auto labels = openvdb::Int32Grid::create(0);
  labels->setTransform(transform);
  for (int k = -14; k <= 14; ++k)
  {
    for (int j = -14; j <= 14; ++j)
    {
      for (int i = -14; i <= 14; ++i)
      {
        const double r = Vec3d(i, j, k).length();
        if (r < 13.0)
        {
          labels->tree().setValue(Coord(i, j, k), r < 7.0 ? 7 : 42);
        }
      }
    }
  }
  PointMatrix<3> fixed;
  PointMatrix<3> moving;
  PushLandmarks(*transform, centre, 6.0, fixed, moving);
  foldfree::SparseWarpOptions options;
  options.Interpolation = foldfree::SparseInterpolation::Nearest;
  const auto result = foldfree::WarpSparseGrid(*labels, fixed, moving, options);
  ASSERT_TRUE(result.Converged);
  const auto & output = static_cast<const openvdb::Int32Grid &>(*result.Output);
  std::size_t inner = 0;
  for (auto value = output.cbeginValueOn(); value; ++value)
  {
    ASSERT_TRUE(*value == 7 || *value == 42) << *value;
    inner += *value == 7;
    // Nearest: the label of the voxel nearest T(x).
    const Vec3d w = transform->indexToWorld(value.getCoord());
    const auto image = result.Map.TransformPoint(Eigen::Vector3d(w[0], w[1], w[2]));
    const Coord nearest = Coord::round(transform->worldToIndex(Vec3d(image[0], image[1], image[2])));
    ASSERT_EQ(*value, labels->tree().getValue(nearest));
  }
  EXPECT_GT(inner, 500u);
  EXPECT_EQ(result.FoldedVoxels, 0u);
}

TEST(SparseGridWarp, LevelSetIsRenormalizedToASignedDistance)
{
  foldfree::InitializeOpenVDB();
  const float radius = 15.0f;
  auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(radius, openvdb::Vec3f(0.0f), 1.0f, 3.0f);
  sphere->setName("sphere");
  PointMatrix<3> fixed;
  PointMatrix<3> moving;
  PushLandmarks(sphere->transform(), Vec3d(0.0), 8.0, fixed, moving);
  for (const bool renormalize : { false, true })
  {
    foldfree::SparseWarpOptions options;
    options.RenormalizeLevelSet = renormalize;
    const auto result = foldfree::WarpSparseGrid(*sphere, fixed, moving, options);
    ASSERT_TRUE(result.Converged);
    EXPECT_EQ(result.LevelSetRenormalized, renormalize);
    EXPECT_EQ(result.UncoveredVoxels, 0u);
    const auto & output = static_cast<const openvdb::FloatGrid &>(*result.Output);
    EXPECT_EQ(output.getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_EQ(output.getName(), "sphere");
    // |grad phi| by central differences over the band's inner voxels: 1 for a distance, not where the map stretched.
    std::vector<double> errors;
    auto accessor = output.getConstAccessor();
    for (auto value = output.cbeginValueOn(); value; ++value)
    {
      if (std::abs(*value) > 1.0f)
      {
        continue;
      }
      const Coord c = value.getCoord();
      Vec3d gradient;
      for (int d = 0; d < 3; ++d)
      {
        Coord plus = c;
        Coord minus = c;
        plus[d] += 1;
        minus[d] -= 1;
        gradient[d] = 0.5 * (accessor.getValue(plus) - accessor.getValue(minus));
      }
      errors.push_back(std::abs(gradient.length() - 1.0));
    }
    ASSERT_GT(errors.size(), 1000u);
    std::sort(errors.begin(), errors.end());
    const double p90 = errors[errors.size() * 9 / 10];
    std::cout << (renormalize ? "renormalized" : "warped only") << ": 90th percentile of ||grad phi| - 1| = " << p90
              << " over " << errors.size() << " voxels\n";
    if (renormalize)
    {
      EXPECT_LT(p90, 0.05);
    }
    else
    {
      EXPECT_GT(p90, 0.1) << "the push should stretch the distance field";
    }
    // Inside stays inside: the warped centre region is negative.
    EXPECT_LT(accessor.getValue(Coord(0, 0, 0)), 0.0f);
  }
}

TEST(SparseGridWarp, BadInputIsRefusedWithAReason)
{
  foldfree::InitializeOpenVDB();
  const auto transform = TiltedTransform(Vec3d(1.0, 1.0, 1.0));
  PointMatrix<3> fixed;
  PointMatrix<3> moving;
  PushLandmarks(*transform, Vec3d(0.0), 4.0, fixed, moving);
  const auto expectError = [&](const openvdb::GridBase & grid,
                               const PointMatrix<3> & f,
                               const PointMatrix<3> & m,
                               const foldfree::SparseWarpOptions & options,
                               const std::string & part)
  {
    try
    {
      foldfree::WarpSparseGrid(grid, f, m, options);
      ADD_FAILURE() << "no error; expected one mentioning '" << part << "'";
    }
    catch (const foldfree::InputError & error)
    {
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
    }
  };
  auto vectors = openvdb::Vec3fGrid::create();
  vectors->setName("velocity");
  vectors->tree().setValue(Coord(0, 0, 0), openvdb::Vec3f(1.0f));
  expectError(*vectors, fixed, moving, {}, "velocity");
  auto empty = openvdb::FloatGrid::create(0.0f);
  expectError(*empty, fixed, moving, {}, "no active voxels");
  auto ball = FogBall(Vec3d(0.0), 10.0, transform);
  PointMatrix<3> far = moving;
  far.row(0) += Eigen::RowVector3d(500.0, 0.0, 0.0);
  expectError(*ball, fixed, far, {}, "RAS");
  auto labels = openvdb::Int32Grid::create(0);
  labels->setTransform(transform);
  labels->tree().setValue(Coord(0, 0, 0), 3);
  foldfree::SparseWarpOptions quadratic;
  quadratic.Interpolation = foldfree::SparseInterpolation::Quadratic;
  expectError(*labels, fixed, moving, quadratic, "quadratic");
  foldfree::SparseWarpOptions negative;
  negative.MarginVoxels = -1;
  expectError(*ball, fixed, moving, negative, "MarginVoxels");
  expectError(*ball, fixed, moving.topRows(3), {}, "");
}

} // namespace
