#include "ffStepLength.h"
#include "ffStepEvaluation.h"

#include "ffCoreTestCases.h"

#include <gtest/gtest.h>

#include <random>

using foldfree::SquareMatrixType;
using foldfree::VectorType;

TEST(StepLength, IsTheRowNormBoundOfEq415)
{
  // Rows (3, 4) and (1, 0): the largest row norm is 5, so delta = 1 / (sqrt(2) * 5).
  SquareMatrixType<2> G;
  G << 3, 4, 1, 0;
  EXPECT_DOUBLE_EQ(foldfree::PointStepLength<2>(G, VectorType<2>::Zero()), 1.0 / (std::sqrt(2.0) * 5.0));
  // The cusp bound adds to the row it belongs to: row 2 becomes 1 + 6 = 7.
  EXPECT_DOUBLE_EQ(foldfree::PointStepLength<2>(G, VectorType<2>(0.0, 6.0)), 1.0 / (std::sqrt(2.0) * 7.0));
  EXPECT_TRUE(std::isinf(foldfree::PointStepLength<3>(SquareMatrixType<3>::Zero(), VectorType<3>::Zero())));
}

TEST(StepLength, GuaranteesPositiveDeterminantOnAdversarialGradients)
{
  // Gerschgorin + Cauchy-Schwarz: for any G and any delta below the bound, det(I + delta G) > 0. Random
  // gradients, many of them with det(I + G) < 0, probe it right at the bound.
  std::mt19937 random(1);
  std::normal_distribution<double> entry(0.0, 3.0);
  int foldingAtUnitStep = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    SquareMatrixType<3> G;
    for (int k = 0; k < 9; ++k)
    {
      G(k / 3, k % 3) = entry(random);
    }
    foldingAtUnitStep += (SquareMatrixType<3>::Identity() + G).determinant() <= 0 ? 1 : 0;
    const double delta = 0.999999 * foldfree::PointStepLength<3>(G, VectorType<3>::Zero());
    EXPECT_GT((SquareMatrixType<3>::Identity() + delta * G).determinant(), 0.0) << G;
  }
  EXPECT_GT(foldingAtUnitStep, 1000);
}

TEST(StepLength, DeterminantPolynomialMatchesDeterminant)
{
  std::mt19937 random(2);
  std::uniform_real_distribution<double> entry(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial)
  {
    SquareMatrixType<3> G3;
    SquareMatrixType<2> G2;
    for (int k = 0; k < 9; ++k)
    {
      G3(k / 3, k % 3) = entry(random);
    }
    for (int k = 0; k < 4; ++k)
    {
      G2(k / 2, k % 2) = entry(random);
    }
    for (double delta : { 0.0, 0.1, 0.5, 1.0, 1.7 })
    {
      EXPECT_NEAR(foldfree::EvaluateDeterminantPolynomial(foldfree::DeterminantPolynomial<3>(G3), delta),
                  (SquareMatrixType<3>::Identity() + delta * G3).determinant(),
                  1e-12);
      EXPECT_NEAR(foldfree::EvaluateDeterminantPolynomial(foldfree::DeterminantPolynomial<2>(G2), delta),
                  (SquareMatrixType<2>::Identity() + delta * G2).determinant(),
                  1e-12);
    }
  }
}

TEST(StepEvaluation, FusedPassAgreesWithPointwiseEvaluation)
{
  std::mt19937 random(4);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<3>(random, 30);
  const foldfree::PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-10.0, 90.0, 11);
  foldfree::RBFInterpolant<3> interpolant;
  interpolant.Fit(landmarks.Source, landmarks.Target - landmarks.Source, { foldfree::KernelType::Biharmonic, 0.0 });
  const auto evaluation = foldfree::EvaluateStep<3>(interpolant, grid);
  double bound = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < grid.rows(); ++k)
  {
    VectorType<3> u;
    VectorType<3> cusp;
    SquareMatrixType<3> G;
    interpolant.EvaluateWithGradient(grid.row(k).transpose(), u, G, cusp);
    EXPECT_LT((evaluation.Displacement.row(k).transpose() - u).norm(), 1e-12);
    EXPECT_NEAR(foldfree::EvaluateDeterminantPolynomial(evaluation.DeterminantCoefficients.row(k), 0.4),
                (SquareMatrixType<3>::Identity() + 0.4 * G).determinant(),
                1e-12);
    bound = std::min(bound, foldfree::PointStepLength<3>(G, cusp));
  }
  EXPECT_DOUBLE_EQ(evaluation.StepLengthBound, bound);
  EXPECT_DOUBLE_EQ(foldfree::StepLengthBound<3>(interpolant, grid), bound);
}
