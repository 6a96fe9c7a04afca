// The local-step Jacobian bounds of thesis Ch. 5 (Eq. 5.3 and 5.4) and the Karni et al. 2009 baseline, against
// matrices built from known rotations and stretches, so that every expectation is computed by hand, not by the code.
#include "ffJacobianBounds.h"

#include "ffInputErrorMessage.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace
{
using namespace foldfree;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;

constexpr double Pi = 3.14159265358979323846;

double
Degrees(double degrees)
{
  return degrees * Pi / 180.0;
}

Eigen::Matrix2d
Rotation(double angle)
{
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

Eigen::Matrix2d
Diagonal(double s0, double s1)
{
  return Eigen::Vector2d(s0, s1).asDiagonal();
}

// The angle of the Frobenius-closest rotation: maximizing tr(R(theta)^T A) = cos(theta) (a00 + a11) +
// sin(theta) (a10 - a01) gives this closed form.
double
ClosestAngle(const Eigen::Matrix2d & a)
{
  return std::atan2(a(1, 0) - a(0, 1), a(0, 0) + a(1, 1));
}

// The difference of two angles, wrapped into (-pi, pi].
double
AngleDifference(double x, double y)
{
  return std::remainder(x - y, 2.0 * Pi);
}

Eigen::Matrix2d
RandomMatrix(std::mt19937 & random, double range = 3.0)
{
  std::uniform_real_distribution<double> entry(-range, range);
  Eigen::Matrix2d a;
  a << entry(random), entry(random), entry(random), entry(random);
  return a;
}

double
MaxAbs(const Eigen::Matrix2d & a)
{
  return a.cwiseAbs().maxCoeff();
}

} // namespace

// ---------------------------------------------------------------------------------------------------- DecomposePolar

TEST(DecomposePolar, RecoversAKnownRotationAndStretch)
{
  // A = R(40 deg) V D V^T with V = R(25 deg), D = diag(3, 0.5): every factor is known.
  const Eigen::Matrix2d v = Rotation(Degrees(25.0));
  const Eigen::Matrix2d a = Rotation(Degrees(40.0)) * v * Diagonal(3.0, 0.5) * v.transpose();
  const PolarDecomposition2D polar = DecomposePolar(a);
  EXPECT_NEAR(polar.Angle, Degrees(40.0), 1e-12);
  EXPECT_LT(MaxAbs(polar.Rotation - Rotation(Degrees(40.0))), 1e-12);
  EXPECT_NEAR(polar.Stretch(0), 3.0, 1e-12);
  EXPECT_NEAR(polar.Stretch(1), 0.5, 1e-12);
  // The principal direction of the larger stretch is (cos 25, sin 25), up to sign.
  EXPECT_NEAR(std::abs(polar.Directions.col(0).dot(v.col(0))), 1.0, 1e-12);
  EXPECT_NEAR(polar.Directions.determinant(), 1.0, 1e-12);
  EXPECT_LT(MaxAbs(polar.Matrix() - a), 1e-12);
}

TEST(DecomposePolar, PutsAReflectionIntoTheSmallerStretch)
{
  // A = R(70 deg) V diag(2, -1) V^T, V = R(-35 deg): det A = -2. The reflection belongs to D, R stays R(70 deg).
  const Eigen::Matrix2d v = Rotation(Degrees(-35.0));
  const Eigen::Matrix2d a = Rotation(Degrees(70.0)) * v * Diagonal(2.0, -1.0) * v.transpose();
  ASSERT_NEAR(a.determinant(), -2.0, 1e-12);
  const PolarDecomposition2D polar = DecomposePolar(a);
  EXPECT_NEAR(polar.Rotation.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(polar.Angle, Degrees(70.0), 1e-12);
  EXPECT_NEAR(polar.Stretch(0), 2.0, 1e-12);
  EXPECT_NEAR(polar.Stretch(1), -1.0, 1e-12);
  EXPECT_NEAR(std::abs(polar.Directions.col(1).dot(v.col(1))), 1.0, 1e-12);
  EXPECT_LT(MaxAbs(polar.Matrix() - a), 1e-12);
}

TEST(DecomposePolar, HandlesSingularAndIdentityMatrices)
{
  // [[1, 2], [2, 4]] has rank 1 and singular values (5, 0) (Frobenius norm 5).
  Eigen::Matrix2d singular;
  singular << 1, 2, 2, 4;
  const PolarDecomposition2D polar = DecomposePolar(singular);
  EXPECT_NEAR(polar.Stretch(0), 5.0, 1e-12);
  EXPECT_NEAR(polar.Stretch(1), 0.0, 1e-12);
  EXPECT_LT(MaxAbs(polar.Matrix() - singular), 1e-12);
  // A singular matrix whose SVD factors have det U det W = -1 must still report Stretch(1) = +0, not -0: a
  // negative zero would claim det A < 0.
  for (const Eigen::Matrix2d & flat : { Diagonal(-1.0, 0.0), Diagonal(0.0, -1.0) })
  {
    const PolarDecomposition2D p = DecomposePolar(flat);
    EXPECT_EQ(p.Stretch(0), 1.0);
    EXPECT_EQ(p.Stretch(1), 0.0);
    EXPECT_FALSE(std::signbit(p.Stretch(1))) << flat;
    EXPECT_NEAR(p.Rotation.determinant(), 1.0, 1e-15);
    EXPECT_LT(MaxAbs(p.Matrix() - flat), 1e-15);
  }

  const PolarDecomposition2D identity = DecomposePolar(Eigen::Matrix2d::Identity());
  EXPECT_NEAR(identity.Angle, 0.0, 1e-15);
  EXPECT_NEAR(identity.Stretch(0), 1.0, 1e-15);
  EXPECT_NEAR(identity.Stretch(1), 1.0, 1e-15);

  // -I is the rotation by pi; the angle is reported in (-pi, pi].
  const PolarDecomposition2D halfTurn = DecomposePolar(-Eigen::Matrix2d::Identity());
  EXPECT_NEAR(std::abs(halfTurn.Angle), Pi, 1e-12);
  EXPECT_GT(halfTurn.Angle, -Pi);
  EXPECT_NEAR(halfTurn.Stretch(1), 1.0, 1e-12);
}

TEST(DecomposePolar, RandomMatricesReconstructWithProperRotations)
{
  std::mt19937 random(5);
  int reflections = 0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const Eigen::Matrix2d a = RandomMatrix(random);
    const PolarDecomposition2D polar = DecomposePolar(a);
    EXPECT_LT(MaxAbs(polar.Matrix() - a), 1e-12) << a;
    EXPECT_NEAR(polar.Rotation.determinant(), 1.0, 1e-12);
    EXPECT_LT(MaxAbs(polar.Rotation.transpose() * polar.Rotation - Eigen::Matrix2d::Identity()), 1e-12);
    EXPECT_LT(MaxAbs(polar.Directions.transpose() * polar.Directions - Eigen::Matrix2d::Identity()), 1e-12);
    EXPECT_NEAR(polar.Directions.determinant(), 1.0, 1e-12);
    EXPECT_GE(polar.Stretch(0), std::abs(polar.Stretch(1)));
    EXPECT_EQ(polar.Stretch(1) < 0.0, a.determinant() < 0.0) << a;
    EXPECT_NEAR(polar.Angle, std::atan2(polar.Rotation(1, 0), polar.Rotation(0, 0)), 1e-15);
    EXPECT_GT(polar.Angle, -Pi);
    EXPECT_LE(polar.Angle, Pi);
    reflections += a.determinant() < 0.0 ? 1 : 0;
  }
  // Both signs of det were exercised.
  EXPECT_GT(reflections, 300);
  EXPECT_LT(reflections, 700);
}

TEST(DecomposePolar, RejectsNonFiniteMatrices)
{
  Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  a(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { DecomposePolar(a); }), "finite"));
  a(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ClosestRotation(a), InputError);
}

