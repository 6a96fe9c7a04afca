#include "ffCompositeMap.h"
#include "ffFoldoverFreeDeformation.h"

#include "ffCoreTestCases.h"

#include <gtest/gtest.h>

#include <random>

namespace
{
using foldfree::PointMatrix;
using foldfree::SquareMatrixType;
using foldfree::VectorType;

// A map of three hand-made steps (each an RBF fitted to random displacements), so the test does not depend on
// the solver.
template <unsigned int VDimension>
foldfree::CompositeMap<VDimension>
ThreeStepMap(const foldfree::RadialKernel & kernel)
{
  std::mt19937 random(21);
  foldfree::CompositeMap<VDimension> map;
  for (double delta : { 0.4, 0.7, 1.0 })
  {
    const auto landmarks = foldfree::testing::RandomLandmarkCase<VDimension>(random, 15);
    foldfree::RBFInterpolant<VDimension> interpolant;
    interpolant.Fit(landmarks.Source, 0.3 * (landmarks.Target - landmarks.Source), kernel);
    map.AppendStep(interpolant, delta);
  }
  return map;
}

template <unsigned int VDimension>
void
ExpectJacobianMatchesFiniteDifferences()
{
  std::mt19937 random(22);
  std::uniform_real_distribution<double> position(0.0, 80.0);
  for (const auto & kernel : foldfree::testing::RandomCaseKernels())
  {
    const auto map = ThreeStepMap<VDimension>(kernel);
    for (int trial = 0; trial < 30; ++trial)
    {
      VectorType<VDimension> x;
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        x(d) = position(random);
      }
      SquareMatrixType<VDimension> jacobian;
      const VectorType<VDimension> y = map.TransformPoint(x, jacobian);
      EXPECT_LT((y - map.TransformPoint(x)).norm(), 1e-12);
      const double h = 1e-5;
      for (unsigned int j = 0; j < VDimension; ++j)
      {
        VectorType<VDimension> e = VectorType<VDimension>::Zero();
        e(j) = h;
        const VectorType<VDimension> numeric = (map.TransformPoint(x + e) - map.TransformPoint(x - e)) / (2.0 * h);
        EXPECT_LT((numeric - jacobian.col(j)).norm() / jacobian.norm(), 1e-6)
          << kernel.Describe() << " at " << x.transpose() << " column " << j;
      }
    }
  }
}
} // namespace

TEST(CompositeMap, JacobianMatchesCentralDifferences)
{
  ExpectJacobianMatchesFiniteDifferences<2>();
  ExpectJacobianMatchesFiniteDifferences<3>();
}

TEST(CompositeMap, AppliesStepsInOrder)
{
  // Two affine steps (all RBF weights zero): x -> x + 0.5 (A1 x + b1), then y -> y + 1.0 (A2 y + b2).
  PointMatrix<2> centres(3, 2);
  centres << 0, 0, 10, 0, 0, 10;
  SquareMatrixType<2> A1;
  A1 << 0.2, 0.0, 0.0, 0.1;
  SquareMatrixType<2> A2;
  A2 << 0.0, 0.3, 0.0, 0.0;
  const VectorType<2> b1(1.0, 2.0);
  const VectorType<2> b2(-1.0, 0.5);
  foldfree::CompositeMap<2> map;
  for (const auto & [A, b, delta] : { std::make_tuple(A1, b1, 0.5), std::make_tuple(A2, b2, 1.0) })
  {
    foldfree::RBFInterpolant<2> interpolant;
    const PointMatrix<2> displacement = (centres * A.transpose()).rowwise() + b.transpose();
    interpolant.Fit(centres, displacement, { foldfree::KernelType::ThinPlateSpline, 0.0 });
    map.AppendStep(interpolant, delta);
  }
  const VectorType<2> x(3.0, -4.0);
  const VectorType<2> y1 = x + 0.5 * (A1 * x + b1);
  const VectorType<2> y2 = y1 + (A2 * y1 + b2);
  EXPECT_LT((map.TransformPoint(x) - y2).norm(), 1e-10);
  const SquareMatrixType<2> expectedJacobian =
    (SquareMatrixType<2>::Identity() + A2) * (SquareMatrixType<2>::Identity() + 0.5 * A1);
  SquareMatrixType<2> jacobian;
  map.TransformPoint(x, jacobian);
  EXPECT_LT((jacobian - expectedJacobian).norm(), 1e-10);
  PointMatrix<2> points(2, 2);
  points << 3.0, -4.0, 0.0, 0.0;
  EXPECT_NEAR(map.JacobianDeterminants(points)(0), expectedJacobian.determinant(), 1e-10);
  EXPECT_LT((map.TransformPoints(points).row(0).transpose() - y2).norm(), 1e-10);
}

