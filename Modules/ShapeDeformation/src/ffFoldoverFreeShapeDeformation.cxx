#include "ffFoldoverFreeShapeDeformation.h"

#include "ffDiscreteHodgeDecomposition.h"
#include "ffConstrainedReparameterization.h"
#include "ffDiskEmbedding.h"
#include "ffInputError.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <set>

namespace foldfree
{
namespace
{
using RowField = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

void
ValidateDeformationInput(const PointMatrix<2> & rest,
                         const TriangleMatrix & triangles,
                         const std::vector<int> & constraints,
                         const PointMatrix<2> & targets)
{
  if (triangles.rows() == 0)
  {
    throw InputError("2-D deformation: the mesh has no triangles");
  }
  if (!rest.allFinite())
  {
    throw InputError("2-D deformation: a vertex is not finite");
  }
  if (triangles.minCoeff() < 0 || triangles.maxCoeff() >= rest.rows())
  {
    throw InputError("2-D deformation: a triangle refers to a vertex out of range");
  }
  const Eigen::VectorXd areas = DoubleSignedAreas(rest, triangles);
  Eigen::Index worst = 0;
  if (areas.minCoeff(&worst) <= 0.0)
  {
    throw InputError("2-D deformation: triangle " + std::to_string(worst) +
                     " of the rest mesh is flipped or degenerate (triangles must be counter-clockwise)");
  }
  if (constraints.empty())
  {
    throw InputError("2-D deformation: no constraints");
  }
  if (Eigen::Index(constraints.size()) != targets.rows())
  {
    throw InputError("2-D deformation: " + std::to_string(constraints.size()) + " constraints but " +
                     std::to_string(targets.rows()) + " targets");
  }
  std::set<int> seen;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    if (constraints[k] < 0 || constraints[k] >= rest.rows())
    {
      throw InputError("2-D deformation: constraint " + std::to_string(k + 1) + " refers to vertex " +
                       std::to_string(constraints[k]) + ", out of range");
    }
    if (!seen.insert(constraints[k]).second)
    {
      throw InputError("2-D deformation: constraint " + std::to_string(k + 1) + " repeats vertex " +
                       std::to_string(constraints[k]));
    }
  }
  if (!targets.allFinite())
  {
    throw InputError("2-D deformation: a target is not finite");
  }
}

double
MaximumResidual(const PointMatrix<2> & positions, const std::vector<int> & constraints, const PointMatrix<2> & targets)
{
  double residual = 0.0;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    residual = std::max(residual, (positions.row(constraints[k]) - targets.row(Eigen::Index(k))).norm());
  }
  return residual;
}

// Eq. 5.5-5.9: each row of the Jacobians is the gradient field of one coordinate function; its curl part is removed
// so that the field the reconstruction integrates is consistent.
TriangleJacobians
IntegrableJacobians(const PointMatrix<2> & rest, const TriangleMatrix & triangles, const TriangleJacobians & jacobians)
{
  TriangleJacobians result = jacobians;
  for (int row = 0; row < 2; ++row)
  {
    RowField field(triangles.rows(), 2);
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      field.row(t) = jacobians[std::size_t(t)].row(row);
    }
    const HodgeDecomposition parts = DecomposeVectorField(rest, triangles, field);
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      result[std::size_t(t)].row(row) = field.row(t) - parts.Rotational.row(t);
    }
  }
  return result;
}

double
MinimumAreaRatio(const Eigen::VectorXd & restAreas, const PointMatrix<2> & positions, const TriangleMatrix & triangles)
{
  return (DoubleSignedAreas(positions, triangles).array() / restAreas.array()).minCoeff();
}
} // namespace

