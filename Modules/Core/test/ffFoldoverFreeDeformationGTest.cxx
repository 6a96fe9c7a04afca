#include "ffFoldoverFreeDeformation.h"
#include "ffInputError.h"
#include "ffOneShotDeformation.h"

#include "ffCoreTestCases.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

namespace
{
using foldfree::DeformationResult;
using foldfree::FoldoverFreeDeformationOptions;
using foldfree::KernelType;
using foldfree::PointMatrix;
using foldfree::RadialKernel;
using foldfree::SquareMatrixType;
using foldfree::VectorType;

// Replays the stored steps at the original samples and checks, independently of the solver's determinant
// polynomial, that det(I + delta G) > 0 at every sample after every step (Eigen's determinant of the step
// Jacobian). det J of the composite map is the product of the step determinants (chain rule); it is summed in
// logs, as the product of the matrices loses all relative precision where det J is tiny, and compared with the
// solver's accumulated log det J. Returns the smallest det J.
template <unsigned int VDimension>
double
ExpectFoldoverFreeAtEveryStep(const DeformationResult<VDimension> & result,
                              const PointMatrix<VDimension> & samples,
                              const std::string & what)
{
  using MatrixT = SquareMatrixType<VDimension>;
  PointMatrix<VDimension> positions = samples;
  Eigen::VectorXd logDeterminant = Eigen::VectorXd::Zero(samples.rows());
  for (std::size_t s = 0; s < result.Map.GetNumberOfSteps(); ++s)
  {
    const auto & step = result.Map.GetStep(s);
    Eigen::Index folded = 0;
    VectorType<VDimension> u;
    MatrixT gradient;
    for (Eigen::Index k = 0; k < samples.rows(); ++k)
    {
      step.Interpolant.EvaluateWithGradient(positions.row(k).transpose(), u, gradient);
      const double determinant = (MatrixT::Identity() + step.StepLength * gradient).determinant();
      folded += determinant <= 0.0 ? 1 : 0;
      logDeterminant(k) += std::log(determinant);
      positions.row(k) += step.StepLength * u.transpose();
    }
    EXPECT_EQ(folded, 0) << what << ": step " << s + 1 << " folds " << folded << " samples";
  }
  // The solver moves the samples through the block loop, this re-evaluation goes point by point: the two take
  // different vector and scalar exp/log (glibc's libmvec and libm, each within 4 ulp), and each step's refit carries
  // the landmarks' difference into the next step (1.5e-9 after the TPS swap's steps, 1e-11 of its extent).
  EXPECT_LT((positions - result.Positions).cwiseAbs().maxCoeff(), 1e-8) << what;
  EXPECT_LT((logDeterminant - result.LogJacobianDeterminant).cwiseAbs().maxCoeff(), 1e-8) << what;
  return std::exp(logDeterminant.minCoeff());
}

// Residual of the landmarks measured by evaluating the composite map at the source points (not by trusting the
// solver's own constraint bookkeeping).
template <unsigned int VDimension>
double
MappedLandmarkResidual(const DeformationResult<VDimension> & result,
                       const foldfree::testing::LandmarkCase<VDimension> & landmarks)
{
  return (result.Map.TransformPoints(landmarks.Source) - landmarks.Target).rowwise().norm().maxCoeff();
}

template <unsigned int VDimension>
void
ExpectRandomCasesFoldoverFree(double side, int gridPerAxis, unsigned int seed)
{
  // The grid reaches 10 beyond the landmark box on every side.
  const PointMatrix<VDimension> grid = foldfree::testing::RegularGrid<VDimension>(-10.0, side + 10.0, gridPerAxis);
  for (const RadialKernel & kernel : foldfree::testing::RandomCaseKernels())
  {
    std::mt19937 random(seed);
    FoldoverFreeDeformationOptions options;
    options.Kernel = kernel;
    int oneShotFolded = 0;
    std::vector<std::size_t> iterations;
    double seconds = 0.0;
    double smallestDeterminant = std::numeric_limits<double>::infinity();
    constexpr int cases = 20;
    for (int c = 0; c < cases; ++c)
    {
      const auto landmarks = foldfree::testing::RandomLandmarkCase<VDimension>(random, 60, side);
      const std::string what = std::to_string(VDimension) + "-D " + kernel.Describe() + " case " + std::to_string(c);

      const Eigen::VectorXd oneShot =
        foldfree::OneShotJacobianDeterminants<VDimension>(landmarks.Source, landmarks.Target, kernel, grid);
      oneShotFolded += oneShot.minCoeff() <= 0.0 ? 1 : 0;

      const auto start = std::chrono::steady_clock::now();
      const DeformationResult<VDimension> result =
        foldfree::DeformFoldoverFree<VDimension>(grid, landmarks.Source, landmarks.Target, options);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      iterations.push_back(result.Iterations.size());

      EXPECT_TRUE(result.Converged) << what << ": " << result.StopReason << ", residual " << result.Residual;
      EXPECT_LT(result.Residual, options.Tolerance) << what;
      EXPECT_LT(MappedLandmarkResidual(result, landmarks), options.Tolerance) << what;
      for (const auto & record : result.Iterations)
      {
        EXPECT_GT(record.MinimumStepDeterminant, 0.0) << what << " iteration " << record.Iteration;
      }
      smallestDeterminant = std::min(smallestDeterminant, ExpectFoldoverFreeAtEveryStep(result, grid, what));
      EXPECT_GT(result.MinimumJacobianDeterminant(), 0.0) << what;
    }
    // The one-shot RBF (a single solve, as ITK's kernel transforms do) must fold in most cases, or the cases
    // would not show anything.
    EXPECT_GE(oneShotFolded, 15) << VDimension << "-D " << kernel.Describe();
    const auto [fewest, most] = std::minmax_element(iterations.begin(), iterations.end());
    double mean = 0.0;
    for (std::size_t count : iterations)
    {
      mean += static_cast<double>(count) / cases;
    }
    std::printf("[measured] %u-D %-20s %d cases, %ld grid samples: iterations %zu-%zu (mean %.1f), %.3f s per case, "
                "min det J %.3g; one-shot RBF folded in %d/%d\n",
                VDimension,
                kernel.Describe().c_str(),
                cases,
                static_cast<long>(grid.rows()),
                *fewest,
                *most,
                mean,
                seconds / cases,
                smallestDeterminant,
                oneShotFolded,
                cases);
  }
}
} // namespace

