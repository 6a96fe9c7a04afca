#include "ffTetrahedralMeshDeformation.h"

#include "ffConstraintValidation.h"
#include "ffInputError.h"
#include "ffRBFInterpolant.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>

namespace foldfree
{

TetrahedronInversionStepLimiter::TetrahedronInversionStepLimiter(const CellMatrix<4> & tetrahedra,
                                                                 unsigned int maximumHalvings)
  : m_Tetrahedra(tetrahedra), m_MaximumHalvings(maximumHalvings)
{
}

Eigen::Index
TetrahedronInversionStepLimiter::FirstInverted(double delta,
                                               const PointMatrixRef & positions,
                                               const PointMatrixRef & displacements) const
{
  const Eigen::Index none = std::numeric_limits<Eigen::Index>::max();
  const Eigen::Index found = tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, m_Tetrahedra.rows(), 4096),
    none,
    [&](const tbb::blocked_range<Eigen::Index> & range, Eigen::Index first)
    {
      for (Eigen::Index t = range.begin(); t != range.end() && t < first; ++t)
      {
        Eigen::Vector3d corner[4];
        for (int c = 0; c < 4; ++c)
        {
          const Eigen::Index v = m_Tetrahedra(t, c);
          corner[c] = (positions.row(v) + delta * displacements.row(v)).transpose();
        }
        const double sixVolume = (corner[1] - corner[0]).dot((corner[2] - corner[0]).cross(corner[3] - corner[0]));
        if (!(sixVolume > 0.0))
        {
          return t;
        }
      }
      return first;
    },
    [](Eigen::Index a, Eigen::Index b) { return std::min(a, b); });
  return found == none ? -1 : found;
}

double
TetrahedronInversionStepLimiter::operator()(double proposed,
                                            const PointMatrixRef & positions,
                                            const PointMatrixRef & displacements)
{
  ++Steps;
  double delta = proposed;
  unsigned int halvings = 0;
  while (halvings < m_MaximumHalvings && FirstInverted(delta, positions, displacements) >= 0)
  {
    delta *= 0.5;
    ++halvings;
  }
  if (halvings > 0)
  {
    ++LimitedSteps;
    Halvings += halvings;
  }
  return delta;
}

void
SummarizeVolumeRatios(const Eigen::VectorXd & ratios, Eigen::Index & inverted, double & minimum, double & maximum)
{
  inverted = (ratios.array() <= 0.0).count();
  minimum = ratios.size() > 0 ? ratios.minCoeff() : 1.0;
  maximum = ratios.size() > 0 ? ratios.maxCoeff() : 1.0;
}

TetrahedralMeshDeformationResult
DeformTetrahedralMesh(const TetrahedralMesh & mesh,
                      const PointMatrix<3> & source,
                      const PointMatrix<3> & target,
                      FoldoverFreeDeformationOptions options)
{
  TetrahedralMesh checked = mesh;
  Eigen::Index reoriented = 0;
  ValidateTetrahedralMesh(checked, "tetrahedral mesh", &reoriented);
  TetrahedronInversionStepLimiter limiter(checked.Tetrahedra);
  const auto userLimiter = options.StepLimiter;
  options.StepLimiter = [&limiter, userLimiter](
                          double proposed, const PointMatrixRef & positions, const PointMatrixRef & displacements) {
    return limiter(userLimiter ? userLimiter(proposed, positions, displacements) : proposed, positions, displacements);
  };

  TetrahedralMeshDeformationResult result;
  result.Deformation = FoldoverFreeDeformation<3>(options).Solve(checked.Vertices, source, target);
  const Eigen::VectorXd before = SignedVolumes(checked.Vertices, checked.Tetrahedra);
  const Eigen::VectorXd after = SignedVolumes(result.Deformation.Positions, checked.Tetrahedra);
  result.VolumeRatios = after.cwiseQuotient(before);
  SummarizeVolumeRatios(
    result.VolumeRatios, result.InvertedTetrahedra, result.MinimumVolumeRatio, result.MaximumVolumeRatio);

  PointMatrix<3> centroids(checked.Tetrahedra.rows(), 3);
  for (Eigen::Index t = 0; t < checked.Tetrahedra.rows(); ++t)
  {
    centroids.row(t) =
      0.25 * (checked.Vertices.row(checked.Tetrahedra(t, 0)) + checked.Vertices.row(checked.Tetrahedra(t, 1)) +
              checked.Vertices.row(checked.Tetrahedra(t, 2)) + checked.Vertices.row(checked.Tetrahedra(t, 3)));
  }
  result.CentroidJacobianDeterminants = result.Deformation.Map.JacobianDeterminants(centroids);
  result.LimitedSteps = limiter.LimitedSteps;
  result.Halvings = limiter.Halvings;
  return result;
}

OneShotMeshDeformation
DeformTetrahedralMeshOneShot(const TetrahedralMesh & mesh,
                             const PointMatrix<3> & source,
                             const PointMatrix<3> & target,
                             const RadialKernel & kernel)
{
  ValidateConstraintPairs<3>(source, target);
  RBFInterpolant<3> interpolant;
  interpolant.Fit(source, target - source, kernel);
  CompositeMap<3> map;
  map.AppendStep(std::move(interpolant), 1.0);
  OneShotMeshDeformation result;
  result.Positions = map.TransformPoints(mesh.Vertices);
  result.LandmarkResidual = (map.TransformPoints(source) - target).rowwise().norm().maxCoeff();
  result.VolumeRatios =
    SignedVolumes(result.Positions, mesh.Tetrahedra).cwiseQuotient(SignedVolumes(mesh.Vertices, mesh.Tetrahedra));
  double maximum = 1.0;
  SummarizeVolumeRatios(result.VolumeRatios, result.InvertedTetrahedra, result.MinimumVolumeRatio, maximum);
  return result;
}

} // namespace foldfree
