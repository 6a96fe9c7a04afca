#pragma once
// Moving a labelling towards a target one voxel at a time, through changes that keep every label's digital topology:
// the core of topology-preserving label resampling (a warped label map that keeps each region's number of components,
// cavities and tunnels, which nearest-neighbour resampling does not).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace foldfree
{

/** \class RelabelResult
 * \brief The labelling reached, and how far from the target it stayed.
 */
struct RelabelResult
{
  std::vector<std::int32_t> Labels;
  /** Voxels changed from the start, and voxels left differing from the target (each change there would have changed
   * a label's topology). */
  std::size_t Changed{ 0 };
  std::size_t DifferentFromTarget{ 0 };
  unsigned int Sweeps{ 0 };
};

/** Starting from `start` (the labels of a grid of `size`, first index fastest), changes voxels to their `target`
 * label in raster sweeps, a change only when the voxel is simple for the label it leaves and for the label it joins
 * under both connectivity pairs, (26, 6) and (6, 26): every label, the background included, then keeps the topology
 * `start` has under either pair. Voxels outside the grid count as `outsideLabel`. Stops when a sweep changes nothing
 * or after `maximumSweeps`. Throws std::invalid_argument for sizes that do not match. */
RelabelResult
RelabelTowards(const std::array<int, 3> & size,
               const std::vector<std::int32_t> & start,
               const std::vector<std::int32_t> & target,
               std::int32_t outsideLabel = 0,
               unsigned int maximumSweeps = 1000);

} // namespace foldfree