DeformationDistortion
MeasureDistortion(const PointMatrix<2> & rest, const PointMatrix<2> & deformed, const TriangleMatrix & triangles)
{
  DeformationDistortion distortion;
  const TriangleJacobians jacobians = ComputeTriangleJacobians(rest, deformed, triangles);
  const Eigen::VectorXd areas = 0.5 * DoubleSignedAreas(rest, triangles);
  double sum = 0.0;
  distortion.MaximumConditionNumber = 1.0;
  for (std::size_t t = 0; t < jacobians.size(); ++t)
  {
    const Eigen::Vector2d singular = Eigen::JacobiSVD<Eigen::Matrix2d>(jacobians[t]).singularValues();
    const double condition = singular(1) > 0.0 ? singular(0) / singular(1) : INFINITY;
    sum += condition;
    distortion.MaximumConditionNumber = std::max(distortion.MaximumConditionNumber, condition);
    distortion.ARAPEnergy += areas(Eigen::Index(t)) * (jacobians[t] - ClosestRotation(jacobians[t])).squaredNorm();
    distortion.FlippedTriangles += jacobians[t].determinant() <= 0.0;
  }
  distortion.MeanConditionNumber = jacobians.empty() ? 1.0 : sum / double(jacobians.size());
  return distortion;
}

