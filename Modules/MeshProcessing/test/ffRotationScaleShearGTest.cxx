// The rotation-scale-shear decomposition of thesis Sec. 6.4.3 (Eq. 6.10-6.14) and the Sumner-Popovic deformation
// gradient of Sec. 6.3: reconstruction and structure on random matrices, the reflection case, closed forms of the
// scales, hand-computed examples, and the bad inputs.
#include "ffRotationScaleShear.h"

#include "ffInputErrorMessage.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{
using namespace foldfree;

const Eigen::Matrix3d kMirror = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();

double
MaxAbs(const Eigen::Matrix3d & m)
{
  return m.cwiseAbs().maxCoeff();
}

Eigen::Matrix3d
RandomMatrix(std::mt19937 & generator)
{
  std::uniform_real_distribution<double> entry(-2.0, 2.0);
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      m(i, j) = entry(generator);
    }
  }
  return m;
}

Eigen::Matrix3d
RandomRotation(std::mt19937 & generator)
{
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> angle(-EIGEN_PI, EIGEN_PI);
  const Eigen::Vector3d axis(gaussian(generator), gaussian(generator), gaussian(generator));
  return Eigen::AngleAxisd(angle(generator), axis.normalized()).toRotationMatrix();
}

// The structure the header promises, checked against the input without using Matrix().
void
ExpectValidDecomposition(const Eigen::Matrix3d & a, const RotationScaleShear & d, double tolerance)
{
  const Eigen::Matrix3d & r = d.Rotation;
  EXPECT_LE(MaxAbs(r * r.transpose() - Eigen::Matrix3d::Identity()), tolerance) << "R is not orthonormal";
  EXPECT_NEAR(r.determinant(), 1.0, tolerance) << "R is not a proper rotation";
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_GT(d.Scale(i, i), 0.0);
    EXPECT_EQ(d.Shear(i, i), 1.0);
    for (int j = 0; j < 3; ++j)
    {
      if (i != j)
      {
        EXPECT_EQ(d.Scale(i, j), 0.0) << "Sc is not diagonal";
      }
      if (j < i)
      {
        EXPECT_EQ(d.Shear(i, j), 0.0) << "Sh is not upper triangular";
      }
    }
  }
  const bool reflected = a.determinant() < 0.0;
  EXPECT_EQ(d.Reflection, reflected ? kMirror : Eigen::Matrix3d::Identity());
  // Eq. 6.14 multiplied out here rather than through Matrix(), which is checked separately.
  EXPECT_LE(MaxAbs(d.Reflection * d.Shear * d.Scale * d.Rotation - a), tolerance) << a;
  EXPECT_LE(MaxAbs(d.Matrix() - a), tolerance);

  // Closed forms of Eq. 6.10/6.12, independent of the Gram-Schmidt code. The rows of the matrix that is actually
  // decomposed (B = diag(1, 1, -1) A when reflected) are b_1 = a_1, b_2 = a_2, b_3 = +-a_3:
  //   r_3 = b_3 / |b_3|, ||a'_3|| = |a_3|;
  //   ||a'_2|| = distance of a_2 from the line of a_3 = |a_2 x a_3| / |a_3|;
  //   ||a'_1|| = distance of a_1 from the plane of a_2, a_3 = |det A| / |a_2 x a_3|.
  const Eigen::Vector3d a2 = a.row(1).transpose();
  const Eigen::Vector3d a3 = a.row(2).transpose();
  const double s = reflected ? -1.0 : 1.0;
  EXPECT_LE((r.row(2).transpose() - s * a3 / a3.norm()).cwiseAbs().maxCoeff(), tolerance);
  // The closed forms carry their own rounding (an LU determinant for ||a'_1||), hence the looser relative bound.
  const auto near = [](double value, double expected)
  { return std::abs(value - expected) <= 1e-10 * (1.0 + expected); };
  EXPECT_PRED2(near, d.Scale(2, 2), a3.norm());
  EXPECT_PRED2(near, d.Scale(1, 1), a2.cross(a3).norm() / a3.norm());
  EXPECT_PRED2(near, d.Scale(0, 0), std::abs(a.determinant()) / a2.cross(a3).norm());
  // r_2 lies in the plane of a_2, a_3 (Eq. 6.10), so it is orthogonal to a_2 x a_3.
  EXPECT_LE(std::abs(r.row(1).dot(a2.cross(a3).normalized().transpose())), tolerance);
}

