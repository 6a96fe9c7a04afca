#include "ffCellCertificate.h"

#include "ffCoreTestCases.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffIndependentFoldCount.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <random>

namespace
{
using foldfree::KernelType;
using foldfree::PointMatrix;
using foldfree::RadialKernel;

struct HardCase
{
  std::string Name;
  PointMatrix<3> Source;
  PointMatrix<3> Target;
};

// The corners of [-40, 40]^3 hold still in every case, so the map is the identity far out.
PointMatrix<3>
WithHeldCorners(const PointMatrix<3> & moving)
{
  PointMatrix<3> points(moving.rows() + 8, 3);
  for (int c = 0; c < 8; ++c)
  {
    for (int d = 0; d < 3; ++d)
    {
      points(c, d) = (c >> d) & 1 ? 40.0 : -40.0;
    }
  }
  points.bottomRows(moving.rows()) = moving;
  return points;
}

HardCase
Cycle3()
{
  // Three landmarks on a circle of radius 12 (20.8 apart) each take the next one's place.
  PointMatrix<3> source(3, 3);
  PointMatrix<3> target(3, 3);
  for (int k = 0; k < 3; ++k)
  {
    const double a = 2.0 * M_PI * k / 3.0;
    const double b = 2.0 * M_PI * ((k + 1) % 3) / 3.0;
    source.row(k) << 12.0 * std::cos(a), 12.0 * std::sin(a), 0.0;
    target.row(k) << 12.0 * std::cos(b), 12.0 * std::sin(b), 0.0;
  }
  return { "3-cycle", WithHeldCorners(source), WithHeldCorners(target) };
}

HardCase
Dense(unsigned int seed, int count, double radius, double displacement)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> shift(-displacement, displacement);
  PointMatrix<3> source(count, 3);
  PointMatrix<3> target(count, 3);
  for (int k = 0; k < count; ++k)
  {
    Eigen::Vector3d p;
    do
    {
      p << unit(random), unit(random), unit(random);
    } while (p.norm() > 1.0);
    source.row(k) = radius * p.transpose();
    for (int d = 0; d < 3; ++d)
    {
      target(k, d) = source(k, d) + shift(random);
    }
  }
  return { "dense" + std::to_string(count), WithHeldCorners(source), WithHeldCorners(target) };
}

HardCase
Twist(double degrees)
{
  // Two rings of 6 landmarks at z = +-12 turn by +-degrees about the z axis.
  PointMatrix<3> source(12, 3);
  PointMatrix<3> target(12, 3);
  const double turn = degrees * M_PI / 180.0;
  for (int k = 0; k < 12; ++k)
  {
    const double z = k < 6 ? 12.0 : -12.0;
    const double a = 2.0 * M_PI * (k % 6) / 6.0;
    const double b = a + (k < 6 ? turn : -turn);
    source.row(k) << 12.0 * std::cos(a), 12.0 * std::sin(a), z;
    target.row(k) << 12.0 * std::cos(b), 12.0 * std::sin(b), z;
  }
  return { "twist", WithHeldCorners(source), WithHeldCorners(target) };
}

std::vector<HardCase>
HardCases()
{
  const auto swap = foldfree::testing::SwapCase<3>();
  return { { "swap", swap.Source, swap.Target }, Cycle3(), Dense(2026, 80, 20.0, 5.0), Twist(60.0) };
}

std::vector<RadialKernel>
AllKernels()
{
  return { { KernelType::Biharmonic, 0.0 },
           { KernelType::ThinPlateSpline, 0.0 },
           { KernelType::Gaussian, 30.0 },
           { KernelType::Gaussian, 15.0 },
           { KernelType::Wendland, 60.0 } };
}

// The map on the grid of spacing h over [-half, half]^3, checked by code that shares nothing with the solver.
foldfree::testing::IndependentFoldCount
CheckOnGrid(const foldfree::CompositeMap<3> & map, double half, double h)
{
  const int n = int(std::lround(2.0 * half / h)) + 1;
  const PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-half, half, n);
  const PointMatrix<3> mapped = map.TransformPoints(grid);
  return foldfree::testing::CountFoldsIndependently<3>(mapped, { n, n, n });
}

