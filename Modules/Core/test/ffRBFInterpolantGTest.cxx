#include "ffRBFInterpolant.h"
#include "ffInputError.h"

#include "ffCoreTestCases.h"

#include <gtest/gtest.h>

#include <random>

namespace
{
using foldfree::KernelType;
using foldfree::PointMatrix;
using foldfree::RadialKernel;
using foldfree::RBFInterpolant;

template <unsigned int VDimension>
void
ExpectInterpolatesConstraints()
{
  std::mt19937 random(3);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<VDimension>(random, 25);
  const PointMatrix<VDimension> displacement = landmarks.Target - landmarks.Source;
  for (const RadialKernel & kernel : foldfree::testing::RandomCaseKernels())
  {
    RBFInterpolant<VDimension> interpolant;
    interpolant.Fit(landmarks.Source, displacement, kernel);
    for (Eigen::Index k = 0; k < landmarks.Source.rows(); ++k)
    {
      const auto u = interpolant.Evaluate(landmarks.Source.row(k).transpose());
      EXPECT_LT((u - displacement.row(k).transpose()).norm(), 1e-9) << kernel.Describe() << " centre " << k;
    }
    // Side conditions of Eq. 4.5 (P^T Lambda = 0): weights sum to zero and have no first moment.
    const auto & weights = interpolant.GetWeights();
    EXPECT_LT(weights.colwise().sum().norm(), 1e-9 * weights.norm()) << kernel.Describe();
    EXPECT_LT((landmarks.Source.transpose() * weights).norm(), 1e-7 * weights.norm() * 80.0) << kernel.Describe();
  }
}

template <unsigned int VDimension>
void
ExpectReproducesAffineDisplacement()
{
  // An affine displacement is in the polynomial part's span: all RBF weights must vanish and the affine part
  // must be recovered exactly.
  std::mt19937 random(5);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<VDimension>(random, 12);
  foldfree::SquareMatrixType<VDimension> A;
  foldfree::VectorType<VDimension> b;
  for (unsigned int i = 0; i < VDimension; ++i)
  {
    b(i) = 1.5 * i - 2.0;
    for (unsigned int j = 0; j < VDimension; ++j)
    {
      A(i, j) = 0.01 * (i + 1) * (j == i ? 3.0 : -1.0 * j);
    }
  }
  const PointMatrix<VDimension> displacement = (landmarks.Source * A.transpose()).rowwise() + b.transpose();
  for (const RadialKernel & kernel : foldfree::testing::RandomCaseKernels())
  {
    RBFInterpolant<VDimension> interpolant;
    interpolant.Fit(landmarks.Source, displacement, kernel);
    EXPECT_LT(interpolant.GetWeights().cwiseAbs().maxCoeff(), 1e-9) << kernel.Describe();
    EXPECT_LT((interpolant.GetAffineMatrix() - A).cwiseAbs().maxCoeff(), 1e-10) << kernel.Describe();
    EXPECT_LT((interpolant.GetTranslation() - b).cwiseAbs().maxCoeff(), 1e-8) << kernel.Describe();
    const foldfree::VectorType<VDimension> x = foldfree::VectorType<VDimension>::Constant(123.0);
    EXPECT_LT((interpolant.Evaluate(x) - (A * x + b)).norm(), 1e-8) << kernel.Describe();
  }
}

template <unsigned int VDimension>
void
ExpectGradientMatchesFiniteDifferences()
{
  std::mt19937 random(9);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<VDimension>(random, 30);
  std::uniform_real_distribution<double> position(-5.0, 85.0);
  for (const RadialKernel & kernel : foldfree::testing::RandomCaseKernels())
  {
    RBFInterpolant<VDimension> interpolant;
    interpolant.Fit(landmarks.Source, landmarks.Target - landmarks.Source, kernel);
    for (int trial = 0; trial < 50; ++trial)
    {
      foldfree::VectorType<VDimension> x;
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        x(d) = position(random);
      }
      foldfree::VectorType<VDimension> u;
      foldfree::SquareMatrixType<VDimension> gradient;
      interpolant.EvaluateWithGradient(x, u, gradient);
      EXPECT_LT((u - interpolant.Evaluate(x)).norm(), 1e-12);
      const double h = 1e-5;
      for (unsigned int j = 0; j < VDimension; ++j)
      {
        foldfree::VectorType<VDimension> e = foldfree::VectorType<VDimension>::Zero();
        e(j) = h;
        const foldfree::VectorType<VDimension> numeric =
          (interpolant.Evaluate(x + e) - interpolant.Evaluate(x - e)) / (2.0 * h);
        const double relative = (numeric - gradient.col(j)).norm() / std::max(gradient.norm(), 1e-3);
        EXPECT_LT(relative, 1e-6) << kernel.Describe() << " at " << x.transpose() << " column " << j;
      }
    }
  }
}
} // namespace