TEST(FoldoverFreeDeformation, RandomCases3DReachTargetsWithoutFolding)
{
  // The foundation issue's cases: 60 landmarks in a cube of side 80, displacements in +-10 per axis.
  ExpectRandomCasesFoldoverFree<3>(80.0, 21, 20261213);
}

TEST(FoldoverFreeDeformation, RandomCases2DReachTargetsWithoutFolding)
{
  // 60 landmarks in a square of side 160: about the 3-D cases' landmark spacing (80 / 60^(1/3) ~ 160 / 60^(1/2)
  // ~ 20) against the same +-10 displacements. The one-shot RBF still folds on every one of them.
  ExpectRandomCasesFoldoverFree<2>(160.0, 81, 4242);
}

namespace
{
template <unsigned int VDimension>
void
ExpectSwapResolved(const RadialKernel & kernel)
{
  const auto landmarks = foldfree::testing::SwapCase<VDimension>();
  const PointMatrix<VDimension> grid =
    foldfree::testing::RegularGrid<VDimension>(-50.0, 50.0, VDimension == 2 ? 41 : 21);
  FoldoverFreeDeformationOptions options;
  options.Kernel = kernel;
  const std::string what = std::to_string(VDimension) + "-D swap, " + kernel.Describe();

  // The one-shot RBF folds on the swap (DESIGN.md: every peer does).
  EXPECT_LE(
    (foldfree::OneShotJacobianDeterminants<VDimension>(landmarks.Source, landmarks.Target, kernel, grid).minCoeff()),
    0.0)
    << what;

  const auto result = foldfree::DeformFoldoverFree<VDimension>(grid, landmarks.Source, landmarks.Target, options);
  EXPECT_TRUE(result.Converged) << what << ": " << result.StopReason;
  EXPECT_GE(result.ReroutedPairs, 1u) << what;
  EXPECT_LT(MappedLandmarkResidual(result, landmarks), options.Tolerance) << what;
  EXPECT_GT(ExpectFoldoverFreeAtEveryStep(result, grid, what), 0.0);
  EXPECT_LE(result.Iterations.size(), 12u) << what;

  // Without rerouting the iteration stalls at an intermediate, foldover-free state (thesis Fig. 4-4) and says so.
  options.RerouteCrossingPaths = false;
  options.MaximumIterations = 400;
  const auto stalled = foldfree::DeformFoldoverFree<VDimension>(grid, landmarks.Source, landmarks.Target, options);
  EXPECT_FALSE(stalled.Converged) << what;
  EXPECT_GT(stalled.Residual, 1.0) << what;
  EXPECT_NE(stalled.StopReason.find("stalled"), std::string::npos) << stalled.StopReason;
  EXPECT_GT(ExpectFoldoverFreeAtEveryStep(stalled, grid, what + " without rerouting"), 0.0);
}
} // namespace