TEST(RotationScaleShear, ReconstructsRandomMatrices)
{
  std::mt19937 generator(20240611);
  int reflected = 0;
  for (int k = 0; k < 1000; ++k)
  {
    const Eigen::Matrix3d a = RandomMatrix(generator);
    const RotationScaleShear d = DecomposeRotationScaleShear(a);
    ExpectValidDecomposition(a, d, 1e-12);
    reflected += a.determinant() < 0.0 ? 1 : 0;
    if (::testing::Test::HasFailure())
    {
      FAIL() << "first failure at sample " << k << ":\n" << a;
    }
  }
  // Both branches of Eq. 6.14 were exercised (about half the random matrices have a negative determinant).
  EXPECT_GT(reflected, 300);
  EXPECT_LT(reflected, 700);
}

TEST(RotationScaleShear, RecoversKnownFactorsOfReflectedInputs)
{
  // Built as A = diag(1, 1, -1) Sh0 Sc0 R0 with R0 proper: the RQ factorization with a positive diagonal is unique,
  // so the decomposition must return exactly these factors.
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> scale(0.2, 3.0);
  std::uniform_real_distribution<double> shear(-1.5, 1.5);
  for (int k = 0; k < 200; ++k)
  {
    const Eigen::Matrix3d r0 = RandomRotation(generator);
    const Eigen::Matrix3d sc0 = Eigen::Vector3d(scale(generator), scale(generator), scale(generator)).asDiagonal();
    Eigen::Matrix3d sh0 = Eigen::Matrix3d::Identity();
    sh0(0, 1) = shear(generator);
    sh0(0, 2) = shear(generator);
    sh0(1, 2) = shear(generator);
    const Eigen::Matrix3d a = kMirror * sh0 * sc0 * r0;
    ASSERT_LT(a.determinant(), 0.0);
    const RotationScaleShear d = DecomposeRotationScaleShear(a);
    EXPECT_EQ(d.Reflection, kMirror);
    EXPECT_LE(MaxAbs(d.Rotation - r0), 1e-12);
    EXPECT_LE(MaxAbs(d.Scale - sc0), 1e-12);
    EXPECT_LE(MaxAbs(d.Shear - sh0), 1e-12);
    ExpectValidDecomposition(a, d, 1e-12);
  }
}

TEST(RotationScaleShear, RandomReflectedMatricesStayProper)
{
  // Negating one row of a positive-determinant matrix: the plain Gram-Schmidt R would be a reflection.
  std::mt19937 generator(99);
  for (int k = 0; k < 200; ++k)
  {
    Eigen::Matrix3d a = RandomMatrix(generator);
    if (a.determinant() > 0.0)
    {
      a.row(k % 3) *= -1.0;
    }
    ASSERT_LT(a.determinant(), 0.0);
    const RotationScaleShear d = DecomposeRotationScaleShear(a);
    EXPECT_EQ(d.Reflection, kMirror);
    ExpectValidDecomposition(a, d, 1e-12);
  }
}

TEST(RotationScaleShear, MirrorsDecomposeByHand)
{
  // A = diag(1, 1, -1): B = diag(1, 1, -1) A = I, so R = Sc = Sh = I and Reflection = the mirror.
  RotationScaleShear d = DecomposeRotationScaleShear(kMirror);
  EXPECT_EQ(d.Reflection, kMirror);
  EXPECT_LE(MaxAbs(d.Rotation - Eigen::Matrix3d::Identity()), 1e-15);
  EXPECT_LE(MaxAbs(d.Scale - Eigen::Matrix3d::Identity()), 1e-15);
  EXPECT_LE(MaxAbs(d.Shear - Eigen::Matrix3d::Identity()), 1e-15);

  // A = -I (det -1): B = diag(-1, -1, 1) has rows b_3 = (0, 0, 1), b_2 = (0, -1, 0), b_1 = (-1, 0, 0), already
  // orthonormal, so Eq. 6.10 gives r_i = b_i: R = diag(-1, -1, 1), the half turn about z (det +1), Sc = Sh = I.
  d = DecomposeRotationScaleShear(-Eigen::Matrix3d::Identity());
  EXPECT_EQ(d.Reflection, kMirror);
  EXPECT_LE(MaxAbs(d.Rotation - Eigen::Matrix3d(Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal())), 1e-15);
  EXPECT_LE(MaxAbs(d.Scale - Eigen::Matrix3d::Identity()), 1e-15);
  EXPECT_LE(MaxAbs(d.Shear - Eigen::Matrix3d::Identity()), 1e-15);
}

