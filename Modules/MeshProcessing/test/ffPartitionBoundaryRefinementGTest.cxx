#include "ffPartitionBoundaryRefinement.h"
#include "ffInputError.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace
{
using foldfree::FaceDualGraph;
using foldfree::InputError;
using foldfree::PointMatrix;
using foldfree::RefineRegionBoundary;
using foldfree::RegionBoundaryEdgeCount;
using foldfree::RegionBoundaryLength;
using foldfree::TriangleMatrix;

/** Unit square in the z = 0 plane, n x n cells, each split along its (i, j)-(i+1, j+1) diagonal. */
struct Grid
{
  int N{ 0 };
  PointMatrix<3> Vertices;
  TriangleMatrix Triangles;
  Eigen::MatrixX2d Centroids;
};

Grid
MakeGrid(int n)
{
  Grid grid;
  grid.N = n;
  grid.Vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
  {
    for (int i = 0; i <= n; ++i)
    {
      grid.Vertices.row(j * (n + 1) + i) << static_cast<double>(i) / n, static_cast<double>(j) / n, 0.0;
    }
  }
  grid.Triangles.resize(2 * n * n, 3);
  int t = 0;
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const int v00 = j * (n + 1) + i;
      const int v10 = v00 + 1;
      const int v01 = v00 + n + 1;
      const int v11 = v01 + 1;
      grid.Triangles.row(t++) << v00, v10, v11;
      grid.Triangles.row(t++) << v00, v11, v01;
    }
  }
  grid.Centroids.resize(grid.Triangles.rows(), 2);
  for (Eigen::Index f = 0; f < grid.Triangles.rows(); ++f)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
    {
      c += grid.Vertices.row(grid.Triangles(f, k)).transpose();
    }
    c /= 3.0;
    grid.Centroids.row(f) << c.x(), c.y();
  }
  return grid;
}

/** The test's own Eq. 6.4 capacity of the A-B cut: sum over pairs of triangles of A and B sharing an edge of
 * |e| exp(-(attribute difference)^2 / sigma^2) (sigma = 0: factor 1). */
double
CutCapacity(const Grid & grid,
            const Eigen::VectorXi & regions,
            const Eigen::VectorXd & attribute,
            int a,
            int b,
            double sigma)
{
  std::map<std::pair<int, int>, std::vector<int>> edgeFaces;
  for (Eigen::Index f = 0; f < grid.Triangles.rows(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int u = grid.Triangles(f, k);
      const int v = grid.Triangles(f, (k + 1) % 3);
      edgeFaces[{ std::min(u, v), std::max(u, v) }].push_back(static_cast<int>(f));
    }
  }
  double capacity = 0.0;
  for (const auto & entry : edgeFaces)
  {
    if (entry.second.size() != 2)
    {
      continue;
    }
    const int f = entry.second[0];
    const int g = entry.second[1];
    if ((regions(f) == a && regions(g) == b) || (regions(f) == b && regions(g) == a))
    {
      const double length = (grid.Vertices.row(entry.first.first) - grid.Vertices.row(entry.first.second)).norm();
      const double d = attribute(f) - attribute(g);
      capacity += length * (sigma > 0.0 ? std::exp(-d * d / (sigma * sigma)) : 1.0);
    }
  }
  return capacity;
}

/** Triangle wave of period p and amplitude 1. */
double
TriangleWave(double y, double p)
{
  const double s = std::fmod(y / p, 1.0);
  return 4.0 * std::abs(s - 0.5) - 1.0;
}

