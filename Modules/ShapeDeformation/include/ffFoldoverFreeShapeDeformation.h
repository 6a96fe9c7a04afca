#pragma once

#include "ffEdgeReconstruction.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffJacobianBounds.h"

#include <functional>
#include <string>
#include <vector>

namespace foldfree
{

/** The positive-Jacobian constraint of the local step (Sec. 5.2.2). */
enum class LocalStepBound
{
  /** Eq. 5.4: the rotation and the singular values of the polar decomposition bounded (as rigid as possible). */
  RotationAndStretch,
  /** Eq. 5.3: I + (A - I) alpha with det in [MinimumDeterminant, MaximumDeterminant]. */
  AlphaScaling
};

/** Per-iteration record of DeformShapeFoldoverFree. */
struct ShapeIterationRecord
{
  unsigned int Iteration{ 0 };
  /** Fraction of the global step taken (halved while a triangle would flip). */
  double StepFraction{ 1.0 };
  /** max over the constraints of |Y_c - target| after the step. */
  double Residual{ 0.0 };
  /** Smallest triangle area ratio (deformed / rest) after the step: > 0 always. */
  double MinimumAreaRatio{ 1.0 };
};

/** Options of DeformShapeFoldoverFree; defaults as measured on the tests' configurations. */
struct ShapeDeformationOptions
{
  LocalStepBound Bound{ LocalStepBound::RotationAndStretch };
  RotationStretchBounds RotationStretch{};
  double MinimumDeterminant{ 0.1 };
  double MaximumDeterminant{ 10.0 };
  /** Remove the curl part of each row's gradient field before the reconstruction (Eq. 5.7-5.9). */
  bool RemoveCurl{ true };
  /** In the units of the mesh. */
  double Tolerance{ 1e-3 };
  unsigned int MaximumIterations{ 300 };
  /** When the local/global stage stalls (StallIterations steps with a step fraction below StallFraction), the
   * constraints are finished by the Core's foldover-free RBF iteration on the vertices with the per-triangle check
   * and Steiner subdivision (ReparameterizeWithConstraints): every iterate stays foldover-free either way. */
  bool FinishWithRBF{ true };
  /** Iterations of the as-rigid-as-possible deformation tried first: when it flips nothing it is the answer. */
  unsigned int InitialARAPIterations{ 200 };
  double StallFraction{ 1e-3 };
  unsigned int StallIterations{ 5 };
  std::function<void(const ShapeIterationRecord &)> Observer{};
};

/** The distortion of a deformation, per triangle from its Jacobian A. */
struct DeformationDistortion
{
  /** mean and max over the triangles of sigma_max / sigma_min of A. */
  double MeanConditionNumber{ 1.0 };
  double MaximumConditionNumber{ 1.0 };
  /** sum_T |T| |A - R(A)|_F^2 with R(A) the closest rotation: 0 for a rigid motion. */
  double ARAPEnergy{ 0.0 };
  Eigen::Index FlippedTriangles{ 0 };
};

/** A 2-D deformation and what it did. */
struct ShapeDeformationResult
{
  /** The mesh the result lives on: the input's vertices first and in order, Steiner vertices (from the finishing
   * stage) appended, in rest coordinates; and its triangles. */
  PointMatrix<2> RestVertices;
  TriangleMatrix Triangles;
  /** #RestVertices by 2: where each vertex went. */
  PointMatrix<2> Positions;
  /** Iterations of the local/global stage, and of the finishing stage (0 when the first reached the targets). */
  unsigned int LocalGlobalIterations{ 0 };
  unsigned int FinishingIterations{ 0 };
  /** The constraint residual when the local/global stage ended. */
  double LocalGlobalResidual{ 0.0 };
  Eigen::Index AddedVertices{ 0 };
  bool Converged{ false };
  double Residual{ 0.0 };
  std::string StopReason;
  std::vector<ShapeIterationRecord> Iterations;
  /** The finishing stage's steps (empty when it did not run). */
  std::vector<IterationRecord> FinishingRecords;
  DeformationDistortion Distortion;
};

/** Sec. 5.2.1, the foldover-free constrained deformation, starting from the rest mesh (which must have no flipped
 * triangle), in three stages; every iterate is foldover-free:
 * 1. the as-rigid-as-possible deformation with the constraints fixed (the thesis' initialization): the answer when it
 *    flips nothing;
 * 2. the local/global scheme: placement by one ARAP global step with the constraints at virtual targets; local step:
 *    each triangle's Jacobian bounded to det > 0 (Eq. 5.3 or 5.4); global step: the rows made integrable (curl part
 *    removed, Eq. 5.8), the vertices reconstructed by Eq. 5.10 without positional constraints and translated so the
 *    constraints' mean is the targets'; the step halved until no triangle flips or shrinks below the bounds' floor;
 *    the virtual targets add up the remaining residual (integral feedback); it ends after StallIterations stalls;
 * 3. when stage 2 stops short, the Core's foldover-free RBF iteration with the per-triangle check and Steiner
 *    subdivision (FinishWithRBF) reaches the constraints.
 * Throws InputError for indices out of range or repeated, a count mismatch, non-finite targets, or a rest mesh with a
 * flipped or degenerate triangle. */
ShapeDeformationResult
DeformShapeFoldoverFree(const PointMatrix<2> & rest,
                        const TriangleMatrix & triangles,
                        const std::vector<int> & constraints,
                        const PointMatrix<2> & targets,
                        const ShapeDeformationOptions & options = {});

/** The local/global baselines of Fig. 5-2, both with the constraints as fixed vertices in the global step. */
enum class BaselineLocalStep
{
  /** Sorkine & Alexa 2007 / Igarashi 2005: the closest rotation (ARAP). */
  ClosestRotation,
  /** Karni et al. 2009: singular values clamped into [MinimumStretch, MaximumStretch], reflections kept. */
  ClampedSingularValues
};

/** A local/global baseline: starts from the rest mesh with the constraint vertices moved to their targets, then up to
 * `iterations` rounds of the local step and the constrained global step (Eq. 5.10 with the constraints fixed), fewer
 * when no vertex moves by more than 1e-12 of the mesh size. No flip check: the point is to count what it flips. */
ShapeDeformationResult
DeformLocalGlobalBaseline(const PointMatrix<2> & rest,
                          const TriangleMatrix & triangles,
                          const std::vector<int> & constraints,
                          const PointMatrix<2> & targets,
                          BaselineLocalStep local,
                          unsigned int iterations = 50,
                          double minimumStretch = 0.5,
                          double maximumStretch = 2.0);

/** Distortion of `deformed` against `rest`. */
DeformationDistortion
MeasureDistortion(const PointMatrix<2> & rest, const PointMatrix<2> & deformed, const TriangleMatrix & triangles);

} // namespace foldfree