TEST(ClosestRotation, IsTheFrobeniusNearestRotation)
{
  std::mt19937 random(6);
  for (int trial = 0; trial < 1000; ++trial)
  {
    const Eigen::Matrix2d a = RandomMatrix(random);
    const Eigen::Matrix2d r = ClosestRotation(a);
    EXPECT_LT(MaxAbs(r - Rotation(ClosestAngle(a))), 1e-12) << a;
  }
  // Brute force for a reflection, where the naive U W^T of the SVD would be the (improper) nearest orthogonal matrix.
  const Eigen::Matrix2d v = Rotation(Degrees(10.0));
  const Eigen::Matrix2d a = Rotation(Degrees(-120.0)) * v * Diagonal(1.5, -0.4) * v.transpose();
  double bestAngle = 0.0;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6283186; ++k)
  {
    const double angle = -Pi + 1e-6 * k;
    const double distance = (a - Rotation(angle)).squaredNorm();
    if (distance < bestDistance)
    {
      bestDistance = distance;
      bestAngle = angle;
    }
  }
  EXPECT_NEAR(AngleDifference(DecomposePolar(a).Angle, bestAngle), 0.0, 1e-6);
  EXPECT_NEAR(AngleDifference(bestAngle, Degrees(-120.0)), 0.0, 1e-6);
}

