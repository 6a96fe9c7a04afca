#include "ffVolumeSurface.h"
#include "ffInputError.h"
#include "ffSurfaceChecks.h"

#include "ffSurfaceTestCases.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace
{
using foldfree::ScalarVolume;
using foldfree::TriangleSurface;
using foldfree::testing::Pi;

ScalarVolume
EmptyVolume(const std::array<int, 3> & size,
            const Eigen::Vector3d & origin = Eigen::Vector3d::Zero(),
            const Eigen::Vector3d & spacing = Eigen::Vector3d::Ones(),
            const Eigen::Matrix3d & direction = Eigen::Matrix3d::Identity())
{
  ScalarVolume volume;
  volume.Size = size;
  volume.Origin = origin;
  volume.Spacing = spacing;
  volume.Direction = direction;
  volume.Values.assign(static_cast<std::size_t>(size[0]) * size[1] * size[2], 0.0f);
  return volume;
}

/** Calls value(physical point, i, j, k) for every voxel and stores the result. */
template <typename TFunction>
void
Fill(ScalarVolume & volume, TFunction value)
{
  const Eigen::Matrix3d indexToPhysical = volume.Direction * volume.Spacing.asDiagonal();
  std::size_t n = 0;
  for (int k = 0; k < volume.Size[2]; ++k)
  {
    for (int j = 0; j < volume.Size[1]; ++j)
    {
      for (int i = 0; i < volume.Size[0]; ++i)
      {
        const Eigen::Vector3d point = volume.Origin + indexToPhysical * Eigen::Vector3d(i, j, k);
        volume.Values[n++] = static_cast<float>(value(point, i, j, k));
      }
    }
  }
}

/** A reflection (det -1, like flipping one axis between RAS and LPS) composed with an oblique rotation. */
Eigen::Matrix3d
ReflectedRotation()
{
  const Eigen::Matrix3d rotation =
    (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()))
      .toRotationMatrix();
  return rotation * Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
}

/** The region enclosed by flying edges at 1/2 around an a x b x c block of voxels (index units): the block grown by
 * half a voxel, minus the chamfers on its edges (a prism of cross-section 1/8 per unit length between the outer voxel
 * centres) and corners (each corner octant keeps a tetrahedron of volume 1/48 of its 1/8). */
double
MarchingCubesBoxVolume(int a, int b, int c)
{
  const double x = a - 1;
  const double y = b - 1;
  const double z = c - 1;
  return x * y * z + (x * y + y * z + z * x) + 0.5 * (x + y + z) + 8.0 / 48.0;
}

void
ExpectNoDuplicateVertices(const TriangleSurface & surface)
{
  std::vector<std::array<double, 3>> points;
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    points.push_back({ surface.Vertices(v, 0), surface.Vertices(v, 1), surface.Vertices(v, 2) });
  }
  std::sort(points.begin(), points.end());
  const auto distinct = std::unique(points.begin(), points.end()) - points.begin();
  EXPECT_EQ(distinct, surface.Vertices.rows()) << "vertices at the same position";
}

void
ExpectClosedSphereTopology(const TriangleSurface & surface)
{
  const foldfree::SurfaceCheckReport report = foldfree::CheckSurface(surface);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.EulerCharacteristic, 2);
  EXPECT_EQ(report.Components, 1);
  EXPECT_EQ(report.DegenerateTriangles, 0);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  ExpectNoDuplicateVertices(surface);
}

