#include "ffOneShotDeformation.h"

#include "ffCoreTestCases.h"

#include <gtest/gtest.h>

TEST(OneShotDeformation, AffineDisplacementHasTheAffineDeterminantEverywhere)
{
  // Delta u = A x + b is reproduced by the polynomial part alone, so det(I + G) = det(I + A) at every point:
  // here diag(1.2, 0.5, 1.0) plus a shear, det = 0.6.
  std::mt19937 random(31);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<3>(random, 10);
  Eigen::Matrix3d A;
  A << 0.2, 0.3, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0;
  const foldfree::PointMatrix<3> target = landmarks.Source + landmarks.Source * A.transpose();
  const foldfree::PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-20.0, 100.0, 7);
  const Eigen::VectorXd determinants = foldfree::OneShotJacobianDeterminants<3>(
    landmarks.Source, target, { foldfree::KernelType::ThinPlateSpline, 0.0 }, grid);
  EXPECT_LT((determinants.array() - 0.6).abs().maxCoeff(), 1e-9);
}

TEST(OneShotDeformation, FoldsOnSwappedLandmarks)
{
  // Midway between two landmarks that swap, the one-shot map reverses the swap axis: det < 0 there.
  const auto landmarks = foldfree::testing::SwapCase<2>();
  foldfree::PointMatrix<2> midpoint = foldfree::PointMatrix<2>::Zero(1, 2);
  for (const foldfree::RadialKernel & kernel : foldfree::testing::RandomCaseKernels())
  {
    EXPECT_LT((foldfree::OneShotJacobianDeterminants<2>(landmarks.Source, landmarks.Target, kernel, midpoint)(0)), 0.0)
      << kernel.Describe();
  }
}