ShapeDeformationResult
DeformShapeFoldoverFree(const PointMatrix<2> & rest,
                        const TriangleMatrix & triangles,
                        const std::vector<int> & constraints,
                        const PointMatrix<2> & targets,
                        const ShapeDeformationOptions & options)
{
  ValidateDeformationInput(rest, triangles, constraints, targets);
  const EdgeReconstruction reconstruction(rest, triangles, {});
  const EdgeReconstruction constrained(rest, triangles, constraints);
  const Eigen::VectorXd restAreas = DoubleSignedAreas(rest, triangles);
  const Eigen::RowVector2d targetMean = targets.colwise().mean();
  // No triangle may shrink below half the area the local step's bounds allow.
  constexpr double floorFactor = 0.5;
  const double areaFloor =
    floorFactor * (options.Bound == LocalStepBound::RotationAndStretch
                     ? options.RotationStretch.MinimumStretch * options.RotationStretch.MinimumStretch
                     : options.MinimumDeterminant);

  ShapeDeformationResult result;
  result.Positions = rest;
  PointMatrix<2> virtualTargets = targets;
  unsigned int stalled = 0;
  // Deformed over rest area of every triangle of the current iterate, kept from the accepted step.
  Eigen::ArrayXd ratios = Eigen::ArrayXd::Ones(triangles.rows());
  {
    // Where the as-rigid-as-possible deformation with the constraints fixed (Igarashi 2005, the initialization of
    // Sec. 5.2.2) flips nothing, it is the answer: exact, and as rigid as the constraints allow.
    const ShapeDeformationResult arap = DeformLocalGlobalBaseline(
      rest, triangles, constraints, targets, BaselineLocalStep::ClosestRotation, options.InitialARAPIterations);
    if (arap.Distortion.FlippedTriangles == 0 && (DoubleSignedAreas(arap.Positions, triangles).array() > 0.0).all())
    {
      ShapeDeformationResult exact = arap;
      exact.Converged = true;
      exact.StopReason = "every constraint is met by the as-rigid-as-possible deformation, which flips nothing";
      exact.Iterations.clear();
      return exact;
    }
  }
  result.Residual = MaximumResidual(result.Positions, constraints, targets);
  for (unsigned int iteration = 1; iteration <= options.MaximumIterations; ++iteration)
  {
    if (result.Residual <= options.Tolerance)
    {
      break;
    }
    // Local step: the affine of each triangle with the constraints placed, then bounded to det > 0.
    // The mesh with the constraints placed: an as-rigid-as-possible global step with the constraints fixed at their
    // virtual targets and the rotations of the current iterate (Igarashi et al. 2005, the initialization of
    // Sec. 5.2.2). It meets the constraints but may flip; the bounds below remove the flips.
    TriangleJacobians rotations = ComputeTriangleJacobians(rest, result.Positions, triangles);
    for (Eigen::Matrix2d & a : rotations)
    {
      a = ClosestRotation(a);
    }
    {
      // Where the as-rigid-as-possible placement on the real targets flips nothing, it is the answer: exact, and as
      // rigid as the rotations allow.
      const PointMatrix<2> exact = constrained.SolveWithFixed(rotations, targets);
      if ((DoubleSignedAreas(exact, triangles).array() > 0.0).all())
      {
        result.Positions = exact;
        result.Residual = MaximumResidual(result.Positions, constraints, targets);
        ShapeIterationRecord record;
        record.Iteration = iteration;
        record.Residual = result.Residual;
        record.MinimumAreaRatio = MinimumAreaRatio(restAreas, result.Positions, triangles);
        result.Iterations.push_back(record);
        break;
      }
    }
    const PointMatrix<2> placed = constrained.SolveWithFixed(rotations, virtualTargets);
    TriangleJacobians jacobians = ComputeTriangleJacobians(rest, placed, triangles);
    for (Eigen::Matrix2d & a : jacobians)
    {
      a = options.Bound == LocalStepBound::RotationAndStretch
            ? BoundRotationAndStretch(a, options.RotationStretch)
            : ScaleTowardsIdentity(a, options.MinimumDeterminant, options.MaximumDeterminant);
    }
    if (options.RemoveCurl)
    {
      jacobians = IntegrableJacobians(rest, triangles, jacobians);
    }
    // Global step without positional constraints (Eq. 5.10); the translation puts the constraints' mean on the
    // targets' mean.
    const PointMatrix<2> reconstructed = reconstruction.Solve(jacobians, constraints, targetMean);
    // The step is halved until no triangle flips, nor shrinks below the area the bounds allow (or its current area,
    // if that is already smaller): the iterate does not creep towards degenerate triangles it could not leave.
    double fraction = 1.0;
    PointMatrix<2> next = reconstructed;
    const Eigen::ArrayXd floor = ratios.min(areaFloor);
    for (int halving = 0; halving < 40; ++halving)
    {
      next = result.Positions + fraction * (reconstructed - result.Positions);
      const Eigen::ArrayXd after = DoubleSignedAreas(next, triangles).array() / restAreas.array();
      if ((after > 0.0).all() && (after >= floor).all())
      {
        ratios = after;
        break;
      }
      fraction *= 0.5;
      next = result.Positions;
    }
    result.Positions = next;
    const double previous = result.Residual;
    result.Residual = MaximumResidual(result.Positions, constraints, targets);
    // The residual left is added to the virtual targets, so that what the bounds and the reconstruction take away
    // is asked for again (integral feedback); it is kept within one target distance of the real target.
    for (std::size_t k = 0; k < constraints.size(); ++k)
    {
      const Eigen::RowVector2d error = targets.row(Eigen::Index(k)) - result.Positions.row(constraints[k]);
      Eigen::RowVector2d offset = virtualTargets.row(Eigen::Index(k)) - targets.row(Eigen::Index(k)) + error;
      const double reach = (targets.row(Eigen::Index(k)) - rest.row(constraints[k])).norm() + options.Tolerance;
      if (offset.norm() > reach)
      {
        offset *= reach / offset.norm();
      }
      virtualTargets.row(Eigen::Index(k)) = targets.row(Eigen::Index(k)) + offset;
    }
    ShapeIterationRecord record;
    record.Iteration = iteration;
    record.StepFraction = fraction;
    record.Residual = result.Residual;
    record.MinimumAreaRatio = ratios.minCoeff();
    result.Iterations.push_back(record);
    if (options.Observer)
    {
      options.Observer(record);
    }
    stalled = fraction < options.StallFraction || !(result.Residual < previous) ? stalled + 1 : 0;
    if (stalled >= options.StallIterations)
    {
      break;
    }
  }
  result.LocalGlobalIterations = unsigned(result.Iterations.size());
  result.LocalGlobalResidual = result.Residual;
  result.RestVertices = rest;
  result.Triangles = triangles;
  result.Converged = result.Residual <= options.Tolerance;
  result.StopReason = result.Converged ? "every constraint is within tolerance of its target (local/global)"
                                       : "the local/global stage stalled";
  if (!result.Converged && options.FinishWithRBF)
  {
    // The finishing stage: the planar mesh as a "parameterization" of itself (rest positions as the 3-D surface, the
    // current positions as uv), moved by the Core iteration with a free boundary.
    DiskEmbedding current;
    current.Vertices = PointMatrix<3>::Zero(rest.rows(), 3);
    current.Vertices.leftCols(2) = rest;
    current.UV = result.Positions;
    current.Triangles = triangles;
    current.InputVertices = rest.rows();
    current.InputTriangles = triangles.rows();
    current.Loops = BoundaryLoops(triangles, rest.rows(), "2-D deformation");
    ReparameterizationOptions finishing;
    finishing.Deformation.Tolerance = options.Tolerance;
    const ReparameterizationResult finished = ReparameterizeWithConstraints(current, constraints, targets, finishing);
    result.RestVertices = finished.Vertices.leftCols(2);
    result.Triangles = finished.Triangles;
    result.Positions = finished.UV;
    result.AddedVertices = finished.AddedVertices;
    result.FinishingIterations = unsigned(finished.Iterations.size());
    result.FinishingRecords = finished.Iterations;
    result.Residual = MaximumResidual(result.Positions, constraints, targets);
    result.Converged = finished.Converged && result.Residual <= options.Tolerance;
    result.StopReason = result.Converged
                          ? std::string("every constraint is within tolerance of its target (finished by the "
                                        "foldover-free RBF iteration)")
                          : "not converged (foldover-free RBF iteration: " + finished.StopReason + ")";
  }
  result.Distortion = MeasureDistortion(result.RestVertices, result.Positions, result.Triangles);
  return result;
}

