// Every compiled instruction-set path of the radial-term loop gives the baseline's sums, for every kernel, and the
// choice can be forced (and is refused where the CPU has no such path).
#include "ffInputError.h"
#include "ffInstructionSet.h"
#include "ffRadialTermsKernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

namespace
{
using foldfree::InstructionSet;
using foldfree::detail::RadialTermsBlockWidth;
constexpr int W = RadialTermsBlockWidth;

/** Sums of one block and of one point for every kernel, on fixed random centres, weights and samples. */
struct Sums
{
  std::vector<double> Values;
};

Sums
Evaluate(InstructionSet set)
{
  foldfree::SetInstructionSet(set);
  EXPECT_EQ(foldfree::ActiveInstructionSet(), set);
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  constexpr int centres = 37; // not a multiple of any vector width: the remainder loops run too
  std::vector<double> c[3], w[3];
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < centres; ++j)
    {
      c[k].push_back(uniform(random));
      w[k].push_back(uniform(random));
    }
  }
  double x3[3][W];
  double x2[2][W];
  for (int s = 0; s < W; ++s)
  {
    for (int k = 0; k < 3; ++k)
    {
      x3[k][s] = 1.2 * uniform(random);
    }
    x2[0][s] = x3[0][s];
    x2[1][s] = x3[1][s];
  }
  // One sample exactly on a centre: the biharmonic cusp term and the r = 0 branches of every kernel.
  x3[0][3] = x2[0][3] = c[0][5];
  x3[1][3] = x2[1][3] = c[1][5];
  x3[2][3] = c[2][5];
  Sums sums;
  for (const auto kernel : { foldfree::KernelType::ThinPlateSpline,
                             foldfree::KernelType::Biharmonic,
                             foldfree::KernelType::Gaussian,
                             foldfree::KernelType::Wendland })
  {
    foldfree::detail::RadialTermsInput input;
    input.Kernel = kernel;
    input.ProfileParameter = kernel == foldfree::KernelType::Gaussian ? 0.7 : 1.5;
    input.NumberOfCentres = centres;
    for (int k = 0; k < 3; ++k)
    {
      input.Centre[k] = c[k].data();
      input.Weight[k] = w[k].data();
    }
    double u[3 * W], g[9 * W], cusp[3 * W];
    foldfree::detail::AccumulateRadialTermsBlock3D(input, x3, u, g, cusp);
    sums.Values.insert(sums.Values.end(), std::begin(u), std::end(u));
    sums.Values.insert(sums.Values.end(), std::begin(g), std::end(g));
    sums.Values.insert(sums.Values.end(), std::begin(cusp), std::end(cusp));
    foldfree::detail::AccumulateRadialTermsBlock2D(input, x2, u, g, cusp);
    sums.Values.insert(sums.Values.end(), u, u + 2 * W);
    sums.Values.insert(sums.Values.end(), g, g + 4 * W);
    sums.Values.insert(sums.Values.end(), cusp, cusp + 2 * W);
    for (int s = 0; s < W; ++s)
    {
      const double p3[3] = { x3[0][s], x3[1][s], x3[2][s] };
      double pu[3], pg[9], pc[3];
      foldfree::detail::AccumulateRadialTermsPoint3D(input, p3, pu, pg, pc);
      sums.Values.insert(sums.Values.end(), std::begin(pu), std::end(pu));
      sums.Values.insert(sums.Values.end(), std::begin(pg), std::end(pg));
      sums.Values.insert(sums.Values.end(), std::begin(pc), std::end(pc));
      const double p2[2] = { x2[0][s], x2[1][s] };
      foldfree::detail::AccumulateRadialTermsPoint2D(input, p2, pu, pg, pc);
      sums.Values.insert(sums.Values.end(), pu, pu + 2);
      sums.Values.insert(sums.Values.end(), pg, pg + 4);
      sums.Values.insert(sums.Values.end(), pc, pc + 2);
    }
  }
  return sums;
}

class InstructionSetPaths : public ::testing::Test
{
protected:
  void
  TearDown() override
  {
    foldfree::SetInstructionSet(initial);
  }
  InstructionSet initial{ foldfree::ActiveInstructionSet() };
};

