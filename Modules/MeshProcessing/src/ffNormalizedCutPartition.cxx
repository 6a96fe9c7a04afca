// The normalized-cut partition of a deformed mesh pair (thesis Sec. 6.3); see ffNormalizedCutPartition.h for every
// choice made here.
#include "ffNormalizedCutPartition.h"

#include "ffInputError.h"
#include "ffPartitionBoundaryRefinement.h"
#include "ffRotationScaleShear.h"
#include "ffSpectralEmbedding.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace foldfree
{
namespace
{

constexpr double WeightFloor = 1e-12;
constexpr int RandomRestarts = 4;
constexpr int LloydIterations = 100;

void
ValidateOptions(const PartitionOptions & options)
{
  if (options.EigenvectorCount < 1)
  {
    throw InputError("PartitionDeformedMesh: EigenvectorCount must be >= 1");
  }
  if (!(options.StopRatio > 0.0 && options.StopRatio <= 1.0))
  {
    throw InputError("PartitionDeformedMesh: StopRatio must lie in (0, 1]");
  }
  if (options.MinimumRegionFaces < 1)
  {
    throw InputError("PartitionDeformedMesh: MinimumRegionFaces must be >= 1");
  }
  if (!(options.NoDeformationBand >= 0.0 && options.NoDeformationBand < 1.0))
  {
    throw InputError("PartitionDeformedMesh: NoDeformationBand must lie in [0, 1)");
  }
  if (options.RefinementRings < 1)
  {
    throw InputError("PartitionDeformedMesh: RefinementRings must be >= 1");
  }
}

/** Renumbers `owner` (any non-negative ids) in the order of the first face into result.Region / Regions, and labels
 * every face from its region's mean attribute. */
void
NumberAndLabel(const std::vector<int> & owner, double band, MeshPartition & result)
{
  const Eigen::Index h = static_cast<Eigen::Index>(owner.size());
  const int largest = owner.empty() ? -1 : *std::max_element(owner.begin(), owner.end());
  std::vector<int> number(static_cast<std::size_t>(largest + 1), -1);
  result.Region.resize(h);
  result.Regions = 0;
  for (Eigen::Index f = 0; f < h; ++f)
  {
    int & k = number[static_cast<std::size_t>(owner[static_cast<std::size_t>(f)])];
    if (k < 0)
    {
      k = result.Regions++;
    }
    result.Region(f) = k;
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(result.Regions);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(result.Regions);
  for (Eigen::Index f = 0; f < h; ++f)
  {
    sum(result.Region(f)) += result.Attribute(f);
    count(result.Region(f)) += 1.0;
  }
  result.Label.resize(h);
  for (Eigen::Index f = 0; f < h; ++f)
  {
    const double mean = sum(result.Region(f)) / count(result.Region(f));
    result.Label(f) = mean > 1.0 + band ? 1 : (mean < 1.0 - band ? -1 : 0);
  }
}

bool
Degenerate(const Eigen::Vector3d & v1, const Eigen::Vector3d & v2, const Eigen::Vector3d & v3)
{
  const Eigen::Vector3d e1 = v2 - v1;
  const Eigen::Vector3d e2 = v3 - v1;
  const double area2 = e1.cross(e2).norm();
  return !(area2 > 1e-12 * e1.norm() * e2.norm()) || !(area2 > 0.0);
}

/** One 2-means run from the given centres; returns the within-cluster sum of squares and fills `assignment`. */
double
Lloyd(const Eigen::MatrixXd & y, Eigen::RowVectorXd c0, Eigen::RowVectorXd c1, std::vector<int> & assignment)
{
  const Eigen::Index n = y.rows();
  assignment.assign(static_cast<std::size_t>(n), -1);
  for (int iteration = 0; iteration < LloydIterations; ++iteration)
  {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const int side = (y.row(i) - c1).squaredNorm() < (y.row(i) - c0).squaredNorm() ? 1 : 0;
      if (assignment[static_cast<std::size_t>(i)] != side)
      {
        assignment[static_cast<std::size_t>(i)] = side;
        changed = true;
      }
    }
    Eigen::RowVectorXd sum0 = Eigen::RowVectorXd::Zero(y.cols());
    Eigen::RowVectorXd sum1 = Eigen::RowVectorXd::Zero(y.cols());
    Eigen::Index count1 = 0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      if (assignment[static_cast<std::size_t>(i)] == 1)
      {
        sum1 += y.row(i);
        ++count1;
      }
      else
      {
        sum0 += y.row(i);
      }
    }
    if (count1 == 0 || count1 == n)
    {
      break;
    }
    c0 = sum0 / static_cast<double>(n - count1);
    c1 = sum1 / static_cast<double>(count1);
    if (!changed)
    {
      break;
    }
  }
  double cost = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    cost += (y.row(i) - (assignment[static_cast<std::size_t>(i)] == 1 ? c1 : c0)).squaredNorm();
  }
  return cost;
}

