// Simple points against the definition, not the characterisation: the 3x3x3 neighbourhood is placed in a 5x5x5 box
// of complement, and a voxel is simple when taking it out of the set leaves the set's number of 26-components, the
// complement's number of 6-components and the Euler characteristic of the union of the set's closed unit cubes (which
// has the topology of the 26-connected set) all unchanged (Kong & Rosenfeld 1989: together they fix the numbers of
// components, cavities and tunnels). Nothing here shares code with ffSimplePoint.cxx.
#include "ffSimplePoint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

namespace
{

constexpr int N = 5;

using Box = std::array<bool, N * N * N>;

int
At(int x, int y, int z)
{
  return x + N * (y + N * z);
}

int
Components(const Box & box, bool value, bool faceOnly)
{
  std::array<bool, N * N * N> seen{};
  int components = 0;
  for (int start = 0; start < N * N * N; ++start)
  {
    if (box[std::size_t(start)] != value || seen[std::size_t(start)])
    {
      continue;
    }
    ++components;
    std::vector<int> stack{ start };
    seen[std::size_t(start)] = true;
    while (!stack.empty())
    {
      const int v = stack.back();
      stack.pop_back();
      const int x = v % N;
      const int y = (v / N) % N;
      const int z = v / (N * N);
      for (int dz = -1; dz <= 1; ++dz)
      {
        for (int dy = -1; dy <= 1; ++dy)
        {
          for (int dx = -1; dx <= 1; ++dx)
          {
            const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if (steps == 0 || (faceOnly && steps != 1))
            {
              continue;
            }
            const int a = x + dx;
            const int b = y + dy;
            const int c = z + dz;
            if (a < 0 || b < 0 || c < 0 || a >= N || b >= N || c >= N)
            {
              continue;
            }
            const int w = At(a, b, c);
            if (box[std::size_t(w)] == value && !seen[std::size_t(w)])
            {
              seen[std::size_t(w)] = true;
              stack.push_back(w);
            }
          }
        }
      }
    }
  }
  return components;
}

/** V - E + F - C of the union of the closed unit cubes of the set's voxels (lattice points 0..N). */
int
EulerCharacteristic(const Box & box)
{
  constexpr int M = N + 1;
  std::vector<bool> vertex(M * M * M), face(3 * M * M * M), edge(3 * M * M * M);
  int cubes = 0;
  for (int z = 0; z < N; ++z)
  {
    for (int y = 0; y < N; ++y)
    {
      for (int x = 0; x < N; ++x)
      {
        if (!box[std::size_t(At(x, y, z))])
        {
          continue;
        }
        ++cubes;
        for (int c = 0; c < 8; ++c)
        {
          vertex[std::size_t((x + (c & 1)) + M * ((y + ((c >> 1) & 1)) + M * (z + ((c >> 2) & 1))))] = true;
        }
        // Edges along axis a start at a corner whose a-coordinate is the cube's; faces normal to a likewise.
        for (int a = 0; a < 3; ++a)
        {
          for (int u = 0; u < 2; ++u)
          {
            for (int w = 0; w < 2; ++w)
            {
              int p[3] = { x, y, z };
              p[(a + 1) % 3] += u;
              p[(a + 2) % 3] += w;
              edge[std::size_t(a + 3 * (p[0] + M * (p[1] + M * p[2])))] = true;
            }
            int q[3] = { x, y, z };
            q[a] += u;
            face[std::size_t(a + 3 * (q[0] + M * (q[1] + M * q[2])))] = true;
          }
        }
      }
    }
  }
  auto count = [](const std::vector<bool> & marks) { return int(std::count(marks.begin(), marks.end(), true)); };
  return count(vertex) - count(edge) + count(face) - cubes;
}

/** Simple by the definition: the set's 26-components, the complement's 6-components and the Euler characteristic are
 * the same with and without the centre voxel. */
bool
SimpleByDefinition(foldfree::VoxelNeighbourhood neighbours)
{
  Box box{};
  for (int bit = 0; bit < 27; ++bit)
  {
    box[std::size_t(At(bit % 3 + 1, (bit / 3) % 3 + 1, bit / 9 + 1))] = bit == 13 || ((neighbours >> bit) & 1u);
  }
  const int components = Components(box, true, false);
  const int background = Components(box, false, true);
  const int euler = EulerCharacteristic(box);
  box[std::size_t(At(2, 2, 2))] = false;
  return Components(box, true, false) == components && Components(box, false, true) == background &&
         EulerCharacteristic(box) == euler;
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
