// Poisson cloning (thesis Eq. 5.11) and the seam measure. The expectations come from properties of the continuous
// problem that the 5-point discretization keeps exactly (discrete harmonic differences are reproduced, the result
// has the patch's Laplacian inside and the background's values elsewhere) and from systems small enough to solve
// by hand; none of them reuses the code's own assembly.
#include "ffPoissonCloning.h"

#include "ffInputErrorMessage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

namespace
{
using namespace foldfree;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;

// A smooth image with a slope, a curvature and a mean of about 100 (rows = y, columns = x).
Eigen::ArrayXXd
SmoothImage(Eigen::Index rows, Eigen::Index columns, double phase = 0.0)
{
  Eigen::ArrayXXd image(rows, columns);
  for (Eigen::Index y = 0; y < rows; ++y)
  {
    for (Eigen::Index x = 0; x < columns; ++x)
    {
      image(y, x) = 100.0 + 40.0 * std::sin(0.05 * double(x) + phase) * std::cos(0.04 * double(y)) + 0.2 * double(x);
    }
  }
  return image;
}

// The background with `patch` copied in: what Poisson cloning is compared against.
Eigen::ArrayXXd
NaivePaste(const Eigen::ArrayXXd & background, const Eigen::ArrayXXd & patch, int row, int column)
{
  Eigen::ArrayXXd result = background;
  result.block(row, column, patch.rows(), patch.cols()) = patch;
  return result;
}

// The largest |5-point Laplacian| of `image` over the interior pixels of its rectangle (the pixels with all four
// neighbours inside it).
double
MaximumInteriorLaplacian(const Eigen::ArrayXXd & image)
{
  double largest = 0.0;
  for (Eigen::Index y = 1; y + 1 < image.rows(); ++y)
  {
    for (Eigen::Index x = 1; x + 1 < image.cols(); ++x)
    {
      const double laplacian =
        image(y - 1, x) + image(y + 1, x) + image(y, x - 1) + image(y, x + 1) - 4.0 * image(y, x);
      largest = std::max(largest, std::abs(laplacian));
    }
  }
  return largest;
}

// The background's region plus `offset(y, x)` (background coordinates), i.e. a patch that differs from what it
// covers by a known function.
template <typename TOffset>
Eigen::ArrayXXd
RegionPlus(const Eigen::ArrayXXd & background, int row, int column, int height, int width, TOffset && offset)
{
  Eigen::ArrayXXd patch = background.block(row, column, height, width);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      patch(y, x) += offset(double(row + y), double(column + x));
    }
  }
  return patch;
}

TEST(PoissonCloning, ConstantOffsetReproducesBackground)
{
  const Eigen::ArrayXXd background = SmoothImage(60, 70);
  // f~ = -c on the boundary; its membrane interpolation is the constant -c, so patch + f~ = background.
  const Eigen::ArrayXXd patch = RegionPlus(background, 12, 9, 31, 40, [](double, double) { return 50.0; });
  const Eigen::ArrayXXd result = PoissonClone(background, patch, 12, 9);
  EXPECT_LT((result - background).abs().maxCoeff(), 1e-10);
  // Not trivially the background: naive pasting is 50 off inside.
  EXPECT_NEAR((NaivePaste(background, patch, 12, 9) - background).abs().maxCoeff(), 50.0, 1e-12);
}

TEST(PoissonCloning, LinearRampReproducesBackground)
{
  const Eigen::ArrayXXd background = SmoothImage(50, 64);
  // a x + b y + c has a zero 5-point Laplacian, so the discrete membrane reproduces it exactly.
  const Eigen::ArrayXXd patch =
    RegionPlus(background, 5, 7, 40, 33, [](double y, double x) { return 1.5 * x - 2.25 * y + 30.0; });
  const Eigen::ArrayXXd result = PoissonClone(background, patch, 5, 7);
  EXPECT_LT((result - background).abs().maxCoeff(), 1e-9);
}

TEST(PoissonCloning, DiscreteHarmonicQuadraticReproducesBackground)
{
  // x y and x^2 - y^2 are harmonic for the 5-point stencil too (its error term is the fourth derivative), so a
  // patch that differs from the background by them also clones to the background; a non-harmonic x^2 + y^2 does not.
  const Eigen::ArrayXXd background = SmoothImage(40, 40);
  const auto harmonic = [](double y, double x) { return 0.05 * (x * y) + 0.03 * (x * x - y * y) - 10.0; };
  const Eigen::ArrayXXd patch = RegionPlus(background, 4, 6, 30, 25, harmonic);
  EXPECT_LT((PoissonClone(background, patch, 4, 6) - background).abs().maxCoeff(), 1e-9);

  const auto bowl = [](double y, double x) { return 0.03 * (x * x + y * y); };
  const Eigen::ArrayXXd bowlPatch = RegionPlus(background, 4, 6, 30, 25, bowl);
  EXPECT_GT((PoissonClone(background, bowlPatch, 4, 6) - background).abs().maxCoeff(), 1.0);
}