/** A ball of radius 10 mm in physical space, on a grid with anisotropic spacing and the given direction. */
void
ExpectBallIsosurface(const Eigen::Matrix3d & direction)
{
  const Eigen::Vector3d spacing(0.7, 0.8, 1.1);
  const Eigen::Vector3d origin(-31.5, 12.25, 7.0);
  ScalarVolume volume = EmptyVolume({ 36, 32, 24 }, origin, spacing, direction);
  // The centre at a continuous index off the grid points, so that no sample is exactly on the sphere.
  const Eigen::Vector3d centre = origin + direction * spacing.asDiagonal() * Eigen::Vector3d(17.3, 15.6, 11.4);
  Fill(volume, [&](const Eigen::Vector3d & point, int, int, int) { return 10.0 - (point - centre).norm(); });

  const TriangleSurface surface = foldfree::ExtractIsosurface(volume, 0.0);
  ExpectClosedSphereTopology(surface);
  const double exact = 4.0 / 3.0 * Pi * 1000.0;
  const double volumeError = foldfree::SignedVolume(surface) / exact - 1.0;
  std::cout << "ball isosurface: " << surface.Vertices.rows() << " vertices, volume error " << 100.0 * volumeError
            << " %\n";
  // Positive: the region above the isovalue is enclosed with outward normals, whatever det Direction.
  EXPECT_LT(std::abs(volumeError), 0.03);
  EXPECT_NEAR(foldfree::WindingNumber(surface, centre), 1.0, 1e-9);
  double worst = 0.0;
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    worst = std::max(worst, std::abs((surface.Vertices.row(v).transpose() - centre).norm() - 10.0));
  }
  // Linear interpolation of the distance between neighbouring samples: far below one voxel.
  EXPECT_LT(worst, 0.2) << "a vertex is " << worst << " mm off the sphere";
}

} // namespace

TEST(ExtractIsosurface, BallOnReflectedObliqueAnisotropicGrid)
{
  ASSERT_NEAR(ReflectedRotation().determinant(), -1.0, 1e-12);
  ExpectBallIsosurface(ReflectedRotation());
}

TEST(ExtractIsosurface, BallOnRotatedGrid)
{
  const Eigen::Matrix3d rotation =
    Eigen::AngleAxisd(-0.9, Eigen::Vector3d(0.2, 1, 0.5).normalized()).toRotationMatrix();
  ExpectBallIsosurface(rotation);
}

TEST(ExtractIsosurface, RegionTouchingTheBorderIsClosed)
{
  // Everything with x > 4.5 is above the isovalue: a box cut by the image border on five sides.
  ScalarVolume volume = EmptyVolume({ 10, 7, 6 }, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.5, 1.0, 2.0));
  Fill(volume, [](const Eigen::Vector3d &, int i, int, int) { return i - 4.5; });
  const TriangleSurface surface = foldfree::ExtractIsosurface(volume, 0.0);
  const foldfree::SurfaceCheckReport report = foldfree::CheckSurface(surface);
  EXPECT_TRUE(report.Closed);
  EXPECT_EQ(report.EulerCharacteristic, 2);
  EXPECT_GT(foldfree::SignedVolume(surface), 0.0);
}

TEST(ExtractIsosurface, RefusesBadVolumes)
{
  ScalarVolume volume = EmptyVolume({ 4, 4, 4 });
  EXPECT_THROW(foldfree::ExtractIsosurface(volume, 0.5), foldfree::InputError); // constant: no surface
  ScalarVolume empty = EmptyVolume({ 0, 4, 4 });
  EXPECT_THROW(foldfree::ExtractIsosurface(empty, 0.5), foldfree::InputError);
  ScalarVolume mismatch = volume;
  mismatch.Values.pop_back();
  EXPECT_THROW(foldfree::ExtractIsosurface(mismatch, 0.5), foldfree::InputError);
  ScalarVolume nan = volume;
  nan.Values[5] = std::nanf("");
  EXPECT_THROW(foldfree::ExtractIsosurface(nan, 0.5), foldfree::InputError);
  ScalarVolume singular = volume;
  singular.Direction.col(2) = singular.Direction.col(0);
  EXPECT_THROW(foldfree::ExtractIsosurface(singular, 0.5), foldfree::InputError);
  ScalarVolume negative = volume;
  negative.Spacing.y() = -1.0;
  EXPECT_THROW(foldfree::ExtractIsosurface(negative, 0.5), foldfree::InputError);
  EXPECT_THROW(foldfree::ExtractIsosurface(volume, std::nan("")), foldfree::InputError);
}

