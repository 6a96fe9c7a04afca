#pragma once
// Simple points of 3-D digital topology: a voxel whose joining or leaving a set of voxels changes the topology of
// neither the set nor its complement (components, cavities, tunnels). The building block of topology-preserving
// label resampling (a labelling may move towards a target only through simple-point changes).
#include <cstdint>

namespace foldfree
{

/** The 26 neighbours of a voxel as bits: bit (dx + 1) + 3 (dy + 1) + 9 (dz + 1), for dx, dy, dz in {-1, 0, 1}, is set
 * when that neighbour is in the set. Bit 13 (the voxel itself) is ignored. */
using VoxelNeighbourhood = std::uint32_t;

/** The bit of neighbour (dx, dy, dz). */
constexpr VoxelNeighbourhood
NeighbourBit(int dx, int dy, int dz)
{
  return VoxelNeighbourhood{ 1 } << ((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1));
}

/** T26(x, X): the number of 26-connected components of the set's voxels among the 26 neighbours (Bertrand &
 * Malandain 1994, with the set 26-connected). */
int
ObjectTopologicalNumber26(VoxelNeighbourhood set);

/** T6(x, complement): the number of 6-connected components, within the 18-neighbourhood, of the complement's voxels
 * there that are 6-adjacent to the voxel (the complement 6-connected). */
int
BackgroundTopologicalNumber6(VoxelNeighbourhood set);

/** True when the voxel is simple for a 26-connected set with a 6-connected complement: T26 = 1 and T6 = 1 (Bertrand &
 * Malandain 1994, Theorem 1). */
bool
IsSimple26(VoxelNeighbourhood set);

/** The dual pair, a 6-connected set with a 26-connected complement: the voxel is simple for the set exactly when it
 * is simple for the complement under (26, 6). */
bool
IsSimple6(VoxelNeighbourhood set);

} // namespace foldfree
