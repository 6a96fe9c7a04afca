#include "ffRotationScaleShear.h"

#include "ffInputError.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <string>

namespace foldfree
{

namespace
{

// Below this fraction of the longest row, an orthogonalized row a'_i is rounding noise: the rows do not span R^3.
constexpr double kSingularTolerance = 1e-12;
// Below this sine of the angle between the two edges, a triangle has no usable normal.
constexpr double kDegenerateTriangleTolerance = 1e-12;

const Eigen::Matrix3d &
MirrorZ()
{
  // The reflection of Eq. 6.14.
  static const Eigen::Matrix3d mirror = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();
  return mirror;
}

// Eq. 6.10-6.13 for a matrix whose entries are at most 1 in magnitude, without the reflection fix. Modified
// Gram-Schmidt with a second pass ("twice is enough") equals Eq. 6.10 in exact arithmetic (r_2 is orthogonal to r_3,
// so <a_1 - <a_1, r_3> r_3, r_2> = <a_1, r_2>) but keeps R orthonormal to rounding for ill-conditioned rows, where the
// classical formula loses orthogonality quadratically in the condition number.
RotationScaleShear
DecomposeUnitScaled(const Eigen::Matrix3d & x)
{
  const double longestRow = x.rowwise().norm().maxCoeff();
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  // u = U of Eq. 6.11: u(i, j) = <a_i, r_j> for j > i, u(i, i) = ||a'_i||.
  Eigen::Matrix3d u = Eigen::Matrix3d::Zero();
  for (int i = 2; i >= 0; --i)
  {
    Eigen::Vector3d orthogonal = x.row(i).transpose();
    for (int pass = 0; pass < 2; ++pass)
    {
      for (int j = 2; j > i; --j)
      {
        const double coefficient = orthogonal.dot(r.row(j));
        orthogonal -= coefficient * r.row(j).transpose();
        u(i, j) += coefficient;
      }
    }
    const double length = orthogonal.norm();
    if (!(length > kSingularTolerance * longestRow))
    {
      throw InputError("DecomposeRotationScaleShear: the matrix is singular (row " + std::to_string(i + 1) +
                       " lies in the span of the rows below it, ||a'_" + std::to_string(i + 1) +
                       "|| <= 1e-12 of the longest row); a rotation-scale-shear decomposition needs an invertible "
                       "matrix");
    }
    u(i, i) = length;
    r.row(i) = orthogonal.transpose() / length;
  }

  RotationScaleShear result;
  result.Rotation = r;
  // Eq. 6.12.
  result.Scale = u.diagonal().asDiagonal();
  // Eq. 6.13 with the columns of U divided by the scales, so that Sh Sc = U exactly (see the header); the diagonal and
  // the lower triangle are set, not computed, so that Sh is exactly unit upper triangular.
  result.Shear.setIdentity();
  for (int i = 0; i < 3; ++i)
  {
    for (int j = i + 1; j < 3; ++j)
    {
      result.Shear(i, j) = u(i, j) / u(j, j);
    }
  }
  return result;
}

// The triangle's frame; `which` names the triangle in the error message.
Eigen::Matrix3d
Frame(const Eigen::Vector3d & v1, const Eigen::Vector3d & v2, const Eigen::Vector3d & v3, const std::string & which)
{
  if (!v1.allFinite() || !v2.allFinite() || !v3.allFinite())
  {
    throw InputError(which + " has a non-finite vertex coordinate");
  }
  const Eigen::Vector3d e1 = v2 - v1;
  const Eigen::Vector3d e2 = v3 - v1;
  const Eigen::Vector3d normal = e1.cross(e2);
  const double doubleArea = normal.norm();
  if (!(doubleArea > kDegenerateTriangleTolerance * e1.norm() * e2.norm()))
  {
    throw InputError(which + " is degenerate (coincident or collinear vertices, |e1 x e2| = " +
                     std::to_string(doubleArea) + "); its Sumner-Popovic frame has no normal edge");
  }
  Eigen::Matrix3d frame;
  frame.col(0) = e1;
  frame.col(1) = e2;
  // Sumner & Popovic 2004: the fourth vertex at distance sqrt(|e1 x e2|) along the normal, so the frame's normal
  // edge scales with the square root of the area, like the in-plane edges.
  frame.col(2) = normal / std::sqrt(doubleArea);
  if (!frame.allFinite())
  {
    throw InputError(which + " is too large: its Sumner-Popovic frame overflows");
  }
  return frame;
}

} // namespace

Eigen::Matrix3d
RotationScaleShear::Matrix() const
{
  // Eq. 6.14 (Reflection = I gives A = Sh Sc R).
  return Reflection * Shear * Scale * Rotation;
}

RotationScaleShear
DecomposeRotationScaleShear(const Eigen::Matrix3d & a)
{
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      if (!std::isfinite(a(i, j)))
      {
        throw InputError("DecomposeRotationScaleShear: the matrix has a non-finite entry at row " +
                         std::to_string(i + 1) + ", column " + std::to_string(j + 1));
      }
    }
  }
  // R and Sh do not change when A is scaled and Sc scales with it: dividing by the largest entry first keeps the row
  // norms from overflowing or underflowing and makes the singularity test independent of the matrix' units.
  const double largest = a.cwiseAbs().maxCoeff();
  if (largest == 0.0)
  {
    throw InputError("DecomposeRotationScaleShear: the matrix is zero (singular); a rotation-scale-shear "
                     "decomposition needs an invertible matrix");
  }
  const Eigen::Matrix3d x = a / largest;

  RotationScaleShear result = DecomposeUnitScaled(x);
  // U has a positive diagonal, so det R has the sign of det A; R is orthonormal to rounding, so its determinant is
  // +-1 to rounding and its sign is a safer test than an LU determinant of a nearly singular A.
  if (result.Rotation.determinant() < 0.0)
  {
    // Eq. 6.14: decompose B = diag(1, 1, -1) A, whose determinant is positive, and put the mirror in front.
    result = DecomposeUnitScaled(MirrorZ() * x);
    result.Reflection = MirrorZ();
  }
  result.Scale *= largest;
  return result;
}

Eigen::Matrix3d
SumnerPopovicFrame(const Eigen::Vector3d & v1, const Eigen::Vector3d & v2, const Eigen::Vector3d & v3)
{
  return Frame(v1, v2, v3, "SumnerPopovicFrame: the triangle");
}

Eigen::Matrix3d
TriangleDeformationGradient(const Eigen::Vector3d & rest1,
                            const Eigen::Vector3d & rest2,
                            const Eigen::Vector3d & rest3,
                            const Eigen::Vector3d & deformed1,
                            const Eigen::Vector3d & deformed2,
                            const Eigen::Vector3d & deformed3)
{
  const Eigen::Matrix3d rest = Frame(rest1, rest2, rest3, "TriangleDeformationGradient: the rest triangle");
  const Eigen::Matrix3d deformed =
    Frame(deformed1, deformed2, deformed3, "TriangleDeformationGradient: the deformed triangle");
  // Sec. 6.3: A_i maps the rest tetrahedron's edges onto the deformed one's, det(A_i) = Vol_d / Vol_0.
  return deformed * rest.inverse();
}

} // namespace foldfree