ShapeDeformationResult
DeformLocalGlobalBaseline(const PointMatrix<2> & rest,
                          const TriangleMatrix & triangles,
                          const std::vector<int> & constraints,
                          const PointMatrix<2> & targets,
                          BaselineLocalStep local,
                          unsigned int iterations,
                          double minimumStretch,
                          double maximumStretch)
{
  ValidateDeformationInput(rest, triangles, constraints, targets);
  const EdgeReconstruction reconstruction(rest, triangles, constraints);
  const double scale = (rest.colwise().maxCoeff() - rest.colwise().minCoeff()).maxCoeff();
  ShapeDeformationResult result;
  result.RestVertices = rest;
  result.Triangles = triangles;
  result.Positions = rest;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    result.Positions.row(constraints[k]) = targets.row(Eigen::Index(k));
  }
  for (unsigned int iteration = 1; iteration <= iterations; ++iteration)
  {
    TriangleJacobians jacobians = ComputeTriangleJacobians(rest, result.Positions, triangles);
    for (Eigen::Matrix2d & a : jacobians)
    {
      a = local == BaselineLocalStep::ClosestRotation ? ClosestRotation(a)
                                                      : ClampSingularValues(a, minimumStretch, maximumStretch);
    }
    const PointMatrix<2> next = reconstruction.SolveWithFixed(jacobians, targets);
    const double change = (next - result.Positions).cwiseAbs().maxCoeff();
    result.Positions = next;
    ShapeIterationRecord record;
    record.Iteration = iteration;
    record.Residual = 0.0;
    result.Iterations.push_back(record);
    if (change <= 1e-12 * scale)
    {
      break; // converged: the local/global alternation has a fixed point here
    }
  }
  result.Residual = MaximumResidual(result.Positions, constraints, targets);
  result.Converged = true;
  result.StopReason = "baseline: the constraints are fixed vertices";
  result.Distortion = MeasureDistortion(rest, result.Positions, triangles);
  return result;
}

} // namespace foldfree
