#include "ffSkinSliding.h"
#include "ffElapsedSeconds.h"

#include "ffDiskEmbedding.h"
#include "ffInputError.h"
#include "ffPatchResampling.h"
#include "ffTriangleMeshTopology.h"

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace foldfree
{
namespace
{

using Clock = std::chrono::steady_clock;

void
ValidateInput(const PointMatrix<3> & before, const PointMatrix<3> & after, const TriangleMatrix & triangles)
{
  const std::string context = "SkinSlide";
  if (before.rows() != after.rows())
  {
    throw InputError(context + ": M0 has " + std::to_string(before.rows()) + " vertices but Md has " +
                     std::to_string(after.rows()));
  }
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": no triangles");
  }
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(f, c) < 0 || triangles(f, c) >= before.rows())
      {
        throw InputError(context + ": triangle " + std::to_string(f) + " has the out-of-range corner " +
                         std::to_string(triangles(f, c)));
      }
    }
    if (triangles(f, 0) == triangles(f, 1) || triangles(f, 1) == triangles(f, 2) || triangles(f, 0) == triangles(f, 2))
    {
      throw InputError(context + ": triangle " + std::to_string(f) + " repeats a corner");
    }
  }
}

double
MeanEdgeLength(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  double sum = 0.0;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      sum += (vertices.row(triangles(f, c)) - vertices.row(triangles(f, (c + 1) % 3))).norm();
    }
  }
  return sum / (3.0 * double(triangles.rows()));
}

/** The rows `faces` of `triangles`. */
TriangleMatrix
SelectFaces(const TriangleMatrix & triangles, const std::vector<Eigen::Index> & faces)
{
  TriangleMatrix selected(Eigen::Index(faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k)
  {
    selected.row(Eigen::Index(k)) = triangles.row(faces[k]);
  }
  return selected;
}

/** Vertices of the patch `faces` that lie on no patch boundary edge (an edge used by exactly one patch face). */
std::vector<Eigen::Index>
InteriorVertices(const TriangleMatrix & patch)
{
  std::map<std::pair<int, int>, int> edgeUse;
  for (Eigen::Index f = 0; f < patch.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = patch(f, c);
      const int b = patch(f, (c + 1) % 3);
      ++edgeUse[{ std::min(a, b), std::max(a, b) }];
    }
  }
  std::map<int, bool> onBoundary;
  for (Eigen::Index f = 0; f < patch.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      onBoundary.emplace(patch(f, c), false);
    }
  }
  for (const auto & [edge, uses] : edgeUse)
  {
    if (uses == 1)
    {
      onBoundary[edge.first] = true;
      onBoundary[edge.second] = true;
    }
  }
  std::vector<Eigen::Index> interior;
  for (const auto & [vertex, boundary] : onBoundary)
  {
    if (!boundary)
    {
      interior.push_back(vertex);
    }
  }
  return interior;
}

/** A patch with its own vertex numbering: local vertex k is mesh vertex Global[k], numbered in the order the patch's
 * triangles first use them. */
struct LocalPatch
{
  std::vector<int> Global;
  TriangleMatrix Triangles;

  explicit LocalPatch(const TriangleMatrix & patch) : Triangles(patch.rows(), 3)
  {
    std::map<int, int> local;
    for (Eigen::Index f = 0; f < patch.rows(); ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        const auto [it, inserted] = local.emplace(patch(f, c), int(Global.size()));
        if (inserted)
        {
          Global.push_back(patch(f, c));
        }
        Triangles(f, c) = it->second;
      }
    }
  }

  /** The rows of `vertices` (mesh numbering) of the patch's vertices, in the local numbering. */
  PointMatrix<3>
  Gather(const PointMatrix<3> & vertices) const
  {
    PointMatrix<3> points(Eigen::Index(Global.size()), 3);
    for (std::size_t k = 0; k < Global.size(); ++k)
    {
      points.row(Eigen::Index(k)) = vertices.row(Global[k]);
    }
    return points;
  }
};

/** Step (3)'s resampling mesh (Sec. 6.4.3): the smoothed Md of one patch resampled at the places of the smoothed M0's
 * vertices. M0's patch goes onto the unit square (corners at the quarters of its boundary length) or, when no corners
 * fit, the unit circle; Md's patch is embedded inside that same boundary (EmbedPatchWithBoundary), so the two domains
 * coincide on it. Every interior vertex of M0's embedding is located in Md's (nanoflann) and takes the barycentric mix
 * of Md's 3-D corners there. Written into `resampled` (global indices) for the patch's interior vertices only; the
 * boundary is kept; `circles` counts the patches put on the circle. Returns false, writing nothing, for a patch that
 * is not a disk with at least four boundary vertices or whose embedding or point location fails: that patch keeps the
 * identity correspondence. */