TEST(RotationScaleShear, PureRotationHasUnitScaleAndShear)
{
  std::mt19937 generator(3);
  for (int k = 0; k < 100; ++k)
  {
    const Eigen::Matrix3d q = RandomRotation(generator);
    const RotationScaleShear d = DecomposeRotationScaleShear(q);
    EXPECT_EQ(d.Reflection, Eigen::Matrix3d::Identity());
    EXPECT_LE(MaxAbs(d.Scale - Eigen::Matrix3d::Identity()), 1e-14);
    EXPECT_LE(MaxAbs(d.Shear - Eigen::Matrix3d::Identity()), 1e-14);
    EXPECT_LE(MaxAbs(d.Rotation - q), 1e-14);
  }
}

TEST(RotationScaleShear, DiagonalScaleIsTheScale)
{
  const Eigen::Matrix3d a = Eigen::Vector3d(2.0, 0.5, 3.0).asDiagonal();
  const RotationScaleShear d = DecomposeRotationScaleShear(a);
  EXPECT_EQ(d.Reflection, Eigen::Matrix3d::Identity());
  EXPECT_LE(MaxAbs(d.Scale - a), 1e-15);
  EXPECT_LE(MaxAbs(d.Shear - Eigen::Matrix3d::Identity()), 1e-15);
  EXPECT_LE(MaxAbs(d.Rotation - Eigen::Matrix3d::Identity()), 1e-15);
}

TEST(RotationScaleShear, HandComputedUpperTriangularExample)
{
  // Rows a_1 = (2, 1, 0), a_2 = (0, 3, 0), a_3 = (0, 0, 1).
  // Eq. 6.10: r_3 = a_3 / 1 = e_3; <a_2, r_3> = 0, a'_2 = (0, 3, 0), r_2 = e_2; <a_1, r_3> = 0, <a_1, r_2> = 1,
  // a'_1 = (2, 0, 0), r_1 = e_1. So R = I and U (Eq. 6.11) = A = [[2, 1, 0], [0, 3, 0], [0, 0, 1]].
  // Eq. 6.12: Sc = diag(2, 3, 1). Sh = U Sc^-1 = [[1, 1/3, 0], [0, 1, 0], [0, 0, 1]]: Sh Sc = [[2, 1, 0], ...] = U.
  // (Eq. 6.13's printed entry <a_1, r_2> = 1 would give Sh Sc = [[2, 3, 0], ...], which is not A.)
  Eigen::Matrix3d a;
  a << 2, 1, 0, 0, 3, 0, 0, 0, 1;
  const RotationScaleShear d = DecomposeRotationScaleShear(a);
  Eigen::Matrix3d shear;
  shear << 1, 1.0 / 3.0, 0, 0, 1, 0, 0, 0, 1;
  EXPECT_EQ(d.Reflection, Eigen::Matrix3d::Identity());
  EXPECT_LE(MaxAbs(d.Rotation - Eigen::Matrix3d::Identity()), 1e-15);
  EXPECT_LE(MaxAbs(d.Scale - Eigen::Matrix3d(Eigen::Vector3d(2.0, 3.0, 1.0).asDiagonal())), 1e-15);
  EXPECT_LE(MaxAbs(d.Shear - shear), 1e-15);
}