// ----------------------------------------------------------------------------------------- ScaleTowardsIdentity

TEST(ScaleTowardsIdentity, ScalesAReflectionToTheLowerBound)
{
  // A = diag(-1, 1): B = diag(-2, 0), det(I + alpha B) = 1 - 2 alpha = 0.2 at alpha = 0.4, giving diag(0.2, 1).
  const Eigen::Matrix2d result = ScaleTowardsIdentity(Diagonal(-1.0, 1.0), 0.2, 5.0);
  EXPECT_LT(MaxAbs(result - Diagonal(0.2, 1.0)), 1e-15) << result;
}

TEST(ScaleTowardsIdentity, ScalesAnExpansionToTheUpperBound)
{
  // A = 4 I: det(I + 3 alpha I) = (1 + 3 alpha)^2 = 4 at alpha = 1/3, giving 2 I.
  const Eigen::Matrix2d result = ScaleTowardsIdentity(4.0 * Eigen::Matrix2d::Identity(), 0.5, 4.0);
  EXPECT_LT(MaxAbs(result - 2.0 * Eigen::Matrix2d::Identity()), 1e-14) << result;
}

TEST(ScaleTowardsIdentity, ReturnsAnAdmissibleMatrixBitForBit)
{
  // B = [[0.1, 0.3], [0.2, -0.1]]: tr B = 0, det B = -0.07, J = 1 - 0.07 alpha^2 >= 0.93 on [0, 1].
  Eigen::Matrix2d a;
  a << 1.1, 0.3, 0.2, 0.9;
  const Eigen::Matrix2d result = ScaleTowardsIdentity(a, 0.5, 2.0);
  EXPECT_TRUE((result.array() == a.array()).all()) << result;
  const Eigen::Matrix2d identity = Eigen::Matrix2d::Identity();
  EXPECT_TRUE((ScaleTowardsIdentity(identity, 1.0, 1.0).array() == identity.array()).all());
}

TEST(ScaleTowardsIdentity, StopsAtTheFirstCrossingNotTheLastAdmissibleAlpha)
{
  // A = -I is a half turn with det 1, admissible at alpha = 1, but the path J = (1 - 2 alpha)^2 passes through 0 at
  // alpha = 1/2. With epsMin = 0.25 the path leaves the bounds at alpha = 1/4: the result is I / 2, not -I.
  const Eigen::Matrix2d result = ScaleTowardsIdentity(-Eigen::Matrix2d::Identity(), 0.25, 2.0);
  EXPECT_LT(MaxAbs(result - 0.5 * Eigen::Matrix2d::Identity()), 1e-15) << result;
}

