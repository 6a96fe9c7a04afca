// The normalized-cut partition of a deformed mesh pair (thesis Sec. 6.3). Ground truth comes from the constructed
// deformations: the per-face volume ratio is computed here from the triangle areas, det = (area ratio)^(3/2), and
// its sign beyond the band gives the expected stretch / compression / no-deformation label.
#include "ffNormalizedCutPartition.h"

#include "ffFoldoverFreeDeformation.h"
#include "ffHandBend.h"
#include "ffInputError.h"
#include "ffPartitionBoundaryRefinement.h"
#include "ffRotationScaleShear.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace
{
using namespace foldfree;
using foldfree::testing::BendHandAtJoint;
using foldfree::testing::HandBend;

double
SmoothStep(double u)
{
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

/** A scale profile: `low` below a - b, `middle` between a + b and c - b, `high` above c + b, smoothstep blends. */
double
Profile(double x, double a, double c, double b, double low, double middle, double high)
{
  if (x < 0.5 * (a + c))
  {
    return low + (middle - low) * SmoothStep((x - (a - b)) / (2.0 * b));
  }
  return middle + (high - middle) * SmoothStep((x - (c - b)) / (2.0 * b));
}

/** The integral of `s` from `from` to `to` (composite Simpson, fine enough for a smooth profile). */
double
Integral(const std::function<double(double)> & s, double from, double to)
{
  const int steps = 2000;
  const double h = (to - from) / steps;
  double sum = s(from) + s(to);
  for (int i = 1; i < steps; ++i)
  {
    sum += (i % 2 == 1 ? 4.0 : 2.0) * s(from + i * h);
  }
  return sum * h / 3.0;
}

double
Area(const PointMatrix<3> & v, const TriangleMatrix & t, Eigen::Index f)
{
  const Eigen::Vector3d a = v.row(t(f, 0)).transpose();
  const Eigen::Vector3d b = v.row(t(f, 1)).transpose();
  const Eigen::Vector3d c = v.row(t(f, 2)).transpose();
  return 0.5 * (b - a).cross(c - a).norm();
}

/** Ground truth per face: (area ratio)^(3/2) and its label beyond `band`. */
void
GroundTruth(const PointMatrix<3> & before,
            const PointMatrix<3> & after,
            const TriangleMatrix & triangles,
            double band,
            Eigen::VectorXd & det,
            Eigen::VectorXi & label)
{
  det.resize(triangles.rows());
  label.resize(triangles.rows());
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    det(f) = std::pow(Area(after, triangles, f) / Area(before, triangles, f), 1.5);
    label(f) = det(f) > 1.0 + band ? 1 : (det(f) < 1.0 - band ? -1 : 0);
  }
}

/** Ground truth from the Sumner-Popovic deformation gradient (ffRotationScaleShear, not the partition code): det and
 * its label beyond `band`. */
void
GradientGroundTruth(const PointMatrix<3> & before,
                    const PointMatrix<3> & after,
                    const TriangleMatrix & triangles,
                    double band,
                    Eigen::VectorXd & det,
                    Eigen::VectorXi & label)
{
  det.resize(triangles.rows());
  label.resize(triangles.rows());
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    const auto corner = [&](const PointMatrix<3> & v, int c) -> Eigen::Vector3d
    { return v.row(triangles(f, c)).transpose(); };
    det(f) =
      TriangleDeformationGradient(
        corner(before, 0), corner(before, 1), corner(before, 2), corner(after, 0), corner(after, 1), corner(after, 2))
        .determinant();
    label(f) = det(f) > 1.0 + band ? 1 : (det(f) < 1.0 - band ? -1 : 0);
  }
}

/** Faces labelled +1 / -1 become regions 0 / 1 (all others 2), so that RegionBoundaryLength and
 * RegionBoundaryEdgeCount measure the boundary between stretch and compression. */
