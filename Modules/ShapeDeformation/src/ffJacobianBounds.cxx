#include "ffJacobianBounds.h"
#include "ffInputError.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace foldfree
{

namespace
{

constexpr double Pi = 3.14159265358979323846;

void
RequireFinite(const Eigen::Matrix2d & a, const char * function)
{
  if (!a.allFinite())
  {
    std::ostringstream message;
    message << function << ": the Jacobian matrix A must be finite, got [" << a(0, 0) << ", " << a(0, 1) << "; "
            << a(1, 0) << ", " << a(1, 1) << "]";
    throw InputError(message.str());
  }
}

Eigen::Matrix2d
RotationMatrix(double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

// The real roots of d x^2 + t x + c = 0 appended to `roots`. The cancellation-free form q = -(t + sign(t) sqrt(disc))
// / 2, x = q / d and c / q keeps the small root accurate when d is tiny (nearly a linear equation); d == 0 exactly is
// the linear case. A polynomial that vanishes identically has no isolated root and adds none.
void
AppendQuadraticRoots(double d, double t, double c, std::vector<double> & roots)
{
  if (d == 0.0)
  {
    if (t != 0.0)
    {
      roots.push_back(-c / t);
    }
    return;
  }
  const double discriminant = t * t - 4.0 * d * c;
  if (discriminant < 0.0)
  {
    return;
  }
  const double q = -0.5 * (t + std::copysign(std::sqrt(discriminant), t));
  if (q == 0.0)
  {
    // t = 0 and c = 0: a double root at 0.
    roots.push_back(0.0);
    return;
  }
  roots.push_back(q / d);
  roots.push_back(c / q);
}

} // namespace

Eigen::Matrix2d
PolarDecomposition2D::Matrix() const
{
  return Rotation * Directions * Stretch.asDiagonal() * Directions.transpose();
}

PolarDecomposition2D
DecomposePolar(const Eigen::Matrix2d & a)
{
  RequireFinite(a, "DecomposePolar");
  // A = U S W^T with S = diag(s0, s1), s0 >= s1 >= 0. Then A = (U W^T)(W S W^T); U W^T is the closest orthogonal
  // matrix, but it may be a reflection.
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d u = svd.matrixU();
  Eigen::Matrix2d w = svd.matrixV();
  Eigen::Vector2d stretch = svd.singularValues();

  PolarDecomposition2D polar;
  if ((u * w.transpose()).determinant() < 0.0)
  {
    // Alexa et al. 2000: move the reflection out of the rotation into the smaller stretch. U diag(1, -1) times
    // diag(s0, -s1) is U S, so A is unchanged, and U diag(1, -1) W^T is then the closest proper rotation.
    u.col(1) = -u.col(1);
    stretch(1) = -stretch(1);
  }
  polar.Rotation = u * w.transpose();
  if (w.determinant() < 0.0)
  {
    // W diag(1, -1) D diag(1, -1) W^T = W D W^T for diagonal D: the symmetric factor is unchanged, V is a rotation.
    w.col(1) = -w.col(1);
  }
  polar.Directions = w;
  // A singular A gets +0, not -0, so that Stretch(1) < 0 means det A < 0 and nothing else.
  if (stretch(1) == 0.0)
  {
    stretch(1) = 0.0;
  }
  polar.Stretch = stretch;
  polar.Angle = std::atan2(polar.Rotation(1, 0), polar.Rotation(0, 0));
  // atan2 gives -pi for (-0, negative); the header promises (-pi, pi], and both are the same rotation.
  if (polar.Angle <= -Pi)
  {
    polar.Angle = Pi;
  }
  return polar;
}

// Eq. 5.3: the largest alpha such that epsMin <= det(I + (A - I) alpha) <= epsMax on all of [0, alpha].
Eigen::Matrix2d
ScaleTowardsIdentity(const Eigen::Matrix2d & a, double epsMin, double epsMax)
{
  RequireFinite(a, "ScaleTowardsIdentity");
  // Written so that NaN fails too.
  if (!(epsMin > 0.0 && epsMin <= 1.0))
  {
    std::ostringstream message;
    message << "ScaleTowardsIdentity: epsMin must satisfy 0 < epsMin <= 1 (the identity must be admissible), got "
            << epsMin;
    throw InputError(message.str());
  }
  if (!(epsMax >= 1.0))
  {
    std::ostringstream message;
    message << "ScaleTowardsIdentity: epsMax must satisfy epsMax >= 1 (the identity must be admissible), got "
            << epsMax;
    throw InputError(message.str());
  }

  // J(alpha) = det(I + alpha B) = 1 + alpha tr B + alpha^2 det B for 2 x 2 matrices.
  const Eigen::Matrix2d b = a - Eigen::Matrix2d::Identity();
  const double t = b.trace();
  const double d = b.determinant();
  const auto jacobian = [t, d](double alpha) { return 1.0 + alpha * (t + alpha * d); };
  const auto admissible = [epsMin, epsMax](double j) { return j >= epsMin && j <= epsMax; };

  // Eq. 5.3 only asks for some alpha in [0, 1] with J(alpha) within the bounds; the set of such alpha can be two
  // intervals (A = -I: J = (1 - 2 alpha)^2 is 1 at alpha = 1 but 0 at 1/2). Taking the end of the interval that
  // holds alpha = 0 keeps the whole path I + s B, s in [0, alpha], fold-free, which is what a local step that is
  // repeated and blended needs, and it never returns a matrix the straight path from I reaches only by folding.
  // J crosses a bound only at a root of J - epsMin or J - epsMax, so between consecutive roots J is wholly inside
  // or wholly outside: the answer is the start of the first piece whose midpoint is outside. A root where J only
  // touches a bound does not stop it.
  std::vector<double> breaks{ 0.0, 1.0 };
  std::vector<double> roots;
  AppendQuadraticRoots(d, t, 1.0 - epsMin, roots);
  if (std::isfinite(epsMax))
  {
    AppendQuadraticRoots(d, t, 1.0 - epsMax, roots);
  }
  for (const double root : roots)
  {
    if (root > 0.0 && root < 1.0)
    {
      breaks.push_back(root);
    }
  }
  std::sort(breaks.begin(), breaks.end());

  double alpha = 1.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
  {
    if (breaks[k + 1] > breaks[k] && !admissible(jacobian(0.5 * (breaks[k] + breaks[k + 1]))))
    {
      alpha = breaks[k];
      break;
    }
  }
  if (alpha == 1.0)
  {
    // I + (A - I) is not A bit for bit; an admissible A is returned as it is.
    return a;
  }
  return Eigen::Matrix2d::Identity() + alpha * b;
}

// Eq. 5.4: A = R V D V^T with the angle of R and the stretches D bounded; det of the result = prod D' > 0.
Eigen::Matrix2d
BoundRotationAndStretch(const Eigen::Matrix2d & a, const RotationStretchBounds & bounds)
{
  if (!(bounds.MinimumStretch > 0.0 && bounds.MinimumStretch <= 1.0))
  {
    std::ostringstream message;
    message << "BoundRotationAndStretch: MinimumStretch must satisfy 0 < MinimumStretch <= 1, got "
            << bounds.MinimumStretch;
    throw InputError(message.str());
  }
  if (!(bounds.MaximumStretch >= 1.0))
  {
    std::ostringstream message;
    message << "BoundRotationAndStretch: MaximumStretch must satisfy MaximumStretch >= 1, got "
            << bounds.MaximumStretch;
    throw InputError(message.str());
  }
  if (!(bounds.MaximumRotation >= 0.0 && bounds.MaximumRotation <= Pi))
  {
    std::ostringstream message;
    message << "BoundRotationAndStretch: MaximumRotation must satisfy 0 <= MaximumRotation <= pi (radians), got "
            << bounds.MaximumRotation;
    throw InputError(message.str());
  }
  RequireFinite(a, "BoundRotationAndStretch");

  PolarDecomposition2D polar = DecomposePolar(a);
  // The thesis bounds log(R), the angle. An angle within bounds keeps R itself rather than cos/sin of its angle.
  if (std::abs(polar.Angle) > bounds.MaximumRotation)
  {
    polar.Angle = std::copysign(bounds.MaximumRotation, polar.Angle);
    polar.Rotation = RotationMatrix(polar.Angle);
  }
  // A negative stretch is the reflection; clamping it to MinimumStretch unfolds the triangle. The clamp is monotone,
  // so Stretch(0) >= Stretch(1) > 0 still holds.
  for (int k = 0; k < 2; ++k)
  {
    polar.Stretch(k) = std::clamp(polar.Stretch(k), bounds.MinimumStretch, bounds.MaximumStretch);
  }
  return polar.Matrix();
}

Eigen::Matrix2d
ClampSingularValues(const Eigen::Matrix2d & a, double minimum, double maximum)
{
  if (!(minimum > 0.0 && minimum <= maximum))
  {
    std::ostringstream message;
    message << "ClampSingularValues: minimum and maximum must satisfy 0 < minimum <= maximum, got minimum = " << minimum
            << ", maximum = " << maximum;
    throw InputError(message.str());
  }
  RequireFinite(a, "ClampSingularValues");
  // Karni et al. 2009: the singular values are non-negative, so clamping them never changes the sign of det; the
  // sign lives in det U det W, which is left as it is. That is the weakness Eq. 5.4 removes.
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector2d clamped = svd.singularValues().cwiseMax(minimum).cwiseMin(maximum);
  return svd.matrixU() * clamped.asDiagonal() * svd.matrixV().transpose();
}

Eigen::Matrix2d
ClosestRotation(const Eigen::Matrix2d & a)
{
  RequireFinite(a, "ClosestRotation");
  return DecomposePolar(a).Rotation;
}

} // namespace foldfree
