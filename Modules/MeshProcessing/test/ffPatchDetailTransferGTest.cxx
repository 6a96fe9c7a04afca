// Detail transfer between patches of different connectivity (thesis Sec. 6.4.3, Fig. 6-5): bumps on an open tube
// patch carried onto a twisted, shrunk tube patch triangulated differently (another resolution, rings graded along the
// axis), with the bump centres as positional constraints on the 2-D embeddings.
#include "ffPatchDetailTransfer.h"

#include "ffInputError.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace
{
using namespace foldfree;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSpan = 1.5 * kPi;
constexpr double kLength = 6.0;
constexpr double kBumpHeight = 0.15;
constexpr double kBumpSigma = 0.3;

/** An open tube patch: `columns` x `rings` vertices at angle kSpan i / (columns - 1) and height z(k). */
struct TubePatch
{
  int Columns{ 0 };
  int Rings{ 0 };
  std::vector<double> Theta;
  std::vector<double> Z;
  TriangleMatrix Triangles;

  int
  Index(int i, int k) const
  {
    return k * Columns + i;
  }
  std::array<int, 4>
  Corners() const
  {
    return { Index(0, 0), Index(Columns - 1, 0), Index(Columns - 1, Rings - 1), Index(0, Rings - 1) };
  }
};

TubePatch
MakePatch(int columns, int rings, double grading)
{
  TubePatch patch;
  patch.Columns = columns;
  patch.Rings = rings;
  for (int i = 0; i < columns; ++i)
  {
    patch.Theta.push_back(kSpan * i / (columns - 1));
  }
  for (int k = 0; k < rings; ++k)
  {
    patch.Z.push_back(kLength * std::pow(double(k) / (rings - 1), grading));
  }
  patch.Triangles.resize(2 * (columns - 1) * (rings - 1), 3);
  int t = 0;
  for (int k = 0; k + 1 < rings; ++k)
  {
    for (int i = 0; i + 1 < columns; ++i)
    {
      const int a = patch.Index(i, k);
      const int b = patch.Index(i + 1, k);
      const int c = patch.Index(i + 1, k + 1);
      const int d = patch.Index(i, k + 1);
      patch.Triangles.row(t++) << a, b, c;
      patch.Triangles.row(t++) << a, c, d;
    }
  }
  return patch;
}

struct BumpCentre
{
  double Theta;
  double Z;
};

const std::vector<BumpCentre> &
BumpCentres()
{
  static const std::vector<BumpCentre> centres{ { 0.3 * kSpan, 1.5 }, { 0.5 * kSpan, 3.0 }, { 0.7 * kSpan, 4.5 } };
  return centres;
}

double
RadiusScale(double z)
{
  return 1.0 - 0.4 * z / kLength;
}

double
TwistAngle(double z)
{
  return 0.25 * kPi * z / kLength;
}

/** The source tube (unit radius), with or without the Gaussian bumps (normal = radial). */
PointMatrix<3>
SourceTube(const TubePatch & patch, bool withBumps)
{
  PointMatrix<3> vertices(patch.Columns * patch.Rings, 3);
  for (int k = 0; k < patch.Rings; ++k)
  {
    for (int i = 0; i < patch.Columns; ++i)
    {
      double radius = 1.0;
      for (const BumpCentre & c : withBumps ? BumpCentres() : std::vector<BumpCentre>{})
      {
        const double d2 = std::pow(patch.Theta[i] - c.Theta, 2) + std::pow(patch.Z[k] - c.Z, 2);
        radius += kBumpHeight * std::exp(-d2 / (2.0 * kBumpSigma * kBumpSigma));
      }
      const double theta = patch.Theta[i];
      vertices.row(patch.Index(i, k)) << radius * std::cos(theta), radius * std::sin(theta), patch.Z[k];
    }
  }
  return vertices;
}

/** The target: the tube twisted and shrunk (no bumps). */
PointMatrix<3>
TargetTube(const TubePatch & patch)
{
  PointMatrix<3> vertices(patch.Columns * patch.Rings, 3);
  for (int k = 0; k < patch.Rings; ++k)
  {
    const double z = patch.Z[k];
    for (int i = 0; i < patch.Columns; ++i)
    {
      const double theta = patch.Theta[i] + TwistAngle(z);
      vertices.row(patch.Index(i, k)) << RadiusScale(z) * std::cos(theta), RadiusScale(z) * std::sin(theta), z;
    }
  }
  return vertices;
}

/** The vertex of `patch` nearest to (theta, z) in the parameter plane (arc on the unit tube, z). */
int
NearestVertex(const TubePatch & patch, double theta, double z)
{
  int best = -1;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < patch.Rings; ++k)
  {
    for (int i = 0; i < patch.Columns; ++i)
    {
      const double d = std::hypot(patch.Theta[i] - theta, patch.Z[k] - z);
      if (d < bestDistance)
      {
        bestDistance = d;
        best = patch.Index(i, k);
      }
    }
  }
  return best;
}

