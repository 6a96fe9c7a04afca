#include "ffDigitalDiffeomorphism.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <memory>
#include <stdexcept>

namespace foldfree
{
namespace
{
// Position of sample `row` after the step: positions + delta * displacement.
template <unsigned int VDimension>
struct MovedPositions
{
  const double * Positions;
  const double * Displacement;
  double Delta;

  void
  operator()(Eigen::Index row, double (&q)[VDimension]) const
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      q[d] = Positions[row * VDimension + d] + (Displacement ? Delta * Displacement[row * VDimension + d] : 0.0);
    }
  }
};

inline double
Determinant3(const double (&a)[3], const double (&b)[3], const double (&c)[3])
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1]) + c[0] * (a[1] * b[2] - a[2] * b[1]);
}

inline void
Difference(const double (&a)[3], const double (&b)[3], double (&out)[3])
{
  for (int d = 0; d < 3; ++d)
  {
    out[d] = a[d] - b[d];
  }
}

bool
VoxelFolds3D(const SampleGrid<3> & grid, const MovedPositions<3> & at, Eigen::Index i, Eigen::Index j, Eigen::Index k)
{
  const auto & n = grid.Size;
  const auto row = [&n](Eigen::Index a, Eigen::Index b, Eigen::Index c) { return a + n[0] * (b + n[1] * c); };
  const Eigen::Index index[3] = { i, j, k };
  double centre[3];
  at(row(i, j, k), centre);
  // Forward and backward differences along each axis (the corner stencils' columns).
  double difference[2][3][3] = {};
  bool available[2][3];
  for (int axis = 0; axis < 3; ++axis)
  {
    for (int side = 0; side < 2; ++side)
    {
      const Eigen::Index neighbourIndex = index[axis] + (side == 0 ? 1 : -1);
      available[side][axis] = neighbourIndex >= 0 && neighbourIndex < n[axis];
      if (!available[side][axis])
      {
        continue;
      }
      Eigen::Index neighbour[3] = { i, j, k };
      neighbour[axis] = neighbourIndex;
      double q[3];
      at(row(neighbour[0], neighbour[1], neighbour[2]), q);
      if (side == 0)
      {
        Difference(q, centre, difference[side][axis]);
      }
      else
      {
        Difference(centre, q, difference[side][axis]);
      }
    }
  }
  for (int s0 = 0; s0 < 2; ++s0)
  {
    for (int s1 = 0; s1 < 2; ++s1)
    {
      for (int s2 = 0; s2 < 2; ++s2)
      {
        if (available[s0][0] && available[s1][1] && available[s2][2] &&
            !(grid.OrientationSign * Determinant3(difference[s0][0], difference[s1][1], difference[s2][2]) > 0.0))
        {
          return true;
        }
      }
    }
  }
  // The central tetrahedra, offsets ordered so that det(O) = +2 for both: they share the corner stencils' sign.
  constexpr Eigen::Index centralOffsets[2][3][3] = { { { -1, -1, 0 }, { -1, 0, -1 }, { 0, -1, -1 } },
                                                     { { 1, 1, 0 }, { 0, 1, 1 }, { 1, 0, 1 } } };
  for (int tetrahedron = 0; tetrahedron < 2; ++tetrahedron)
  {
    const Eigen::Index(&o)[3][3] = centralOffsets[tetrahedron];
    const Eigen::Index sign = tetrahedron == 0 ? -1 : 1;
    bool inside = true;
    for (int axis = 0; axis < 3; ++axis)
    {
      inside = inside && index[axis] + sign >= 0 && index[axis] + sign < n[axis];
    }
    if (!inside)
    {
      continue;
    }
    double columns[3][3];
    for (int c = 0; c < 3; ++c)
    {
      double q[3];
      at(row(i + o[c][0], j + o[c][1], k + o[c][2]), q);
      Difference(q, centre, columns[c]);
    }
    if (!(grid.OrientationSign * Determinant3(columns[0], columns[1], columns[2]) > 0.0))
    {
      return true;
    }
  }
  return false;
}

bool
VoxelFolds2D(const SampleGrid<2> & grid, const MovedPositions<2> & at, Eigen::Index i, Eigen::Index j)
{
  const auto & n = grid.Size;
  const Eigen::Index index[2] = { i, j };
  double centre[2];
  at(i + n[0] * j, centre);
  double difference[2][2][2] = {};
  bool available[2][2];
  for (int axis = 0; axis < 2; ++axis)
  {
    for (int side = 0; side < 2; ++side)
    {
      const Eigen::Index neighbourIndex = index[axis] + (side == 0 ? 1 : -1);
      available[side][axis] = neighbourIndex >= 0 && neighbourIndex < n[axis];
      if (!available[side][axis])
      {
        continue;
      }
      Eigen::Index neighbour[2] = { i, j };
      neighbour[axis] = neighbourIndex;
      double q[2];
      at(neighbour[0] + n[0] * neighbour[1], q);
      for (int d = 0; d < 2; ++d)
      {
        difference[side][axis][d] = side == 0 ? q[d] - centre[d] : centre[d] - q[d];
      }
    }
  }
  for (int s0 = 0; s0 < 2; ++s0)
  {
    for (int s1 = 0; s1 < 2; ++s1)
    {
      if (available[s0][0] && available[s1][1])
      {
        const double(&a)[2] = difference[s0][0];
        const double(&b)[2] = difference[s1][1];
        if (!(grid.OrientationSign * (a[0] * b[1] - a[1] * b[0]) > 0.0))
        {
          return true;
        }
      }
    }
  }
  return false;
}
} // namespace