TEST(ScaleTowardsIdentity, ATouchingBoundDoesNotStopThePath)
{
  // B = [[-0.5, 1.5], [-0.5, -0.5]]: tr B = -1, det B = 1, J = 1 - alpha + alpha^2, whose minimum 0.75 is at
  // alpha = 1/2. With epsMin = 0.75 the path touches the bound and stays admissible: alpha = 1, A itself.
  Eigen::Matrix2d a;
  a << 0.5, 1.5, -0.5, 0.5;
  const Eigen::Matrix2d touching = ScaleTowardsIdentity(a, 0.75, 2.0);
  EXPECT_TRUE((touching.array() == a.array()).all()) << touching;
  // With epsMin = 0.8 it crosses at alpha^2 - alpha + 0.2 = 0, alpha = (1 - sqrt(0.2)) / 2.
  const double alpha = 0.5 * (1.0 - std::sqrt(0.2));
  const Eigen::Matrix2d crossing = ScaleTowardsIdentity(a, 0.8, 2.0);
  EXPECT_LT(MaxAbs(crossing - (Eigen::Matrix2d::Identity() + alpha * (a - Eigen::Matrix2d::Identity()))), 1e-14);
  EXPECT_NEAR(crossing.determinant(), 0.8, 1e-14);
}

TEST(ScaleTowardsIdentity, RandomResultsStayOnTheSegmentWithinTheBounds)
{
  const double epsMin = 0.1;
  const double epsMax = 3.0;
  std::mt19937 random(7);
  int scaled = 0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const Eigen::Matrix2d a = RandomMatrix(random);
    const Eigen::Matrix2d result = ScaleTowardsIdentity(a, epsMin, epsMax);
    const Eigen::Matrix2d b = a - Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d step = result - Eigen::Matrix2d::Identity();
    // result = I + alpha B: alpha is the projection of the step on B, and the residual must vanish.
    const double alpha = (step.array() * b.array()).sum() / b.squaredNorm();
    EXPECT_GE(alpha, -1e-15);
    EXPECT_LE(alpha, 1.0 + 1e-15);
    EXPECT_LT(MaxAbs(step - alpha * b), 1e-12) << a;
    const double det = result.determinant();
    EXPECT_GE(det, epsMin - 1e-12) << a;
    EXPECT_LE(det, epsMax + 1e-12) << a;
    // The whole path from I stays within the bounds.
    for (int k = 1; k < 64; ++k)
    {
      const double j = (Eigen::Matrix2d::Identity() + (alpha * k / 64.0) * b).determinant();
      EXPECT_GE(j, epsMin - 1e-12) << a;
      EXPECT_LE(j, epsMax + 1e-12) << a;
    }
    // Largest: a result short of A sits on a bound, and just beyond it the path is outside.
    if (alpha < 1.0 - 1e-12)
    {
      ++scaled;
      EXPECT_TRUE(std::abs(det - epsMin) < 1e-9 || std::abs(det - epsMax) < 1e-9) << a << "\ndet " << det;
      const double beyond = (Eigen::Matrix2d::Identity() + (alpha + 1e-6) * b).determinant();
      EXPECT_TRUE(beyond < epsMin || beyond > epsMax) << a;
    }
    else
    {
      EXPECT_TRUE((result.array() == a.array()).all());
    }
  }
  EXPECT_GT(scaled, 200);
}

TEST(ScaleTowardsIdentity, RejectsBadBoundsAndMatrices)
{
  const Eigen::Matrix2d a = Diagonal(-1.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(a, 0.0, 2.0); }), "epsMin"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(a, -0.1, 2.0); }), "epsMin"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(a, 1.5, 2.0); }), "epsMin"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(a, nan, 2.0); }), "epsMin"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(a, 0.5, 0.9); }), "epsMax"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(a, 0.5, nan); }), "epsMax"));
  Eigen::Matrix2d infinite = a;
  infinite(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ScaleTowardsIdentity(infinite, 0.5, 2.0); }), "finite"));
  // epsMax = +infinity is no upper bound: 4 I is kept.
  const Eigen::Matrix2d expansion = 4.0 * Eigen::Matrix2d::Identity();
  EXPECT_TRUE(
    (ScaleTowardsIdentity(expansion, 0.5, std::numeric_limits<double>::infinity()).array() == expansion.array()).all());
}

// -------------------------------------------------------------------------------------- BoundRotationAndStretch