/** The outward (radial) normal of the twisted target at a vertex, analytically. */
Eigen::Vector3d
TargetNormal(const PointMatrix<3> & target, int v)
{
  return Eigen::Vector3d(target(v, 0), target(v, 1), 0.0).normalized();
}

/** Where the transferred bump stands: the largest normal offset over the target vertices within 2 sigma of (theta, z)
 * in the parameter plane, and that vertex. */
std::pair<double, int>
BumpApex(const PointMatrix<3> & result, const PointMatrix<3> & target, const TubePatch & patch, double theta, double z)
{
  double height = -std::numeric_limits<double>::infinity();
  int apex = -1;
  for (int k = 0; k < patch.Rings; ++k)
  {
    for (int i = 0; i < patch.Columns; ++i)
    {
      if (std::hypot(patch.Theta[i] - theta, patch.Z[k] - z) > 2.0 * kBumpSigma)
      {
        continue;
      }
      const int v = patch.Index(i, k);
      const double h = (result.row(v) - target.row(v)).dot(TargetNormal(target, v).transpose());
      if (h > height)
      {
        height = h;
        apex = v;
      }
    }
  }
  return { height, apex };
}

TEST(PatchDetailTransfer, BumpsReachATwistedShrunkTubeOfAnotherConnectivity)
{
  // Source 46 x 41 vertices, uniform rings; target 31 x 29, rings graded (z ~ u^1.4), so neither the vertices nor the
  // embeddings correspond.
  const TubePatch source = MakePatch(46, 41, 1.0);
  const TubePatch target = MakePatch(31, 29, 1.4);
  const PointMatrix<3> detailed = SourceTube(source, true);
  const PointMatrix<3> base = SourceTube(source, false);
  const PointMatrix<3> targetBase = TargetTube(target);

  std::vector<std::pair<int, int>> landmarks;
  std::vector<int> targetCentres;
  for (const BumpCentre & c : BumpCentres())
  {
    const int t = NearestVertex(target, c.Theta, c.Z);
    landmarks.emplace_back(NearestVertex(source, c.Theta, c.Z), t);
    targetCentres.push_back(t);
  }

  PatchDetailTransferReport report;
  const PointMatrix<3> withLandmarks = TransferDetailBetweenPatches(detailed,
                                                                    base,
                                                                    source.Triangles,
                                                                    source.Corners(),
                                                                    targetBase,
                                                                    target.Triangles,
                                                                    target.Corners(),
                                                                    landmarks,
                                                                    report);
  EXPECT_EQ(report.FlippedTriangles, 0);
  EXPECT_LT(report.LandmarkResidual, 1e-3);
  PatchDetailTransferReport free;
  const PointMatrix<3> withoutLandmarks = TransferDetailBetweenPatches(
    detailed, base, source.Triangles, source.Corners(), targetBase, target.Triangles, target.Corners(), {}, free);
  PatchDetailTransferOptions rotationOnly;
  rotationOnly.Method = DetailTransfer::Rotation;
  const PointMatrix<3> eq615 = TransferDetailBetweenPatches(detailed,
                                                            base,
                                                            source.Triangles,
                                                            source.Corners(),
                                                            targetBase,
                                                            target.Triangles,
                                                            target.Corners(),
                                                            landmarks,
                                                            report,
                                                            rotationOnly);

  // The boundary loop is held exactly.
  for (int i = 0; i < target.Columns; ++i)
  {
    for (const int k : { 0, target.Rings - 1 })
    {
      EXPECT_EQ((withLandmarks.row(target.Index(i, k)) - targetBase.row(target.Index(i, k))).norm(), 0.0);
    }
  }

  for (std::size_t b = 0; b < BumpCentres().size(); ++b)
  {
    const int t = targetCentres[b];
    const double theta = target.Theta[std::size_t(t % target.Columns)];
    const double z = target.Z[std::size_t(t / target.Columns)];
    // Eq. 6.17's normal scale is the square root of the area change: circumference s, length 1.
    const double expected = kBumpHeight * std::sqrt(RadiusScale(z));
    const auto [height, apex] = BumpApex(withLandmarks, targetBase, target, theta, z);
    const auto [freeHeight, freeApex] = BumpApex(withoutLandmarks, targetBase, target, theta, z);
    const auto [rotationHeight, rotationApex] = BumpApex(eq615, targetBase, target, theta, z);
    const double apexOffset = (targetBase.row(apex) - targetBase.row(t)).norm();
    const double freeOffset = (targetBase.row(freeApex) - targetBase.row(t)).norm();
    std::printf("bump %zu at z=%.2f (s=%.3f): expected %.4f; with landmarks height %.4f, apex %.3f from the landmark; "
                "without landmarks %.4f, apex %.3f off; Eq. 6.15 %.4f\n",
                b,
                z,
                RadiusScale(z),
                expected,
                height,
                apexOffset,
                freeHeight,
                freeOffset,
                rotationHeight);
    EXPECT_NEAR(height, expected, 0.08 * expected);
    // The apex sits on the landmark vertex (or its neighbour: the target's column spacing is 0.157).
    EXPECT_LT(apexOffset, 0.2);
    // Without the scale, the bump keeps about its source height on the shrunk tube.
    EXPECT_GT(rotationHeight - height, 0.5 * kBumpHeight * (1.0 - std::sqrt(RadiusScale(z))));
  }
}