TEST(PoissonCloning, OutsideIsUnchangedAndBorderIsBackground)
{
  const Eigen::ArrayXXd background = SmoothImage(45, 52);
  Eigen::ArrayXXd patch = Eigen::ArrayXXd::Random(20, 17) * 100.0;
  const int row = 10;
  const int column = 23;
  const Eigen::ArrayXXd result = PoissonClone(background, patch, row, column);
  ASSERT_EQ(result.rows(), background.rows());
  ASSERT_EQ(result.cols(), background.cols());
  int changedOutside = 0;
  int changedBorder = 0;
  int unchangedInterior = 0;
  for (Eigen::Index y = 0; y < background.rows(); ++y)
  {
    for (Eigen::Index x = 0; x < background.cols(); ++x)
    {
      const bool inside = y >= row && y < row + 20 && x >= column && x < column + 17;
      const bool border = inside && (y == row || y == row + 19 || x == column || x == column + 16);
      if (!inside)
      {
        changedOutside += result(y, x) != background(y, x); // bit-identical
      }
      else if (border)
      {
        changedBorder += result(y, x) != background(y, x);
      }
      else
      {
        unchangedInterior += result(y, x) == background(y, x);
      }
    }
  }
  EXPECT_EQ(changedOutside, 0);
  EXPECT_EQ(changedBorder, 0);
  EXPECT_EQ(unchangedInterior, 0); // the random patch shows through everywhere inside
}

TEST(PoissonCloning, InteriorKeepsPatchLaplacian)
{
  // A checkerboard of 2 x 2 squares (+-20, mean 170) on a smooth background of mean about 100: the result inside
  // must have the patch's texture, i.e. result - patch = f~ is discrete harmonic in Omega.
  const Eigen::ArrayXXd background = SmoothImage(64, 72);
  const int row = 14;
  const int column = 11;
  Eigen::ArrayXXd patch(36, 44);
  for (Eigen::Index y = 0; y < patch.rows(); ++y)
  {
    for (Eigen::Index x = 0; x < patch.cols(); ++x)
    {
      patch(y, x) = 170.0 + (((y / 2) + (x / 2)) % 2 == 0 ? 20.0 : -20.0);
    }
  }
  const Eigen::ArrayXXd result = PoissonClone(background, patch, row, column);
  const Eigen::ArrayXXd membrane = result.block(row, column, patch.rows(), patch.cols()) - patch;
  EXPECT_LT(MaximumInteriorLaplacian(membrane), 1e-9);
  // The texture is there (its Laplacian is up to 80), and the mean has moved towards the background's.
  EXPECT_GT(MaximumInteriorLaplacian(result.block(row, column, patch.rows(), patch.cols())), 40.0);
  const double innerMean = result.block(row + 1, column + 1, patch.rows() - 2, patch.cols() - 2).mean();
  EXPECT_LT(std::abs(innerMean - background.block(row, column, patch.rows(), patch.cols()).mean()), 20.0);
}

TEST(PoissonCloning, SingleInteriorPixelByHand)
{
  // A 3 x 3 patch has one unknown: 4 f~ = sum of the four edge neighbours' (background - patch); the corners do not
  // enter the 5-point stencil.
  Eigen::ArrayXXd background = Eigen::ArrayXXd::Constant(5, 5, 10.0);
  background(1, 2) = 14.0; // top
  background(3, 2) = 6.0;  // bottom
  background(2, 1) = 9.0;  // left
  background(2, 3) = 19.0; // right
  background(1, 1) = 1000.0;
  Eigen::ArrayXXd patch = Eigen::ArrayXXd::Zero(3, 3);
  patch(0, 1) = 2.0;
  patch(2, 1) = 1.0;
  patch(1, 0) = 3.0;
  patch(1, 2) = -1.0;
  patch(1, 1) = 7.0;
  patch(0, 0) = -500.0;
  const Eigen::ArrayXXd result = PoissonClone(background, patch, 1, 1);
  const double membrane = ((14.0 - 2.0) + (6.0 - 1.0) + (9.0 - 3.0) + (19.0 - -1.0)) / 4.0;
  EXPECT_NEAR(result(2, 2), 7.0 + membrane, 1e-13);
}

