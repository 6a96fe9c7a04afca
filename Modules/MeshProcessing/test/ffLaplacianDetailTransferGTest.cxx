// Detail transfer by Laplacian coordinates, thesis Sec. 6.4.3 (Eq. 6.5-6.7, 6.15-6.17): the uniform Laplacian, the
// delta-coordinates, reproduction without deformation, and the twisted-and-shrunk tube of Fig. 6-5 with embossed
// bumps, comparing the linear-interpolation baseline, Eq. 6.15 and Eq. 6.17.
#include "ffLaplacianDetailTransfer.h"

#include "ffInputErrorMessage.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace
{
using namespace foldfree;

constexpr double kPi = 3.14159265358979323846;
constexpr int kAround = 60;
constexpr int kAlong = 40;
constexpr double kLength = 6.0;
constexpr double kBumpHeight = 0.15;
constexpr double kBumpSigma = 0.3;

int
TubeIndex(int around, int along)
{
  return along * kAround + ((around % kAround) + kAround) % kAround;
}

double
RingZ(int along)
{
  return kLength * along / (kAlong - 1);
}

// Radius scale and twist angle of `based` at height z: 1 -> 0.6 and 0 -> 90 degrees, linearly along the tube.
double
RadiusScale(double z)
{
  return 1.0 - 0.4 * z / kLength;
}

double
TwistAngle(double z)
{
  return 0.5 * kPi * z / kLength;
}

TriangleMatrix
TubeTriangles()
{
  TriangleMatrix triangles(2 * kAround * (kAlong - 1), 3);
  int t = 0;
  for (int k = 0; k + 1 < kAlong; ++k)
  {
    for (int i = 0; i < kAround; ++i)
    {
      const int a = TubeIndex(i, k);
      const int b = TubeIndex(i + 1, k);
      const int c = TubeIndex(i + 1, k + 1);
      const int d = TubeIndex(i, k + 1);
      // Outward normals: (theta direction) x (z direction) is radial.
      triangles.row(t++) << a, b, c;
      triangles.row(t++) << a, c, d;
    }
  }
  return triangles;
}

struct Bump
{
  int Around;
  int Along;
};

const std::vector<Bump> &
Bumps()
{
  // Centres at z = 1.54, 3.08, 4.62 (twist 23, 46, 69 degrees; radius scale 0.90, 0.79, 0.69).
  static const std::vector<Bump> bumps{ { 5, 10 }, { 25, 20 }, { 45, 30 } };
  return bumps;
}

// Unit radius; with bumps, each vertex off the two end rings moves along its normal (radial) by the sum of Gaussians
// of height kBumpHeight in the surface distance (arc, z) to the bump centres.
PointMatrix<3>
Tube(bool withBumps)
{
  PointMatrix<3> vertices(kAround * kAlong, 3);
  for (int k = 0; k < kAlong; ++k)
  {
    for (int i = 0; i < kAround; ++i)
    {
      const double theta = 2.0 * kPi * i / kAround;
      double radius = 1.0;
      if (withBumps && k > 0 && k + 1 < kAlong)
      {
        for (const Bump & bump : Bumps())
        {
          double dTheta = std::abs(theta - 2.0 * kPi * bump.Around / kAround);
          dTheta = std::min(dTheta, 2.0 * kPi - dTheta);
          const double dz = RingZ(k) - RingZ(bump.Along);
          radius += kBumpHeight * std::exp(-(dTheta * dTheta + dz * dz) / (2.0 * kBumpSigma * kBumpSigma));
        }
      }
      vertices.row(TubeIndex(i, k)) << radius * std::cos(theta), radius * std::sin(theta), RingZ(k);
    }
  }
  return vertices;
}

// The base tube twisted and shrunk (Fig. 6-5b).
PointMatrix<3>
TwistedShrunkTube()
{
  PointMatrix<3> vertices(kAround * kAlong, 3);
  for (int k = 0; k < kAlong; ++k)
  {
    const double z = RingZ(k);
    for (int i = 0; i < kAround; ++i)
    {
      const double theta = 2.0 * kPi * i / kAround + TwistAngle(z);
      vertices.row(TubeIndex(i, k)) << RadiusScale(z) * std::cos(theta), RadiusScale(z) * std::sin(theta), z;
    }
  }
  return vertices;
}

std::vector<int>
EndRings()
{
  std::vector<int> fixed;
  for (int i = 0; i < kAround; ++i)
  {
    fixed.push_back(TubeIndex(i, 0));
    fixed.push_back(TubeIndex(i, kAlong - 1));
  }
  return fixed;
}

Eigen::Vector3d
VertexNormal(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, int vertex)
{
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    if (triangles(t, 0) == vertex || triangles(t, 1) == vertex || triangles(t, 2) == vertex)
    {
      const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
      const Eigen::Vector3d p1 = vertices.row(triangles(t, 1)).transpose();
      const Eigen::Vector3d p2 = vertices.row(triangles(t, 2)).transpose();
      normal += (p1 - p0).cross(p2 - p0);
    }
  }
  return normal.normalized();
}

