#pragma once

#include <Eigen/Core>

namespace foldfree
{

/** \struct RotationScaleShear
 * \brief The rotation-scale-shear decomposition of thesis Sec. 6.4.3 (Eq. 6.10-6.14): A = Reflection Sh Sc R.
 *
 * Convention (the thesis'): a_1, a_2, a_3 are the ROWS of A and r_1, r_2, r_3 the rows of R. The rows are
 * orthonormalized Gram-Schmidt style from a_3 upwards (Eq. 6.10), so a_i = ||a'_i|| r_i + sum_{j>i} <a_i, r_j> r_j,
 * i.e. A = U R with U upper triangular (Eq. 6.11); this is an RQ decomposition with a positive diagonal. Acting on a
 * column vector x, A x = Reflection Sh Sc R x rotates first, then scales along the axes, then shears.
 *
 * Sc = diag(||a'_1||, ||a'_2||, ||a'_3||) (Eq. 6.12) and Sh = U Sc^-1, which is UNIT UPPER triangular with
 * Sh_ij = <a_i, r_j> / ||a'_j|| (j > i). Eq. 6.13 prints the entries <a_i, r_j> without the division; with those
 * entries Sh Sc reproduces U (and A = Sh Sc R holds) only when ||a'_2|| = ||a'_3|| = 1, so the code keeps the stated
 * product A = Sh Sc R and divides the columns of U by the scales.
 *
 * Reflection is the identity when det A > 0. When det A < 0 the plain factorization would give det R = -1 (U has a
 * positive diagonal), so, as in Eq. 6.14, B = diag(1, 1, -1) A is decomposed instead and Reflection = diag(1, 1, -1):
 * R is then always a proper rotation (det R = +1).
 * \ingroup FoldFreeMeshProcessing
 */
struct RotationScaleShear
{
  /** I, or diag(1, 1, -1) when det A < 0 (Eq. 6.14). */
  Eigen::Matrix3d Reflection{ Eigen::Matrix3d::Identity() };
  /** Unit upper triangular (Eq. 6.13, divided by the scales so that Sh Sc = U of Eq. 6.11). */
  Eigen::Matrix3d Shear{ Eigen::Matrix3d::Identity() };
  /** Diagonal, positive: the lengths ||a'_i|| of the orthogonalized rows (Eq. 6.12). */
  Eigen::Matrix3d Scale{ Eigen::Matrix3d::Identity() };
  /** Proper rotation, rows r_1, r_2, r_3 of Eq. 6.10. */
  Eigen::Matrix3d Rotation{ Eigen::Matrix3d::Identity() };

  /** Reflection * Shear * Scale * Rotation, which reproduces the decomposed matrix. */
  Eigen::Matrix3d
  Matrix() const;
};

/** Decomposes `a` as in Eq. 6.10-6.14 (see RotationScaleShear for the convention). Throws InputError when `a` has a
 * non-finite entry or is singular: an orthogonalized row ||a'_i|| at or below 1e-12 times the largest row length
 * (after scaling `a` by its largest entry), where the rows no longer span a rotation. */
RotationScaleShear
DecomposeRotationScaleShear(const Eigen::Matrix3d & a);

/** The frame of Sumner & Popovic 2004 for the triangle (v1, v2, v3): the COLUMNS e1 = v2 - v1, e2 = v3 - v1 and
 * e4 = v4 - v1 with the fourth vertex v4 = v1 + (e1 x e2) / sqrt(|e1 x e2|). e4 is normal to the triangle with length
 * sqrt(|e1 x e2|), so the normal direction scales like the square root of the area. Throws InputError for a
 * non-finite or degenerate triangle (|e1 x e2| at or below 1e-12 |e1| |e2|, or zero). */
Eigen::Matrix3d
SumnerPopovicFrame(const Eigen::Vector3d & v1, const Eigen::Vector3d & v2, const Eigen::Vector3d & v3);

/** The per-face affine A of Sec. 6.3: frame(deformed) * frame(rest)^-1 with the frames of SumnerPopovicFrame, so that
 * A maps the rest edges (columns) onto the deformed edges. det A = (deformed area / rest area)^(3/2) > 0, the volume
 * ratio of the two frames' prisms. Throws InputError when either triangle is degenerate. */
Eigen::Matrix3d
TriangleDeformationGradient(const Eigen::Vector3d & rest1,
                            const Eigen::Vector3d & rest2,
                            const Eigen::Vector3d & rest3,
                            const Eigen::Vector3d & deformed1,
                            const Eigen::Vector3d & deformed2,
                            const Eigen::Vector3d & deformed3);

} // namespace foldfree
