#pragma once

#include "ffTriangleMeshTopology.h"

namespace foldfree
{

/** Options of TangentPlaneSmoothing. */
struct TangentPlaneSmoothingOptions
{
  /** lambda of Eq. 6.9; the thesis requires lambda < 0.25 (larger steps give growing ripples). Must lie in (0, 0.25).
   */
  double StepLength{ 0.2 };
  /** Stop once the largest move of one Gauss-Seidel sweep is below Tolerance times the input's mean edge length. */
  double Tolerance{ 1e-4 };
  /** Upper bound on the number of sweeps (>= 0; 0 returns the input). On curved meshes long runs let vertices drift
   * through the tangent planes and the quality can degrade again (Sec. 6.4.2: "much iteration may still degrade"). */
  int MaximumIterations{ 50 };
  /** Keep vertices on boundary edges (edges of one triangle) where they are. */
  bool FixBoundary{ true };
  /** The "smart smoothing" guard: a move is halved (up to 5 times, then skipped) while it would turn an incident
   * triangle's normal more than 60 degrees from its input normal or lower the smallest angle of the incident triangles.
   * No triangle flips and the worst angle never gets worse, at the price of moves the plain iteration needs to get
   * past a bad spot. Measured on CGAL's hand.off jittered tangentially
   * (MeshSmoothing.CGALHandTangentPlaneVersusCurvatureFlow): off, 50 sweeps raise the minimum angle 1.29 -> 6.69
   * degrees; on, to 2.64. On the deformed regions of the bent hand (SkinSliding.HandBentByFoldoverFreeMap) 10 sweeps
   * without it flipped 4 faces, and the restored result had 2 flipped faces; with it, none. Off by default (Eq. 6.9 as
   * printed); SkinSlide turns it on. */
  bool QualityGuard{ false };
};

/** Options of CurvatureFlowSmoothing. */
struct CurvatureFlowOptions
{
  /** lambda of (I - lambda dt L) v^{n+1} = v^n (> 0). */
  double StepLength{ 1.0 };
  /** dt = RelativeTimeStep * (mean edge length of the input)^2, so the flow moves a similar fraction of an edge on
   * meshes of any scale (> 0). */
  double RelativeTimeStep{ 1.0 };
  /** Number of implicit steps (>= 0). */
  int Steps{ 3 };
  /** Keep vertices on boundary edges where they are. */
  bool FixBoundary{ true };
};

/** The smoothed vertices and how many sweeps (tangent-plane) or implicit steps (curvature flow) produced them. */
struct SmoothingResult
{
  PointMatrix<3> Vertices;
  int Iterations{ 0 };
  /** Largest move of the last sweep or step divided by the input's mean edge length. */
  double LastRelativeMove{ 0.0 };
};

/** Yu, thesis Ch. 6 Sec. 6.4.2 (Eq. 6.8-6.9): tangent-plane smoothing. For each vertex v_i in turn (Gauss-Seidel,
 * so later vertices see the moved earlier ones):
 *  - its normal N_i is the eigenvector of the smallest eigenvalue of the covariance of its 1-ring neighbours about
 *    their mean, oriented like the area-weighted face normal (which replaces it where the neighbours are collinear,
 *    e.g. at a corner of a grid with two neighbours);
 *  - the neighbours are projected onto the tangent plane through v_i, p_j = v_j - ((v_j - v_i).N_i) N_i;
 *  - w_j = (A_{j-1} + A_j) / (2 sum A) with A_{j-1}, A_j the tangent-plane areas of the (one or two) 1-ring triangles
 *    on the edge v_i v_j (Eq. 6.8);
 *  - v_i <- v_i + lambda sum_j w_j (p_j - v_i) (Eq. 6.9 with the projections, so the move is in the tangent plane).
 * Sweeps repeat until the largest move falls below the tolerance or MaximumIterations.
 * Throws InputError for lambda outside (0, 0.25), a non-positive tolerance, negative MaximumIterations, NaN/Inf
 * coordinates, no triangles, or a triangle with an out-of-range or repeated corner index. */
SmoothingResult
TangentPlaneSmoothing(const PointMatrix<3> & vertices,
                      const TriangleMatrix & triangles,
                      const TangentPlaneSmoothingOptions & options = {});

/** Desbrun, Meyer, Schroeder and Barr 1999, implicit mean-curvature flow (the baseline of Sec. 6.4.2): each step
 * solves (I - lambda dt L) v^{n+1} = v^n with L = M^{-1} C built from v^n, C the cotangent matrix
 * (C_ij = (cot alpha_ij + cot beta_ij) / 2, C_ii = -sum_j C_ij) and M the mixed Voronoi area of Meyer et al. 2003
 * (Voronoi area for non-obtuse triangles, half / quarter of the triangle's area at / beside an obtuse corner), so
 * L v_i approximates the mean curvature normal 2 H n_i. The system is solved in its symmetric form
 * (M - lambda dt C) v^{n+1} = M v^n with CHOLMOD; fixed boundary vertices move to the right-hand side.
 * The flow moves vertices along the normal, which is what shrinks a closed mesh's volume.
 * Throws InputError like TangentPlaneSmoothing, and for non-positive StepLength / RelativeTimeStep or negative Steps.
 */
SmoothingResult
CurvatureFlowSmoothing(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const CurvatureFlowOptions & options = {});

/** Shape of the triangles of a mesh. The aspect ratio of a triangle is circumradius / (2 inradius)
 * = abc (a + b + c) / (16 Area^2) (1 for an equilateral triangle, growing without bound as it degenerates; infinite
 * for a zero-area triangle). */
struct TriangleQuality
{
  /** Smallest interior angle over all triangles, degrees. */
  double MinimumAngle{ 0.0 };
  /** Fraction of the triangles whose smallest angle is below 15 degrees. */
  double ShareBelow15Degrees{ 0.0 };
  double MeanAspectRatio{ 0.0 };
  double MaximumAspectRatio{ 0.0 };
};

/** The smallest interior angle of every triangle, degrees. Throws InputError for an out-of-range corner index. */
Eigen::VectorXd
SmallestAngles(const PointMatrix<3> & vertices, const TriangleMatrix & triangles);

/** Throws InputError for no triangles or an out-of-range corner index. */
TriangleQuality
ComputeTriangleQuality(const PointMatrix<3> & vertices, const TriangleMatrix & triangles);

/** Volume enclosed by a closed, consistently oriented mesh: sum over triangles of v0.(v1 x v2) / 6 (positive for
 * outward, counter-clockwise triangles). Throws InputError for an out-of-range corner index. */
double
SignedVolume(const PointMatrix<3> & vertices, const TriangleMatrix & triangles);

/** Unit area-weighted vertex normals (sum of the incident triangles' cross products); zero for an isolated vertex. */
PointMatrix<3>
AreaWeightedVertexNormals(const PointMatrix<3> & vertices, const TriangleMatrix & triangles);

/** How far a smoothing moved the vertices off the surface: the mean over vertices of |(moved_v - v).n_v| with n_v
 * the area-weighted normal of the original mesh (AreaWeightedVertexNormals of `original`). Throws InputError for
 * different vertex counts or an out-of-range corner index. */
double
MeanNormalMovement(const PointMatrix<3> & original, const PointMatrix<3> & moved, const TriangleMatrix & triangles);

} // namespace foldfree