struct BumpMeasure
{
  // Max over the vertices within 3 rings / 3 columns of the centre of (result - based) . (normal of based).
  double Height{ 0.0 };
  // Angle in degrees between (result - based) at the centre and the normal of based there.
  double AngleDegrees{ 0.0 };
};

BumpMeasure
MeasureBump(const PointMatrix<3> & result,
            const PointMatrix<3> & based,
            const TriangleMatrix & triangles,
            const Bump & bump)
{
  BumpMeasure measure;
  measure.Height = -std::numeric_limits<double>::infinity();
  for (int dk = -3; dk <= 3; ++dk)
  {
    for (int di = -3; di <= 3; ++di)
    {
      const int v = TubeIndex(bump.Around + di, bump.Along + dk);
      const Eigen::Vector3d offset = (result.row(v) - based.row(v)).transpose();
      measure.Height = std::max(measure.Height, offset.dot(VertexNormal(based, triangles, v)));
    }
  }
  const int c = TubeIndex(bump.Around, bump.Along);
  const Eigen::Vector3d offset = (result.row(c) - based.row(c)).transpose();
  const double cosine = std::clamp(offset.normalized().dot(VertexNormal(based, triangles, c)), -1.0, 1.0);
  measure.AngleDegrees = std::acos(cosine) * 180.0 / kPi;
  return measure;
}

