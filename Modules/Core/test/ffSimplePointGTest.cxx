// Simple points against the definition, not the characterisation (ffDigitalTopologyTesting.h measures it by brute
// force): the 3x3x3 neighbourhood is placed in a box of complement, and a voxel is simple when taking it out of the set
// leaves the set's number of 26-components, the complement's number of 6-components and the Euler characteristic of the
// union of the set's closed unit cubes (which has the topology of the 26-connected set) all unchanged (Kong & Rosenfeld
// 1989: together they fix the numbers of components, cavities and tunnels). Nothing here shares code with
// ffSimplePoint.cxx.
#include "ffSimplePoint.h"

#include "ffDigitalTopologyTesting.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

namespace
{

/** Simple by the definition: the set's 26-components, the complement's 6-components and the Euler characteristic are
 * the same with and without the centre voxel (the 3x3x3 block in a box of complement). */
bool
SimpleByDefinition(foldfree::VoxelNeighbourhood neighbours)
{
  foldfree::testing::VoxelSet block;
  block.Size = { { 3, 3, 3 } };
  block.Members.resize(27);
  for (std::size_t bit = 0; bit < 27; ++bit)
  {
    block.Members[bit] = bit == 13 || ((neighbours >> bit) & 1u);
  }
  const auto with = foldfree::testing::TopologyOf(block);
  block.Members[13] = false;
  const auto without = foldfree::testing::TopologyOf(block);
  return with[0] == without[0] && with[1] == without[1] && with[2] == without[2];
}

constexpr foldfree::VoxelNeighbourhood All = ((foldfree::VoxelNeighbourhood{ 1 } << 27) - 1) & ~(1u << 13);

TEST(SimplePoint, KnownCases)
{
  using foldfree::NeighbourBit;
  // An isolated voxel, an interior voxel, the end of a line, the middle of a line, a voxel on a flat face.
  EXPECT_FALSE(foldfree::IsSimple26(0));
  EXPECT_FALSE(foldfree::IsSimple26(All));
  EXPECT_TRUE(foldfree::IsSimple26(NeighbourBit(1, 0, 0)));
  EXPECT_FALSE(foldfree::IsSimple26(NeighbourBit(1, 0, 0) | NeighbourBit(-1, 0, 0)));
  foldfree::VoxelNeighbourhood lowerHalf = 0;
  for (int dx = -1; dx <= 1; ++dx)
  {
    for (int dy = -1; dy <= 1; ++dy)
    {
      lowerHalf |= NeighbourBit(dx, dy, -1);
    }
  }
  EXPECT_TRUE(foldfree::IsSimple26(lowerHalf));
  EXPECT_EQ(foldfree::ObjectTopologicalNumber26(NeighbourBit(1, 1, 1) | NeighbourBit(-1, -1, -1)), 2);
  EXPECT_EQ(foldfree::BackgroundTopologicalNumber6(All), 0);
  // Two voxels meeting at a corner only: one 26-component, but under (6, 26) two.
  EXPECT_TRUE(foldfree::IsSimple26(NeighbourBit(1, 1, 1)));
  EXPECT_FALSE(foldfree::IsSimple6(NeighbourBit(1, 1, 1)));
  EXPECT_TRUE(foldfree::IsSimple6(NeighbourBit(0, 0, 1)));
}

TEST(SimplePoint, MatchesTheDefinitionOnRandomNeighbourhoods)
{
  std::mt19937 random(26);
  int simple = 0;
  for (int trial = 0; trial < 60000; ++trial)
  {
    // Densities from sparse to nearly full, so that lines, plates, tunnels and cavities all occur.
    std::bernoulli_distribution member(0.05 + 0.9 * (trial % 19) / 18.0);
    foldfree::VoxelNeighbourhood neighbours = 0;
    for (int bit = 0; bit < 27; ++bit)
    {
      if (bit != 13 && member(random))
      {
        neighbours |= 1u << bit;
      }
    }
    const bool expected = SimpleByDefinition(neighbours);
    ASSERT_EQ(foldfree::IsSimple26(neighbours), expected) << "neighbourhood 0x" << std::hex << neighbours;
    simple += expected ? 1 : 0;
  }
  // Both answers are common: the check is not one-sided.
  EXPECT_GT(simple, 5000);
  EXPECT_LT(simple, 55000);
}

TEST(SimplePoint, DualPairIsTheComplementsAnswer)
{
  std::mt19937 random(6);
  std::uniform_int_distribution<foldfree::VoxelNeighbourhood> any(0, All);
  for (int trial = 0; trial < 20000; ++trial)
  {
    const foldfree::VoxelNeighbourhood neighbours = any(random) & All;
    EXPECT_EQ(foldfree::IsSimple6(neighbours), foldfree::IsSimple26(~neighbours & All));
  }
}

} // namespace