TEST(PartitionBoundaryRefinement, ZigZagBoundaryBecomesStraightAttributeEdge)
{
  const Grid grid = MakeGrid(30);
  const double cell = 1.0 / grid.N;
  const double amplitude = 2.0 * cell;
  const Eigen::Index faceCount = grid.Triangles.rows();
  Eigen::VectorXi regions(faceCount);
  Eigen::VectorXd attribute(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    const double x = grid.Centroids(f, 0);
    const double y = grid.Centroids(f, 1);
    attribute(f) = x < 0.5 ? 1.0 : 2.0;
    regions(f) = x < 0.5 + amplitude * TriangleWave(y, 8.0 * cell) ? 0 : 1;
  }
  const double lengthBefore = RegionBoundaryLength(grid.Vertices, grid.Triangles, regions, 0, 1);
  const int edgesBefore = RegionBoundaryEdgeCount(grid.Triangles, regions, 0, 1);

  const Eigen::VectorXi refined = RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, attribute, 0, 1);
  const double lengthAfter = RegionBoundaryLength(grid.Vertices, grid.Triangles, refined, 0, 1);
  const int edgesAfter = RegionBoundaryEdgeCount(grid.Triangles, refined, 0, 1);
  std::cout << "zig-zag: length " << lengthBefore << " -> " << lengthAfter << " (straight 1), edges " << edgesBefore
            << " -> " << edgesAfter << " (straight " << grid.N << ")\n";

  EXPECT_LT(lengthAfter, lengthBefore);
  EXPECT_NEAR(lengthAfter, 1.0, 0.1);
  EXPECT_LT(edgesAfter, edgesBefore);
  int farFaces = 0;
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    // The zig-zag stays within 2 cells of x = 0.5 and the 4-ring band within 2 more cells of it.
    if (std::abs(grid.Centroids(f, 0) - 0.5) > amplitude + 3.0 * cell)
    {
      ++farFaces;
      EXPECT_EQ(refined(f), regions(f)) << "far face " << f;
    }
  }
  EXPECT_GT(farFaces, faceCount / 2);

  // The same on one FaceDualGraph built for the mesh (what PartitionAndRefine does for all its pairs).
  const FaceDualGraph dual(grid.Triangles, grid.Vertices.rows());
  EXPECT_EQ(RefineRegionBoundary(grid.Vertices, dual, regions, attribute, 0, 1), refined);
  EXPECT_EQ(RegionBoundaryLength(grid.Vertices, dual, refined, 0, 1), lengthAfter);
  EXPECT_EQ(RegionBoundaryEdgeCount(dual, refined, 0, 1), edgesAfter);
}

TEST(FaceDualGraph, TwoTrianglesShareOneEdge)
{
  TriangleMatrix triangles(2, 3);
  triangles << 0, 1, 2, 0, 2, 3;
  const FaceDualGraph dual(triangles, 4);
  ASSERT_EQ(dual.Edges().size(), 1U);
  EXPECT_EQ(dual.Edges()[0].Face0, 0);
  EXPECT_EQ(dual.Edges()[0].Face1, 1);
  EXPECT_EQ(dual.Edges()[0].Vertex0, 0);
  EXPECT_EQ(dual.Edges()[0].Vertex1, 2);
  EXPECT_EQ(dual.Incident()[0], std::vector<int>{ 0 });
  EXPECT_EQ(dual.Incident()[1], std::vector<int>{ 0 });
  EXPECT_EQ(dual.Faces(), 2);
  EXPECT_EQ(dual.VertexEnd(), 4);
  EXPECT_THROW(FaceDualGraph(triangles, 3), InputError);
  PointMatrix<3> three = PointMatrix<3>::Zero(3, 3);
  EXPECT_THROW(RegionBoundaryLength(three, dual, Eigen::VectorXi::Zero(2), 0, 1), InputError);
  TriangleMatrix repeated = triangles;
  repeated(1, 2) = 2;
  EXPECT_THROW(FaceDualGraph{ repeated }, InputError);
}

TEST(PartitionBoundaryRefinement, OffsetBoundaryMovesOntoAttributeEdge)
{
  const Grid grid = MakeGrid(24);
  const double cell = 1.0 / grid.N;
  const Eigen::Index faceCount = grid.Triangles.rows();
  // Two offsets: one cell column (two triangle rings) to either side of the attribute's edge x = 0.5, region ids
  // 3 (left) and 7 (right).
  for (const double offset : { cell, -cell })
  {
    Eigen::VectorXi regions(faceCount);
    Eigen::VectorXd attribute(faceCount);
    for (Eigen::Index f = 0; f < faceCount; ++f)
    {
      const double x = grid.Centroids(f, 0);
      attribute(f) = x < 0.5 ? 0.8 : 1.3;
      regions(f) = x < 0.5 + offset ? 3 : 7;
    }
    const Eigen::VectorXi refined = RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, attribute, 3, 7);
    int bandFaces = 0;
    int agreeing = 0;
    int agreeingBefore = 0;
    for (Eigen::Index f = 0; f < faceCount; ++f)
    {
      const double x = grid.Centroids(f, 0);
      if (std::abs(x - (0.5 + offset)) < 2.0 * cell)
      {
        const int expected = x < 0.5 ? 3 : 7;
        ++bandFaces;
        agreeing += refined(f) == expected ? 1 : 0;
        agreeingBefore += regions(f) == expected ? 1 : 0;
      }
    }
    const double share = static_cast<double>(agreeing) / bandFaces;
    std::cout << "offset " << offset << ": " << agreeingBefore << " -> " << agreeing << " of " << bandFaces
              << " band faces agree with the attribute, boundary x-length "
              << RegionBoundaryLength(grid.Vertices, grid.Triangles, refined, 3, 7) << "\n";
    EXPECT_GT(share, 0.9);
    EXPECT_LT(agreeingBefore, 0.9 * bandFaces);

    // A one-ring band holds only the faces along the boundary, all tied to their own side: nothing can move.
    EXPECT_EQ(RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, attribute, 3, 7, 1), regions);
  }
}