namespace
{

/** Label 1 fills [2, 17]^3 of a 20^3 grid; label 3 the block `low`..`high` (inclusive) inside or at its border. */
ScalarVolume
TwoLabels(const Eigen::Vector3d & spacing,
          const Eigen::Matrix3d & direction,
          const std::array<int, 3> & low,
          const std::array<int, 3> & high)
{
  ScalarVolume labels = EmptyVolume({ 20, 20, 20 }, Eigen::Vector3d(-5, 3, 40), spacing, direction);
  Fill(labels,
       [&](const Eigen::Vector3d &, int i, int j, int k)
       {
         const std::array<int, 3> index{ i, j, k };
         bool inBlock = true;
         bool inRegion = true;
         for (int d = 0; d < 3; ++d)
         {
           inBlock = inBlock && index[d] >= low[d] && index[d] <= high[d];
           inRegion = inRegion && index[d] >= 2 && index[d] <= 17;
         }
         return inBlock ? 3.0 : inRegion ? 1.0 : 0.0;
       });
  return labels;
}

} // namespace

TEST(ExtractLabelSurface, BoxInsideAnotherLabel)
{
  const Eigen::Vector3d spacing(0.9, 1.2, 0.75);
  const Eigen::Matrix3d direction = ReflectedRotation();
  const ScalarVolume labels = TwoLabels(spacing, direction, { 5, 6, 4 }, { 10, 12, 9 });
  const double voxelVolume = spacing.prod();

  const TriangleSurface box = foldfree::ExtractLabelSurface(labels, 3.0);
  ExpectClosedSphereTopology(box);
  // Exact for marching cubes on a block of 6 x 7 x 6 voxels, and within a few % of the voxels' own volume.
  const double expected = MarchingCubesBoxVolume(6, 7, 6) * voxelVolume;
  EXPECT_NEAR(foldfree::SignedVolume(box), expected, 1e-9 * expected);
  EXPECT_NEAR(foldfree::SignedVolume(box), 6 * 7 * 6 * voxelVolume, 0.05 * 6 * 7 * 6 * voxelVolume);

  // Label 1 is a shell around the block: its outer surface and the cavity, both closed, the cavity facing inwards.
  const TriangleSurface shell = foldfree::ExtractLabelSurface(labels, 1.0);
  const foldfree::SurfaceCheckReport report = foldfree::CheckSurface(shell);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.Components, 2);
  EXPECT_EQ(report.EulerCharacteristic, 4);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  const double shellVolume = (MarchingCubesBoxVolume(16, 16, 16) - MarchingCubesBoxVolume(6, 7, 6)) * voxelVolume;
  EXPECT_NEAR(foldfree::SignedVolume(shell), shellVolume, 1e-9 * shellVolume);
}

TEST(ExtractLabelSurface, BoxTouchingTheBorderIsClosed)
{
  const Eigen::Vector3d spacing(1.0, 0.5, 2.0);
  const ScalarVolume labels = TwoLabels(spacing, Eigen::Matrix3d::Identity(), { 0, 6, 4 }, { 5, 12, 9 });
  const TriangleSurface box = foldfree::ExtractLabelSurface(labels, 3.0);
  ExpectClosedSphereTopology(box);
  // The padding voxel outside the border plays the part of the missing neighbour: the same volume as inside.
  const double expected = MarchingCubesBoxVolume(6, 7, 6) * spacing.prod();
  EXPECT_NEAR(foldfree::SignedVolume(box), expected, 1e-9 * expected);
  // The face on the border lies half a voxel outside the image, at index -0.5.
  EXPECT_NEAR(box.Vertices.col(0).minCoeff(), -5.0 - 0.5, 1e-6);
}

TEST(ExtractLabelSurface, RefusesAbsentLabel)
{
  const ScalarVolume labels = TwoLabels(Eigen::Vector3d::Ones(), Eigen::Matrix3d::Identity(), { 5, 5, 5 }, { 8, 8, 8 });
  EXPECT_THROW(foldfree::ExtractLabelSurface(labels, 2.0), foldfree::InputError);
  EXPECT_THROW(foldfree::ExtractLabelSurface(labels, std::nan("")), foldfree::InputError);
}

namespace
{

/** Mean and standard deviation of the vertices' distances to `centre`. */
std::pair<double, double>
RadiusStatistics(const TriangleSurface & surface, const Eigen::Vector3d & centre)
{
  const Eigen::VectorXd radius = (surface.Vertices.rowwise() - centre.transpose()).rowwise().norm();
  const double mean = radius.mean();
  return { mean, std::sqrt((radius.array() - mean).square().mean()) };
}

} // namespace