TEST(LaplacianDetailTransfer, UniformLaplacianRowsAreIMinusMeanOfNeighbours)
{
  // A fan of 4 triangles around vertex 0 (degree 4) plus the rim vertices (degree 3).
  TriangleMatrix triangles(4, 3);
  triangles << 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1;
  const Eigen::SparseMatrix<double> laplacian = UniformLaplacian(5, triangles);
  const Eigen::MatrixXd dense(laplacian);
  EXPECT_DOUBLE_EQ(dense(0, 0), 1.0);
  for (int j = 1; j <= 4; ++j)
  {
    EXPECT_DOUBLE_EQ(dense(0, j), -0.25);
  }
  EXPECT_DOUBLE_EQ(dense(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(dense(1, 0), -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(dense(1, 2), -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(dense(1, 4), -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(dense(1, 3), 0.0);
  EXPECT_LT((dense * Eigen::VectorXd::Ones(5)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LaplacianDetailTransfer, DeltaCoordinatesOfPlanarGridInteriorVanish)
{
  constexpr int size = 8;
  PointMatrix<3> vertices(size * size, 3);
  TriangleMatrix triangles(2 * (size - 1) * (size - 1), 3);
  int t = 0;
  for (int y = 0; y < size; ++y)
  {
    for (int x = 0; x < size; ++x)
    {
      vertices.row(y * size + x) << 0.3 * x, 0.3 * y, 0.0;
      if (x + 1 < size && y + 1 < size)
      {
        const int a = y * size + x;
        triangles.row(t++) << a, a + 1, a + size + 1;
        triangles.row(t++) << a, a + size + 1, a + size;
      }
    }
  }
  const PointMatrix<3> delta = DeltaCoordinates(UniformLaplacian(vertices.rows(), triangles), vertices);
  double interiorMax = 0.0;
  double boundaryMax = 0.0;
  for (int y = 0; y < size; ++y)
  {
    for (int x = 0; x < size; ++x)
    {
      const double norm = delta.row(y * size + x).norm();
      if (x > 0 && y > 0 && x + 1 < size && y + 1 < size)
      {
        interiorMax = std::max(interiorMax, norm);
      }
      else
      {
        boundaryMax = std::max(boundaryMax, norm);
      }
    }
  }
  EXPECT_LT(interiorMax, 1e-14);
  // The boundary ones are not zero (the operator sees the one-sided ring), so the check above can fail.
  EXPECT_GT(boundaryMax, 0.05);
}

TEST(LaplacianDetailTransfer, WithoutDeformationEveryMethodReproducesTheDetail)
{
  const TriangleMatrix triangles = TubeTriangles();
  const PointMatrix<3> detailed0 = Tube(true);
  const PointMatrix<3> base0 = Tube(false);
  for (const DetailTransfer method :
       { DetailTransfer::LinearInterpolation, DetailTransfer::Rotation, DetailTransfer::RotationAndScale })
  {
    for (const double weight : { 1.0, std::numeric_limits<double>::infinity() })
    {
      DetailTransferOptions options;
      options.ConstraintWeight = weight;
      const PointMatrix<3> result = TransferDetail(detailed0, base0, base0, triangles, EndRings(), method, options);
      EXPECT_LT((result - detailed0).cwiseAbs().maxCoeff(), 1e-8)
        << "method " << static_cast<int>(method) << " weight " << weight;
    }
  }
}

TEST(LaplacianDetailTransfer, TwistedShrunkTubeRotationAndScaleKeepsScaledBumps)
{
  const TriangleMatrix triangles = TubeTriangles();
  const PointMatrix<3> detailed0 = Tube(true);
  const PointMatrix<3> base0 = Tube(false);
  const PointMatrix<3> based = TwistedShrunkTube();
  const std::vector<int> fixed = EndRings();

  const PointMatrix<3> linear =
    TransferDetail(detailed0, base0, based, triangles, fixed, DetailTransfer::LinearInterpolation);
  const PointMatrix<3> rotation = TransferDetail(detailed0, base0, based, triangles, fixed, DetailTransfer::Rotation);
  const PointMatrix<3> scaled =
    TransferDetail(detailed0, base0, based, triangles, fixed, DetailTransfer::RotationAndScale);
  const std::vector<VertexTransform> transforms = VertexTransforms(base0, based, triangles);

  // The source heights themselves, measured the same way, are kBumpHeight.
  for (const Bump & bump : Bumps())
  {
    EXPECT_NEAR(MeasureBump(detailed0, base0, triangles, bump).Height, kBumpHeight, 1e-12);
  }

  for (const Bump & bump : Bumps())
  {
    const double z = RingZ(bump.Along);
    const double s = RadiusScale(z);
    // Expected height with Eq. 6.17: the normal entry Sc_33 of the decomposition times the source height. A_i's normal
    // column is the Sumner-Popovic e4, whose length goes with the square root of the area, and the area scales by
    // s (circumference) x 1 (length; the twist shears the surface without changing its area), so
    // Sc_33 = sqrt(s) and the bump should stand 0.15 sqrt(s) -- neither 0.15 (no scaling, Eq. 6.15) nor 0.15 s
    // (which would need a normal that scales like the circumference).
    const double normalScale = transforms[static_cast<size_t>(TubeIndex(bump.Around, bump.Along))].Scale(2, 2);
    EXPECT_NEAR(normalScale, std::sqrt(s), 0.03 * std::sqrt(s));
    const double expected = kBumpHeight * std::sqrt(s);

    const BumpMeasure l = MeasureBump(linear, based, triangles, bump);
    const BumpMeasure r = MeasureBump(rotation, based, triangles, bump);
    const BumpMeasure sc = MeasureBump(scaled, based, triangles, bump);
    std::printf("bump at z=%.2f (twist %.0f deg, s=%.3f, Sc33=%.3f, expected 6.17 %.4f): height linear %.4f "
                "(angle %.1f deg), 6.15 %.4f (angle %.1f deg), 6.17 %.4f (angle %.1f deg)\n",
                z,
                TwistAngle(z) * 180.0 / kPi,
                s,
                normalScale,
                expected,
                l.Height,
                l.AngleDegrees,
                r.Height,
                r.AngleDegrees,
                sc.Height,
                sc.AngleDegrees);

    // Eq. 6.17: the height follows the local scale (within 5 %; measured < 1.1 %), and the bump points along the
    // normal. Eq. 6.15 (height ~0.15) misses this band at the two shrunk bumps.
    EXPECT_NEAR(sc.Height, expected, 0.05 * expected);
    EXPECT_LT(sc.AngleDegrees, 10.0);

    // Linear interpolation keeps the detail in the global axes: after the twist it leans by about the twist angle,
    // and its normal height errs by more than twice the error of Eq. 6.17.
    EXPECT_GT(std::abs(l.Height - expected), 2.0 * std::abs(sc.Height - expected));
    EXPECT_GT(l.AngleDegrees, 0.6 * TwistAngle(z) * 180.0 / kPi);

    // Eq. 6.15 rotates but does not scale: where the tube shrinks the bump keeps about its source height 0.15, too
    // large relative to the shrunk tube, i.e. higher than with Eq. 6.17 by about 0.15 (1 - sqrt(s)).
    EXPECT_LT(r.AngleDegrees, 10.0);
    EXPECT_NEAR(r.Height, kBumpHeight, 0.15 * kBumpHeight);
    EXPECT_GT(r.Height - sc.Height, 0.5 * kBumpHeight * (1.0 - std::sqrt(s)));
  }

  // The end rings stay near their targets with the soft constraints of Eq. 6.16 (weight 1) ...
  double softDrift = 0.0;
  for (const int j : fixed)
  {
    softDrift = std::max(softDrift, (scaled.row(j) - based.row(j)).norm());
  }
  EXPECT_LT(softDrift, 0.05);
  // ... and exactly on them with hard ones.
  DetailTransferOptions hard;
  hard.ConstraintWeight = std::numeric_limits<double>::infinity();
  const PointMatrix<3> hardResult =
    TransferDetail(detailed0, base0, based, triangles, fixed, DetailTransfer::RotationAndScale, hard);
  for (const int j : fixed)
  {
    EXPECT_EQ((hardResult.row(j) - based.row(j)).norm(), 0.0);
  }
  for (const Bump & bump : Bumps())
  {
    const double expected = kBumpHeight * std::sqrt(RadiusScale(RingZ(bump.Along)));
    EXPECT_NEAR(MeasureBump(hardResult, based, triangles, bump).Height, expected, 0.05 * expected);
  }
}

TEST(LaplacianDetailTransfer, NormalDetailOnlyDropsATangentialResampling)
{
  // detailed0 is the plain tube with its interior vertices slid along the surface (angle and height jittered): no
  // shape detail, only another sampling. The whole detail carries that sampling onto the twisted tube; its normal
  // part alone leaves the twisted tube's own vertices nearly where they are.
  const TriangleMatrix triangles = TubeTriangles();
  const PointMatrix<3> base0 = Tube(false);
  PointMatrix<3> detailed0 = base0;
  for (int k = 1; k + 1 < kAlong; ++k)
  {
    for (int i = 0; i < kAround; ++i)
    {
      const double theta = 2.0 * kPi * (i + 0.3 * std::sin(1.7 * i + 0.9 * k)) / kAround;
      const double z = RingZ(k) + 0.3 * (RingZ(1) - RingZ(0)) * std::cos(2.3 * i - 1.1 * k);
      detailed0.row(TubeIndex(i, k)) << std::cos(theta), std::sin(theta), z;
    }
  }
  const PointMatrix<3> based = TwistedShrunkTube();
  const std::vector<int> fixed = EndRings();
  DetailTransferOptions full;
  full.ConstraintWeight = std::numeric_limits<double>::infinity();
  DetailTransferOptions normal = full;
  normal.NormalDetailOnly = true;
  for (const DetailTransfer method : { DetailTransfer::RotationAndScale, DetailTransfer::LinearInterpolation })
  {
    const PointMatrix<3> whole = TransferDetail(detailed0, base0, based, triangles, fixed, method, full);
    const PointMatrix<3> normalOnly = TransferDetail(detailed0, base0, based, triangles, fixed, method, normal);
    const double wholeMove = (whole - based).rowwise().norm().maxCoeff();
    const double normalMove = (normalOnly - based).rowwise().norm().maxCoeff();
    std::printf("tangential resampling: largest move off the twisted tube's vertices %.4f (whole detail), %.4f "
                "(normal part)\n",
                wholeMove,
                normalMove);
    EXPECT_GT(wholeMove, 0.02);
    EXPECT_LT(normalMove, 0.2 * wholeMove);
  }
  // The bumps survive with the normal part alone, but stand higher: the tangential part of a bump's delta pulls its
  // flanks in (measured 0.155 / 0.153 / 0.133 against the expected 0.142 / 0.134 / 0.125 that the whole detail meets
  // within 1.1 %).
  const PointMatrix<3> bumps =
    TransferDetail(Tube(true), base0, based, triangles, fixed, DetailTransfer::RotationAndScale, normal);
  for (const Bump & bump : Bumps())
  {
    const double expected = kBumpHeight * std::sqrt(RadiusScale(RingZ(bump.Along)));
    const double height = MeasureBump(bumps, based, triangles, bump).Height;
    std::printf("bump at z=%.2f, normal detail only: height %.4f (expected 0.15 sqrt(s), which Eq. 6.17 with the whole "
                "detail meets: %.4f)\n",
                RingZ(bump.Along),
                height,
                expected);
    EXPECT_GT(height, expected);
    EXPECT_LT(height, 1.2 * expected);
  }
}

TEST(LaplacianDetailTransfer, VertexTransformsFactorTheLocalAffine)
{
  // On the twisted, shrunk tube: F_d^T A F_0 = Sh Sc R with Sh unit upper triangular, and F_d R F_0^T is a proper
  // rotation taking the rest normal to within a few degrees of the deformed normal.
  const TriangleMatrix triangles = TubeTriangles();
  const std::vector<VertexTransform> transforms = VertexTransforms(Tube(false), TwistedShrunkTube(), triangles);
  for (size_t i = 0; i < transforms.size(); ++i)
  {
    const VertexTransform & x = transforms[i];
    const Eigen::Matrix3d local = x.DeformedFrame.transpose() * x.Affine * x.RestFrame;
    const Eigen::Matrix3d shear = local * (x.Scale * x.Rotation).inverse();
    EXPECT_LT((shear.diagonal() - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff(), 1e-10) << i;
    EXPECT_LT(std::abs(shear(1, 0)) + std::abs(shear(2, 0)) + std::abs(shear(2, 1)), 1e-10) << i;
    const Eigen::Matrix3d rotation = x.DeformedFrame * x.Rotation * x.RestFrame.transpose();
    EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-10) << i;
    EXPECT_NEAR(rotation.determinant(), 1.0, 1e-10) << i;
    EXPECT_GT((rotation * x.RestFrame.col(2)).dot(x.DeformedFrame.col(2)), std::cos(10.0 * kPi / 180.0)) << i;
  }
}

TEST(LaplacianDetailTransfer, BadInputsThrowInputError)
{
  using foldfree::testing::Contains;
  using foldfree::testing::InputErrorMessage;
  const TriangleMatrix triangles = TubeTriangles();
  const PointMatrix<3> tube = Tube(false);
  const std::vector<int> fixed = EndRings();
  EXPECT_TRUE(
    Contains(InputErrorMessage(
               [&] { TransferDetail(tube, tube, tube.topRows(10), triangles, fixed, DetailTransfer::Rotation); }),
             "based"));
  EXPECT_TRUE(Contains(
    InputErrorMessage([&] { TransferDetail(tube, tube, tube, triangles, {}, DetailTransfer::Rotation); }), "fixed"));
  EXPECT_TRUE(Contains(
    InputErrorMessage([&] { TransferDetail(tube, tube, tube, triangles, { -1 }, DetailTransfer::Rotation); }), "-1"));
  DetailTransferOptions zero;
  zero.ConstraintWeight = 0.0;
  EXPECT_TRUE(Contains(
    InputErrorMessage([&] { TransferDetail(tube, tube, tube, triangles, fixed, DetailTransfer::Rotation, zero); }),
    "ConstraintWeight"));
  PointMatrix<3> nan = tube;
  nan(7, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { TransferDetail(nan, tube, tube, triangles, fixed, DetailTransfer::Rotation); }),
             "vertex 7"));
  TriangleMatrix bad = triangles;
  bad(3, 1) = 100000;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { UniformLaplacian(tube.rows(), bad); }), "triangle 3"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { UniformLaplacian(tube.rows() + 1, triangles); }), "no triangle"));
  // A second, unconstrained copy of the tube makes Eq. 6.16 singular.
  TriangleMatrix twice(2 * triangles.rows(), 3);
  twice << triangles, (triangles.array() + static_cast<int>(tube.rows())).matrix();
  PointMatrix<3> two(2 * tube.rows(), 3);
  two << tube, tube;
  EXPECT_TRUE(Contains(
    InputErrorMessage([&] { TransferDetail(two, two, two, twice, fixed, DetailTransfer::LinearInterpolation); }),
    "singular"));
}

} // namespace