TEST(BoundRotationAndStretch, ClampsTheRotationAngle)
{
  RotationStretchBounds bounds;
  bounds.MaximumRotation = Degrees(60.0);
  const Eigen::Matrix2d result = BoundRotationAndStretch(Rotation(Degrees(100.0)), bounds);
  EXPECT_LT(MaxAbs(result - Rotation(Degrees(60.0))), 1e-12) << result;
  EXPECT_NEAR(ClosestAngle(result), Degrees(60.0), 1e-12);
  const Eigen::Matrix2d negative = BoundRotationAndStretch(Rotation(Degrees(-100.0)), bounds);
  EXPECT_LT(MaxAbs(negative - Rotation(Degrees(-60.0))), 1e-12) << negative;
  // Within the bound the rotation is left alone.
  EXPECT_LT(MaxAbs(BoundRotationAndStretch(Rotation(Degrees(45.0)), bounds) - Rotation(Degrees(45.0))), 1e-12);
}

TEST(BoundRotationAndStretch, ClampsTheStretches)
{
  // A = R(20 deg) V diag(3, 0.1) V^T, V = R(30 deg); stretches into [0.5, 2] give R(20 deg) V diag(2, 0.5) V^T.
  const Eigen::Matrix2d v = Rotation(Degrees(30.0));
  const Eigen::Matrix2d r = Rotation(Degrees(20.0));
  const Eigen::Matrix2d a = r * v * Diagonal(3.0, 0.1) * v.transpose();
  RotationStretchBounds bounds;
  bounds.MinimumStretch = 0.5;
  bounds.MaximumStretch = 2.0;
  const Eigen::Matrix2d result = BoundRotationAndStretch(a, bounds);
  EXPECT_LT(MaxAbs(result - r * v * Diagonal(2.0, 0.5) * v.transpose()), 1e-12) << result;
  EXPECT_NEAR(result.determinant(), 1.0, 1e-12);
}

TEST(BoundRotationAndStretch, UnfoldsAReflection)
{
  // A = R(-50 deg) V diag(2, -0.8) V^T, V = R(15 deg), det A = -1.6 < 0: the negative stretch becomes
  // MinimumStretch = 0.5 (not |-0.8|, which is within bounds), giving R(-50 deg) V diag(2, 0.5) V^T with det 1.
  const Eigen::Matrix2d v = Rotation(Degrees(15.0));
  const Eigen::Matrix2d r = Rotation(Degrees(-50.0));
  const Eigen::Matrix2d a = r * v * Diagonal(2.0, -0.8) * v.transpose();
  RotationStretchBounds bounds;
  bounds.MinimumStretch = 0.5;
  bounds.MaximumStretch = 2.5;
  const Eigen::Matrix2d result = BoundRotationAndStretch(a, bounds);
  EXPECT_GT(result.determinant(), 0.0);
  EXPECT_NEAR(result.determinant(), 1.0, 1e-12);
  EXPECT_LT(MaxAbs(result - r * v * Diagonal(2.0, 0.5) * v.transpose()), 1e-12) << result;
}

TEST(BoundRotationAndStretch, UnitStretchBoundsGiveTheClosestRotation)
{
  RotationStretchBounds bounds;
  bounds.MinimumStretch = 1.0;
  bounds.MaximumStretch = 1.0;
  std::mt19937 random(8);
  for (int trial = 0; trial < 200; ++trial)
  {
    const Eigen::Matrix2d a = RandomMatrix(random);
    const Eigen::Matrix2d result = BoundRotationAndStretch(a, bounds);
    EXPECT_LT(MaxAbs(result - Rotation(ClosestAngle(a))), 1e-12) << a;
    EXPECT_LT(MaxAbs(result - ClosestRotation(a)), 1e-14) << a;
  }
}