TEST(SmoothSurface, KeepsConnectivityAndSmoothsAVoxelBall)
{
  ScalarVolume labels = EmptyVolume({ 20, 20, 20 }, Eigen::Vector3d(3, -2, 1), Eigen::Vector3d(1.0, 1.0, 1.0));
  const Eigen::Vector3d centre(9.4, 9.7, 10.2);
  Fill(labels,
       [&](const Eigen::Vector3d &, int i, int j, int k)
       { return (Eigen::Vector3d(i, j, k) - centre).norm() <= 6.0 ? 1.0 : 0.0; });
  TriangleSurface jagged = foldfree::ExtractLabelSurface(labels, 1.0);
  jagged.PointData.push_back(
    foldfree::NamedArray{ "Index", Eigen::VectorXd::LinSpaced(jagged.Vertices.rows(), 0.0, 1.0) });
  const TriangleSurface smooth = foldfree::SmoothSurface(jagged);

  EXPECT_EQ(smooth.Vertices.rows(), jagged.Vertices.rows());
  EXPECT_EQ(smooth.Triangles, jagged.Triangles);
  ASSERT_EQ(smooth.PointData.size(), 1u);
  EXPECT_EQ(smooth.PointData[0].Values, jagged.PointData[0].Values);
  EXPECT_GT((smooth.Vertices - jagged.Vertices).rowwise().norm().maxCoeff(), 0.05);
  // The staircase flattens: less area and a rounder shape, while the windowed-sinc filter barely shrinks.
  const double jaggedArea = foldfree::testing::SurfaceArea(jagged);
  const double smoothArea = foldfree::testing::SurfaceArea(smooth);
  std::cout << "voxel ball area " << jaggedArea << " -> " << smoothArea << "\n";
  EXPECT_LT(smoothArea, 0.97 * jaggedArea);
  const Eigen::Vector3d physicalCentre = labels.Origin + centre;
  EXPECT_LT(RadiusStatistics(smooth, physicalCentre).second, 0.7 * RadiusStatistics(jagged, physicalCentre).second);
  EXPECT_NEAR(foldfree::SignedVolume(smooth), foldfree::SignedVolume(jagged), 0.05 * foldfree::SignedVolume(jagged));
  const foldfree::SurfaceCheckReport report = foldfree::CheckSurface(smooth);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  EXPECT_TRUE(report.Closed);
}

TEST(SmoothSurface, RefusesBadParameters)
{
  const TriangleSurface sphere = foldfree::testing::UVSphere(8, 10);
  EXPECT_THROW(foldfree::SmoothSurface(sphere, -1), foldfree::InputError);
  EXPECT_THROW(foldfree::SmoothSurface(sphere, 10, 0.0), foldfree::InputError);
  EXPECT_THROW(foldfree::SmoothSurface(sphere, 10, 2.0), foldfree::InputError);
  EXPECT_EQ(foldfree::SmoothSurface(sphere, 0).Vertices, sphere.Vertices);
  TriangleSurface nan = sphere;
  nan.Vertices(3, 2) = std::nan("");
  EXPECT_THROW(foldfree::SmoothSurface(nan), foldfree::InputError);
}

TEST(ExtractIsosurface, IsovalueOnTheSamplesGivesMergedClosedSurface)
{
  // Flying edges puts the point of every edge that ends on a sample equal to the isovalue on that sample, so several
  // points coincide and the triangles between them collapse; they must come out merged and dropped.
  const ScalarVolume labels =
    TwoLabels(Eigen::Vector3d(0.5, 1.0, 1.5), Eigen::Matrix3d::Identity(), { 5, 6, 4 }, { 10, 12, 9 });
  ScalarVolume block = labels;
  for (float & value : block.Values)
  {
    value = value == 3.0f ? 1.0f : 0.0f;
  }
  const TriangleSurface surface = foldfree::ExtractIsosurface(block, 1.0);
  ExpectClosedSphereTopology(surface);
  // The box through the centres of the block's outer voxels: 5 x 6 x 5 voxel steps.
  EXPECT_NEAR(foldfree::SignedVolume(surface), 5 * 6 * 5 * 0.75, 1e-9);
}