bool
ResampleOnCommonSquare(const TriangleMatrix & patch,
                       const PointMatrix<3> & smoothedBefore,
                       const PointMatrix<3> & smoothedAfter,
                       PointMatrix<3> & resampled,
                       int & circles)
{
  const LocalPatch local(patch);
  const std::vector<int> & global = local.Global;
  const TriangleMatrix & triangles = local.Triangles;
  const PointMatrix<3> before = local.Gather(smoothedBefore);
  const PointMatrix<3> after = local.Gather(smoothedAfter);
  try
  {
    const std::vector<std::vector<int>> loops = ValidateDiskLikeMesh(before, triangles, "SkinSlide patch");
    if (loops.size() > 1)
    {
      // A band around a finger (two loops). Resampled through EmbedDisk's virtual fill on a circle, with Md embedded
      // inside M0's boundary, the bent hand's band came out with 29 flipped faces: the mean-value maps of the two
      // annuli differ most near the inner loop, and vertices that fall into Md's filled hole have no partner.
      return false;
    }
    if (loops.front().size() < 4)
    {
      return false;
    }
    const std::vector<int> & loop = loops.front();
    std::vector<double> arc(loop.size() + 1, 0.0);
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      arc[k + 1] = arc[k] + (before.row(loop[(k + 1) % loop.size()]) - before.row(loop[k])).norm();
    }
    // Corners at the quarters of M0's boundary length; when they leave an interior edge between two vertices of
    // one side (a flat triangle on the square), the quarters are turned by an eighth of a side and tried again.
    PointMatrix<2> uv0;
    for (int turn = 0; turn < 8 && uv0.rows() == 0; ++turn)
    {
      std::array<int, 4> corners{};
      const double offset = arc.back() * turn / 32.0;
      std::size_t next = 0;
      for (int q = 0; q < 4; ++q)
      {
        const double wanted = offset + arc.back() * q / 4.0;
        std::size_t k = next;
        while (k + 1 < loop.size() && arc[k + 1] <= wanted)
        {
          ++k;
        }
        // Distinct corners in loop order, each leaving room for the ones still to come.
        k = std::clamp(k, next, loop.size() - std::size_t(4 - q));
        corners[std::size_t(q)] = loop[k];
        next = k + 1;
      }
      try
      {
        uv0 = EmbedPatchOnUnitSquare(before, triangles, corners);
      }
      catch (const InputError &)
      {
        continue;
      }
    }
    if (uv0.rows() == 0)
    {
      // A ragged region boundary (notches whose two boundary vertices share an interior edge all round) fits no
      // square; on the unit circle every such edge is a chord.
      uv0 = EmbedDisk(before, triangles, ConvexBoundary::Circle, "SkinSlide patch").UV;
      ++circles;
    }
    const PointMatrix<2> uvD = EmbedPatchWithBoundary(after, triangles, uv0);
    const PointMatrix<3> sampled = ResamplePatch(after, uvD, triangles, uv0);
    for (const Eigen::Index v : InteriorVertices(triangles))
    {
      resampled.row(global[std::size_t(v)]) = sampled.row(v);
    }
    return true;
  }
  catch (const InputError &)
  {
    return false;
  }
}

/** Tangent-plane smoothing of the patch (global vertex indices) of `vertices`, written back in place. */
void
SmoothPatch(PointMatrix<3> & vertices, const TriangleMatrix & patch, const TangentPlaneSmoothingOptions & options)
{
  const LocalPatch local(patch);
  TangentPlaneSmoothingOptions fixed = options;
  fixed.FixBoundary = true;
  const SmoothingResult smoothed = TangentPlaneSmoothing(local.Gather(vertices), local.Triangles, fixed);
  for (std::size_t k = 0; k < local.Global.size(); ++k)
  {
    vertices.row(local.Global[k]) = smoothed.Vertices.row(Eigen::Index(k));
  }
}