TEST(PoissonCloning, TwoInteriorPixelsByHand)
{
  // A 4 x 3 patch has two coupled unknowns u (row 1) and v (row 2): 4 u - v = bu, 4 v - u = bv, hence
  // u = (4 bu + bv) / 15 and v = (bu + 4 bv) / 15, where b sums the three boundary neighbours' differences.
  const Eigen::ArrayXXd background = SmoothImage(8, 7);
  Eigen::ArrayXXd patch(4, 3);
  patch << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12;
  const int row = 2;
  const int column = 3;
  const auto d = [&](int y, int x) { return background(row + y, column + x) - patch(y, x); };
  const double bu = d(0, 1) + d(1, 0) + d(1, 2);
  const double bv = d(3, 1) + d(2, 0) + d(2, 2);
  const Eigen::ArrayXXd result = PoissonClone(background, patch, row, column);
  EXPECT_NEAR(result(row + 1, column + 1), patch(1, 1) + (4.0 * bu + bv) / 15.0, 1e-12);
  EXPECT_NEAR(result(row + 2, column + 1), patch(2, 1) + (bu + 4.0 * bv) / 15.0, 1e-12);
}

TEST(PoissonCloning, ThinOrCornerPatches)
{
  const Eigen::ArrayXXd background = SmoothImage(20, 30);
  // Two rows: all boundary, no interior, so the background comes back unchanged.
  const Eigen::ArrayXXd thin = Eigen::ArrayXXd::Constant(2, 12, -7.0);
  EXPECT_TRUE((PoissonClone(background, thin, 3, 4) == background).all());
  const Eigen::ArrayXXd single = Eigen::ArrayXXd::Constant(1, 1, -7.0);
  EXPECT_TRUE((PoissonClone(background, single, 19, 29) == background).all());
  // A patch touching the image's corners: allowed (it lies inside), and a constant offset still vanishes.
  for (const auto & [row, column] : { std::pair<int, int>{ 0, 0 }, std::pair<int, int>{ 8, 18 } })
  {
    const Eigen::ArrayXXd patch = RegionPlus(background, row, column, 12, 12, [](double, double) { return 3.0; });
    EXPECT_LT((PoissonClone(background, patch, row, column) - background).abs().maxCoeff(), 1e-10);
  }
}

TEST(PoissonCloning, RejectsBadInput)
{
  const Eigen::ArrayXXd background = SmoothImage(100, 80);
  const Eigen::ArrayXXd patch = Eigen::ArrayXXd::Constant(10, 12, 1.0);
  // Partly outside, at each edge.
  for (const auto & position : { std::pair<int, int>{ -1, 0 },
                                 std::pair<int, int>{ 0, -1 },
                                 std::pair<int, int>{ 91, 0 },
                                 std::pair<int, int>{ 0, 69 },
                                 std::pair<int, int>{ 1000, 1000 } })
  {
    const int row = position.first; // not a structured binding: C++17 lambdas cannot capture those
    const int column = position.second;
    const std::string message = InputErrorMessage([&] { PoissonClone(background, patch, row, column); });
    EXPECT_TRUE(Contains(message, "10 x 12")) << row << ", " << column << ": " << message;
    EXPECT_TRUE(Contains(message, "100 x 80")) << message;
  }
  EXPECT_TRUE(InputErrorMessage([&] { PoissonClone(background, patch, 90, 68); }).empty()); // just fits
  const Eigen::ArrayXXd patchTooLarge = Eigen::ArrayXXd::Zero(101, 5);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PoissonClone(background, patchTooLarge, 0, 0); }), "101 x 5"));
  // Empty.
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PoissonClone(background, Eigen::ArrayXXd(0, 4), 0, 0); }), "empty"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PoissonClone(background, Eigen::ArrayXXd(3, 0), 0, 0); }), "empty"));
  EXPECT_FALSE(InputErrorMessage([&] { PoissonClone(Eigen::ArrayXXd(0, 0), patch, 0, 0); }).empty());
  // Not finite, in the patch or in the background.
  Eigen::ArrayXXd nanPatch = patch;
  nanPatch(4, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PoissonClone(background, nanPatch, 3, 3); }), "finite"));
  Eigen::ArrayXXd infBackground = background;
  infBackground(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PoissonClone(infBackground, patch, 3, 3); }), "finite"));
}

TEST(PoissonCloning, LargePatch)
{
  // 198 x 198 = 39204 unknowns; the supernodal factorization takes a few tens of milliseconds (reported, not
  // asserted).
  const Eigen::ArrayXXd background = SmoothImage(230, 240);
  const Eigen::ArrayXXd patch = SmoothImage(200, 200, 1.3) + 50.0;
  const auto start = std::chrono::steady_clock::now();
  const Eigen::ArrayXXd result = PoissonClone(background, patch, 15, 20);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("  200 x 200 patch: %.3f s\n", seconds);
  EXPECT_LT(MaximumInteriorLaplacian(result.block(15, 20, 200, 200) - patch), 1e-9);
  EXPECT_TRUE((result.row(15).segment(20, 200) == background.row(15).segment(20, 200)).all());
}