template <unsigned int VDimension>
Eigen::Index
CountDigitallyFoldedVoxels(const SampleGrid<VDimension> & grid,
                           const PointMatrixRef & positions,
                           const PointMatrixRef * displacement,
                           double delta,
                           Eigen::Index limit)
{
  Eigen::Index count = 1;
  for (Eigen::Index n : grid.Size)
  {
    count *= n;
  }
  if (positions.rows() < count || positions.cols() != Eigen::Index(VDimension) ||
      (displacement && (displacement->rows() < count || displacement->cols() != Eigen::Index(VDimension))))
  {
    throw std::invalid_argument("CountDigitallyFoldedVoxels: the positions do not cover the grid");
  }
  const MovedPositions<VDimension> at{ positions.data(), displacement ? displacement->data() : nullptr, delta };
  const Eigen::Index slices = grid.Size[VDimension - 1];
  std::atomic<Eigen::Index> found{ 0 };
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, slices),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      for (Eigen::Index last = range.begin(); last < range.end() && found.load() < limit; ++last)
                      {
                        Eigen::Index local = 0;
                        if constexpr (VDimension == 3)
                        {
                          for (Eigen::Index j = 0; j < grid.Size[1]; ++j)
                          {
                            for (Eigen::Index i = 0; i < grid.Size[0]; ++i)
                            {
                              local += VoxelFolds3D(grid, at, i, j, last);
                            }
                          }
                        }
                        else
                        {
                          for (Eigen::Index i = 0; i < grid.Size[0]; ++i)
                          {
                            local += VoxelFolds2D(grid, at, i, last);
                          }
                        }
                        found += local;
                      }
                    });
  return std::min(found.load(), limit);
}

template <unsigned int VDimension>
std::function<double(double, const PointMatrixRef &, const PointMatrixRef &)>
DigitalDiffeomorphismStepLimiter(const SampleGrid<VDimension> & grid,
                                 double smallestFraction,
                                 DigitalDiffeomorphismStepStatistics * statistics)
{
  // Folded voxels of the current positions: 0 for the identity grid; a step may not add to them.
  auto currentFolds = std::make_shared<Eigen::Index>(0);
  return [grid, smallestFraction, statistics, currentFolds](
           double proposed, const PointMatrixRef & positions, const PointMatrixRef & displacement)
  {
    for (double delta = proposed; delta >= smallestFraction * proposed; delta *= 0.5)
    {
      const Eigen::Index folds =
        CountDigitallyFoldedVoxels<VDimension>(grid, positions, &displacement, delta, *currentFolds + 1);
      if (folds <= *currentFolds)
      {
        *currentFolds = folds;
        if (statistics)
        {
          statistics->FoldedVoxels = folds;
        }
        return delta;
      }
      if (statistics)
      {
        ++statistics->Halvings;
      }
    }
    // No step of at least smallestFraction keeps the grid as it is (seen on Colin27 at a landmark voxel with the
    // biharmonic kernel, when two landmarks swap): take the step the smooth bound allows, so that the iteration
    // still converges with det J > 0 at every voxel centre, and count it.
    *currentFolds = CountDigitallyFoldedVoxels<VDimension>(grid, positions, &displacement, proposed);
    if (statistics)
    {
      ++statistics->UnconstrainedSteps;
      statistics->FoldedVoxels = *currentFolds;
    }
    return proposed;
  };
}

template Eigen::Index
CountDigitallyFoldedVoxels<2>(const SampleGrid<2> &,
                              const PointMatrixRef &,
                              const PointMatrixRef *,
                              double,
                              Eigen::Index);
template Eigen::Index
CountDigitallyFoldedVoxels<3>(const SampleGrid<3> &,
                              const PointMatrixRef &,
                              const PointMatrixRef *,
                              double,
                              Eigen::Index);
template std::function<double(double, const PointMatrixRef &, const PointMatrixRef &)>
DigitalDiffeomorphismStepLimiter<2>(const SampleGrid<2> &, double, DigitalDiffeomorphismStepStatistics *);
template std::function<double(double, const PointMatrixRef &, const PointMatrixRef &)>
DigitalDiffeomorphismStepLimiter<3>(const SampleGrid<3> &, double, DigitalDiffeomorphismStepStatistics *);

} // namespace foldfree