// Rows a_1 = (2, 10, 5), a_2 = (0, 7, 1), a_3 = (0, 3, 4); det A = 2 (7 * 4 - 1 * 3) = 50.
// Eq. 6.10 by hand:
//   r_3 = a_3 / ||a_3|| = (0, 3, 4) / 5 = (0, 0.6, 0.8), ||a'_3|| = 5.
//   <a_2, r_3> = 7 * 0.6 + 1 * 0.8 = 5; a'_2 = (0, 7, 1) - 5 (0, 0.6, 0.8) = (0, 4, -3), ||a'_2|| = 5,
//   r_2 = (0, 0.8, -0.6).
//   <a_1, r_3> = 10 * 0.6 + 5 * 0.8 = 10; <a_1, r_2> = 10 * 0.8 - 5 * 0.6 = 5;
//   a'_1 = (2, 10, 5) - 10 (0, 0.6, 0.8) - 5 (0, 0.8, -0.6) = (2, 0, 0), ||a'_1|| = 2, r_1 = (1, 0, 0).
// det R = 1 * (0.8 * 0.8 + 0.6 * 0.6) = 1: proper. Eq. 6.11: U = [[2, 5, 10], [0, 5, 5], [0, 0, 5]].
// Eq. 6.12: Sc = diag(2, 5, 5). Sh = U Sc^-1 = [[1, 5/5, 10/5], [0, 1, 5/5], [0, 0, 1]] = [[1, 1, 2], [0, 1, 1],
// [0, 0, 1]]. Check U R: row 1 = 2 r_1 + 5 r_2 + 10 r_3 = (2, 4 + 6, -3 + 8) = (2, 10, 5); row 2 = 5 r_2 + 5 r_3 =
// (0, 7, 1); row 3 = 5 r_3 = (0, 3, 4).
Eigen::Matrix3d
HandExample()
{
  Eigen::Matrix3d a;
  a << 2, 10, 5, 0, 7, 1, 0, 3, 4;
  return a;
}

void
ExpectHandExampleFactors(const RotationScaleShear & d)
{
  Eigen::Matrix3d rotation;
  rotation << 1, 0, 0, 0, 0.8, -0.6, 0, 0.6, 0.8;
  Eigen::Matrix3d shear;
  shear << 1, 1, 2, 0, 1, 1, 0, 0, 1;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_NEAR(d.Rotation(i, j), rotation(i, j), 1e-15) << "R(" << i << ", " << j << ")";
      EXPECT_NEAR(d.Shear(i, j), shear(i, j), 1e-14) << "Sh(" << i << ", " << j << ")";
    }
  }
  EXPECT_NEAR(d.Scale(0, 0), 2.0, 1e-14);
  EXPECT_NEAR(d.Scale(1, 1), 5.0, 1e-14);
  EXPECT_NEAR(d.Scale(2, 2), 5.0, 1e-14);
}

TEST(RotationScaleShear, HandComputedExample)
{
  const RotationScaleShear d = DecomposeRotationScaleShear(HandExample());
  EXPECT_EQ(d.Reflection, Eigen::Matrix3d::Identity());
  ExpectHandExampleFactors(d);
  EXPECT_LE(MaxAbs(d.Matrix() - HandExample()), 1e-14);
}

TEST(RotationScaleShear, HandComputedReflectedExample)
{
  // A = diag(1, 1, -1) * HandExample() (row 3 negated, det -50). Eq. 6.14: B = diag(1, 1, -1) A is the hand example,
  // so the factors are the same and Reflection = diag(1, 1, -1).
  const Eigen::Matrix3d a = kMirror * HandExample();
  const RotationScaleShear d = DecomposeRotationScaleShear(a);
  EXPECT_EQ(d.Reflection, kMirror);
  ExpectHandExampleFactors(d);
  EXPECT_LE(MaxAbs(d.Matrix() - a), 1e-14);
}

TEST(RotationScaleShear, IndependentOfUnits)
{
  // R and Sh do not depend on the scale of A and Sc scales with it, even where the row norms would overflow or
  // underflow if they were computed directly.
  const RotationScaleShear reference = DecomposeRotationScaleShear(HandExample());
  for (const double factor : { 1e-300, 1e-150, 1e150, 1e300 })
  {
    const RotationScaleShear d = DecomposeRotationScaleShear(factor * HandExample());
    EXPECT_LE(MaxAbs(d.Rotation - reference.Rotation), 1e-14) << factor;
    EXPECT_LE(MaxAbs(d.Shear - reference.Shear), 1e-14) << factor;
    EXPECT_LE(MaxAbs(d.Scale / factor - reference.Scale), 1e-13) << factor;
  }
}