TEST(SeamGradientJump, DefinitionByHand)
{
  // Linear along every normal: no jump.
  Eigen::ArrayXXd ramp(12, 14);
  for (Eigen::Index y = 0; y < ramp.rows(); ++y)
  {
    for (Eigen::Index x = 0; x < ramp.cols(); ++x)
    {
      ramp(y, x) = 3.0 * double(x) - 2.0 * double(y) + 5.0;
    }
  }
  EXPECT_NEAR(SeamGradientJump(ramp, 3, 4, 5, 6), 0.0, 1e-12);

  // A step s on the rectangle itself (naive pasting): d_seam = -s, d_in = d_out = 0, so every jump is s.
  Eigen::ArrayXXd pasted = Eigen::ArrayXXd::Zero(12, 14);
  pasted.block(3, 4, 5, 6) = 8.0;
  EXPECT_NEAR(SeamGradientJump(pasted, 3, 4, 5, 6), 8.0, 1e-12);
  // The same step one pixel further in (the rectangle's ring keeps the outside value): d_in = -s, jump s / 2,
  // except at the ring's corners, whose inward neighbour is on the ring too (jump 0): 4 of the 6 pixels of the top
  // and bottom sides, 3 of the 5 of the left and right ones.
  Eigen::ArrayXXd inner = Eigen::ArrayXXd::Zero(12, 14);
  inner.block(4, 5, 3, 4) = 8.0;
  EXPECT_NEAR(SeamGradientJump(inner, 3, 4, 5, 6), 4.0 * (4 + 4 + 3 + 3) / (6 + 6 + 5 + 5), 1e-12);

  // Only the top side can be measured (the others are within 2 pixels of the edge). Along y the image is
  // 0, 0, 1, 2 on rows 0-3 and p is on row 2, so each of its 6 pixels sees |(0 - 1) - ((1 - 2) + (0 - 0)) / 2| = 0.5.
  Eigen::ArrayXXd profile = Eigen::ArrayXXd::Zero(6, 6);
  profile.row(2).setConstant(1.0);
  profile.row(3).setConstant(2.0);
  profile.bottomRows(2).setConstant(2.0);
  EXPECT_NEAR(SeamGradientJump(profile, 2, 0, 4, 6), 0.5, 1e-12);
}

TEST(SeamGradientJump, RejectsBadInput)
{
  const Eigen::ArrayXXd image = SmoothImage(20, 20);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SeamGradientJump(image, 5, 5, 1, 4); }), "1 x 4"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SeamGradientJump(image, 15, 5, 6, 4); }), "20 x 20"));
  EXPECT_FALSE(InputErrorMessage([&] { SeamGradientJump(image, -1, 5, 6, 4); }).empty());
  // Every side within 2 pixels of the edge: nothing to measure.
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SeamGradientJump(image, 1, 1, 18, 18); }), "edge"));
  Eigen::ArrayXXd nan = image;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SeamGradientJump(nan, 5, 5, 6, 4); }), "finite"));
}

TEST(SeamGradientJump, PoissonRemovesTheSeam)
{
  const Eigen::ArrayXXd background = SmoothImage(120, 140);
  const int row = 30;
  const int column = 35;
  const int height = 60;
  const int width = 70;
  // The background's own region offset by 50, and a different smooth image (another phase) offset by 50: the
  // second's boundary difference varies, so the membrane does real work.
  const Eigen::ArrayXXd offset = background.block(row, column, height, width) + 50.0;
  const Eigen::ArrayXXd other = SmoothImage(120, 140, 0.8).block(row, column, height, width) + 50.0;
  for (const auto & [name, patch] : { std::pair<const char *, const Eigen::ArrayXXd &>{ "offset 50", offset },
                                      std::pair<const char *, const Eigen::ArrayXXd &>{ "other phase + 50", other } })
  {
    const double naive = SeamGradientJump(NaivePaste(background, patch, row, column), row, column, height, width);
    const double poisson = SeamGradientJump(PoissonClone(background, patch, row, column), row, column, height, width);
    std::printf("  %-16s: seam jump naive %.4f, Poisson %.4f (ratio %.2e)\n", name, naive, poisson, poisson / naive);
    EXPECT_GT(naive, 25.0) << name;
    EXPECT_LT(poisson, 0.1 * naive) << name;
  }
}

} // namespace