TEST(FoldoverFreeDeformation, SwappedLandmarksReachTargets3D)
{
  ExpectSwapResolved<3>({ KernelType::Biharmonic, 0.0 });
  ExpectSwapResolved<3>({ KernelType::ThinPlateSpline, 0.0 });
}

TEST(FoldoverFreeDeformation, SwappedLandmarksReachTargets2D)
{
  ExpectSwapResolved<2>({ KernelType::ThinPlateSpline, 0.0 });
  ExpectSwapResolved<2>({ KernelType::Biharmonic, 0.0 });
}

namespace
{
// The reference prototype's grid: linspace(-50, 50, n) per axis, last axis varying fastest.
template <unsigned int VDimension>
PointMatrix<VDimension>
PrototypeGrid(int perAxis)
{
  PointMatrix<VDimension> grid = foldfree::testing::RegularGrid<VDimension>(-50.0, 50.0, perAxis);
  return grid.rowwise().reverse().eval();
}
} // namespace

TEST(FoldoverFreeDeformation, MatchesReferencePrototypeOnSwap)
{
  // Step lengths, final positions and min det J printed by shared/reference/prototype_ffrbf.py (numpy, dense
  // solve) for its TPS swap cases; TPS has no cusp, so both evaluate the same bound at the same points.
  FoldoverFreeDeformationOptions options;
  options.Kernel = { KernelType::ThinPlateSpline, 0.0 };
  {
    const auto landmarks = foldfree::testing::SwapCase<2>();
    const PointMatrix<2> grid = PrototypeGrid<2>(41);
    const auto result = foldfree::DeformFoldoverFree<2>(grid, landmarks.Source, landmarks.Target, options);
    const std::vector<double> expected = { 0.5613697331264632, 0.9290583773383881, 1.0,
                                           0.5613697331264644, 0.9290583773383929, 1.0 };
    ASSERT_EQ(result.Iterations.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
    {
      EXPECT_NEAR(result.Iterations[k].StepLength, expected[k], 1e-9) << "step " << k;
    }
    EXPECT_NEAR(result.MinimumJacobianDeterminant(), 0.16377143055187973, 1e-9);
    EXPECT_NEAR(result.Positions(0, 0), -54.76591288590615, 1e-8);
    EXPECT_NEAR(result.Positions(0, 1), -47.88235488423217, 1e-8);
    EXPECT_NEAR(result.Positions(560, 0), -24.595930325866338, 1e-8);
    EXPECT_NEAR(result.Positions(560, 1), 3.3033569095234006, 1e-8);
  }
  {
    const auto landmarks = foldfree::testing::SwapCase<3>();
    const PointMatrix<3> grid = PrototypeGrid<3>(21);
    const auto result = foldfree::DeformFoldoverFree<3>(grid, landmarks.Source, landmarks.Target, options);
    const std::vector<double> expected = { 0.46352589705646596, 0.623092546062474,  1.0,
                                           0.4635258970564624,  0.6230925460624709, 1.0 };
    ASSERT_EQ(result.Iterations.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
    {
      EXPECT_NEAR(result.Iterations[k].StepLength, expected[k], 1e-9) << "step " << k;
    }
    EXPECT_NEAR(result.MinimumJacobianDeterminant(), 0.2477630909334943, 1e-9);
    const Eigen::RowVector3d first(-47.317423005104715, -54.4370335916026, -50.0);
    const Eigen::RowVector3d other(-15.769964251542524, -50.35039900323428, -50.0);
    EXPECT_LT((result.Positions.row(0) - first).norm(), 1e-8);
    EXPECT_LT((result.Positions.row(3087) - other).norm(), 1e-8);
  }
}

TEST(FoldoverFreeDeformation, CompositeMapReproducesIteratedPositionsAndDeterminants)
{
  std::mt19937 random(7);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<3>(random);
  const PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-10.0, 90.0, 13);
  for (const RadialKernel & kernel : foldfree::testing::RandomCaseKernels())
  {
    FoldoverFreeDeformationOptions options;
    options.Kernel = kernel;
    const auto result = foldfree::DeformFoldoverFree<3>(grid, landmarks.Source, landmarks.Target, options);
    ASSERT_GE(result.Map.GetNumberOfSteps(), 2u) << kernel.Describe();
    const PointMatrix<3> mapped = result.Map.TransformPoints(grid);
    EXPECT_LT((mapped - result.Positions).cwiseAbs().maxCoeff(), 1e-9) << kernel.Describe();
    EXPECT_LT((result.Map.TransformPoints(landmarks.Source) - result.ConstraintPositions).cwiseAbs().maxCoeff(), 1e-9)
      << kernel.Describe();
    // The accumulated log det (determinant polynomial per step) equals log det of the chain-rule Jacobian.
    const Eigen::VectorXd determinants = result.Map.JacobianDeterminants(grid);
    ASSERT_GT(determinants.minCoeff(), 0.0);
    EXPECT_LT((determinants.array().log() - result.LogJacobianDeterminant.array()).abs().maxCoeff(), 1e-9)
      << kernel.Describe();
  }
}

TEST(FoldoverFreeDeformation, StepLimiterShortensSteps)
{
  std::mt19937 random(11);
  const auto landmarks = foldfree::testing::RandomLandmarkCase<2>(random, 20);
  const PointMatrix<2> grid = foldfree::testing::RegularGrid<2>(-10.0, 90.0, 31);
  FoldoverFreeDeformationOptions options;
  options.Kernel = { KernelType::ThinPlateSpline, 0.0 };
  options.MaximumIterations = 200;
  int calls = 0;
  options.StepLimiter =
    [&](double proposed, const foldfree::PointMatrixRef & positions, const foldfree::PointMatrixRef & displacement)
  {
    ++calls;
    EXPECT_EQ(positions.rows(), grid.rows());
    EXPECT_EQ(displacement.rows(), grid.rows());
    return std::min(proposed, 0.3);
  };
  const auto result = foldfree::DeformFoldoverFree<2>(grid, landmarks.Source, landmarks.Target, options);
  EXPECT_TRUE(result.Converged) << result.StopReason;
  EXPECT_EQ(calls, static_cast<int>(result.Iterations.size()));
  // 0.7^k * 10 sqrt(2) < 1e-3 needs k >= 27 steps of 0.3.
  EXPECT_GE(result.Iterations.size(), 27u);
  for (const auto & record : result.Iterations)
  {
    EXPECT_LE(record.StepLength, 0.3);
  }
}

TEST(FoldoverFreeDeformation, ReportsIterationLimitHonestly)
{
  const auto landmarks = foldfree::testing::SwapCase<2>();
  const PointMatrix<2> grid = foldfree::testing::RegularGrid<2>(-50.0, 50.0, 21);
  FoldoverFreeDeformationOptions options;
  options.MaximumIterations = 1;
  std::vector<unsigned int> observed;
  options.Observer = [&](const foldfree::IterationRecord & record) { observed.push_back(record.Iteration); };
  const auto result = foldfree::DeformFoldoverFree<2>(grid, landmarks.Source, landmarks.Target, options);
  EXPECT_FALSE(result.Converged);
  EXPECT_EQ(result.StopReason, "iteration limit reached");
  EXPECT_EQ(observed, std::vector<unsigned int>{ 1 });
  // After one step towards the waypoints the swapped points are still far from their targets.
  EXPECT_GT(result.Residual, 1.0);
  EXPECT_NEAR(result.Residual, (result.ConstraintPositions - landmarks.Target).rowwise().norm().maxCoeff(), 1e-12);
}

// A tolerance at least as long as a rerouted leg (the swapped pair's legs are about 14 long here) used to finish the
// leg without a step, plan the next one, and loop forever without counting an iteration.
TEST(FoldoverFreeDeformation, EndsWhenTheToleranceIsLongerThanARerouteLeg)
{
  const auto landmarks = foldfree::testing::SwapCase<3>();
  const PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-50.0, 50.0, 11);
  for (const double tolerance : { 10.0, 14.0, 15.0, 20.0, 25.0, 40.0, 1e6 })
  {
    FoldoverFreeDeformationOptions options;
    options.Tolerance = tolerance;
    options.MaximumIterations = 20;
    const auto result = foldfree::DeformFoldoverFree<3>(grid, landmarks.Source, landmarks.Target, options);
    EXPECT_TRUE(result.Converged) << tolerance << ": " << result.StopReason;
    EXPECT_LE(result.Iterations.size(), 20u) << tolerance;
    EXPECT_LT((result.ConstraintPositions - landmarks.Target).rowwise().norm().maxCoeff(), tolerance) << tolerance;
  }
}