TEST(RotationScaleShear, IllConditionedRowsKeepRotationOrthonormal)
{
  // Rows about 1e-8 apart in angle (condition number ~1e8): one Gram-Schmidt pass leaves R non-orthogonal at about
  // eps * cond (classical: eps * cond^2), far above rounding; the second pass brings it back to rounding.
  const Eigen::RowVector3d base(1.0, 0.3, 0.7);
  Eigen::Matrix3d a;
  a.row(0) = base + 1e-8 * Eigen::RowVector3d(-0.4, 0.1, 0.6);
  a.row(1) = base + 1e-8 * Eigen::RowVector3d(0.2, -0.5, 0.9);
  a.row(2) = base;
  const RotationScaleShear d = DecomposeRotationScaleShear(a);
  EXPECT_LE(MaxAbs(d.Rotation * d.Rotation.transpose() - Eigen::Matrix3d::Identity()), 1e-14);
  EXPECT_NEAR(d.Rotation.determinant(), 1.0, 1e-14);
  EXPECT_LE(MaxAbs(d.Matrix() - a), 1e-14);
}

TEST(RotationScaleShear, SingularOrNonFiniteThrows)
{
  using foldfree::testing::Contains;
  using foldfree::testing::InputErrorMessage;
  const auto message = [](const Eigen::Matrix3d & a)
  { return InputErrorMessage([&] { DecomposeRotationScaleShear(a); }); };

  EXPECT_TRUE(Contains(message(Eigen::Matrix3d::Zero()), "singular"));
  Eigen::Matrix3d rank2;
  rank2 << 1, 2, 3, 4, 5, 6, 5, 7, 9; // row 3 = row 1 + row 2
  EXPECT_TRUE(Contains(message(rank2), "singular")) << message(rank2);
  Eigen::Matrix3d rank2Top;
  rank2Top << 2, 4, 6, 1, 0, 0, 1, 2, 3; // row 1 = 2 row 3: found at a'_1
  EXPECT_TRUE(Contains(message(rank2Top), "row 1")) << message(rank2Top);
  Eigen::Matrix3d zeroRow = Eigen::Matrix3d::Identity();
  zeroRow.row(2).setZero();
  EXPECT_TRUE(Contains(message(zeroRow), "row 3")) << message(zeroRow);
  Eigen::Matrix3d rank1 = Eigen::Vector3d(1, 2, 3) * Eigen::RowVector3d(4, 5, 6);
  EXPECT_TRUE(Contains(message(rank1), "singular"));

  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(message(nan), "non-finite entry at row 2, column 3")) << message(nan);
  Eigen::Matrix3d inf = Eigen::Matrix3d::Identity();
  inf(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(message(inf), "non-finite")) << message(inf);

  // Invertible but tiny: not singular (the test is relative to the matrix' own scale).
  EXPECT_EQ(message(1e-200 * Eigen::Matrix3d::Identity()), "");
}

TEST(SumnerPopovicFrame, HandComputedFrame)
{
  // v1 = 0, v2 = (2, 0, 0), v3 = (0, 2, 0): e1 x e2 = (0, 0, 4), |e1 x e2| = 4, v4 - v1 = (0, 0, 4) / sqrt(4) =
  // (0, 0, 2). The frame is 2 I (columns e1, e2, e4).
  const Eigen::Matrix3d frame =
    SumnerPopovicFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 2, 0));
  EXPECT_LE(MaxAbs(frame - 2.0 * Eigen::Matrix3d::Identity()), 1e-15);
}