TEST(PatchDetailTransfer, BadLandmarksAreRefused)
{
  const TubePatch source = MakePatch(12, 10, 1.0);
  const TubePatch target = MakePatch(10, 9, 1.2);
  const PointMatrix<3> base = SourceTube(source, false);
  const PointMatrix<3> targetBase = TargetTube(target);
  PatchDetailTransferReport report;
  const auto run = [&](const std::vector<std::pair<int, int>> & landmarks)
  {
    return TransferDetailBetweenPatches(base,
                                        base,
                                        source.Triangles,
                                        source.Corners(),
                                        targetBase,
                                        target.Triangles,
                                        target.Corners(),
                                        landmarks,
                                        report);
  };
  EXPECT_NO_THROW(run({}));
  EXPECT_THROW(run({ { source.Index(5, 5), 1000 } }), InputError);
  EXPECT_THROW(run({ { source.Index(0, 5), target.Index(4, 4) } }), InputError); // on the source boundary
  EXPECT_THROW(run({ { source.Index(5, 5), target.Index(4, 4) }, { source.Index(5, 5), target.Index(5, 4) } }),
               InputError);
  const PointMatrix<3> fewer = base.topRows(base.rows() - 1);
  EXPECT_THROW(
    TransferDetailBetweenPatches(
      base, fewer, source.Triangles, source.Corners(), targetBase, target.Triangles, target.Corners(), {}, report),
    InputError);
}

} // namespace
