#pragma once

// Fold counts of a map sampled on a regular grid, written for the tests from the definitions alone: it shares no
// code with the solver or with ffDigitalDiffeomorphism (its own loops, determinants and stencil tables), so a bound
// that the solver gets wrong cannot be hidden by the same mistake here.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace foldfree::testing
{

struct IndependentFoldCount
{
  /** Voxels whose central-difference (one-sided at the border) Jacobian has det <= 0. */
  std::size_t CentralDifference{ 0 };
  /** Voxels with some stencil of Liu et al. (2024) of det <= 0: 2^n corners, and in 3-D the two central tetrahedra. */
  std::size_t Strict{ 0 };
  double MinimumCentralDifference{ 1e300 };
  double MaximumCentralDifference{ -1e300 };
};

/** `mapped` holds the images of the grid points, row i + n0 (j + n1 k), of a grid with positive orientation. */
template <int VDimension>
IndependentFoldCount
CountFoldsIndependently(const Eigen::MatrixXd & mapped, const std::array<int, VDimension> & size)
{
  IndependentFoldCount count;
  const auto row = [&size](const std::array<int, VDimension> & i)
  {
    long r = 0;
    long stride = 1;
    for (int d = 0; d < VDimension; ++d)
    {
      r += stride * i[d];
      stride *= size[d];
    }
    return r;
  };
  const auto determinant = [](const std::array<Eigen::VectorXd, VDimension> & c)
  {
    Eigen::Matrix<double, VDimension, VDimension> m;
    for (int k = 0; k < VDimension; ++k)
    {
      m.col(k) = c[k];
    }
    return m.determinant();
  };
  long total = 1;
  for (int d = 0; d < VDimension; ++d)
  {
    total *= size[d];
  }
  for (long linear = 0; linear < total; ++linear)
  {
    std::array<int, VDimension> i{};
    long rest = linear;
    for (int d = 0; d < VDimension; ++d)
    {
      i[d] = int(rest % size[d]);
      rest /= size[d];
    }
    const Eigen::VectorXd x = mapped.row(row(i)).transpose();
    const auto at = [&](std::array<int, VDimension> j, int axis, int offset, bool & inside)
    {
      j[axis] += offset;
      inside = j[axis] >= 0 && j[axis] < size[axis];
      return inside ? Eigen::VectorXd(mapped.row(row(j)).transpose()) : x;
    };
    // Central differences (one-sided at the border), per unit index step.
    std::array<Eigen::VectorXd, VDimension> central;
    std::array<Eigen::VectorXd, VDimension> forward;
    std::array<Eigen::VectorXd, VDimension> backward;
    std::array<bool, VDimension> hasForward{};
    std::array<bool, VDimension> hasBackward{};
    for (int d = 0; d < VDimension; ++d)
    {
      bool inside = false;
      const Eigen::VectorXd plus = at(i, d, 1, inside);
      hasForward[d] = inside;
      const Eigen::VectorXd minus = at(i, d, -1, inside);
      hasBackward[d] = inside;
      forward[d] = plus - x;
      backward[d] = x - minus;
      const double steps = double(hasForward[d]) + double(hasBackward[d]);
      central[d] = steps > 0 ? Eigen::VectorXd((plus - minus) / steps) : Eigen::VectorXd::Zero(VDimension);
    }
    const double cd = determinant(central);
    count.MinimumCentralDifference = std::min(count.MinimumCentralDifference, cd);
    count.MaximumCentralDifference = std::max(count.MaximumCentralDifference, cd);
    count.CentralDifference += cd <= 0.0;
    bool folded = false;
    for (int corner = 0; corner < (1 << VDimension) && !folded; ++corner)
    {
      std::array<Eigen::VectorXd, VDimension> columns;
      bool available = true;
      for (int d = 0; d < VDimension; ++d)
      {
        const bool useForward = (corner >> d) & 1;
        available = available && (useForward ? hasForward[d] : hasBackward[d]);
        columns[d] = useForward ? forward[d] : backward[d];
      }
      folded = available && determinant(columns) <= 0.0;
    }
    if constexpr (VDimension == 3)
    {
      // The central tetrahedra of the two 5-tetrahedra splits of the voxel cubes: edges to x + o for
      // o in {(-1,-1,0), (-1,0,-1), (0,-1,-1)} and {(1,1,0), (0,1,1), (1,0,1)}, both of positive orientation.
      const int offsets[2][3][3] = { { { -1, -1, 0 }, { -1, 0, -1 }, { 0, -1, -1 } },
                                     { { 1, 1, 0 }, { 0, 1, 1 }, { 1, 0, 1 } } };
      for (int t = 0; t < 2 && !folded; ++t)
      {
        std::array<Eigen::VectorXd, 3> columns;
        bool inside = true;
        for (int c = 0; c < 3; ++c)
        {
          std::array<int, 3> j = i;
          for (int d = 0; d < 3; ++d)
          {
            j[d] += offsets[t][c][d];
            inside = inside && j[d] >= 0 && j[d] < size[d];
          }
          columns[c] = inside ? Eigen::VectorXd(mapped.row(row(j)).transpose() - x) : x;
        }
        folded = inside && determinant(columns) <= 0.0;
      }
    }
    count.Strict += folded;
  }
  return count;
}

} // namespace foldfree::testing