TEST(PartitionBoundaryRefinement, MinCutNeverIncreasesCutCapacity)
{
  const Grid grid = MakeGrid(30);
  const double cell = 1.0 / grid.N;
  const Eigen::Index faceCount = grid.Triangles.rows();
  std::mt19937 random(20240611U);
  std::uniform_int_distribution<int> shift(-2, 2);
  std::vector<int> rowOffset(static_cast<std::size_t>(grid.N));
  for (int & o : rowOffset)
  {
    o = shift(random);
  }
  Eigen::VectorXi regions(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    const int row = std::min(grid.N - 1, static_cast<int>(grid.Centroids(f, 1) / cell));
    regions(f) = grid.Centroids(f, 0) < 0.5 + rowOffset[static_cast<std::size_t>(row)] * cell ? 0 : 1;
  }

  // Uniform attribute: the automatic sigma is 0 and the capacity is the boundary length.
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(faceCount, 1.0);
  const Eigen::VectorXi refinedUniform = RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, uniform, 0, 1);
  const double before = CutCapacity(grid, regions, uniform, 0, 1, 0.0);
  const double after = CutCapacity(grid, refinedUniform, uniform, 0, 1, 0.0);
  std::cout << "uniform attribute: cut capacity " << before << " -> " << after << ", edges "
            << RegionBoundaryEdgeCount(grid.Triangles, regions, 0, 1) << " -> "
            << RegionBoundaryEdgeCount(grid.Triangles, refinedUniform, 0, 1) << "\n";
  EXPECT_LE(after, before + 1e-12);
  EXPECT_LT(after, before - 0.1); // a noisy boundary has a strictly shorter replacement
  EXPECT_NEAR(RegionBoundaryLength(grid.Vertices, grid.Triangles, refinedUniform, 0, 1), after, 1e-12);

  // Noisy attribute with an explicit sigma.
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd noisy(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    noisy(f) = noise(random);
  }
  for (const double sigma : { 0.2, 0.5 })
  {
    const Eigen::VectorXi refined = RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, noisy, 0, 1, 4, sigma);
    const double noisyBefore = CutCapacity(grid, regions, noisy, 0, 1, sigma);
    const double noisyAfter = CutCapacity(grid, refined, noisy, 0, 1, sigma);
    std::cout << "noisy attribute, sigma " << sigma << ": cut capacity " << noisyBefore << " -> " << noisyAfter << "\n";
    EXPECT_LE(noisyAfter, noisyBefore + 1e-12);
  }
}