Eigen::Vector3d
ClosestPointOnTriangle(const Eigen::Vector3d & p,
                       const Eigen::Vector3d & a,
                       const Eigen::Vector3d & b,
                       const Eigen::Vector3d & c)
{
  // Ericson, Real-Time Collision Detection, Sec. 5.1.5.
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

struct VertexCloud
{
  const PointMatrix<3> * Points{ nullptr };

  std::size_t
  kdtree_get_point_count() const
  {
    return std::size_t(Points->rows());
  }

  double
  kdtree_get_pt(std::size_t index, std::size_t dimension) const
  {
    return (*Points)(Eigen::Index(index), Eigen::Index(dimension));
  }

  template <class TBox>
  bool
  kdtree_get_bbox(TBox &) const
  {
    return false;
  }
};

using TreeIndex = std::uint32_t;
using VertexTree =
  nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexCloud>, VertexCloud, 3, TreeIndex>;

/** Distances of the rows `queries` of `points` to the surface `surface`/`triangles` (nearest point on the faces
 * incident to the 16 nearest surface vertices). */
std::vector<double>
SurfaceDistances(const PointMatrix<3> & points,
                 const std::vector<Eigen::Index> & queries,
                 const PointMatrix<3> & surface,
                 const TriangleMatrix & triangles)
{
  std::vector<std::vector<Eigen::Index>> incident(std::size_t(surface.rows()));
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      incident[std::size_t(triangles(f, c))].push_back(f);
    }
  }
  VertexCloud cloud;
  cloud.Points = &surface;
  VertexTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const std::size_t k = std::min<std::size_t>(16, std::size_t(surface.rows()));
  std::vector<TreeIndex> indices(k);
  std::vector<double> squared(k);
  std::vector<double> distances;
  distances.reserve(queries.size());
  for (const Eigen::Index q : queries)
  {
    const Eigen::Vector3d p = points.row(q).transpose();
    const double query[3] = { p.x(), p.y(), p.z() };
    const std::size_t found = tree.knnSearch(query, k, indices.data(), squared.data());
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < found; ++r)
    {
      for (const Eigen::Index f : incident[std::size_t(indices[r])])
      {
        const Eigen::Vector3d closest = ClosestPointOnTriangle(p,
                                                               surface.row(triangles(f, 0)).transpose(),
                                                               surface.row(triangles(f, 1)).transpose(),
                                                               surface.row(triangles(f, 2)).transpose());
        best = std::min(best, (closest - p).norm());
      }
    }
    distances.push_back(best);
  }
  return distances;
}

Eigen::Vector3d
FaceNormal(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, Eigen::Index f)
{
  const Eigen::Vector3d a = vertices.row(triangles(f, 0)).transpose();
  const Eigen::Vector3d b = vertices.row(triangles(f, 1)).transpose();
  const Eigen::Vector3d c = vertices.row(triangles(f, 2)).transpose();
  return (b - a).cross(c - a);
}

} // namespace