TEST(FoldoverFreeDeformation, RejectsInvalidInput)
{
  const auto landmarks = foldfree::testing::SwapCase<3>();
  const PointMatrix<3> grid = foldfree::testing::RegularGrid<3>(-50.0, 50.0, 5);
  PointMatrix<3> shortTarget = landmarks.Target.topRows(landmarks.Target.rows() - 1);
  EXPECT_THROW(foldfree::DeformFoldoverFree<3>(grid, landmarks.Source, shortTarget), foldfree::InputError);
  PointMatrix<3> nanSamples = grid;
  nanSamples(3, 1) = std::nan("");
  EXPECT_THROW(foldfree::DeformFoldoverFree<3>(nanSamples, landmarks.Source, landmarks.Target), foldfree::InputError);
  PointMatrix<3> coincident = landmarks.Source;
  coincident.row(2) = coincident.row(5);
  EXPECT_THROW(foldfree::DeformFoldoverFree<3>(grid, coincident, landmarks.Target), foldfree::InputError);
  FoldoverFreeDeformationOptions options;
  options.SafetyFactor = 1.0;
  EXPECT_THROW(foldfree::FoldoverFreeDeformation<3>{ options }, foldfree::InputError);
  options.SafetyFactor = 0.9;
  options.Kernel = { KernelType::Wendland, -1.0 };
  EXPECT_THROW(foldfree::FoldoverFreeDeformation<3>{ options }, foldfree::InputError);
}
