// Skin sliding (thesis Ch. 6 Sec. 6.2) on CGAL's closed hand.off bent by this project's foldover-free map.
#include "ffSkinSliding.h"

#include "ffFoldoverFreeDeformation.h"
#include "ffHandBend.h"
#include "ffInputError.h"
#include "ffLandmarkPairTable.h"
#include "ffMeshSmoothing.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace
{
using namespace foldfree;

void
Print(const std::string & name, const SkinSlidingReport & r)
{
  std::cout << name << ": " << r.Regions << " regions (" << r.DeformedRegions << " deformed), " << r.DeformedFaces
            << " deformed faces, " << r.MovedVertices << " moved vertices, " << r.ResampledPatches
            << " patches resampled on the unit square (" << r.CircleEmbeddedPatches << " on the circle), "
            << r.IdentityPatches << " by vertex identity\n"
            << "  deformed faces min angle " << r.Before.MinimumAngle << " -> " << r.After.MinimumAngle
            << " deg, share < 15 deg " << r.Before.ShareBelow15Degrees << " -> " << r.After.ShareBelow15Degrees
            << ", mean aspect " << r.Before.MeanAspectRatio << " -> " << r.After.MeanAspectRatio << ", max aspect "
            << r.Before.MaximumAspectRatio << " -> " << r.After.MaximumAspectRatio << '\n'
            << "  volume change " << r.VolumeChange << ", detail error " << r.DetailError
            << " (mean edges), surface distance mean " << r.MeanSurfaceDistance << " max " << r.MaximumSurfaceDistance
            << " (mean edges), flipped faces " << r.FlippedFaces << '\n'
            << "  seconds: partition " << r.Seconds.at("partition") << ", smoothing " << r.Seconds.at("smoothing")
            << ", resampling " << r.Seconds.at("resampling") << ", detail " << r.Seconds.at("detail") << ", total "
            << r.Seconds.at("total") << '\n';
}

/** Per-face normals of `vertices` against those of `reference`: the smallest dot product of the unit normals. */
double
MinimumNormalDot(const PointMatrix<3> & vertices, const PointMatrix<3> & reference, const TriangleMatrix & triangles)
{
  double minimum = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    const auto normal = [&](const PointMatrix<3> & p)
    {
      const Eigen::Vector3d a = p.row(triangles(f, 0)).transpose();
      return Eigen::Vector3d((p.row(triangles(f, 1)).transpose() - a).cross(p.row(triangles(f, 2)).transpose() - a))
        .normalized();
    };
    minimum = std::min(minimum, normal(vertices).dot(normal(reference)));
  }
  return minimum;
}

TEST(SkinSliding, BundledHandBendLandmarksAreTheTestBend)
{
  // Data/Landmarks/hand-bend.csv (what `foldfree skinslide --landmarks` is shown with) is BendHandAtJoint(50 degrees,
  // 12 landmarks, bottom 55 % held, joint shift 0.3) written with 9 significant digits.
  const std::string path = foldfree::testing::ExtractCGALMesh("hand.off", "SkinSliding.handLandmarks");
  if (path.empty())
  {
    GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
  }
  const TriangleSurface surface = ReadSurface(path);
  const foldfree::testing::HandBend bend = foldfree::testing::BendHandAtJoint(surface.Vertices, 50.0, 12, 0.55, 0.3);
  const LandmarkPairTable table = ReadLandmarkPairTable(foldfree::testing::DataPath("Landmarks/hand-bend.csv"));
  ASSERT_EQ(table.Fixed.rows(), bend.Source.rows());
  EXPECT_LT((table.Fixed - bend.Source).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((table.Moving - bend.Target).cwiseAbs().maxCoeff(), 1e-8);
}

} // namespace

TEST(SkinSliding, RejectsBadInput)
{
  PointMatrix<3> v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TriangleMatrix t(4, 3);
  t << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  SkinSlidingReport report;
  const PointMatrix<3> fewer = v.topRows(3);
  EXPECT_THROW(SkinSlide(v, fewer, t, SkinSlidingMethod::GraphLaplacian, report), InputError);
  EXPECT_THROW(SkinSlide(v, v, TriangleMatrix(0, 3), SkinSlidingMethod::GraphLaplacian, report), InputError);
  TriangleMatrix outOfRange = t;
  outOfRange(1, 2) = 7;
  EXPECT_THROW(SkinSlide(v, v, outOfRange, SkinSlidingMethod::GraphLaplacian, report), InputError);
  TriangleMatrix repeated = t;
  repeated(2, 1) = repeated(2, 0);
  EXPECT_THROW(SkinSlide(v, v, repeated, SkinSlidingMethod::GraphLaplacian, report), InputError);
}

