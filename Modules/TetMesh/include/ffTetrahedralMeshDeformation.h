#pragma once

#include "ffFoldoverFreeDeformation.h"
#include "ffTetrahedralMesh.h"

#include <cstddef>

namespace foldfree
{

/** \class TetrahedronInversionStepLimiter
 * \brief The per-tetrahedron check of DESIGN.md ("Meshes"): det(I + delta G) > 0 at every vertex does not keep the
 * piecewise-linear tetrahedra from inverting, because a tetrahedron's signed volume is a cubic in delta of its four
 * corner displacements, not a function of one Jacobian. After each proposed step every tetrahedron's volume is
 * checked; while one would be non-positive, delta is halved.
 * Plugs into FoldoverFreeDeformationOptions::StepLimiter.
 * \ingroup FoldFreeTetMesh
 */
class TetrahedronInversionStepLimiter
{
public:
  /** `tetrahedra` must outlive the limiter. */
  explicit TetrahedronInversionStepLimiter(const CellMatrix<4> & tetrahedra, unsigned int maximumHalvings = 60);

  /** The largest delta / 2^k <= proposed (k <= maximumHalvings) at which every tetrahedron of
   * `positions + delta * displacements` has positive volume. */
  double
  operator()(double proposed, const PointMatrixRef & positions, const PointMatrixRef & displacements);

  /** Steps checked, and steps that had to be shortened. */
  std::size_t Steps{ 0 };
  std::size_t LimitedSteps{ 0 };
  /** Halvings over all steps. */
  std::size_t Halvings{ 0 };

private:
  // Index of a tetrahedron with non-positive volume at delta, or -1.
  Eigen::Index
  FirstInverted(double delta, const PointMatrixRef & positions, const PointMatrixRef & displacements) const;

  const CellMatrix<4> & m_Tetrahedra;
  unsigned int m_MaximumHalvings;
};

/** \class TetrahedralMeshDeformationResult
 * \brief The deformed mesh and the numbers a user checks it by.
 * \ingroup FoldFreeTetMesh
 */
struct TetrahedralMeshDeformationResult
{
  /** The Core result: the composite map, deformed vertices (Positions), det J at the vertices, iterations. */
  DeformationResult<3> Deformation;
  /** #T deformed volume / original volume: det J of the piecewise-linear map on each tetrahedron. */
  Eigen::VectorXd VolumeRatios;
  /** #T det J of the smooth composite map at each tetrahedron's centroid. */
  Eigen::VectorXd CentroidJacobianDeterminants;
  Eigen::Index InvertedTetrahedra{ 0 };
  double MinimumVolumeRatio{ 1.0 };
  double MaximumVolumeRatio{ 1.0 };
  /** From the per-tetrahedron check. */
  std::size_t LimitedSteps{ 0 };
  std::size_t Halvings{ 0 };
};

/** Deforms the vertices of `mesh` so that `source` lands on `target` (a forward map of the mesh; the landmarks may
 * be vertices or any points), with the Core iteration and the per-tetrahedron check (applied after
 * `options.StepLimiter` when one is given). The Tolerance is used as given (callers scale it to the mesh, see
 * MeanEdgeLength). Throws InputError as FoldoverFreeDeformation::Solve does, and for an invalid mesh. */
TetrahedralMeshDeformationResult
DeformTetrahedralMesh(const TetrahedralMesh & mesh,
                      const PointMatrix<3> & source,
                      const PointMatrix<3> & target,
                      FoldoverFreeDeformationOptions options);

/** \class OneShotMeshDeformation
 * \brief The single-solve RBF (ITK's kernel transforms, plastimatch) applied to the mesh vertices, for comparison.
 * \ingroup FoldFreeTetMesh
 */
struct OneShotMeshDeformation
{
  PointMatrix<3> Positions;
  Eigen::VectorXd VolumeRatios;
  Eigen::Index InvertedTetrahedra{ 0 };
  double MinimumVolumeRatio{ 1.0 };
  /** max |T(source_i) - target_i|: 0 up to rounding, the one-shot map interpolates. */
  double LandmarkResidual{ 0.0 };
};

OneShotMeshDeformation
DeformTetrahedralMeshOneShot(const TetrahedralMesh & mesh,
                             const PointMatrix<3> & source,
                             const PointMatrix<3> & target,
                             const RadialKernel & kernel);

/** Counts the tetrahedra whose ratio is <= 0 and the minimum and maximum ratio. */
void
SummarizeVolumeRatios(const Eigen::VectorXd & ratios, Eigen::Index & inverted, double & minimum, double & maximum);

} // namespace foldfree
