#include "ffRadialKernel.h"
#include "ffInputError.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
using foldfree::KernelType;
using foldfree::RadialKernel;

std::vector<RadialKernel>
AllKernels()
{
  return { { KernelType::ThinPlateSpline, 0.0 },
           { KernelType::Biharmonic, 0.0 },
           { KernelType::Gaussian, 7.5 },
           { KernelType::Wendland, 12.0 } };
}
} // namespace

TEST(RadialKernel, ValuesMatchClosedForms)
{
  // r^2 log r at r = e is e^2; at r = 1 it is 0.
  const RadialKernel tps{ KernelType::ThinPlateSpline, 0.0 };
  EXPECT_NEAR(tps.Value(std::exp(1.0)), std::exp(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(tps.Value(1.0), 0.0);
  EXPECT_DOUBLE_EQ(tps.Value(0.0), 0.0);
  const RadialKernel biharmonic{ KernelType::Biharmonic, 0.0 };
  EXPECT_DOUBLE_EQ(biharmonic.Value(3.25), 3.25);
  // exp(-r^2/sigma^2) at r = sigma is 1/e.
  const RadialKernel gaussian{ KernelType::Gaussian, 4.0 };
  EXPECT_NEAR(gaussian.Value(4.0), std::exp(-1.0), 1e-15);
  EXPECT_DOUBLE_EQ(gaussian.Value(0.0), 1.0);
  // (1 - r/a)^4 (4 r/a + 1): 1 at 0, (1/2)^4 * 3 = 3/16 at a/2, 0 at and beyond the support.
  const RadialKernel wendland{ KernelType::Wendland, 10.0 };
  EXPECT_DOUBLE_EQ(wendland.Value(0.0), 1.0);
  EXPECT_NEAR(wendland.Value(5.0), 3.0 / 16.0, 1e-15);
  EXPECT_DOUBLE_EQ(wendland.Value(10.0), 0.0);
  EXPECT_DOUBLE_EQ(wendland.Value(25.0), 0.0);
}

TEST(RadialKernel, DerivativeAgreesWithCentralDifferences)
{
  for (const RadialKernel & kernel : AllKernels())
  {
    for (double r : { 0.3, 1.0, 2.7, 6.0, 11.0, 30.0 })
    {
      const double h = 1e-6 * r;
      const double numeric = (kernel.Value(r + h) - kernel.Value(r - h)) / (2.0 * h);
      const double analytic = kernel.Derivative(r);
      const double scale = std::max(std::abs(analytic), 1e-3 * std::abs(kernel.Value(r)) + 1e-12);
      EXPECT_LT(std::abs(numeric - analytic) / scale, 1e-6) << kernel.Describe() << " at r = " << r;
    }
  }
}

TEST(RadialKernel, OneSidedDerivativeAtZero)
{
  // Only phi(r) = r has a cusp: phi'(0+) = 1; the others are flat at the centre.
  for (const RadialKernel & kernel : AllKernels())
  {
    const double h = 1e-7;
    const double forward = (kernel.Value(h) - kernel.Value(0.0)) / h;
    EXPECT_NEAR(kernel.DerivativeAtZero(), forward, 1e-5) << kernel.Describe();
    EXPECT_DOUBLE_EQ(kernel.Derivative(0.0), kernel.DerivativeAtZero());
  }
}

TEST(RadialKernel, ParsesNamesAndRejectsUnknownOnes)
{
  EXPECT_EQ(foldfree::ParseKernelType("tps"), KernelType::ThinPlateSpline);
  EXPECT_EQ(foldfree::ParseKernelType("r"), KernelType::Biharmonic);
  EXPECT_EQ(foldfree::ParseKernelType("biharmonic"), KernelType::Biharmonic);
  EXPECT_EQ(foldfree::ParseKernelType("gaussian"), KernelType::Gaussian);
  EXPECT_EQ(foldfree::ParseKernelType("wendland"), KernelType::Wendland);
  for (KernelType type :
       { KernelType::ThinPlateSpline, KernelType::Biharmonic, KernelType::Gaussian, KernelType::Wendland })
  {
    EXPECT_EQ(foldfree::ParseKernelType(foldfree::KernelTypeName(type)), type);
  }
  try
  {
    foldfree::ParseKernelType("cubic");
    FAIL() << "expected InputError";
  }
  catch (const foldfree::InputError & error)
  {
    EXPECT_NE(std::string(error.what()).find("'cubic'"), std::string::npos) << error.what();
  }
}

TEST(RadialKernel, RejectsInvalidParameters)
{
  for (double bad : { 0.0, -3.0, std::nan(""), double(INFINITY) })
  {
    EXPECT_THROW((RadialKernel{ KernelType::Gaussian, bad }.Validate()), foldfree::InputError);
    EXPECT_THROW((RadialKernel{ KernelType::Wendland, bad }.Validate()), foldfree::InputError);
  }
  EXPECT_NO_THROW((RadialKernel{ KernelType::ThinPlateSpline, 0.0 }.Validate()));
  EXPECT_NO_THROW((RadialKernel{ KernelType::Wendland, 20.0 }.Validate()));
}