TEST(PartitionBoundaryRefinement, MatchesBruteForceMinimumCutOnJitteredMesh)
{
  // 6 x 3 cells with jittered vertices (edge lengths all differ) and a random attribute; the test's own 2-ring band
  // (breadth-first over dual edges from the faces along the 0-1 boundary) and ties, and an exhaustive search over
  // all labellings of the band faces that respect the ties.
  Grid grid = MakeGrid(6);
  std::mt19937 random(7U);
  std::uniform_real_distribution<double> jitter(-0.04, 0.04);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Only 3 of the 6 cell rows: drop the triangles above y = 0.5.
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < grid.Triangles.rows(); ++f)
  {
    if (grid.Centroids(f, 1) < 0.5)
    {
      kept.push_back(static_cast<int>(f));
    }
  }
  TriangleMatrix triangles(static_cast<Eigen::Index>(kept.size()), 3);
  Eigen::MatrixX2d centroids(static_cast<Eigen::Index>(kept.size()), 2);
  for (std::size_t k = 0; k < kept.size(); ++k)
  {
    triangles.row(static_cast<Eigen::Index>(k)) = grid.Triangles.row(kept[k]);
    centroids.row(static_cast<Eigen::Index>(k)) = grid.Centroids.row(kept[k]);
  }
  grid.Triangles = triangles;
  grid.Centroids = centroids;
  for (Eigen::Index v = 0; v < grid.Vertices.rows(); ++v)
  {
    grid.Vertices(v, 0) += jitter(random);
    grid.Vertices(v, 1) += jitter(random);
  }
  const Eigen::Index faceCount = grid.Triangles.rows();
  Eigen::VectorXi regions(faceCount);
  Eigen::VectorXd attribute(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    const double x = grid.Centroids(f, 0);
    const int row = static_cast<int>(grid.Centroids(f, 1) * 6.0);
    regions(f) = x < (row == 1 ? 0.34 : 0.5) ? 0 : 1;
    attribute(f) = unit(random);
  }
  const int rings = 2;
  const double sigma = 0.4;

  std::map<std::pair<int, int>, std::vector<int>> edgeFaces;
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int u = grid.Triangles(f, k);
      const int v = grid.Triangles(f, (k + 1) % 3);
      edgeFaces[{ std::min(u, v), std::max(u, v) }].push_back(static_cast<int>(f));
    }
  }
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(faceCount));
  for (const auto & entry : edgeFaces)
  {
    if (entry.second.size() == 2)
    {
      neighbours[static_cast<std::size_t>(entry.second[0])].push_back(entry.second[1]);
      neighbours[static_cast<std::size_t>(entry.second[1])].push_back(entry.second[0]);
    }
  }
  std::vector<int> distance(static_cast<std::size_t>(faceCount), -1);
  std::vector<int> frontier;
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    for (const int g : neighbours[static_cast<std::size_t>(f)])
    {
      if (regions(g) != regions(f) && distance[static_cast<std::size_t>(f)] < 0)
      {
        distance[static_cast<std::size_t>(f)] = 0;
        frontier.push_back(static_cast<int>(f));
      }
    }
  }
  for (int ring = 1; ring < rings; ++ring)
  {
    std::vector<int> next;
    for (const int f : frontier)
    {
      for (const int g : neighbours[static_cast<std::size_t>(f)])
      {
        if (distance[static_cast<std::size_t>(g)] < 0)
        {
          distance[static_cast<std::size_t>(g)] = ring;
          next.push_back(g);
        }
      }
    }
    frontier = next;
  }
  std::vector<int> band;
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    if (distance[static_cast<std::size_t>(f)] >= 0)
    {
      band.push_back(static_cast<int>(f));
    }
  }
  ASSERT_LE(band.size(), 22U);
  ASSERT_LT(band.size(), static_cast<std::size_t>(faceCount));
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXi labels = regions;
  for (unsigned long mask = 0; mask < (1UL << band.size()); ++mask)
  {
    for (std::size_t k = 0; k < band.size(); ++k)
    {
      labels(band[k]) = ((mask >> k) & 1UL) != 0 ? 1 : 0;
    }
    bool feasible = true;
    for (std::size_t k = 0; k < band.size() && feasible; ++k)
    {
      for (const int g : neighbours[static_cast<std::size_t>(band[k])])
      {
        if (distance[static_cast<std::size_t>(g)] < 0 && labels(g) != labels(band[k]))
        {
          feasible = false;
        }
      }
    }
    if (feasible)
    {
      best = std::min(best, CutCapacity(grid, labels, attribute, 0, 1, sigma));
    }
  }
  const Eigen::VectorXi refined =
    RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, attribute, 0, 1, rings, sigma);
  const double refinedCapacity = CutCapacity(grid, refined, attribute, 0, 1, sigma);
  std::cout << "brute force over " << band.size() << " band faces: minimum " << best << ", min-cut " << refinedCapacity
            << ", initial " << CutCapacity(grid, regions, attribute, 0, 1, sigma) << "\n";
  EXPECT_NEAR(refinedCapacity, best, 1e-9);
}