Eigen::VectorXi
StretchCompressionClasses(const Eigen::VectorXi & label)
{
  return label.unaryExpr([](int l) { return l == 1 ? 0 : (l == -1 ? 1 : 2); });
}

/** Share of the clearly deformed faces (|det - 1| > 2 band) whose label matches the ground truth; `clear` is their
 * number. */
double
ClearAgreement(const MeshPartition & p,
               const Eigen::VectorXd & det,
               const Eigen::VectorXi & truth,
               double band,
               int & clear)
{
  clear = 0;
  int agree = 0;
  for (Eigen::Index f = 0; f < det.size(); ++f)
  {
    if (std::abs(det(f) - 1.0) > 2.0 * band)
    {
      ++clear;
      agree += p.Label(f) == truth(f) ? 1 : 0;
    }
  }
  return static_cast<double>(agree) / std::max(clear, 1);
}

TriangleMatrix
GridTriangles(int nx, int ny)
{
  TriangleMatrix triangles(2 * nx * ny, 3);
  int k = 0;
  for (int i = 0; i < nx; ++i)
  {
    for (int j = 0; j < ny; ++j)
    {
      const int v00 = i * (ny + 1) + j;
      const int v10 = (i + 1) * (ny + 1) + j;
      triangles.row(k++) << v00, v10, v10 + 1;
      triangles.row(k++) << v00, v10 + 1, v00 + 1;
    }
  }
  return triangles;
}