/** 2-means: a farthest-point start (the row farthest from row 0, then the row farthest from that) and RandomRestarts
 * starts from distinct random rows; the assignment with the smallest within-cluster sum of squares wins. */
std::vector<int>
TwoMeans(const Eigen::MatrixXd & y, unsigned seed)
{
  const Eigen::Index n = y.rows();
  Eigen::Index first = 0;
  (y.rowwise() - y.row(0)).rowwise().squaredNorm().maxCoeff(&first);
  Eigen::Index second = 0;
  (y.rowwise() - y.row(first)).rowwise().squaredNorm().maxCoeff(&second);
  std::vector<int> best;
  double bestCost = Lloyd(y, y.row(first), y.row(second), best);
  std::mt19937 random(seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  for (int restart = 0; restart < RandomRestarts; ++restart)
  {
    const Eigen::Index a = pick(random);
    Eigen::Index b = pick(random);
    if (a == b || (y.row(a) - y.row(b)).squaredNorm() == 0.0)
    {
      continue;
    }
    std::vector<int> assignment;
    const double cost = Lloyd(y, y.row(a), y.row(b), assignment);
    if (cost < bestCost)
    {
      bestCost = cost;
      best = std::move(assignment);
    }
  }
  return best;
}

struct DualGraph
{
  /** Per face: (neighbour face, weight) over the kept (weight > WeightFloor) edges. */
  std::vector<std::vector<std::pair<int, double>>> Neighbours;
};

/** The connected pieces of `faces` in the kept graph, restricted to faces with inRegion[f] == mark. */
std::vector<std::vector<int>>
ConnectedPieces(const DualGraph & graph, const std::vector<int> & faces, std::vector<int> & inRegion, int mark)
{
  std::vector<std::vector<int>> pieces;
  const int visited = -mark - 2;
  for (const int start : faces)
  {
    if (inRegion[static_cast<std::size_t>(start)] != mark)
    {
      continue;
    }
    std::vector<int> piece{ start };
    inRegion[static_cast<std::size_t>(start)] = visited;
    for (std::size_t k = 0; k < piece.size(); ++k)
    {
      for (const auto & [g, w] : graph.Neighbours[static_cast<std::size_t>(piece[k])])
      {
        static_cast<void>(w);
        if (inRegion[static_cast<std::size_t>(g)] == mark)
        {
          inRegion[static_cast<std::size_t>(g)] = visited;
          piece.push_back(g);
        }
      }
    }
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

/** Bipartitions a connected region when its embedding is elongated; returns {} when the region is final. */
std::vector<int>
Bipartition(const DualGraph & graph,
            const Eigen::VectorXd & attribute,
            const std::vector<int> & faces,
            std::vector<int> & local,
            const PartitionOptions & options)
{
  const int n = static_cast<int>(faces.size());
  int stretched = 0;
  int compressed = 0;
  for (const int f : faces)
  {
    stretched += attribute(f) > 1.0 + options.NoDeformationBand ? 1 : 0;
    compressed += attribute(f) < 1.0 - options.NoDeformationBand ? 1 : 0;
  }
  // A smooth deformation changes det(A_i) little between neighbours, so the Eq. 6.1 weights barely shape the graph
  // and a region spanning both a stretched and a compressed part can look compact to the spectral criterion.
  const bool mixed = std::min(stretched, compressed) >= options.MinimumRegionFaces;
  const int t = std::min(options.EigenvectorCount, n - 2);
  if (n < 2 * options.MinimumRegionFaces || t < 1)
  {
    return {};
  }
  for (int i = 0; i < n; ++i)
  {
    local[static_cast<std::size_t>(faces[static_cast<std::size_t>(i)])] = i;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i < n; ++i)
  {
    for (const auto & [g, w] : graph.Neighbours[static_cast<std::size_t>(faces[static_cast<std::size_t>(i)])])
    {
      const int j = local[static_cast<std::size_t>(g)];
      if (j >= 0)
      {
        triplets.emplace_back(i, j, w);
      }
    }
  }
  for (const int f : faces)
  {
    local[static_cast<std::size_t>(f)] = -1;
  }
  Eigen::SparseMatrix<double> weights(n, n);
  weights.setFromTriplets(triplets.begin(), triplets.end());

  SpectralEmbedding embedding;
  try
  {
    embedding = SmallestGeneralizedEigenpairs(weights, t + 1);
  }
  catch (const std::runtime_error &)
  {
    return {};
  }
  Eigen::MatrixXd y = embedding.Eigenvectors.rightCols(t);
  for (int k = 0; k < t; ++k)
  {
    const double lambda = std::max(embedding.Eigenvalues(k + 1), 1e-12);
    y.col(k) *= std::pow(lambda, -0.5);
  }
  const Eigen::MatrixXd centred = y.rowwise() - y.colwise().mean();
  const Eigen::MatrixXd covariance = centred.transpose() * centred / static_cast<double>(n);
  const Eigen::VectorXd singular = Eigen::JacobiSVD<Eigen::MatrixXd>(covariance).singularValues();
  const double largest = singular.maxCoeff();
  if (!(largest > 0.0))
  {
    return {};
  }
  const double ratio = t == 1 ? 0.0 : singular.minCoeff() / largest;
  if (!(ratio < options.StopRatio) && !mixed)
  {
    return {};
  }
  std::vector<int> sides = TwoMeans(y, options.Seed);
  const auto ones = std::count(sides.begin(), sides.end(), 1);
  if (std::min<Eigen::Index>(ones, n - ones) >= options.MinimumRegionFaces)
  {
    return sides;
  }
  // 2-means peeled off a fragment (a few weakly attached faces lie far out in the embedding): choose the splitting
  // point along the first embedding coordinate that minimizes Ncut (Eq. 6.3) among the splits whose sides both have
  // at least MinimumRegionFaces faces.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&y](int a, int b) { return y(a, 0) < y(b, 0); });
  const Eigen::VectorXd degree = weights * Eigen::VectorXd::Ones(n);
  const double total = degree.sum();
  std::vector<char> left(static_cast<std::size_t>(n), 0);
  double cut = 0.0;
  double assocLeft = 0.0;
  double bestNcut = std::numeric_limits<double>::infinity();
  int bestCount = -1;
  for (int k = 0; k + 1 < n; ++k)
  {
    const int i = order[static_cast<std::size_t>(k)];
    left[static_cast<std::size_t>(i)] = 1;
    assocLeft += degree(i);
    for (Eigen::SparseMatrix<double>::InnerIterator it(weights, i); it; ++it)
    {
      cut += left[static_cast<std::size_t>(it.row())] != 0 ? -it.value() : it.value();
    }
    const int count = k + 1;
    if (count < options.MinimumRegionFaces || n - count < options.MinimumRegionFaces)
    {
      continue;
    }
    const double ncut = cut / assocLeft + cut / (total - assocLeft);
    if (ncut < bestNcut)
    {
      bestNcut = ncut;
      bestCount = count;
    }
  }
  if (bestCount < 0)
  {
    return {};
  }
  sides.assign(static_cast<std::size_t>(n), 1);
  for (int k = 0; k < bestCount; ++k)
  {
    sides[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 0;
  }
  return sides;
}

} // namespace

std::vector<std::pair<int, int>>
FaceAdjacency(const TriangleMatrix & triangles)
{
  std::map<std::pair<int, int>, std::vector<int>> edgeFaces;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(f, c);
      const int b = triangles(f, (c + 1) % 3);
      if (a < 0 || b < 0)
      {
        throw InputError("FaceAdjacency: triangle " + std::to_string(f) + " has a negative vertex index");
      }
      if (a != b)
      {
        edgeFaces[{ std::min(a, b), std::max(a, b) }].push_back(static_cast<int>(f));
      }
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (const auto & [edge, faces] : edgeFaces)
  {
    static_cast<void>(edge);
    for (std::size_t i = 0; i < faces.size(); ++i)
    {
      for (std::size_t j = i + 1; j < faces.size(); ++j)
      {
        if (faces[i] != faces[j])
        {
          pairs.emplace_back(std::min(faces[i], faces[j]), std::max(faces[i], faces[j]));
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

namespace
{

/** PartitionDeformedMesh, also returning the sigma of Eq. 6.1 it used. */
MeshPartition
Partition(const PointMatrix<3> & before,
          const PointMatrix<3> & after,
          const TriangleMatrix & triangles,
          const PartitionOptions & options,
          double & sigma)
{
  ValidateOptions(options);
  if (before.rows() != after.rows())
  {
    throw InputError("PartitionDeformedMesh: the meshes have different vertex counts (" +
                     std::to_string(before.rows()) + " before, " + std::to_string(after.rows()) + " after)");
  }
  const Eigen::Index h = triangles.rows();
  if (h == 0)
  {
    throw InputError("PartitionDeformedMesh: no triangles");
  }
  MeshPartition result;
  result.Attribute.resize(h);
  for (Eigen::Index f = 0; f < h; ++f)
  {
    const std::string face = "PartitionDeformedMesh: triangle " + std::to_string(f);
    for (int c = 0; c < 3; ++c)
    {
      const int v = triangles(f, c);
      if (v < 0 || v >= before.rows())
      {
        throw InputError(face + " has vertex index " + std::to_string(v) + " outside [0, " +
                         std::to_string(before.rows()) + ")");
      }
      if (!before.row(v).allFinite() || !after.row(v).allFinite())
      {
        throw InputError(face + " uses vertex " + std::to_string(v) + " with a non-finite coordinate");
      }
    }
    const Eigen::Vector3d b1 = before.row(triangles(f, 0)).transpose();
    const Eigen::Vector3d b2 = before.row(triangles(f, 1)).transpose();
    const Eigen::Vector3d b3 = before.row(triangles(f, 2)).transpose();
    const Eigen::Vector3d a1 = after.row(triangles(f, 0)).transpose();
    const Eigen::Vector3d a2 = after.row(triangles(f, 1)).transpose();
    const Eigen::Vector3d a3 = after.row(triangles(f, 2)).transpose();
    if (Degenerate(b1, b2, b3))
    {
      throw InputError(face + " is degenerate before the deformation");
    }
    if (Degenerate(a1, a2, a3))
    {
      throw InputError(face + " is degenerate after the deformation");
    }
    result.Attribute(f) = TriangleDeformationGradient(b1, b2, b3, a1, a2, a3).determinant();
  }

  // Eq. 6.1 on the dual graph, sigma once for the whole mesh.
  const std::vector<std::pair<int, int>> edges = FaceAdjacency(triangles);
  DualGraph graph;
  graph.Neighbours.resize(static_cast<std::size_t>(h));
  sigma = 1.0;
  if (!edges.empty())
  {
    sigma = PairwiseDistanceDeviation(result.Attribute, edges);
    if (!(sigma > 0.0))
    {
      const auto & [i, j] = edges.front();
      sigma = std::abs(result.Attribute(i) - result.Attribute(j));
      if (!(sigma > 0.0))
      {
        sigma = 1.0;
      }
    }
    const Eigen::SparseMatrix<double> weights = GaussianAffinity(edges, result.Attribute, static_cast<int>(h), sigma);
    for (const auto & [i, j] : edges)
    {
      const double w = weights.coeff(i, j);
      if (w > WeightFloor)
      {
        graph.Neighbours[static_cast<std::size_t>(i)].emplace_back(j, w);
        graph.Neighbours[static_cast<std::size_t>(j)].emplace_back(i, w);
      }
    }
  }

  // Recursive bipartition (steps 2-4), starting from the connected components.
  std::vector<int> mark(static_cast<std::size_t>(h), 0);
  std::vector<int> all(static_cast<std::size_t>(h));
  std::iota(all.begin(), all.end(), 0);
  std::vector<std::vector<int>> pending = ConnectedPieces(graph, all, mark, 0);
  std::vector<std::vector<int>> regions;
  std::vector<int> local(static_cast<std::size_t>(h), -1);
  while (!pending.empty())
  {
    std::vector<int> faces = std::move(pending.back());
    pending.pop_back();
    const std::vector<int> sides = Bipartition(graph, result.Attribute, faces, local, options);
    if (sides.empty())
    {
      regions.push_back(std::move(faces));
      continue;
    }
    for (int side = 0; side < 2; ++side)
    {
      for (std::size_t i = 0; i < faces.size(); ++i)
      {
        mark[static_cast<std::size_t>(faces[i])] = sides[i] == side ? 1 : 0;
      }
      for (auto & piece : ConnectedPieces(graph, faces, mark, 1))
      {
        pending.push_back(std::move(piece));
      }
    }
  }

  // Fragment merging. Region adjacency uses every dual edge (also the cut ones, with their tiny weights), so that a
  // fragment enclosed by cut edges still finds its neighbour.
  std::vector<int> owner(static_cast<std::size_t>(h), -1);
  for (std::size_t r = 0; r < regions.size(); ++r)
  {
    for (const int f : regions[r])
    {
      owner[static_cast<std::size_t>(f)] = static_cast<int>(r);
    }
  }
  std::vector<std::vector<std::pair<int, double>>> allNeighbours(static_cast<std::size_t>(h));
  for (const auto & [i, j] : edges)
  {
    {
      const double d = result.Attribute(i) - result.Attribute(j);
      const double w = std::exp(-d * d / (sigma * sigma));
      allNeighbours[static_cast<std::size_t>(i)].emplace_back(j, w);
      allNeighbours[static_cast<std::size_t>(j)].emplace_back(i, w);
    }
  }
  std::vector<std::size_t> sizes(regions.size());
  for (std::size_t r = 0; r < regions.size(); ++r)
  {
    sizes[r] = regions[r].size();
  }
  std::vector<bool> stuck(regions.size(), false);
  for (;;)
  {
    int fragment = -1;
    for (std::size_t r = 0; r < regions.size(); ++r)
    {
      if (!stuck[r] && sizes[r] > 0 && sizes[r] < static_cast<std::size_t>(options.MinimumRegionFaces) &&
          (fragment < 0 || sizes[r] < sizes[static_cast<std::size_t>(fragment)]))
      {
        fragment = static_cast<int>(r);
      }
    }
    if (fragment < 0)
    {
      break;
    }
    std::map<int, std::pair<double, int>> links;
    for (const int f : regions[static_cast<std::size_t>(fragment)])
    {
      for (const auto & [g, w] : allNeighbours[static_cast<std::size_t>(f)])
      {
        const int other = owner[static_cast<std::size_t>(g)];
        if (other != fragment)
        {
          links[other].first += w;
          links[other].second += 1;
        }
      }
    }
    if (links.empty())
    {
      stuck[static_cast<std::size_t>(fragment)] = true;
      continue;
    }
    int target = links.begin()->first;
    for (const auto & [other, link] : links)
    {
      const auto & best = links[target];
      if (link.first > best.first || (link.first == best.first && link.second > best.second))
      {
        target = other;
      }
    }
    for (const int f : regions[static_cast<std::size_t>(fragment)])
    {
      owner[static_cast<std::size_t>(f)] = target;
    }
    auto & into = regions[static_cast<std::size_t>(target)];
    auto & from = regions[static_cast<std::size_t>(fragment)];
    into.insert(into.end(), from.begin(), from.end());
    sizes[static_cast<std::size_t>(target)] = into.size();
    from.clear();
    sizes[static_cast<std::size_t>(fragment)] = 0;
  }

  // Numbering in the order of the first face, labels from the mean attribute.
  NumberAndLabel(owner, options.NoDeformationBand, result);
  if (!options.MergeSameLabelRegions)
  {
    return result;
  }
  // Adjacent regions of one label become one region. A region's mean stays on the same side of the band when it is
  // joined with regions of its own label, so no label changes.
  std::vector<int> parent(static_cast<std::size_t>(result.Regions));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](int r)
  {
    while (parent[static_cast<std::size_t>(r)] != r)
    {
      r = parent[static_cast<std::size_t>(r)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(r)])];
    }
    return r;
  };
  for (const auto & [i, j] : edges)
  {
    if (result.Label(i) == result.Label(j))
    {
      const int a = find(result.Region(i));
      const int b = find(result.Region(j));
      parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  for (Eigen::Index f = 0; f < h; ++f)
  {
    owner[static_cast<std::size_t>(f)] = find(result.Region(f));
  }
  NumberAndLabel(owner, options.NoDeformationBand, result);
  return result;
}

} // namespace

MeshPartition
PartitionDeformedMesh(const PointMatrix<3> & before,
                      const PointMatrix<3> & after,
                      const TriangleMatrix & triangles,
                      const PartitionOptions & options)
{
  double sigma = 0.0;
  return Partition(before, after, triangles, options, sigma);
}

MeshPartition
PartitionAndRefine(const PointMatrix<3> & before,
                   const PointMatrix<3> & after,
                   const TriangleMatrix & triangles,
                   const PartitionOptions & options)
{
  double sigma = 0.0;
  MeshPartition result = Partition(before, after, triangles, options, sigma);
  const Eigen::Index h = triangles.rows();
  const Eigen::VectorXi initial = result.Region;

  // The adjacent region pairs of the normalized cut, ascending.
  const FaceDualGraph dual(triangles, before.rows());
  std::vector<std::pair<int, int>> pairs;
  for (const FaceDualGraph::Edge & edge : dual.Edges())
  {
    const int a = initial(edge.Face0);
    const int b = initial(edge.Face1);
    if (a != b)
    {
      pairs.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

  const int initialRegions = result.Regions;
  Eigen::VectorXi regions = initial;
  std::vector<bool> applied;
  for (const auto & [a, b] : pairs)
  {
    if (RegionBoundaryEdgeCount(dual, regions, a, b) == 0)
    {
      applied.push_back(false);
      continue;
    }
    const Eigen::VectorXi refined =
      RefineRegionBoundary(before, dual, regions, result.Attribute, a, b, options.RefinementRings, sigma);
    if (!(refined.array() == a).any() || !(refined.array() == b).any())
    {
      applied.push_back(false);
      continue;
    }
    regions = refined;
    applied.push_back(true);
  }

  // Final numbering and labels; the pair records in the final ids.
  NumberAndLabel(std::vector<int>(regions.data(), regions.data() + regions.size()), options.NoDeformationBand, result);
  std::vector<int> finalId(static_cast<std::size_t>(initialRegions), -1);
  for (Eigen::Index f = 0; f < h; ++f)
  {
    finalId[static_cast<std::size_t>(regions(f))] = result.Region(f);
  }
  result.Refinements.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    const auto & [a, b] = pairs[k];
    RegionPairRefinement record;
    record.A = std::min(finalId[static_cast<std::size_t>(a)], finalId[static_cast<std::size_t>(b)]);
    record.B = std::max(finalId[static_cast<std::size_t>(a)], finalId[static_cast<std::size_t>(b)]);
    record.LengthBefore = RegionBoundaryLength(before, dual, initial, a, b);
    record.EdgesBefore = RegionBoundaryEdgeCount(dual, initial, a, b);
    record.LengthAfter = RegionBoundaryLength(before, dual, result.Region, record.A, record.B);
    record.EdgesAfter = RegionBoundaryEdgeCount(dual, result.Region, record.A, record.B);
    record.Applied = applied[k];
    result.Refinements.push_back(record);
  }
  return result;
}

} // namespace foldfree