TEST(SumnerPopovicFrame, FourthEdgeIsNormalWithSqrtAreaLength)
{
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> coordinate(-5.0, 5.0);
  const auto point = [&]
  { return Eigen::Vector3d(coordinate(generator), coordinate(generator), coordinate(generator)); };
  for (int k = 0; k < 200; ++k)
  {
    const Eigen::Vector3d v1 = point();
    const Eigen::Vector3d v2 = point();
    const Eigen::Vector3d v3 = point();
    const Eigen::Matrix3d frame = SumnerPopovicFrame(v1, v2, v3);
    const Eigen::Vector3d e1 = v2 - v1;
    const Eigen::Vector3d e2 = v3 - v1;
    EXPECT_EQ(Eigen::Vector3d(frame.col(0)), e1);
    EXPECT_EQ(Eigen::Vector3d(frame.col(1)), e2);
    const Eigen::Vector3d e4 = frame.col(2);
    EXPECT_LE(std::abs(e4.dot(e1)), 1e-12 * e4.norm() * e1.norm());
    EXPECT_LE(std::abs(e4.dot(e2)), 1e-12 * e4.norm() * e2.norm());
    const double doubleArea = e1.cross(e2).norm();
    EXPECT_NEAR(e4.norm(), std::sqrt(doubleArea), 1e-12 * std::sqrt(doubleArea));
    // On the side of e1 x e2 (right-handed frame): det = e4 . (e1 x e2) = |e1 x e2|^(3/2).
    EXPECT_NEAR(frame.determinant(), std::pow(doubleArea, 1.5), 1e-11 * std::pow(doubleArea, 1.5));
  }
}

TEST(SumnerPopovicFrame, DegenerateTriangleThrows)
{
  using foldfree::testing::Contains;
  using foldfree::testing::InputErrorMessage;
  const auto message = [](const Eigen::Vector3d & a, const Eigen::Vector3d & b, const Eigen::Vector3d & c)
  { return InputErrorMessage([&] { SumnerPopovicFrame(a, b, c); }); };
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  EXPECT_TRUE(Contains(message(o, Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2)), "degenerate"));
  EXPECT_TRUE(Contains(message(o, o, Eigen::Vector3d(1, 0, 0)), "degenerate"));
  EXPECT_TRUE(Contains(message(o, o, o), "degenerate"));
  EXPECT_TRUE(Contains(message(o, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(std::nan(""), 0, 0)), "non-finite"));
}

TEST(TriangleDeformationGradient, SimilarityIsRecovered)
{
  // For M = s Q (Q a rotation, s > 0) the deformed edges are s Q e1, s Q e2 and (s Q e1) x (s Q e2) = s^2 Q (e1 x e2)
  // (det Q = 1), so the deformed normal edge is s^2 Q (e1 x e2) / sqrt(s^2 |e1 x e2|) = s Q e4: the whole frame is
  // mapped by M, and A = M (s Q F) F^-1. A translation does not enter (edges only).
  // det A = s^3: the area scales by s^2 and the normal edge by s, i.e. det = (area ratio)^(3/2) = (s^2)^(3/2).
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  std::uniform_real_distribution<double> scale(0.1, 4.0);
  const auto point = [&]
  { return Eigen::Vector3d(coordinate(generator), coordinate(generator), coordinate(generator)); };
  for (int k = 0; k < 200; ++k)
  {
    const Eigen::Vector3d v1 = point();
    const Eigen::Vector3d v2 = point();
    const Eigen::Vector3d v3 = point();
    const double s = scale(generator);
    const Eigen::Matrix3d m = s * RandomRotation(generator);
    const Eigen::Vector3d t = point();
    const Eigen::Matrix3d a = TriangleDeformationGradient(v1, v2, v3, m * v1 + t, m * v2 + t, m * v3 + t);
    EXPECT_LE(MaxAbs(a - m), 1e-11 * s) << "s = " << s;
    EXPECT_NEAR(a.determinant(), s * s * s, 1e-10 * s * s * s);

    // The rotation-scale-shear decomposition then splits M back: R = Q, Sc = s I, Sh = I.
    const RotationScaleShear d = DecomposeRotationScaleShear(a);
    EXPECT_EQ(d.Reflection, Eigen::Matrix3d::Identity());
    EXPECT_LE(MaxAbs(d.Rotation - m / s), 1e-10);
    EXPECT_LE(MaxAbs(d.Scale - s * Eigen::Matrix3d::Identity()), 1e-10 * s);
    EXPECT_LE(MaxAbs(d.Shear - Eigen::Matrix3d::Identity()), 1e-10);
  }
}