namespace
{
// Forward then inverse on a map the solver built (so every step satisfies the step-length bound at the
// samples), at the samples and at off-grid points between them.
template <unsigned int VDimension>
void
ExpectInverseUndoesTheMap()
{
  std::mt19937 random(23);
  for (const auto & kernel : foldfree::testing::RandomCaseKernels())
  {
    const auto landmarks = foldfree::testing::RandomLandmarkCase<VDimension>(random, 30);
    const auto samples = foldfree::testing::RegularGrid<VDimension>(-10.0, 90.0, VDimension == 3 ? 9 : 21);
    foldfree::FoldoverFreeDeformationOptions options;
    options.Kernel = kernel;
    const auto result = foldfree::DeformFoldoverFree<VDimension>(samples, landmarks.Source, landmarks.Target, options);
    ASSERT_TRUE(result.Converged) << kernel.Describe();
    ASSERT_GT(result.Map.GetNumberOfSteps(), 1u);

    Eigen::Index failures = -1;
    const PointMatrix<VDimension> back = result.Map.InverseTransformPoints(result.Positions, 1e-10, &failures);
    EXPECT_EQ(failures, 0) << kernel.Describe();
    EXPECT_LT((back - samples).cwiseAbs().maxCoeff(), 1e-8) << kernel.Describe();

    const PointMatrix<VDimension> landmarksBack = result.Map.InverseTransformPoints(landmarks.Target);
    EXPECT_LT((landmarksBack - landmarks.Source).cwiseAbs().maxCoeff(), 1e-3 + 1e-8) << kernel.Describe();

    std::uniform_real_distribution<double> position(0.0, 80.0);
    for (int trial = 0; trial < 50; ++trial)
    {
      VectorType<VDimension> x;
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        x(d) = position(random);
      }
      VectorType<VDimension> preimage;
      EXPECT_TRUE(result.Map.InverseTransformPoint(result.Map.TransformPoint(x), preimage));
      EXPECT_LT((preimage - x).norm(), 1e-8) << kernel.Describe() << " at " << x.transpose();
    }
  }
}
} // namespace

TEST(CompositeMap, InverseUndoesTheMap)
{
  ExpectInverseUndoesTheMap<2>();
  ExpectInverseUndoesTheMap<3>();
}

TEST(CompositeMap, SetCoefficientsReproducesAFittedInterpolant)
{
  std::mt19937 random(24);
  for (const auto & kernel : foldfree::testing::RandomCaseKernels())
  {
    const auto landmarks = foldfree::testing::RandomLandmarkCase<3>(random, 12);
    foldfree::RBFInterpolant<3> fitted;
    fitted.Fit(landmarks.Source, landmarks.Target - landmarks.Source, kernel);
    foldfree::RBFInterpolant<3> copy;
    copy.SetCoefficients(
      fitted.GetKernel(), fitted.GetCentres(), fitted.GetWeights(), fitted.GetAffineMatrix(), fitted.GetTranslation());
    for (Eigen::Index k = 0; k < landmarks.Source.rows(); ++k)
    {
      const VectorType<3> x = landmarks.Source.row(k).transpose() + VectorType<3>::Constant(0.37);
      EXPECT_EQ(copy.Evaluate(x), fitted.Evaluate(x)) << kernel.Describe();
    }
  }
  foldfree::RBFInterpolant<3> bad;
  EXPECT_THROW(
    bad.SetCoefficients(
      {}, PointMatrix<3>::Zero(4, 3), PointMatrix<3>::Zero(3, 3), SquareMatrixType<3>::Zero(), VectorType<3>::Zero()),
    foldfree::InputError);
}