TEST(FaceAdjacency, TetrahedronHasSixPairs)
{
  TriangleMatrix t(4, 3);
  t << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  const auto pairs = FaceAdjacency(t);
  const std::vector<std::pair<int, int>> expected{ { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  EXPECT_EQ(pairs, expected);
}

TEST(FaceAdjacency, TwoTriangleSquareHasOnePair)
{
  TriangleMatrix t(2, 3);
  t << 0, 1, 2, 0, 2, 3;
  const auto pairs = FaceAdjacency(t);
  ASSERT_EQ(pairs.size(), 1U);
  EXPECT_EQ(pairs[0], std::make_pair(0, 1));
}

TEST(NormalizedCut, StretchedAndCompressedStrip)
{
  // x in [0, 3], y in [0, 0.6]: the left third is stretched along x by 1.5, the right third compressed by 0.7, the
  // middle third untouched; the slope of the x map blends smoothly over bands of width 0.2 around x = 1 and x = 2.
  const int nx = 60;
  const int ny = 12;
  const double h = 3.0 / nx;
  const double b = 0.1;
  const auto slope = [b](double x) { return Profile(x, 1.0, 2.0, b, 1.5, 1.0, 0.7); };
  PointMatrix<3> before((nx + 1) * (ny + 1), 3);
  PointMatrix<3> after((nx + 1) * (ny + 1), 3);
  for (int i = 0; i <= nx; ++i)
  {
    const double x = i * h;
    const double mapped = Integral(slope, 0.0, x);
    for (int j = 0; j <= ny; ++j)
    {
      before.row(i * (ny + 1) + j) << x, j * h, 0.0;
      after.row(i * (ny + 1) + j) << mapped, j * h, 0.0;
    }
  }
  const TriangleMatrix triangles = GridTriangles(nx, ny);
  const PartitionOptions options;
  const MeshPartition partition = PartitionDeformedMesh(before, after, triangles, options);
  Eigen::VectorXd det;
  Eigen::VectorXi truth;
  GroundTruth(before, after, triangles, options.NoDeformationBand, det, truth);

  ASSERT_EQ(partition.Region.size(), triangles.rows());
  ASSERT_EQ(partition.Label.size(), triangles.rows());
  EXPECT_LT((partition.Attribute - det).cwiseAbs().maxCoeff(), 1e-9);
  const double agreement = (partition.Label.array() == truth.array()).cast<double>().mean();
  std::cout << "strip: " << partition.Regions << " regions, label agreement " << agreement << '\n';
  EXPECT_GT(agreement, 0.9);
  std::set<int> stretched;
  std::set<int> compressed;
  // The regions of the faces inside the constant stretch and compression zones.
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    const double xMax =
      std::max({ before(triangles(f, 0), 0), before(triangles(f, 1), 0), before(triangles(f, 2), 0) });
    const double xMin =
      std::min({ before(triangles(f, 0), 0), before(triangles(f, 1), 0), before(triangles(f, 2), 0) });
    if (xMax <= 1.0 - b)
    {
      stretched.insert(partition.Region(f));
    }
    if (xMin >= 2.0 + b)
    {
      compressed.insert(partition.Region(f));
    }
  }
  ASSERT_FALSE(stretched.empty());
  ASSERT_FALSE(compressed.empty());
  for (const int r : stretched)
  {
    EXPECT_EQ(compressed.count(r), 0U) << "region " << r << " holds stretched and compressed faces";
  }
  // The full pipeline keeps the regions and the labels of this clean case.
  const MeshPartition refined = PartitionAndRefine(before, after, triangles, options);
  const double refinedAgreement = (refined.Label.array() == truth.array()).cast<double>().mean();
  std::cout << "strip refined: " << refined.Regions << " regions, " << refined.Refinements.size()
            << " pairs, label agreement " << refinedAgreement << '\n';
  EXPECT_EQ(refined.Regions, partition.Regions);
  EXPECT_FALSE(refined.Refinements.empty());
  EXPECT_GT(refinedAgreement, 0.9);
}

TEST(NormalizedCut, BentHandFindsStretchAndCompression)
{
  const std::string path = foldfree::testing::ExtractCGALMesh("hand.off", "NormalizedCut.hand");
  if (path.empty())
  {
    GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
  }
  const TriangleSurface surface = ReadSurface(path);
  const PointMatrix<3> & before = surface.Vertices;
  const TriangleMatrix triangles = surface.Triangles;

  // A smooth non-rigid deformation along the principal axis e through the centroid c: p = c + t e + r (r normal to
  // e) goes to c + F(t) e + s(t) r with F' = s. Its Jacobian is triangular in (e, r) with det = s^3 > 0 everywhere,
  // so it is foldover-free. s = 0.8 on the lowest third of t, 1 on the middle third, 1.3 on the top third, blended
  // by smoothsteps over 10 % of the extent.
  const Eigen::RowVector3d c = before.colwise().mean();
  const Eigen::MatrixXd centred = before.rowwise() - c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(centred.transpose() * centred);
  const Eigen::RowVector3d e = pca.eigenvectors().col(2).transpose();
  const Eigen::VectorXd t = centred * e.transpose();
  std::vector<double> sorted(t.data(), t.data() + t.size());
  std::sort(sorted.begin(), sorted.end());
  const double t1 = sorted[sorted.size() / 3];
  const double t2 = sorted[2 * sorted.size() / 3];
  const double band = 0.05 * (sorted.back() - sorted.front());
  const auto scale = [&](double x) { return Profile(x, t1, t2, band, 0.8, 1.0, 1.3); };
  PointMatrix<3> after(before.rows(), 3);
  for (Eigen::Index v = 0; v < before.rows(); ++v)
  {
    const Eigen::RowVector3d r = centred.row(v) - t(v) * e;
    after.row(v) = c + Integral(scale, 0.0, t(v)) * e + scale(t(v)) * r;
  }

  const PartitionOptions options;
  const MeshPartition partition = PartitionDeformedMesh(before, after, triangles, options);
  Eigen::VectorXd det;
  Eigen::VectorXi truth;
  GroundTruth(before, after, triangles, options.NoDeformationBand, det, truth);
  int deformed = 0;
  int deformedAgree = 0;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    if (truth(f) != 0)
    {
      ++deformed;
      deformedAgree += partition.Label(f) == truth(f) ? 1 : 0;
    }
  }
  const double agreement = (partition.Label.array() == truth.array()).cast<double>().mean();
  const double deformedAgreement = static_cast<double>(deformedAgree) / std::max(deformed, 1);
  std::cout << "hand: " << triangles.rows() << " faces, " << partition.Regions << " regions, label agreement "
            << agreement << " (all faces), " << deformedAgreement << " (" << deformed << " deformed faces)\n";
  ASSERT_GT(deformed, 0);
  EXPECT_GT(deformedAgreement, 0.8);
  EXPECT_TRUE((partition.Label.array() == 1).any()) << "no stretch region";
  EXPECT_TRUE((partition.Label.array() == -1).any()) << "no compression region";
}

