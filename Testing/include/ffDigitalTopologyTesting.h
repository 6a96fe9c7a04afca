#pragma once
// Digital topology measured by brute force, for tests of code that must preserve it (simple points, relabelling):
// connected components under 6- or 26-adjacency and the Euler characteristic of the union of closed unit cubes, on a
// grid padded with one layer of voxels outside the set. Shares nothing with the library's characterisations.
#include <algorithm>
#include <array>
#include <cstdlib>
#include <functional>
#include <vector>

namespace foldfree::testing
{

/** A grid of flags, first index fastest, with its size. */
struct VoxelSet
{
  std::array<int, 3> Size{ { 0, 0, 0 } };
  std::vector<bool> Members;

  bool
  At(int x, int y, int z) const
  {
    return x >= 0 && y >= 0 && z >= 0 && x < Size[0] && y < Size[1] && z < Size[2] &&
           Members[std::size_t(x) + std::size_t(Size[0]) * (std::size_t(y) + std::size_t(Size[1]) * std::size_t(z))];
  }
};

/** Components of the voxels where `member` is `value`, in the grid grown by one voxel on every side (the outside
 * counts as not a member), under 26-adjacency (`faceOnly` false) or 6-adjacency. */
inline int
CountComponents(const VoxelSet & set, bool value, bool faceOnly)
{
  const int nx = set.Size[0] + 2;
  const int ny = set.Size[1] + 2;
  const int nz = set.Size[2] + 2;
  auto is = [&](int x, int y, int z) { return set.At(x - 1, y - 1, z - 1) == value; };
  std::vector<bool> seen(std::size_t(nx) * ny * nz, false);
  auto index = [&](int x, int y, int z)
  { return std::size_t(x) + std::size_t(nx) * (std::size_t(y) + std::size_t(ny) * z); };
  int components = 0;
  for (int z = 0; z < nz; ++z)
  {
    for (int y = 0; y < ny; ++y)
    {
      for (int x = 0; x < nx; ++x)
      {
        if (!is(x, y, z) || seen[index(x, y, z)])
        {
          continue;
        }
        ++components;
        std::vector<std::array<int, 3>> stack{ { { x, y, z } } };
        seen[index(x, y, z)] = true;
        while (!stack.empty())
        {
          const auto [a, b, c] = stack.back();
          stack.pop_back();
          for (int dz = -1; dz <= 1; ++dz)
          {
            for (int dy = -1; dy <= 1; ++dy)
            {
              for (int dx = -1; dx <= 1; ++dx)
              {
                const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
                const int p = a + dx;
                const int q = b + dy;
                const int r = c + dz;
                if (steps == 0 || (faceOnly && steps != 1) || p < 0 || q < 0 || r < 0 || p >= nx || q >= ny ||
                    r >= nz || !is(p, q, r) || seen[index(p, q, r)])
                {
                  continue;
                }
                seen[index(p, q, r)] = true;
                stack.push_back({ { p, q, r } });
              }
            }
          }
        }
      }
    }
  }
  return components;
}

/** V - E + F - C of the union of the closed unit cubes of the members (the topology of the set under 26-adjacency). */
inline int
EulerCharacteristic(const VoxelSet & set)
{
  const int mx = set.Size[0] + 1;
  const int my = set.Size[1] + 1;
  const int mz = set.Size[2] + 1;
  auto point = [&](int x, int y, int z)
  { return std::size_t(x) + std::size_t(mx) * (std::size_t(y) + std::size_t(my) * z); };
  const std::size_t points = std::size_t(mx) * my * mz;
  std::vector<bool> vertex(points), edge(3 * points), face(3 * points);
  int cubes = 0;
  for (int z = 0; z < set.Size[2]; ++z)
  {
    for (int y = 0; y < set.Size[1]; ++y)
    {
      for (int x = 0; x < set.Size[0]; ++x)
      {
        if (!set.At(x, y, z))
        {
          continue;
        }
        ++cubes;
        for (int c = 0; c < 8; ++c)
        {
          vertex[point(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1))] = true;
        }
        for (int a = 0; a < 3; ++a)
        {
          for (int u = 0; u < 2; ++u)
          {
            for (int w = 0; w < 2; ++w)
            {
              int p[3] = { x, y, z };
              p[(a + 1) % 3] += u;
              p[(a + 2) % 3] += w;
              edge[3 * point(p[0], p[1], p[2]) + std::size_t(a)] = true;
            }
            int q[3] = { x, y, z };
            q[a] += u;
            face[3 * point(q[0], q[1], q[2]) + std::size_t(a)] = true;
          }
        }
      }
    }
  }
  auto count = [](const std::vector<bool> & marks) { return int(std::count(marks.begin(), marks.end(), true)); };
  return count(vertex) - count(edge) + count(face) - cubes;
}

/** Components (26), cavities and outside (complement's 6-components), Euler characteristic; and the dual pair's
 * components (6) and complement components (26). */
inline std::array<int, 5>
TopologyOf(const VoxelSet & set)
{
  return { CountComponents(set, true, false),
           CountComponents(set, false, true),
           EulerCharacteristic(set),
           CountComponents(set, true, true),
           CountComponents(set, false, false) };
}

} // namespace foldfree::testing
