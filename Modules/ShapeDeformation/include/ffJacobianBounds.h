#pragma once

#include <Eigen/Core>

namespace foldfree
{

/** The polar decomposition of a 2 x 2 matrix with a proper rotation, A = R V D V^T (Eq. 5.4): R a rotation by Angle
 * (radians, in (-pi, pi]), V a rotation (the principal directions), D = diag(Stretch) with Stretch(0) >= |Stretch(1)|.
 * When det A < 0 the reflection is carried by Stretch(1) < 0, so R stays a rotation (Alexa et al. 2000).
 * \ingroup FoldFreeShapeDeformation */
struct PolarDecomposition2D
{
  Eigen::Matrix2d Rotation{ Eigen::Matrix2d::Identity() };
  double Angle{ 0.0 };
  Eigen::Matrix2d Directions{ Eigen::Matrix2d::Identity() };
  Eigen::Vector2d Stretch{ 1.0, 1.0 };

  /** R V D V^T. */
  Eigen::Matrix2d
  Matrix() const;
};

/** Decomposes `a` (any finite matrix; a singular one gets Stretch(1) = 0) through Eigen::JacobiSVD. R is the
 * Frobenius-closest rotation to `a`. Throws InputError if `a` is not finite. */
PolarDecomposition2D
DecomposePolar(const Eigen::Matrix2d & a);

/** Eq. 5.3: I + (A - I) alpha with the largest alpha in [0, 1] for which epsMin <= det(I + (A - I) s) <= epsMax
 * for every s in [0, alpha]: the end of the admissible interval that starts at the identity. (Eq. 5.3 alone would
 * also accept an alpha reached only through a fold, e.g. A = -I, alpha = 1; this choice keeps the path from I
 * fold-free.) Requires 0 < epsMin <= 1 <= epsMax (alpha = 0, the identity, always qualifies); epsMax may be
 * +infinity. det(I + alpha B) = 1 + alpha tr B + alpha^2 det B is a quadratic in alpha, so alpha is found exactly
 * from its roots. An `a` admissible at alpha = 1 is returned bit for bit. Throws InputError for bad bounds or a
 * non-finite `a`. */
Eigen::Matrix2d
ScaleTowardsIdentity(const Eigen::Matrix2d & a, double epsMin, double epsMax);

/** Bounds of the rotation-and-stretch local step (Eq. 5.4). */
struct RotationStretchBounds
{
  /** |Angle| of R is clamped to this (radians); pi leaves the rotation free. */
  double MaximumRotation{ 3.14159265358979323846 };
  /** The singular values are clamped into [MinimumStretch, MaximumStretch] (0 < Minimum <= 1 <= Maximum); a
   * negative one (a reflection) becomes MinimumStretch, so det > 0 always. Minimum = Maximum = 1 is as rigid as
   * possible. */
  double MinimumStretch{ 0.5 };
  double MaximumStretch{ 2.0 };
};

/** Eq. 5.4: R' V D' V^T with R' the rotation clamped to MaximumRotation and D' the stretches clamped; det > 0.
 * Throws InputError unless 0 < MinimumStretch <= 1 <= MaximumStretch, 0 <= MaximumRotation <= pi and `a` is
 * finite. */
Eigen::Matrix2d
BoundRotationAndStretch(const Eigen::Matrix2d & a, const RotationStretchBounds & bounds);

/** The eigenvalue (singular-value) clamping of Karni et al. 2009, the baseline: A = U S W^T by the ordinary SVD,
 * S clamped into [minimum, maximum] (0 < minimum <= maximum, else InputError). A reflection (det A < 0) stays a
 * reflection, which is why it can flip. */
Eigen::Matrix2d
ClampSingularValues(const Eigen::Matrix2d & a, double minimum, double maximum);

/** The best rotation in the Frobenius sense (the ARAP local step): R of DecomposePolar. */
Eigen::Matrix2d
ClosestRotation(const Eigen::Matrix2d & a);

} // namespace foldfree