TEST_F(InstructionSetPaths, EveryPathGivesTheBaselineSums)
{
  const std::vector<InstructionSet> sets = foldfree::SupportedInstructionSets();
  ASSERT_FALSE(sets.empty());
  EXPECT_EQ(sets.front(), InstructionSet::Baseline);
  // By default the best path runs (unless FOLDFREE_INSTRUCTION_SET forced one for this process).
  if (!std::getenv("FOLDFREE_INSTRUCTION_SET"))
  {
    EXPECT_EQ(initial, sets.back());
  }
  const Sums baseline = Evaluate(InstructionSet::Baseline);
  for (const double value : baseline.Values)
  {
    ASSERT_TRUE(std::isfinite(value));
  }
  for (const InstructionSet set : sets)
  {
    SCOPED_TRACE(foldfree::InstructionSetName(set));
    const Sums path = Evaluate(set);
    ASSERT_EQ(path.Values.size(), baseline.Values.size());
    // Fused multiply-adds and vector math round differently from the scalar path, by a few ulps of the sums.
    for (std::size_t i = 0; i < path.Values.size(); ++i)
    {
      EXPECT_NEAR(path.Values[i], baseline.Values[i], 1e-12 * std::max(1.0, std::abs(baseline.Values[i]))) << i;
    }
  }
}

TEST_F(InstructionSetPaths, RefusesWhatTheCPUCannotRunAndNamesThatAreNotSets)
{
  const std::vector<InstructionSet> sets = foldfree::SupportedInstructionSets();
  for (const InstructionSet set : { InstructionSet::X86_64_V3, InstructionSet::X86_64_V4 })
  {
    if (std::find(sets.begin(), sets.end(), set) == sets.end())
    {
      try
      {
        foldfree::SetInstructionSet(set);
        ADD_FAILURE() << foldfree::InstructionSetName(set) << " accepted on a CPU that cannot run it";
      }
      catch (const foldfree::InputError & error)
      {
        EXPECT_NE(std::string(error.what()).find("no such path"), std::string::npos) << error.what();
      }
    }
  }
  EXPECT_EQ(foldfree::ParseInstructionSet("x86-64-v4", "--isa"), InstructionSet::X86_64_V4);
  EXPECT_EQ(foldfree::ParseInstructionSet("AVX2", "--isa"), InstructionSet::X86_64_V3);
  EXPECT_EQ(foldfree::ParseInstructionSet("baseline", "--isa"), InstructionSet::Baseline);
  for (const InstructionSet set : { InstructionSet::Baseline, InstructionSet::X86_64_V3, InstructionSet::X86_64_V4 })
  {
    EXPECT_EQ(foldfree::ParseInstructionSet(foldfree::InstructionSetName(set), "--isa"), set);
  }
  try
  {
    foldfree::ParseInstructionSet("sse9", "FOLDFREE_INSTRUCTION_SET");
    ADD_FAILURE() << "'sse9' accepted";
  }
  catch (const foldfree::InputError & error)
  {
    const std::string message = error.what();
    EXPECT_NE(message.find("FOLDFREE_INSTRUCTION_SET"), std::string::npos) << message;
    EXPECT_NE(message.find("'sse9'"), std::string::npos) << message;
    EXPECT_NE(message.find("x86-64-v3"), std::string::npos) << message;
  }
}

TEST(InstructionSet, NamesTheCPU)
{
  // /proc/cpuinfo exists on every Linux machine this runs on; its flags decide the paths.
  EXPECT_FALSE(foldfree::CPUModelName().empty());
  const std::vector<std::string> flags = foldfree::CPUInstructionSetFlags();
  const std::vector<InstructionSet> sets = foldfree::SupportedInstructionSets();
  const bool v3 = std::find(sets.begin(), sets.end(), InstructionSet::X86_64_V3) != sets.end();
  const bool avx2 = std::find(flags.begin(), flags.end(), "avx2") != flags.end();
  // x86-64-v3 needs AVX2 (and FMA, BMI2, MOVBE, ...; a virtual machine may hide one of those, so not the converse).
  if (v3)
  {
    EXPECT_TRUE(avx2);
  }
}
} // namespace