// The step's gradient on random balls, against 10x oversampled points of each ball: a sampled value beyond a bound is a
// failure of the bound.
TEST(BallGradientBound, HoldsAtEveryOversampledPointOfRandomBalls)
{
  std::mt19937 random(20261220);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> radius(0.2, 6.0);
  std::size_t checked = 0;
  for (const HardCase & hard : HardCases())
  {
    for (const RadialKernel & kernel : AllKernels())
    {
      foldfree::RBFInterpolant<3> interpolant;
      interpolant.Fit(hard.Source, hard.Target - hard.Source, kernel);
      for (int trial = 0; trial < 40; ++trial)
      {
        // Half the balls sit on or next to a centre, where the biharmonic cusp and the TPS log live.
        Eigen::Vector3d y(25.0 * unit(random), 25.0 * unit(random), 25.0 * unit(random));
        if (trial % 2 == 0)
        {
          y = hard.Source.row(8 + trial % (hard.Source.rows() - 8)).transpose() +
              Eigen::Vector3d(unit(random), unit(random), unit(random));
        }
        const double rho = radius(random);
        const auto bound = foldfree::BoundGradientOnBall<3>(interpolant, y, rho);
        const Eigen::Matrix3d symmetric = 0.5 * (bound.Gradient + bound.Gradient.transpose());
        EXPECT_NEAR(bound.SymmetricMinimum,
                    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(symmetric).eigenvalues()(0),
                    1e-9 * (1.0 + bound.GradientNorm));
        for (int s = 0; s < 200; ++s)
        {
          Eigen::Vector3d d(unit(random), unit(random), unit(random));
          // Every fourth point on the sphere, the others spread through the ball.
          d = d.normalized() * rho * (s % 4 == 0 ? 1.0 : std::cbrt((s + 0.5) / 200.0));
          Eigen::Vector3d u;
          Eigen::Matrix3d G;
          Eigen::Vector3d cusp;
          interpolant.EvaluateWithGradient(y + d, u, G, cusp);
          ASSERT_TRUE(cusp.isZero()) << "a sample on a centre";
          const double variation = Eigen::JacobiSVD<Eigen::Matrix3d>(G - bound.Gradient).singularValues()(0);
          EXPECT_LE(variation, bound.Variation * (1.0 + 1e-9) + 1e-12)
            << hard.Name << " " << kernel.Describe() << " ball " << y.transpose() << " radius " << rho;
          EXPECT_LE(Eigen::JacobiSVD<Eigen::Matrix3d>(G).singularValues()(0),
                    bound.GradientNormBound() * (1.0 + 1e-9) + 1e-12);
          // The displacement is Lipschitz with the gradient bound on the (convex) ball.
          EXPECT_LE((u - bound.Displacement).norm(), bound.GradientNormBound() * d.norm() * (1.0 + 1e-9) + 1e-12);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 4u * 5u * 40u * 200u);
}

// Finite differences of phi itself check the per-kernel closed forms of RadialKernel on random intervals.
TEST(RadialKernelBounds, HoldAtDenselySampledRadii)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> end(0.01, 80.0);
  for (const RadialKernel & kernel : AllKernels())
  {
    for (int trial = 0; trial < 100; ++trial)
    {
      double a = end(random);
      double b = end(random);
      if (a > b)
      {
        std::swap(a, b);
      }
      const double hessian = kernel.HessianNormBound(a, b);
      const double third = kernel.ThirdDerivativeBound(a, b);
      const double slope = kernel.SlopeBound(b);
      for (int k = 0; k <= 400; ++k)
      {
        const double r = a + (b - a) * k / 400.0;
        const double h = 1e-4 * std::max(r, 1e-2);
        const double first = kernel.Derivative(r);
        const double second = (kernel.Derivative(r + h) - kernel.Derivative(r - h)) / (2.0 * h);
        EXPECT_LE(std::abs(first), slope * (1.0 + 1e-9) + 1e-12) << kernel.Describe() << " r " << r;
        EXPECT_LE(std::max(std::abs(second), std::abs(first / r)), hessian * (1.0 + 1e-5) + 1e-9)
          << kernel.Describe() << " r " << r << " on [" << a << ", " << b << "]";
        // A(r) = phi'' - phi'/r, and |A'| + 3 |A| / r.
        EXPECT_NEAR(kernel.HessianRadialPart(r), second - first / r, 1e-5 * (1.0 + std::abs(second)));
        const double aPrime = (kernel.HessianRadialPart(r + h) - kernel.HessianRadialPart(r - h)) / (2.0 * h);
        EXPECT_LE(std::abs(aPrime) + 3.0 * std::abs(kernel.HessianRadialPart(r)) / r, third * (1.0 + 1e-5) + 1e-9)
          << kernel.Describe() << " r " << r;
      }
      EXPECT_LE(kernel.SlopeBound(a), slope * (1.0 + 1e-12));
    }
  }
}

// The certified solve on swaps, 3-cycles and twists with every kernel: the landmarks are reached, and the map sampled
// on the 1 mm grid (and for one case on 0.5 mm) has no central-difference fold, checked independently of the solver;
// the certified singular value range holds at every grid point.
TEST(CellCertificate, HardCasesReachTheirTargetsAndTheGridDoesNotFold)
{
  for (const HardCase & hard : { HardCases()[0], HardCases()[1], HardCases()[3] })
  {
    for (const RadialKernel & kernel : AllKernels())
    {
      foldfree::FoldoverFreeDeformationOptions options;
      options.Kernel = kernel;
      options.Certificate.Enabled = true;
      options.Certificate.DomainLower = Eigen::Vector3d::Constant(-45.0);
      options.Certificate.DomainUpper = Eigen::Vector3d::Constant(45.0);
      const auto result = foldfree::DeformFoldoverFree<3>(PointMatrix<3>(0, 3), hard.Source, hard.Target, options);
      const std::string what = hard.Name + " " + kernel.Describe();
      ASSERT_TRUE(result.Converged) << what << ": " << result.StopReason;
      EXPECT_LT((result.Map.TransformPoints(hard.Source) - hard.Target).rowwise().norm().maxCoeff(), 1e-3) << what;
      const auto count = CheckOnGrid(result.Map, 25.0, 1.0);
      EXPECT_EQ(count.CentralDifference, 0u) << what;
      EXPECT_GT(count.MinimumCentralDifference, 0.0) << what;
      // The smooth kernels, wide against the pair, pass the strict test too (the biharmonic cone points and the
      // narrow Gaussian do not: Documentation/Algorithm.md).
      if (kernel.Type != KernelType::Biharmonic && !(kernel.Type == KernelType::Gaussian && kernel.Parameter < 20.0))
      {
        EXPECT_EQ(count.Strict, 0u) << what;
      }
      const auto & certificate = result.Certificate;
      ASSERT_TRUE(certificate.Enabled);
      EXPECT_GE(certificate.SingularValueLower, 1.0 / options.Certificate.MaximumDistortion) << what;
      EXPECT_LE(certificate.SingularValueUpper, options.Certificate.MaximumDistortion) << what;
      const double lower = std::min(certificate.SingularValueLower, certificate.ConeSingularValueLower);
      const double upper = std::max(certificate.SingularValueUpper, certificate.ConeSingularValueUpper);
      const PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-40.0, 40.0, 17);
      for (Eigen::Index k = 0; k < grid.rows(); ++k)
      {
        Eigen::Matrix3d J;
        result.Map.TransformPoint(grid.row(k).transpose(), J);
        const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::Matrix3d>(J).singularValues();
        EXPECT_GE(sigma(2), lower * (1.0 - 1e-9)) << what;
        EXPECT_LE(sigma(0), upper * (1.0 + 1e-9)) << what;
      }
    }
  }
  // The same map on a grid twice as fine: the certificate does not depend on the grid.
  const HardCase twist = Twist(60.0);
  foldfree::FoldoverFreeDeformationOptions options;
  options.Kernel = { KernelType::ThinPlateSpline, 0.0 };
  options.Certificate.Enabled = true;
  const auto result = foldfree::DeformFoldoverFree<3>(PointMatrix<3>(0, 3), twist.Source, twist.Target, options);
  ASSERT_TRUE(result.Converged);
  const auto fine = CheckOnGrid(result.Map, 16.0, 0.5);
  EXPECT_EQ(fine.CentralDifference, 0u);
  EXPECT_EQ(fine.Strict, 0u);
}

} // namespace