TEST(NormalizedCut, HandBentByFoldoverFreeMap)
{
  // M0 is CGAL's closed hand.off; Md is M0 under this project's own foldover-free map (Core, DeformFoldoverFree): the
  // top 15 % along the principal axis e1 is rotated by 50 degrees about the second principal axis e2 through a joint
  // at 70 % of the length, the bottom 55 % is held fixed (12 farthest-point landmarks each). The bend stretches the
  // outer side and compresses the inner side (the side the top moves to) around the joint. The joint point lies 30 %
  // of the inner half-extent towards the inner side (BendHandAtJoint).
  // Other bends (angles, landmarks, holds, joint shifts): NormalizedCut.HandBendsOfSeveralShapes.
  const std::string path = foldfree::testing::ExtractCGALMesh("hand.off", "NormalizedCut.handBent");
  if (path.empty())
  {
    GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
  }
  const TriangleSurface surface = ReadSurface(path);
  const PointMatrix<3> & before = surface.Vertices;
  const TriangleMatrix triangles = surface.Triangles;

  const HandBend bend = BendHandAtJoint(before, 50.0, 12, 0.55, 0.3);
  ASSERT_TRUE(bend.Converged) << bend.Failure;
  const PointMatrix<3> & after = bend.After;
  const Eigen::Vector3d & e1 = bend.Axis;
  const Eigen::Vector3d & inner = bend.Inner;
  const Eigen::Vector3d & joint = bend.Joint;
  const double length = bend.Length;

  const PartitionOptions options;
  const MeshPartition cut = PartitionDeformedMesh(before, after, triangles, options);
  const MeshPartition partition = PartitionAndRefine(before, after, triangles, options);
  Eigen::VectorXd det;
  Eigen::VectorXi truth;
  GradientGroundTruth(before, after, triangles, options.NoDeformationBand, det, truth);
  EXPECT_LT((partition.Attribute - det).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(partition.Regions, cut.Regions);

  // Label agreement on the clearly deformed faces, and on all faces.
  int clear = 0;
  const double cutAgreement = ClearAgreement(cut, det, truth, options.NoDeformationBand, clear);
  const double refinedAgreement = ClearAgreement(partition, det, truth, options.NoDeformationBand, clear);
  const double allAgreement = (partition.Label.array() == truth.array()).cast<double>().mean();
  std::cout << "hand bend: " << triangles.rows() << " faces, det in [" << det.minCoeff() << ", " << det.maxCoeff()
            << "], " << (truth.array() == 1).count() << " stretched / " << (truth.array() == -1).count()
            << " compressed faces, " << clear << " clearly deformed; " << partition.Regions
            << " regions; agreement on the clearly deformed faces " << cutAgreement << " (normalized cut), "
            << refinedAgreement << " (refined), on all faces " << allAgreement << '\n';
  ASSERT_GT(clear, 0);
  EXPECT_GE(refinedAgreement, 0.75);

  // A stretch and a compression region around the joint (faces whose centroid lies within 15 % of the length of the
  // joint along e1), the stretched faces on the outer side.
  int stretchNear = 0;
  int compressionNear = 0;
  double stretchSide = 0.0;
  double compressionSide = 0.0;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    const Eigen::Vector3d centroid =
      (before.row(triangles(f, 0)) + before.row(triangles(f, 1)) + before.row(triangles(f, 2))).transpose() / 3.0;
    if (std::abs((centroid - joint).dot(e1)) > 0.15 * length)
    {
      continue;
    }
    if (partition.Label(f) == 1)
    {
      ++stretchNear;
      stretchSide += (centroid - joint).dot(inner);
    }
    else if (partition.Label(f) == -1)
    {
      ++compressionNear;
      compressionSide += (centroid - joint).dot(inner);
    }
  }
  std::cout << "hand bend: near the joint " << stretchNear << " stretch faces (mean offset to the inner side "
            << stretchSide / std::max(stretchNear, 1) << "), " << compressionNear << " compression faces ("
            << compressionSide / std::max(compressionNear, 1) << ")\n";
  EXPECT_GT(stretchNear, 0) << "no stretch region near the joint";
  EXPECT_GT(compressionNear, 0) << "no compression region near the joint";
  if (stretchNear > 0 && compressionNear > 0)
  {
    EXPECT_LT(stretchSide / stretchNear, compressionSide / compressionNear) << "stretch not on the outer side";
  }

  // Boundary refinement: per pair and for the boundary between stretch- and compression-labelled faces.
  ASSERT_FALSE(partition.Refinements.empty());
  double totalBefore = 0.0;
  double totalAfter = 0.0;
  int improved = 0;
  for (const RegionPairRefinement & r : partition.Refinements)
  {
    totalBefore += r.LengthBefore;
    totalAfter += r.LengthAfter;
    const bool better = r.LengthAfter < r.LengthBefore - 1e-12 || r.EdgesAfter < r.EdgesBefore;
    improved += better ? 1 : 0;
    std::cout << "  pair " << r.A << "-" << r.B << (r.Applied ? "" : " (not applied)") << ": length " << r.LengthBefore
              << " -> " << r.LengthAfter << ", edges " << r.EdgesBefore << " -> " << r.EdgesAfter << '\n';
  }
  const Eigen::VectorXi classesBefore = StretchCompressionClasses(cut.Label);
  const Eigen::VectorXi classesAfter = StretchCompressionClasses(partition.Label);
  const double scBefore = RegionBoundaryLength(before, triangles, classesBefore, 0, 1);
  const double scAfter = RegionBoundaryLength(before, triangles, classesAfter, 0, 1);
  const int scEdgesBefore = RegionBoundaryEdgeCount(triangles, classesBefore, 0, 1);
  const int scEdgesAfter = RegionBoundaryEdgeCount(triangles, classesAfter, 0, 1);
  std::cout << "hand bend: " << partition.Refinements.size() << " adjacent pairs, " << improved
            << " shortened or with fewer edges; all boundaries " << totalBefore << " -> " << totalAfter
            << "; stretch-compression boundary " << scBefore << " -> " << scAfter << " (" << scEdgesBefore << " -> "
            << scEdgesAfter << " edges)\n";
  EXPECT_LE(scAfter, scBefore + 1e-9);
  EXPECT_LE(totalAfter, totalBefore + 1e-9);
  EXPECT_GT(improved, 0);
}