TEST(BoundRotationAndStretch, RandomResultsArePositiveAndWithinBounds)
{
  RotationStretchBounds bounds;
  bounds.MaximumRotation = Degrees(30.0);
  bounds.MinimumStretch = 0.25;
  bounds.MaximumStretch = 1.5;
  std::mt19937 random(9);
  for (int trial = 0; trial < 1000; ++trial)
  {
    const Eigen::Matrix2d a = RandomMatrix(random);
    const Eigen::Matrix2d result = BoundRotationAndStretch(a, bounds);
    EXPECT_GT(result.determinant(), 0.0) << a;
    const Eigen::Vector2d singular = Eigen::JacobiSVD<Eigen::Matrix2d>(result).singularValues();
    EXPECT_GE(singular(1), bounds.MinimumStretch - 1e-12) << a;
    EXPECT_LE(singular(0), bounds.MaximumStretch + 1e-12) << a;
    // det > 0, so the closest rotation of the result is its polar rotation; its angle is the clamped one.
    const double angle = ClosestAngle(result);
    EXPECT_LE(std::abs(angle), bounds.MaximumRotation + 1e-12) << a;
    const double expected = std::clamp(ClosestAngle(a), -bounds.MaximumRotation, bounds.MaximumRotation);
    EXPECT_NEAR(angle, expected, 1e-12) << a;
  }
}

TEST(BoundRotationAndStretch, RejectsBadBounds)
{
  const Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  RotationStretchBounds bounds;
  bounds.MinimumStretch = 0.0;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(a, bounds); }), "MinimumStretch"));
  bounds.MinimumStretch = 1.2;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(a, bounds); }), "MinimumStretch"));
  bounds = RotationStretchBounds{};
  bounds.MaximumStretch = 0.8;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(a, bounds); }), "MaximumStretch"));
  bounds = RotationStretchBounds{};
  bounds.MaximumRotation = -0.1;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(a, bounds); }), "MaximumRotation"));
  bounds.MaximumRotation = 4.0;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(a, bounds); }), "MaximumRotation"));
  bounds.MaximumRotation = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(a, bounds); }), "MaximumRotation"));
  Eigen::Matrix2d nan = a;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { BoundRotationAndStretch(nan, RotationStretchBounds{}); }), "finite"));
}

// ------------------------------------------------------------------------------------------ ClampSingularValues

TEST(ClampSingularValues, KeepsAReflectionAReflection)
{
  // A = R(40 deg) diag(2, -1) = U diag(2, 1) W^T with U = R(40 deg) diag(1, -1), W = I; clamping into [0.5, 1.5]
  // gives R(40 deg) diag(1.5, -1), det -1.5: the baseline does not unfold, where Eq. 5.4 does.
  const Eigen::Matrix2d a = Rotation(Degrees(40.0)) * Diagonal(2.0, -1.0);
  const Eigen::Matrix2d result = ClampSingularValues(a, 0.5, 1.5);
  EXPECT_LT(result.determinant(), 0.0);
  EXPECT_LT(MaxAbs(result - Rotation(Degrees(40.0)) * Diagonal(1.5, -1.0)), 1e-12) << result;
  RotationStretchBounds bounds;
  bounds.MinimumStretch = 0.5;
  bounds.MaximumStretch = 1.5;
  EXPECT_GT(BoundRotationAndStretch(a, bounds).determinant(), 0.0);
}

TEST(ClampSingularValues, ClampsPositiveSingularValues)
{
  // A = R(35 deg) diag(3, 0.2) R(-70 deg)^T; into [0.5, 2]: R(35 deg) diag(2, 0.5) R(-70 deg)^T.
  const Eigen::Matrix2d u = Rotation(Degrees(35.0));
  const Eigen::Matrix2d w = Rotation(Degrees(-70.0));
  const Eigen::Matrix2d result = ClampSingularValues(u * Diagonal(3.0, 0.2) * w.transpose(), 0.5, 2.0);
  EXPECT_LT(MaxAbs(result - u * Diagonal(2.0, 0.5) * w.transpose()), 1e-12) << result;
  // Values already inside are untouched.
  const Eigen::Matrix2d inside = u * Diagonal(1.5, 0.7) * w.transpose();
  EXPECT_LT(MaxAbs(ClampSingularValues(inside, 0.5, 2.0) - inside), 1e-12);
}

TEST(ClampSingularValues, RejectsBadBounds)
{
  const Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ClampSingularValues(a, 0.0, 2.0); }), "minimum"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ClampSingularValues(a, 2.0, 1.0); }), "maximum"));
  Eigen::Matrix2d nan = a;
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ClampSingularValues(nan, 0.5, 2.0); }), "finite"));
}
