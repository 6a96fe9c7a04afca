#include "ffSimplePoint.h"

#include <array>
#include <cstdlib>

namespace foldfree
{

namespace
{

constexpr int Centre = 13;

struct Offset
{
  int X;
  int Y;
  int Z;
};

constexpr Offset
OffsetOf(int bit)
{
  return { bit % 3 - 1, (bit / 3) % 3 - 1, bit / 9 - 1 };
}

/** Components of the neighbours in `members` (bits) under an adjacency, by a flood fill over the 27 positions. */
template <typename TAdjacent>
int
CountComponents(VoxelNeighbourhood members, TAdjacent adjacent, VoxelNeighbourhood mustTouch = ~VoxelNeighbourhood{ 0 })
{
  int components = 0;
  VoxelNeighbourhood unseen = members & ~(VoxelNeighbourhood{ 1 } << Centre);
  while (unseen != 0)
  {
    const int seed = __builtin_ctz(unseen);
    std::array<int, 27> stack{};
    int top = 0;
    stack[std::size_t(top++)] = seed;
    unseen &= ~(VoxelNeighbourhood{ 1 } << seed);
    bool touches = false;
    while (top > 0)
    {
      const int bit = stack[std::size_t(--top)];
      touches = touches || ((mustTouch >> bit) & 1u);
      for (VoxelNeighbourhood rest = unseen; rest != 0; rest &= rest - 1)
      {
        const int other = __builtin_ctz(rest);
        if (adjacent(OffsetOf(bit), OffsetOf(other)))
        {
          unseen &= ~(VoxelNeighbourhood{ 1 } << other);
          stack[std::size_t(top++)] = other;
        }
      }
    }
    components += touches ? 1 : 0;
  }
  return components;
}

constexpr VoxelNeighbourhood
NeighbourhoodMask(int maximumCityBlock)
{
  VoxelNeighbourhood mask = 0;
  for (int bit = 0; bit < 27; ++bit)
  {
    const Offset o = OffsetOf(bit);
    const int cityBlock = (o.X < 0 ? -o.X : o.X) + (o.Y < 0 ? -o.Y : o.Y) + (o.Z < 0 ? -o.Z : o.Z);
    if (bit != Centre && cityBlock <= maximumCityBlock)
    {
      mask |= VoxelNeighbourhood{ 1 } << bit;
    }
  }
  return mask;
}

constexpr VoxelNeighbourhood N26 = NeighbourhoodMask(3);
constexpr VoxelNeighbourhood N18 = NeighbourhoodMask(2);
constexpr VoxelNeighbourhood N6 = NeighbourhoodMask(1);

bool
Adjacent26(Offset a, Offset b)
{
  return std::abs(a.X - b.X) <= 1 && std::abs(a.Y - b.Y) <= 1 && std::abs(a.Z - b.Z) <= 1;
}

bool
Adjacent6(Offset a, Offset b)
{
  return std::abs(a.X - b.X) + std::abs(a.Y - b.Y) + std::abs(a.Z - b.Z) == 1;
}

} // namespace

int
ObjectTopologicalNumber26(VoxelNeighbourhood set)
{
  return CountComponents(set & N26, Adjacent26);
}

int
BackgroundTopologicalNumber6(VoxelNeighbourhood set)
{
  return CountComponents(~set & N18, Adjacent6, N6);
}

bool
IsSimple26(VoxelNeighbourhood set)
{
  return ObjectTopologicalNumber26(set) == 1 && BackgroundTopologicalNumber6(set) == 1;
}

bool
IsSimple6(VoxelNeighbourhood set)
{
  return IsSimple26(~set & N26);
}

} // namespace foldfree