TEST(PartitionBoundaryRefinement, OtherRegionsAndDisjointPairsUntouched)
{
  const Grid grid = MakeGrid(16);
  const double cell = 1.0 / grid.N;
  const Eigen::Index faceCount = grid.Triangles.rows();
  Eigen::VectorXi regions(faceCount);
  Eigen::VectorXd attribute(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    const double x = grid.Centroids(f, 0);
    const double y = grid.Centroids(f, 1);
    attribute(f) = x < 0.5 ? 1.0 : 2.0;
    regions(f) = y > 0.75 ? 2 : (x < 0.5 + cell * TriangleWave(y, 4.0 * cell) ? 0 : 1);
  }
  const Eigen::VectorXi refined = RefineRegionBoundary(grid.Vertices, grid.Triangles, regions, attribute, 0, 1, 2);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    if (regions(f) == 2)
    {
      EXPECT_EQ(refined(f), 2);
    }
    else
    {
      EXPECT_TRUE(refined(f) == 0 || refined(f) == 1);
    }
  }
  EXPECT_LE(RegionBoundaryLength(grid.Vertices, grid.Triangles, refined, 0, 1),
            RegionBoundaryLength(grid.Vertices, grid.Triangles, regions, 0, 1));

  // Regions 0 and 2 of a split without a shared edge: unchanged.
  Eigen::VectorXi apart(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    const double x = grid.Centroids(f, 0);
    apart(f) = x < 0.3 ? 0 : (x < 0.6 ? 1 : 2);
  }
  EXPECT_EQ(RefineRegionBoundary(grid.Vertices, grid.Triangles, apart, attribute, 0, 2), apart);
}

TEST(PartitionBoundaryRefinement, RegionBoundaryMeasures)
{
  const Grid grid = MakeGrid(10);
  Eigen::VectorXi regions(grid.Triangles.rows());
  for (Eigen::Index f = 0; f < grid.Triangles.rows(); ++f)
  {
    regions(f) = grid.Centroids(f, 0) < 0.3 ? 4 : 5;
  }
  EXPECT_NEAR(RegionBoundaryLength(grid.Vertices, grid.Triangles, regions, 4, 5), 1.0, 1e-12);
  EXPECT_NEAR(RegionBoundaryLength(grid.Vertices, grid.Triangles, regions, 5, 4), 1.0, 1e-12);
  EXPECT_EQ(RegionBoundaryEdgeCount(grid.Triangles, regions, 4, 5), 10);
  EXPECT_EQ(RegionBoundaryEdgeCount(grid.Triangles, regions, 4, 6), 0);
  EXPECT_DOUBLE_EQ(RegionBoundaryLength(grid.Vertices, grid.Triangles, regions, 4, 6), 0.0);
  EXPECT_THROW(RegionBoundaryLength(grid.Vertices, grid.Triangles, regions.head(5), 4, 5), InputError);
  EXPECT_THROW(RegionBoundaryEdgeCount(grid.Triangles, regions.head(5), 4, 5), InputError);
}

TEST(PartitionBoundaryRefinement, BadInputThrows)
{
  const Grid grid = MakeGrid(8);
  const Eigen::Index faceCount = grid.Triangles.rows();
  Eigen::VectorXi regions(faceCount);
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    regions(f) = grid.Centroids(f, 0) < 0.5 ? 0 : 1;
  }
  const Eigen::VectorXd attribute = Eigen::VectorXd::Ones(faceCount);
  const auto & v = grid.Vertices;
  const auto & t = grid.Triangles;
  EXPECT_NO_THROW(RefineRegionBoundary(v, t, regions, attribute, 0, 1));
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute, 0, 9), InputError); // region id not present
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute, 9, 1), InputError); // region id not present
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute, 1, 1), InputError); // same region twice
  EXPECT_THROW(RefineRegionBoundary(v, t, regions.head(faceCount - 1), attribute, 0, 1), InputError); // size
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute.head(faceCount - 1), 0, 1), InputError); // size
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute, 0, 1, 0), InputError);                  // rings < 1
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute, 0, 1, -3), InputError);
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, attribute, 0, 1, 4, -1.0), InputError); // sigma < 0
  Eigen::VectorXd nanAttribute = attribute;
  nanAttribute(3) = std::nan("");
  EXPECT_THROW(RefineRegionBoundary(v, t, regions, nanAttribute, 0, 1), InputError);
  TriangleMatrix badTriangles = t;
  badTriangles(2, 1) = static_cast<int>(v.rows());
  EXPECT_THROW(RefineRegionBoundary(v, badTriangles, regions, attribute, 0, 1), InputError);
  EXPECT_THROW(RefineRegionBoundary(v, TriangleMatrix(0, 3), Eigen::VectorXi(0), Eigen::VectorXd(0), 0, 1), InputError);
}

} // namespace