TEST(SkinSliding, UndeformedMeshIsReturnedUnchanged)
{
  // A tetrahedron mapped onto itself: no face is deformed, so nothing moves.
  PointMatrix<3> v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TriangleMatrix t(4, 3);
  t << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  SkinSlidingReport report;
  SkinSlidingOptions options;
  options.Partition.MinimumRegionFaces = 1;
  const PointMatrix<3> result = SkinSlide(v, v, t, SkinSlidingMethod::GraphLaplacian, report, options);
  EXPECT_EQ(report.DeformedFaces, 0);
  EXPECT_EQ(report.MovedVertices, 0);
  EXPECT_DOUBLE_EQ((result - v).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SkinSliding, HandBentByFoldoverFreeMap)
{
  const std::string path = foldfree::testing::ExtractCGALMesh("hand.off", "SkinSliding.hand");
  if (path.empty())
  {
    GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
  }
  const TriangleSurface surface = ReadSurface(path);
  const PointMatrix<3> & before = surface.Vertices;
  const TriangleMatrix & triangles = surface.Triangles;
  PointMatrix<3> after;
  const foldfree::testing::HandBend bend = foldfree::testing::BendHandAtJoint(before, 50.0, 12, 0.55, 0.3);
  ASSERT_TRUE(bend.Converged) << bend.Failure;
  after = bend.After;

  SkinSlidingReport ours;
  SkinSlidingReport baseline;
  SkinSlidingReport smoothingOnly;
  const PointMatrix<3> result = SkinSlide(before, after, triangles, SkinSlidingMethod::GraphLaplacian, ours);
  const PointMatrix<3> linear = SkinSlide(before, after, triangles, SkinSlidingMethod::LinearInterpolation, baseline);
  const PointMatrix<3> smoothed = SkinSlide(before, after, triangles, SkinSlidingMethod::SmoothingOnly, smoothingOnly);
  std::cout << "hand: " << before.rows() << " vertices, " << triangles.rows() << " faces, volume of Md "
            << SignedVolume(after, triangles) << '\n';
  Print("ours (graph Laplacian, Eq. 6.17)", ours);
  Print("baseline (linear interpolation)", baseline);
  Print("smoothing only", smoothingOnly);
  const double dotOurs = MinimumNormalDot(result, after, triangles);
  const double dotBaseline = MinimumNormalDot(linear, after, triangles);
  const double dotSmoothed = MinimumNormalDot(smoothed, after, triangles);
  std::cout << "min unit-normal dot with Md: ours " << dotOurs << ", baseline " << dotBaseline << ", smoothing only "
            << dotSmoothed << '\n';
  std::cout << "detail error ours " << ours.DetailError << " vs baseline " << baseline.DetailError
            << " vs smoothing only " << smoothingOnly.DetailError << '\n';

  ASSERT_GT(ours.DeformedFaces, 0);
  ASSERT_GT(ours.MovedVertices, 0);
  // Better triangles in the deformed regions.
  EXPECT_TRUE(ours.After.MinimumAngle > ours.Before.MinimumAngle ||
              ours.After.ShareBelow15Degrees < ours.Before.ShareBelow15Degrees);
  // Close to Md's surface, small volume change, no flipped face.
  EXPECT_LT(ours.MeanSurfaceDistance, 0.1);
  EXPECT_LT(std::abs(ours.VolumeChange), 0.005);
  EXPECT_EQ(ours.FlippedFaces, 0);
  EXPECT_GT(dotOurs, 0.0);
  // Measured: ours 0.0041, linear-interpolation baseline 0.046, smoothing only 0.089 (mean edge lengths). The metric
  // compares the result's normal detail over the smoothed Md with M0's, which is what Eq. 6.16 fits, so it favours
  // the Laplacian transfers by construction; the baseline adds the same detail unrotated.
  EXPECT_LE(ours.DetailError, baseline.DetailError);
  EXPECT_LT(ours.DetailError, smoothingOnly.DetailError);
  EXPECT_EQ(ours.ResampledPatches, 0);

  // The resampling mesh of Sec. 6.4.3 through the unit-square embeddings (off by default, measured here): the disk
  // patches and the banded ones are resampled; every vertex outside the patches stays exactly where Md has it.
  SkinSlidingOptions resampling;
  resampling.ResampleByEmbedding = true;
  SkinSlidingReport embedded;
  const PointMatrix<3> viaEmbedding =
    SkinSlide(before, after, triangles, SkinSlidingMethod::GraphLaplacian, embedded, resampling);
  Print("ours, resampled on the unit square", embedded);
  EXPECT_GT(embedded.ResampledPatches, 0);
  EXPECT_EQ(embedded.ResampledPatches + embedded.IdentityPatches, ours.ResampledPatches + ours.IdentityPatches);
  int outsideMoved = 0;
  for (Eigen::Index v = 0; v < before.rows(); ++v)
  {
    bool inPatch = false;
    for (Eigen::Index f = 0; f < triangles.rows() && !inPatch; ++f)
    {
      inPatch =
        embedded.Partition.Label(f) != 0 && (triangles(f, 0) == v || triangles(f, 1) == v || triangles(f, 2) == v);
    }
    outsideMoved += !inPatch && (viaEmbedding.row(v) - after.row(v)).norm() > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(outsideMoved, 0);
  EXPECT_LT(embedded.MeanSurfaceDistance, 0.2);
  EXPECT_EQ(embedded.FlippedFaces, 0);
  EXPECT_LT(embedded.After.ShareBelow15Degrees, embedded.Before.ShareBelow15Degrees);
}