PointMatrix<3>
SkinSlide(const PointMatrix<3> & before,
          const PointMatrix<3> & after,
          const TriangleMatrix & triangles,
          SkinSlidingMethod method,
          SkinSlidingReport & report,
          const SkinSlidingOptions & options)
{
  const Clock::time_point start = Clock::now();
  ValidateInput(before, after, triangles);
  report = SkinSlidingReport{};

  // (1) Partition.
  Clock::time_point stage = Clock::now();
  report.Partition = PartitionAndRefine(before, after, triangles, options.Partition);
  const MeshPartition & partition = report.Partition;
  report.Regions = partition.Regions;
  report.Seconds["partition"] = SecondsSince(stage);

  // The deformed patches: faces grouped by region (or all deformed faces together).
  std::map<int, std::vector<Eigen::Index>> patchFaces;
  std::vector<Eigen::Index> deformedFaces;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    if (partition.Label(f) != 0)
    {
      deformedFaces.push_back(f);
      patchFaces[options.SmoothRegionsSeparately ? partition.Region(f) : 0].push_back(f);
    }
  }
  {
    std::map<int, bool> deformedRegion;
    for (const Eigen::Index f : deformedFaces)
    {
      deformedRegion[partition.Region(f)] = true;
    }
    report.DeformedRegions = int(deformedRegion.size());
  }
  report.DeformedFaces = int(deformedFaces.size());
  if (deformedFaces.empty())
  {
    report.Seconds["smoothing"] = 0.0;
    report.Seconds["resampling"] = 0.0;
    report.Seconds["detail"] = 0.0;
    report.Seconds["total"] = SecondsSince(start);
    return after;
  }
  const TriangleMatrix deformedTriangles = SelectFaces(triangles, deformedFaces);

  // (2) Tangent-plane smoothing of every patch of Md and of M0, the patch boundary fixed.
  stage = Clock::now();
  PointMatrix<3> smoothedBefore = before;
  PointMatrix<3> smoothedAfter = after;
  std::vector<bool> moved(std::size_t(before.rows()), false);
  std::vector<TriangleMatrix> patches;
  for (const auto & [patch, faces] : patchFaces)
  {
    patches.push_back(SelectFaces(triangles, faces));
  }
  for (const TriangleMatrix & patchTriangles : patches)
  {
    SmoothPatch(smoothedAfter, patchTriangles, options.Smoothing);
    SmoothPatch(smoothedBefore, patchTriangles, options.Smoothing);
    for (const Eigen::Index v : InteriorVertices(patchTriangles))
    {
      moved[std::size_t(v)] = true;
    }
  }
  std::vector<int> fixed;
  std::vector<Eigen::Index> movedVertices;
  for (Eigen::Index v = 0; v < before.rows(); ++v)
  {
    if (moved[std::size_t(v)])
    {
      movedVertices.push_back(v);
    }
    else
    {
      fixed.push_back(int(v));
    }
  }
  report.MovedVertices = int(movedVertices.size());
  report.Seconds["smoothing"] = SecondsSince(stage);

  // (3a) The resampling mesh over the smoothed Md (Sec. 6.4.3), patch by patch.
  stage = Clock::now();
  PointMatrix<3> resampledAfter = smoothedAfter;
  if (options.ResampleByEmbedding && method != SkinSlidingMethod::SmoothingOnly)
  {
    for (const TriangleMatrix & patchTriangles : patches)
    {
      const bool resampled = ResampleOnCommonSquare(
        patchTriangles, smoothedBefore, smoothedAfter, resampledAfter, report.CircleEmbeddedPatches);
      ++(resampled ? report.ResampledPatches : report.IdentityPatches);
    }
  }
  else
  {
    report.IdentityPatches = int(patches.size());
  }
  report.Seconds["resampling"] = SecondsSince(stage);

  // (3) Detail restoration by Laplacian coordinates (Eq. 6.16 / 6.17), (4) everything outside the patches fixed.
  stage = Clock::now();
  PointMatrix<3> result;
  if (method == SkinSlidingMethod::SmoothingOnly)
  {
    result = smoothedAfter;
  }
  else
  {
    DetailTransferOptions transferOptions;
    transferOptions.ConstraintWeight = std::numeric_limits<double>::infinity();
    // The Yang et al. baseline adds the detail as it is; only ours drops the tangential part.
    transferOptions.NormalDetailOnly = options.NormalDetailOnly && method == SkinSlidingMethod::GraphLaplacian;
    if (fixed.empty())
    {
      // No vertex outside the deformed patches: soft constraints towards the smoothed Md everywhere.
      transferOptions.ConstraintWeight = 1.0;
      for (Eigen::Index v = 0; v < before.rows(); ++v)
      {
        fixed.push_back(int(v));
      }
    }
    const DetailTransfer transfer = method == SkinSlidingMethod::GraphLaplacian ? DetailTransfer::RotationAndScale
                                                                                : DetailTransfer::LinearInterpolation;
    result = TransferDetail(before, smoothedBefore, resampledAfter, triangles, fixed, transfer, transferOptions);
  }
  report.Seconds["detail"] = SecondsSince(stage);

  // Measurements.
  report.Before = ComputeTriangleQuality(after, deformedTriangles);
  report.After = ComputeTriangleQuality(result, deformedTriangles);
  const double volume = SignedVolume(after, triangles);
  report.VolumeChange = (SignedVolume(result, triangles) - volume) / std::abs(volume);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
  {
    if (FaceNormal(result, triangles, f).dot(FaceNormal(after, triangles, f)) <= 0.0)
    {
      ++report.FlippedFaces;
    }
  }
  const double edge = MeanEdgeLength(after, triangles);
  if (!movedVertices.empty())
  {
    const Eigen::SparseMatrix<double> laplacian = UniformLaplacian(before.rows(), triangles);
    const PointMatrix<3> detail0 = DeltaCoordinates(laplacian, before) - DeltaCoordinates(laplacian, smoothedBefore);
    const PointMatrix<3> detailResult =
      DeltaCoordinates(laplacian, result) - DeltaCoordinates(laplacian, resampledAfter);
    const PointMatrix<3> normals0 = AreaWeightedVertexNormals(smoothedBefore, triangles);
    const PointMatrix<3> normalsD = AreaWeightedVertexNormals(resampledAfter, triangles);
    double sum = 0.0;
    for (const Eigen::Index v : movedVertices)
    {
      const double d0 = detail0.row(v).dot(normals0.row(v));
      const double dr = detailResult.row(v).dot(normalsD.row(v));
      sum += (dr - d0) * (dr - d0);
    }
    report.DetailError = std::sqrt(sum / double(movedVertices.size())) / edge;

    const std::vector<double> distances = SurfaceDistances(result, movedVertices, after, triangles);
    double total = 0.0;
    for (const double d : distances)
    {
      total += d;
      report.MaximumSurfaceDistance = std::max(report.MaximumSurfaceDistance, d / edge);
    }
    report.MeanSurfaceDistance = total / double(distances.size()) / edge;
  }
  report.Seconds["total"] = SecondsSince(start);
  return result;
}

} // namespace foldfree
