#pragma once

#include "ffCertificateSummary.h"
#include "ffRBFInterpolant.h"

#include <Eigen/Core>

#include <vector>

namespace foldfree
{

/** \class CompositeMap
 * \brief The deformation the iteration built: x -> x + delta_k Delta u_k(x) applied for k = 1..K in order,
 * kept step by step so it can be evaluated at any point (other grids, mesh vertices, landmarks) together with
 * its Jacobian by the chain rule J = prod_k (I + delta_k G_k(x_k)) (Sec. 4.2 steps 4-5).
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
class CompositeMap
{
public:
  using PointMatrixType = PointMatrix<VDimension>;
  using VectorType = foldfree::VectorType<VDimension>;
  using MatrixType = SquareMatrixType<VDimension>;

  struct Step
  {
    RBFInterpolant<VDimension> Interpolant;
    double StepLength{ 1.0 };
  };

  void
  AppendStep(RBFInterpolant<VDimension> interpolant, double stepLength)
  {
    m_Steps.push_back(Step{ std::move(interpolant), stepLength });
  }

  std::size_t
  GetNumberOfSteps() const
  {
    return m_Steps.size();
  }

  const Step &
  GetStep(std::size_t index) const
  {
    return m_Steps.at(index);
  }

  /** The image of x. */
  VectorType
  TransformPoint(const VectorType & x) const;

  /** The image of x and the Jacobian of the map at x (chain rule). At a biharmonic centre the cusp term is
   * taken as 0 (the mean of the one-sided derivatives).
   */
  VectorType
  TransformPoint(const VectorType & x, MatrixType & jacobian) const;

  /** Images of all rows of `points` (multi-threaded).
   * @param[in] points  #P by VDimension
   * @return            #P by VDimension images
   */
  PointMatrixType
  TransformPoints(const PointMatrixType & points) const;

  /** Jacobian determinants of the map at all rows of `points` (multi-threaded), from the chain rule. */
  Eigen::VectorXd
  JacobianDeterminants(const PointMatrixType & points) const;

  /** The preimage x of y under the map, steps undone last to first. Each step y = x + delta Delta u(x) is the
   * identity plus a perturbation with Lipschitz constant below 1 where the step-length bound holds, so its inverse
   * is the fixed point of x <- y - delta Delta u(x); Newton's iteration with I + delta G reaches it quickly, and
   * the fixed-point step is taken whenever Newton would not reduce the residual.
   * @param[in]  y          the point to pull back
   * @param[out] x          its preimage
   * @param[in]  tolerance  each step is solved until |x + delta Delta u(x) - y| <= tolerance
   * @return false if some step did not reach the tolerance within maximumIterations (x is then the best found)
   */
  bool
  InverseTransformPoint(const VectorType & y,
                        VectorType & x,
                        double tolerance = 1e-10,
                        unsigned int maximumIterations = 100) const;

  /** Preimages of all rows of `points` (multi-threaded). Rows whose inversion did not reach the tolerance are
   * counted in `failures` when given. */
  PointMatrixType
  InverseTransformPoints(const PointMatrixType & points,
                         double tolerance = 1e-10,
                         Eigen::Index * failures = nullptr) const;

  /** Points per call of the block form below (the RBF evaluation vectorises over them). */
  static constexpr int BlockWidth = RBFInterpolant<VDimension>::BlockWidth;

  /** Images of `count` <= BlockWidth points and, if `jacobians` is not null, the Jacobians there (chain rule):
   * the form a resampler calls once per run of voxels, without a matrix of all points. */
  void
  TransformBlock(const VectorType * points, int count, VectorType * images, MatrixType * jacobians) const;

private:
  // TransformBlock of rows first..first+count of `points`.
  void
  TransformBlock(const PointMatrixType & points,
                 Eigen::Index first,
                 int count,
                 VectorType * images,
                 MatrixType * jacobians) const;

  std::vector<Step> m_Steps{};
  CertificateSummary m_Certificate{};

public:
  /** What the solve that built the map certified (Enabled false: nothing beyond its samples). */
  void
  SetCertificate(const CertificateSummary & certificate)
  {
    m_Certificate = certificate;
  }
  const CertificateSummary &
  GetCertificate() const
  {
    return m_Certificate;
  }
};

extern template class CompositeMap<2>;
extern template class CompositeMap<3>;

} // namespace foldfree

#include "ffCompositeMap.hxx"