TEST(RBFInterpolant, InterpolatesConstraintDisplacements)
{
  ExpectInterpolatesConstraints<2>();
  ExpectInterpolatesConstraints<3>();
}

TEST(RBFInterpolant, ReproducesAffineDisplacementExactly)
{
  ExpectReproducesAffineDisplacement<2>();
  ExpectReproducesAffineDisplacement<3>();
}

TEST(RBFInterpolant, GradientMatchesCentralDifferences)
{
  ExpectGradientMatchesFiniteDifferences<2>();
  ExpectGradientMatchesFiniteDifferences<3>();
}

TEST(RBFInterpolant, BoundsTheBiharmonicCuspAtItsCentres)
{
  // At a centre of phi(r) = r the term lambda_j |x - c_j| has direction-dependent slope lambda_j e^T for unit e:
  // the cusp bound must be |lambda_j| per row, and 0 for a smooth kernel.
  std::mt19937 random(13);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<3>(random, 10);
  for (const RadialKernel & kernel :
       { RadialKernel{ KernelType::Biharmonic, 0.0 }, RadialKernel{ KernelType::ThinPlateSpline, 0.0 } })
  {
    RBFInterpolant<3> interpolant;
    interpolant.Fit(landmarks.Source, landmarks.Target - landmarks.Source, kernel);
    foldfree::VectorType<3> u;
    foldfree::VectorType<3> cusp;
    foldfree::SquareMatrixType<3> gradient;
    interpolant.EvaluateWithGradient(landmarks.Source.row(4).transpose(), u, gradient, cusp);
    const foldfree::VectorType<3> expected = kernel.Type == KernelType::Biharmonic
                                               ? foldfree::VectorType<3>(interpolant.GetWeights().row(4).cwiseAbs())
                                               : foldfree::VectorType<3>::Zero();
    EXPECT_LT((cusp - expected).norm(), 1e-15) << kernel.Describe();
    // One-sided difference quotients in any direction lie within the bound of the reported gradient.
    for (const foldfree::VectorType<3> & direction :
         { foldfree::VectorType<3>(1, 0, 0), foldfree::VectorType<3>(0, -1, 0), foldfree::VectorType<3>(0.6, 0, 0.8) })
    {
      const double h = 1e-6;
      const foldfree::VectorType<3> quotient =
        (interpolant.Evaluate(landmarks.Source.row(4).transpose() + h * direction) - u) / h;
      const foldfree::VectorType<3> deviation = quotient - gradient * direction;
      for (int i = 0; i < 3; ++i)
      {
        EXPECT_LE(std::abs(deviation(i)), cusp(i) + 1e-4) << kernel.Describe();
      }
    }
  }
}

TEST(RBFInterpolant, RejectsSingularSystems)
{
  // A Gaussian far wider than the point spread makes K numerically singular: an input error, not garbage.
  std::mt19937 random(17);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<3>(random, 40);
  RBFInterpolant<3> interpolant;
  try
  {
    interpolant.Fit(landmarks.Source, landmarks.Target - landmarks.Source, { KernelType::Gaussian, 1e5 });
    FAIL() << "expected InputError";
  }
  catch (const foldfree::InputError & error)
  {
    EXPECT_NE(std::string(error.what()).find("numerically singular"), std::string::npos) << error.what();
  }
  EXPECT_THROW(interpolant.Fit(landmarks.Source, landmarks.Target.topRows(3), { KernelType::Biharmonic, 0.0 }),
               foldfree::InputError);
}