TEST(NormalizedCut, HandBendsOfSeveralShapes)
{
  // Not one chosen setup: bends of 40 and 60 degrees, 8 and 12 landmarks, the bottom 40 % or 55 % held, the joint on
  // the centroid axis or shifted 30 % towards the inner side. Each must give stretch and compression labels that
  // agree with the ground truth on the clearly deformed faces.
  const std::string path = foldfree::testing::ExtractCGALMesh("hand.off", "NormalizedCut.handBends");
  if (path.empty())
  {
    GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
  }
  const TriangleSurface surface = ReadSurface(path);
  const PartitionOptions options;
  double worst = 1.0;
  for (const double angle : { 40.0, 60.0 })
  {
    for (const int landmarks : { 8, 12 })
    {
      for (const double hold : { 0.4, 0.55 })
      {
        for (const double shift : { 0.0, 0.3 })
        {
          const HandBend bend = BendHandAtJoint(surface.Vertices, angle, landmarks, hold, shift);
          ASSERT_TRUE(bend.Converged) << bend.Failure;
          const MeshPartition cut = PartitionDeformedMesh(surface.Vertices, bend.After, surface.Triangles, options);
          const MeshPartition partition = PartitionAndRefine(surface.Vertices, bend.After, surface.Triangles, options);
          Eigen::VectorXd det;
          Eigen::VectorXi truth;
          GradientGroundTruth(surface.Vertices, bend.After, surface.Triangles, options.NoDeformationBand, det, truth);
          int clear = 0;
          const double cutAgreement = ClearAgreement(cut, det, truth, options.NoDeformationBand, clear);
          const double agreement = ClearAgreement(partition, det, truth, options.NoDeformationBand, clear);
          worst = std::min(worst, agreement);
          // Adjacent regions of the normalized cut carry different labels (MergeSameLabelRegions).
          int sameLabelNeighbours = 0;
          for (const auto & [i, j] : FaceAdjacency(surface.Triangles))
          {
            sameLabelNeighbours += cut.Region(i) != cut.Region(j) && cut.Label(i) == cut.Label(j) ? 1 : 0;
          }
          EXPECT_EQ(sameLabelNeighbours, 0);
          double lengthBefore = 0.0;
          double lengthAfter = 0.0;
          for (const RegionPairRefinement & r : partition.Refinements)
          {
            lengthBefore += r.LengthBefore;
            lengthAfter += r.LengthAfter;
          }
          EXPECT_LE(lengthAfter, lengthBefore + 1e-9);
          std::cout << "bend " << angle << " deg, " << landmarks << " landmarks, hold " << hold << ", shift " << shift
                    << ": det in [" << det.minCoeff() << ", " << det.maxCoeff() << "], " << clear
                    << " clearly deformed faces, " << partition.Regions << " regions, agreement " << cutAgreement
                    << " (cut) " << agreement << " (refined), boundaries " << lengthBefore << " -> " << lengthAfter
                    << '\n';
          EXPECT_GE(agreement, 0.75) << angle << " deg, " << landmarks << " landmarks, hold " << hold << ", shift "
                                     << shift;
        }
      }
    }
  }
  std::cout << "worst agreement over the bends: " << worst << '\n';
}

