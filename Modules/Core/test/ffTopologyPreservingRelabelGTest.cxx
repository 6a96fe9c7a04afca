// RelabelTowards keeps every label's topology (components, cavities, Euler characteristic under (26, 6), and the
// components of the dual pair) whatever the target, measured by brute force on the whole grid
// (ffDigitalTopologyTesting.h), and reaches the target where the target has the same topology.
#include "ffTopologyPreservingRelabel.h"

#include "ffDigitalTopologyTesting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace
{

using foldfree::testing::TopologyOf;
using foldfree::testing::VoxelSet;

constexpr std::array<int, 3> Size{ { 24, 24, 24 } };

std::size_t
Index(int x, int y, int z)
{
  return std::size_t(x) + std::size_t(Size[0]) * (std::size_t(y) + std::size_t(Size[1]) * std::size_t(z));
}

template <typename TLabel>
std::vector<std::int32_t>
Labelling(TLabel label)
{
  std::vector<std::int32_t> labels(static_cast<std::size_t>(Size[0]) * Size[1] * Size[2]);
  for (int z = 0; z < Size[2]; ++z)
  {
    for (int y = 0; y < Size[1]; ++y)
    {
      for (int x = 0; x < Size[0]; ++x)
      {
        labels[Index(x, y, z)] = label(x, y, z);
      }
    }
  }
  return labels;
}

VoxelSet
SetOf(const std::vector<std::int32_t> & labels, std::int32_t label)
{
  VoxelSet set;
  set.Size = Size;
  set.Members.resize(labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k)
  {
    set.Members[k] = labels[k] == label;
  }
  return set;
}

/** Every label's topology in `result` equals its topology in `start` (label 0, the background, included). */
void
ExpectSameTopology(const std::vector<std::int32_t> & start, const std::vector<std::int32_t> & result)
{
  const std::set<std::int32_t> labels(start.begin(), start.end());
  for (const std::int32_t label : labels)
  {
    EXPECT_EQ(TopologyOf(SetOf(result, label)), TopologyOf(SetOf(start, label))) << "label " << label;
  }
}

double
Distance(int x, int y, int z, double cx, double cy, double cz)
{
  return std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
}

TEST(RelabelTowards, ReachesATranslatedBall)
{
  const auto start = Labelling([](int x, int y, int z) { return Distance(x, y, z, 10, 11, 12) <= 5.0 ? 1 : 0; });
  const auto target = Labelling([](int x, int y, int z) { return Distance(x, y, z, 13, 13, 12) <= 5.0 ? 1 : 0; });
  const foldfree::RelabelResult result = foldfree::RelabelTowards(Size, start, target);
  EXPECT_EQ(result.DifferentFromTarget, 0u);
  EXPECT_GT(result.Changed, 100u);
  ExpectSameTopology(start, result.Labels);
}

TEST(RelabelTowards, KeepsTheBridgeATargetWouldBreak)
{
  // Two balls joined by a bar one voxel thick; the target has the balls without the bar: 2 components.
  auto dumbbell = [](bool bar)
  {
    return Labelling(
      [bar](int x, int y, int z)
      {
        const bool ball = Distance(x, y, z, 6, 12, 12) <= 4.0 || Distance(x, y, z, 17, 12, 12) <= 4.0;
        return ball || (bar && y == 12 && z == 12 && x > 6 && x < 17) ? 1 : 0;
      });
  };
  const auto start = dumbbell(true);
  const auto target = dumbbell(false);
  const foldfree::RelabelResult result = foldfree::RelabelTowards(Size, start, target);
  EXPECT_EQ(TopologyOf(SetOf(result.Labels, 1))[0], 1) << "still one piece";
  EXPECT_EQ(TopologyOf(SetOf(target, 1))[0], 2);
  // Only the bar's voxels between the balls can stay: at most its 4 voxels outside both balls... and at least one.
  EXPECT_GE(result.DifferentFromTarget, 1u);
  EXPECT_LE(result.DifferentFromTarget, 4u);
  ExpectSameTopology(start, result.Labels);
}

TEST(RelabelTowards, KeepsTheHandleOfATorusWhoseTargetIsADisk)
{
  const auto start = Labelling(
    [](int x, int y, int z)
    {
      const double ring = std::hypot(x - 11.5, y - 11.5) - 7.0;
      return std::hypot(ring, z - 12.0) <= 2.5 ? 1 : 0;
    });
  const auto target = Labelling([](int x, int y, int z)
                                { return std::hypot(x - 11.5, y - 11.5) <= 9.5 && std::abs(z - 12.0) <= 2.5 ? 1 : 0; });
  ASSERT_EQ(TopologyOf(SetOf(start, 1))[2], 0) << "a solid torus";
  ASSERT_EQ(TopologyOf(SetOf(target, 1))[2], 1) << "a solid disk";
  const foldfree::RelabelResult result = foldfree::RelabelTowards(Size, start, target);
  ExpectSameTopology(start, result.Labels);
  EXPECT_GT(result.Changed, 200u) << "it moved towards the disk";
}

TEST(RelabelTowards, KeepsEveryLabelsTopologyOnRandomTargets)
{
  // Four labels (three blobs and the background), targets where 2 % to 30 % of the voxels take a random label.
  std::mt19937 random(22);
  for (int trial = 0; trial < 6; ++trial)
  {
    const auto start = Labelling(
      [](int x, int y, int z)
      {
        if (Distance(x, y, z, 8, 8, 12) <= 5.5)
        {
          return 1;
        }
        if (Distance(x, y, z, 16, 10, 12) <= 5.0)
        {
          return 2;
        }
        return std::abs(x - 12) <= 6 && y >= 15 && y <= 20 && std::abs(z - 12) <= 6 &&
                   !(std::abs(x - 12) <= 2 && std::abs(z - 12) <= 2)
                 ? 3
                 : 0;
      });
    std::vector<std::int32_t> target = start;
    std::bernoulli_distribution flip(0.02 + 0.056 * trial);
    std::uniform_int_distribution<std::int32_t> label(0, 3);
    for (std::int32_t & value : target)
    {
      if (flip(random))
      {
        value = label(random);
      }
    }
    const foldfree::RelabelResult result = foldfree::RelabelTowards(Size, start, target);
    ExpectSameTopology(start, result.Labels);
    // Most random flips make holes or islands, which is exactly what must not be copied; but some are taken.
    EXPECT_GT(result.Changed, 0u) << trial;
    EXPECT_LT(result.DifferentFromTarget, target.size() / 3) << trial;
  }
}

TEST(RelabelTowards, RefusesSizesThatDoNotMatch)
{
  EXPECT_THROW(foldfree::RelabelTowards(Size, std::vector<std::int32_t>(5), std::vector<std::int32_t>(5)),
               std::invalid_argument);
}

} // namespace