TEST(TriangleDeformationGradient, HandComputedStretch)
{
  // Rest (0,0,0), (1,0,0), (0,1,0): e1 = x, e2 = y, |e1 x e2| = 1, e4 = (0, 0, 1): frame I.
  // Deformed (0,0,0), (4,0,0), (0,1,0): e1 = (4,0,0), e2 = (0,1,0), e1 x e2 = (0,0,4), e4 = (0,0,4)/2 = (0,0,2).
  // A = diag(4, 1, 2) I^-1; det A = 8 = (area ratio 4)^(3/2).
  const Eigen::Matrix3d a = TriangleDeformationGradient(Eigen::Vector3d(0, 0, 0),
                                                        Eigen::Vector3d(1, 0, 0),
                                                        Eigen::Vector3d(0, 1, 0),
                                                        Eigen::Vector3d(0, 0, 0),
                                                        Eigen::Vector3d(4, 0, 0),
                                                        Eigen::Vector3d(0, 1, 0));
  EXPECT_LE(MaxAbs(a - Eigen::Matrix3d(Eigen::Vector3d(4.0, 1.0, 2.0).asDiagonal())), 1e-15);
  EXPECT_NEAR(a.determinant(), 8.0, 1e-14);
}

TEST(TriangleDeformationGradient, GeneralAffineMapsEdgesAndDeterminantIsVolumeRatio)
{
  // For a general M only the in-plane edges follow M (A e1 = M e1, A e2 = M e2); the normal edge goes to the deformed
  // triangle's own normal edge. det of a frame = e4 . (e1 x e2) = |e1 x e2|^(3/2), so det A = Vol_d / Vol_0 =
  // (area_d / area_0)^(3/2) > 0 even when det M < 0 (Sec. 6.3's volume ratio is never negative).
  std::mt19937 generator(13);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  const auto point = [&]
  { return Eigen::Vector3d(coordinate(generator), coordinate(generator), coordinate(generator)); };
  int negativeM = 0;
  for (int k = 0; k < 200; ++k)
  {
    const Eigen::Vector3d v1 = point();
    const Eigen::Vector3d v2 = point();
    const Eigen::Vector3d v3 = point();
    const Eigen::Matrix3d m = RandomMatrix(generator);
    negativeM += m.determinant() < 0.0 ? 1 : 0;
    const Eigen::Vector3d w1 = m * v1;
    const Eigen::Vector3d w2 = m * v2;
    const Eigen::Vector3d w3 = m * v3;
    const Eigen::Matrix3d a = TriangleDeformationGradient(v1, v2, v3, w1, w2, w3);
    const double scale = MaxAbs(m) * (v2 - v1).norm();
    EXPECT_LE((a * (v2 - v1) - (w2 - w1)).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_LE((a * (v3 - v1) - (w3 - w1)).cwiseAbs().maxCoeff(), 1e-9 * ((v3 - v1).norm() * MaxAbs(m)));
    const double restArea = 0.5 * (v2 - v1).cross(v3 - v1).norm();
    const double deformedArea = 0.5 * (w2 - w1).cross(w3 - w1).norm();
    const double ratio = std::pow(deformedArea / restArea, 1.5);
    EXPECT_GT(a.determinant(), 0.0);
    EXPECT_NEAR(a.determinant(), ratio, 1e-8 * ratio);
  }
  EXPECT_GT(negativeM, 50);
}

TEST(TriangleDeformationGradient, DegenerateTriangleThrows)
{
  using foldfree::testing::Contains;
  using foldfree::testing::InputErrorMessage;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const Eigen::Vector3d x(1, 0, 0);
  const Eigen::Vector3d y(0, 1, 0);
  const std::string rest = InputErrorMessage([&] { TriangleDeformationGradient(o, x, 2.0 * x, o, x, y); });
  EXPECT_TRUE(Contains(rest, "rest triangle")) << rest;
  EXPECT_TRUE(Contains(rest, "degenerate")) << rest;
  const std::string deformed = InputErrorMessage([&] { TriangleDeformationGradient(o, x, y, o, x, x); });
  EXPECT_TRUE(Contains(deformed, "deformed triangle")) << deformed;
  EXPECT_TRUE(Contains(deformed, "degenerate")) << deformed;
}

} // namespace
