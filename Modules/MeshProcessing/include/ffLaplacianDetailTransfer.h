#pragma once

#include "ffTriangleMeshTopology.h"

#include <Eigen/SparseCore>

#include <vector>

namespace foldfree
{

/** How the detail xi_i = delta_i(detailed0) - delta_i(base0) is carried to the deformed base (thesis Sec. 6.4.3). */
enum class DetailTransfer
{
  /** delta^(d)_i = delta_i(based) + xi_i: the detail is added unchanged, in the global axes (the linear-interpolation
   * baseline, Yang et al. 2009 as the issue calls it). */
  LinearInterpolation,
  /** Eq. 6.15: delta^(d)_i = delta_i(based) + R_i xi_i. */
  Rotation,
  /** Eq. 6.17: delta^(d)_i = delta_i(based) + Sc_i R_i xi_i. */
  RotationAndScale
};

/** Options of TransferDetail. */
struct DetailTransferOptions
{
  /** Weight w of the constraint term of Eq. 6.16, E = sum_i ||delta^(d)_i - L(v'_i)||^2 + w^2 sum_j ||v'_j - v^c_j||^2.
   * w = 1 is Eq. 6.16 as printed (soft constraints). +infinity makes the constraints hard: the constrained vertices
   * are eliminated and keep exactly their positions in `based`. Must be > 0 (NaN rejected). */
  double ConstraintWeight{ 1.0 };
  /** Keep only the normal part of the detail: xi_i is replaced by (xi_i . n_i) n_i, n_i the normal of base0's frame at
   * vertex i, before it is reoriented (or, for LinearInterpolation, added unchanged). On irregular meshes the uniform
   * Laplacian's delta has a tangential part that encodes the sampling rather than the shape; when base0 is a
   * tangentially smoothed detailed0 that part is the very irregularity the smoothing removed, and carrying it over
   * would bring the skinny triangles back. The price: a bump's delta also has a tangential part, and without it the
   * bumps of the twisted tube (Fig. 6-5) stand 6-15 % higher than with Eq. 6.17 as printed. Off (the default):
   * Eq. 6.15 / 6.17 as printed. */
  bool NormalDetailOnly{ false };
};

/** Eq. 6.5 with UNIFORM weights: L = I - D^-1 W, W the 0/1 adjacency of the mesh edges and D = diag(degree), so row
 * i of L V is v_i - (1/|N(i)|) sum_{j in N(i)} v_j. This is Eq. 6.6 with w_ij = 1/|N(i)| (sum_j w_ij = 1) up to the
 * sign: Eq. 6.6 writes sum_j w_ij (v_j - v_i), which is -(L V)_i; the sign cancels everywhere in the transfer (it
 * is the same operator in the detail and in the solve). L is not symmetric on irregular meshes. Throws InputError
 * for n < 1, a triangle with an out-of-range or repeated corner, or a vertex in no triangle (D^-1 undefined). */
Eigen::SparseMatrix<double>
UniformLaplacian(Eigen::Index vertexCount, const TriangleMatrix & triangles);

/** The delta-coordinates of Eq. 6.7, delta_i = L(v_i): row i is (L V)_i. Throws InputError when L is not
 * n x n with n = V.rows(), or V has a non-finite coordinate. */
PointMatrix<3>
DeltaCoordinates(const Eigen::SparseMatrix<double> & laplacian, const PointMatrix<3> & vertices);

/** Per-vertex affine map from base0 to based and its local frames, as used by TransferDetail (exposed for tests and
 * inspection). */
struct VertexTransform
{
  /** Orthonormal frames (columns t1, t2, n) at the vertex of base0 and of based; n is the area-weighted vertex normal
   * (orientation of the triangles), t1 of based is the tangential part of A t1 of base0, so the two frames
   * correspond. */
  Eigen::Matrix3d RestFrame{ Eigen::Matrix3d::Identity() };
  Eigen::Matrix3d DeformedFrame{ Eigen::Matrix3d::Identity() };
  /** A_i: the mean of the deformation gradients (TriangleDeformationGradient) of the incident triangles, in global
   * coordinates, acting on column vectors. */
  Eigen::Matrix3d Affine{ Eigen::Matrix3d::Identity() };
  /** Rotation and Scale of DecomposeRotationScaleShear(DeformedFrame^T A_i RestFrame), i.e. of A_i written from the
   * rest frame to the deformed frame (normal = third axis). */
  Eigen::Matrix3d Rotation{ Eigen::Matrix3d::Identity() };
  Eigen::Matrix3d Scale{ Eigen::Matrix3d::Identity() };
};

/** The VertexTransform of every vertex (see TransferDetail for the construction). Throws InputError like
 * TransferDetail, and when a triangle of base0 or based is degenerate or a vertex normal vanishes. */
std::vector<VertexTransform>
VertexTransforms(const PointMatrix<3> & base0, const PointMatrix<3> & based, const TriangleMatrix & triangles);

/** Yu, thesis Ch. 6 Sec. 6.4.3: transfers the detail of `detailed0` over its smooth base `base0` onto the deformed
 * base `based` (all three with the connectivity `triangles`) and returns V' of Eq. 6.16.
 *
 * - L = UniformLaplacian; xi_i = delta_i(detailed0) - delta_i(base0).
 * - A_i (Rotation, RotationAndScale): the mean of the Sumner-Popovic deformation gradients base0 -> based of the
 *   triangles around vertex i. Its normal column has length sqrt(area ratio) (SumnerPopovicFrame), so the normal
 *   scale of A_i is the square root of the local area change.
 * - The decomposition of Eq. 6.10-6.14 is a Gram-Schmidt on the ROWS of A from the third row up, so it depends on
 *   the axes in which A is written. It is applied to B_i = F_d^T A_i F_0, A_i written from the rest frame F_0 to
 *   the deformed frame F_d (columns t1, t2, n; see VertexTransform): then r_3 = b_3 / ||b_3|| with b_3 = n_d^T A_i F_0
 *   is the rest direction that A_i sends onto the deformed normal, Sc_33 = ||b_3|| is the normal scale, and the
 *   result does not depend on the global axes. B_i = Sh Sc R as column operators (B x = Sh (Sc (R x))), so the
 *   transferred detail is F_d R (F_0^T xi_i) (Eq. 6.15) or F_d Sc R (F_0^T xi_i) (Eq. 6.17); the shear is dropped
 *   as in the thesis, and so is the mirror of Eq. 6.14 (R is a rotation in every case).
 * - delta^(d)_i = delta_i(based) + transferred detail; V' minimizes Eq. 6.16 with v^c_j = based_j for j in `fixed`
 *   (the patch boundary), solved by a sparse Cholesky (LDL^T) of the normal equations.
 *
 * With based = base0 every method returns detailed0 (when detailed0 and base0 agree on `fixed`).
 * Throws InputError for mismatched row counts, non-finite coordinates, bad triangles (see UniformLaplacian), an
 * empty, out-of-range `fixed`, a bad ConstraintWeight, degenerate triangles (rotation methods), or a singular
 * system (a connected component without a constrained vertex). */
PointMatrix<3>
TransferDetail(const PointMatrix<3> & detailed0,
               const PointMatrix<3> & base0,
               const PointMatrix<3> & based,
               const TriangleMatrix & triangles,
               const std::vector<int> & fixed,
               DetailTransfer method,
               const DetailTransferOptions & options = {});

} // namespace foldfree
