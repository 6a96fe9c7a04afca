#pragma once

#include "ffBallGradientBound.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>

namespace foldfree
{

template <unsigned int VDimension>
BallGradientBound<VDimension>
BoundGradientOnBall(const RBFInterpolant<VDimension> & interpolant, const VectorType<VDimension> & y, double rho)
{
  using VectorT = VectorType<VDimension>;
  using MatrixT = SquareMatrixType<VDimension>;
  BallGradientBound<VDimension> bound;
  const RadialKernel & kernel = interpolant.GetKernel();
  const PointMatrix<VDimension> & centres = interpolant.GetCentres();
  const PointMatrix<VDimension> & weights = interpolant.GetWeights();
  const double parameter = kernel.ProfileParameter();
  VectorT u = VectorT::Zero();
  MatrixT gradient = MatrixT::Zero();
  VectorT nearVariation = VectorT::Zero();
  VectorT farVariation = VectorT::Zero();
  // The far terms' Hessian tensor at y, H(i, l, k) = d G_il / d x_k: sum_j lambda_j (A_j n_j n_j^T + B_j I), kept as
  // the part with n n^T per (i, l, k) and the part with I per i, and the termwise bound of its variation.
  std::array<MatrixT, VDimension> hessianOuter{};
  for (MatrixT & h : hessianOuter)
  {
    h.setZero();
  }
  VectorT hessianIdentity = VectorT::Zero();
  double thirdDerivative = 0.0;
  bool cusp = false;
  DispatchKernelProfile(
    kernel,
    [&](auto profile)
    {
      for (Eigen::Index j = 0; j < centres.rows(); ++j)
      {
        const VectorT difference = y - centres.row(j).transpose();
        const double r2 = difference.squaredNorm();
        const double r = std::sqrt(r2);
        double phi = 0.0;
        double factor = 0.0; // phi'(r) / r
        profile.Evaluate(r2, parameter, phi, factor);
        const VectorT lambda = weights.row(j).transpose();
        u += phi * lambda;
        // Only the kernels whose Hessian is singular at the centre (biharmonic 1/r, TPS log r) leave a term out, and
        // only near it: the smooth kernels' terms stay in the exact gradient and Hessian, where their weights cancel.
        const bool singular = kernel.Type == KernelType::Biharmonic || kernel.Type == KernelType::ThinPlateSpline;
        const bool near = singular && (rho > 0.0 ? r < 2.0 * rho : r2 < 1e-18);
        double termVariation;
        if (near)
        {
          // The whole term: its gradient lambda phi'(.) (x - c)/|x - c| has length <= |lambda| sup |phi'|.
          termVariation = kernel.SlopeBound(r + rho);
          cusp = cusp || (kernel.Type == KernelType::Biharmonic && r <= rho);
        }
        else
        {
          gradient += lambda * (factor * difference).transpose();
          // Mean value theorem with the Hessian norm on [r - rho, r + rho], or both gradients' lengths.
          const double slope = std::abs(factor) * r;
          termVariation = std::min(rho * kernel.HessianNormBound(r - rho, r + rho), slope + kernel.SlopeBound(r + rho));
          const VectorT n = r > 0.0 ? VectorT(difference / r) : VectorT::Zero();
          const double a = r > 0.0 ? kernel.HessianRadialPart(r) : 0.0;
          for (unsigned int i = 0; i < VDimension; ++i)
          {
            hessianOuter[i] += (lambda(i) * a) * (n * n.transpose());
          }
          hessianIdentity += factor * lambda;
          thirdDerivative += lambda.norm() * kernel.ThirdDerivativeBound(r - rho, r + rho);
        }
        (near ? nearVariation : farVariation) += termVariation * lambda.cwiseAbs();
      }
    });
  bound.Displacement = u + interpolant.GetAffineMatrix() * y + interpolant.GetTranslation();
  bound.Gradient = gradient + interpolant.GetAffineMatrix();
  bound.RowVariation = nearVariation + farVariation;
  // The far terms either one by one, or (where their weights cancel) through the exact Hessian at y and a termwise
  // bound of the third derivatives: ||G(x) - G(y)|| <= rho ||H(y)|| + rho^2 / 2 sup ||grad^3 u||.
  double hessianNorm2 = 0.0;
  for (unsigned int k = 0; k < VDimension; ++k)
  {
    MatrixT slice; // d G / d x_k
    for (unsigned int i = 0; i < VDimension; ++i)
    {
      slice.row(i) = hessianOuter[i].row(k);
      slice(i, k) += hessianIdentity(i);
    }
    hessianNorm2 += slice.squaredNorm();
  }
  const double taylor = rho * std::sqrt(hessianNorm2) + 0.5 * rho * rho * thirdDerivative;
  bound.Variation = nearVariation.norm() + std::min(farVariation.norm(), taylor * (1.0 + 1e-12));
  bound.ContainsCusp = cusp;
  const Eigen::SelfAdjointEigenSolver<MatrixT> eigen(bound.Gradient.transpose() * bound.Gradient,
                                                     Eigen::EigenvaluesOnly);
  // A relative 1e-12 over the computed values absorbs the eigensolver's rounding.
  bound.GradientNorm = std::sqrt(std::max(0.0, eigen.eigenvalues().maxCoeff())) * (1.0 + 1e-12) + 1e-300;
  const Eigen::SelfAdjointEigenSolver<MatrixT> symmetric(0.5 * (bound.Gradient + bound.Gradient.transpose()),
                                                         Eigen::EigenvaluesOnly);
  bound.SymmetricMinimum = symmetric.eigenvalues().minCoeff() - 1e-12 * bound.GradientNorm;
  return bound;
}

} // namespace foldfree