TEST(NormalizedCut, BadInput)
{
  PointMatrix<3> v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  TriangleMatrix t(2, 3);
  t << 0, 1, 2, 0, 2, 3;
  EXPECT_NO_THROW(PartitionDeformedMesh(v, v, t));
  const PointMatrix<3> fewer = v.topRows(3);
  EXPECT_THROW(PartitionDeformedMesh(v, fewer, t), InputError);
  TriangleMatrix outOfRange = t;
  outOfRange(1, 2) = 4;
  EXPECT_THROW(PartitionDeformedMesh(v, v, outOfRange), InputError);
  outOfRange(1, 2) = -1;
  EXPECT_THROW(PartitionDeformedMesh(v, v, outOfRange), InputError);
  TriangleMatrix repeated = t;
  repeated(1, 2) = 2;
  EXPECT_THROW(PartitionDeformedMesh(v, v, repeated), InputError);
  PointMatrix<3> collapsed = v;
  collapsed.row(3) = collapsed.row(2);
  EXPECT_THROW(PartitionDeformedMesh(v, collapsed, t), InputError);
  EXPECT_THROW(PartitionDeformedMesh(collapsed, v, t), InputError);
  PartitionOptions bad;
  bad.StopRatio = 0.0;
  EXPECT_THROW(PartitionDeformedMesh(v, v, t, bad), InputError);
  EXPECT_NO_THROW(PartitionAndRefine(v, v, t));
  EXPECT_THROW(PartitionAndRefine(v, fewer, t), InputError);
  PartitionOptions noRings;
  noRings.RefinementRings = 0;
  EXPECT_THROW(PartitionAndRefine(v, v, t, noRings), InputError);
}

} // namespace
