#include "ffTopologyPreservingRelabel.h"

#include "ffSimplePoint.h"

#include <stdexcept>
#include <string>

namespace foldfree
{

namespace
{

/** The neighbourhood mask of `label` around voxel (x, y, z). */
VoxelNeighbourhood
MaskOf(const std::array<int, 3> & size,
       const std::vector<std::int32_t> & labels,
       int x,
       int y,
       int z,
       std::int32_t label,
       std::int32_t outsideLabel)
{
  VoxelNeighbourhood mask = 0;
  for (int dz = -1; dz <= 1; ++dz)
  {
    for (int dy = -1; dy <= 1; ++dy)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        const int a = x + dx;
        const int b = y + dy;
        const int c = z + dz;
        const bool inside = a >= 0 && b >= 0 && c >= 0 && a < size[0] && b < size[1] && c < size[2];
        const std::int32_t value =
          inside ? labels[std::size_t(a) + std::size_t(size[0]) * (std::size_t(b) + std::size_t(size[1]) * c)]
                 : outsideLabel;
        if (value == label)
        {
          mask |= NeighbourBit(dx, dy, dz);
        }
      }
    }
  }
  return mask & ~NeighbourBit(0, 0, 0);
}

bool
SimpleUnderBothPairs(VoxelNeighbourhood mask)
{
  return IsSimple26(mask) && IsSimple6(mask);
}

} // namespace

RelabelResult
RelabelTowards(const std::array<int, 3> & size,
               const std::vector<std::int32_t> & start,
               const std::vector<std::int32_t> & target,
               std::int32_t outsideLabel,
               unsigned int maximumSweeps)
{
  const std::size_t count = std::size_t(size[0]) * std::size_t(size[1]) * std::size_t(size[2]);
  if (size[0] <= 0 || size[1] <= 0 || size[2] <= 0 || start.size() != count || target.size() != count)
  {
    throw std::invalid_argument("RelabelTowards: " + std::to_string(start.size()) + " start and " +
                                std::to_string(target.size()) + " target labels for a grid of " +
                                std::to_string(count) + " voxels");
  }
  RelabelResult result;
  result.Labels = start;
  std::vector<std::int32_t> & labels = result.Labels;
  bool changed = true;
  while (changed && result.Sweeps < maximumSweeps)
  {
    changed = false;
    ++result.Sweeps;
    std::size_t k = 0;
    for (int z = 0; z < size[2]; ++z)
    {
      for (int y = 0; y < size[1]; ++y)
      {
        for (int x = 0; x < size[0]; ++x, ++k)
        {
          const std::int32_t from = labels[k];
          const std::int32_t to = target[k];
          // Leaving `from` must keep its topology, and joining `to` keep `to`'s: the voxel is simple for both sets
          // (a voxel simple for a set is simple for adding it to, or taking it from, that set). Other labels do not
          // change, nor do their complements.
          if (from != to && SimpleUnderBothPairs(MaskOf(size, labels, x, y, z, from, outsideLabel)) &&
              SimpleUnderBothPairs(MaskOf(size, labels, x, y, z, to, outsideLabel)))
          {
            labels[k] = to;
            changed = true;
          }
        }
      }
    }
  }
  for (std::size_t k = 0; k < count; ++k)
  {
    result.Changed += labels[k] != start[k] ? 1 : 0;
    result.DifferentFromTarget += labels[k] != target[k] ? 1 : 0;
  }
  return result;
}

} // namespace foldfree
