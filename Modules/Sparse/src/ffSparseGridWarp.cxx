#include "ffSparseGridWarp.h"
#include "ffElapsedSeconds.h"

#include "ffInputError.h"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetTracker.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <type_traits>
#include <unordered_map>

namespace foldfree
{
namespace
{
using Clock = std::chrono::steady_clock;
using openvdb::Coord;
using openvdb::MaskTree;
using openvdb::Vec3d;

std::string
Count(std::size_t n)
{
  std::ostringstream text;
  if (n >= 1000000)
  {
    text << std::fixed << std::setprecision(2) << double(n) / 1e6 << "M";
  }
  else
  {
    text << n;
  }
  return text.str();
}

/** The leaves of a voxelized mask in a fixed order and each leaf's first row in the sample matrix: the candidates'
 * rows are the leaves' active voxels in leaf order, then in offset order inside a leaf. */
struct LeafRows
{
  std::vector<const MaskTree::LeafNodeType *> Leaves;
  std::vector<Eigen::Index> FirstRow;

  explicit LeafRows(const MaskTree & tree)
  {
    for (auto it = tree.cbeginLeaf(); it; ++it)
    {
      Leaves.push_back(it.getLeaf());
    }
    FirstRow.assign(Leaves.size() + 1, 0);
    for (std::size_t i = 0; i < Leaves.size(); ++i)
    {
      FirstRow[i + 1] = FirstRow[i] + Eigen::Index(Leaves[i]->onVoxelCount());
    }
  }

  Eigen::Index
  Rows() const
  {
    return FirstRow.back();
  }

  template <typename TFunction>
  void
  ForEachLeaf(TFunction && function) const
  {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, Leaves.size()),
                      [&](const tbb::blocked_range<std::size_t> & range)
                      {
                        for (std::size_t i = range.begin(); i != range.end(); ++i)
                        {
                          function(i, *Leaves[i], FirstRow[i]);
                        }
                      });
  }
};

Vec3d
RowVector(const PointMatrix<3> & points, Eigen::Index row)
{
  return Vec3d(points(row, 0), points(row, 1), points(row, 2));
}

PointMatrix<3>
CandidatePoints(const LeafRows & rows, const openvdb::math::Transform & transform)
{
  PointMatrix<3> points(rows.Rows(), 3);
  rows.ForEachLeaf(
    [&](std::size_t, const MaskTree::LeafNodeType & leaf, Eigen::Index row)
    {
      for (auto voxel = leaf.cbeginValueOn(); voxel; ++voxel, ++row)
      {
        const Vec3d world = transform.indexToWorld(voxel.getCoord());
        points.row(row) << world[0], world[1], world[2];
      }
    });
  return points;
}

struct CoordHash
{
  std::size_t
  operator()(const Coord & c) const
  {
    return std::size_t(c.x()) * 73856093u ^ std::size_t(c.y()) * 19349663u ^ std::size_t(c.z()) * 83492791u;
  }
};

Coord
Rounded(const Vec3d & p)
{
  return Coord(int(std::lround(p[0])), int(std::lround(p[1])), int(std::lround(p[2])));
}

/** Where T^-1 sends the input's active region, before T is known: every input leaf's box corners go through the
 * opposite foldover-free map S (moving -> fixed, solved at the corners only); the leaf's active voxels are placed by
 * trilinear interpolation of its corner images, and the set is dilated by what the largest stretch of a leaf edge
 * can leave open between the images of neighbouring voxels, plus the margin. */
MaskTree
EstimateOutputRegion(const MaskTree & inputMask,
                     const openvdb::math::Transform & transform,
                     const PointMatrix<3> & fixed,
                     const PointMatrix<3> & moving,
                     const SparseWarpOptions & options,
                     int & dilation)
{
  constexpr int LeafDim = int(MaskTree::LeafNodeType::DIM);
  std::vector<const MaskTree::LeafNodeType *> leaves;
  for (auto it = inputMask.cbeginLeaf(); it; ++it)
  {
    leaves.push_back(it.getLeaf());
  }
  // Leaves share corners: one sample per distinct corner.
  std::unordered_map<Coord, Eigen::Index, CoordHash> cornerRow;
  std::vector<std::array<Eigen::Index, 8>> leafCorners(leaves.size());
  std::vector<Coord> corners;
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    const Coord origin = leaves[i]->origin();
    for (int c = 0; c < 8; ++c)
    {
      const Coord corner = origin.offsetBy((c & 1) * LeafDim, ((c >> 1) & 1) * LeafDim, ((c >> 2) & 1) * LeafDim);
      const auto inserted = cornerRow.emplace(corner, Eigen::Index(corners.size()));
      if (inserted.second)
      {
        corners.push_back(corner);
      }
      leafCorners[i][std::size_t(c)] = inserted.first->second;
    }
  }
  PointMatrix<3> cornerPoints(Eigen::Index(corners.size()), 3);
  for (std::size_t k = 0; k < corners.size(); ++k)
  {
    // A leaf's box ends half a voxel outside its first and last voxel centres.
    const Vec3d world = transform.indexToWorld(corners[k].asVec3d() - Vec3d(0.5));
    cornerPoints.row(Eigen::Index(k)) << world[0], world[1], world[2];
  }
  FoldoverFreeDeformationOptions opposite = options.Deformation;
  opposite.Observer = nullptr;
  opposite.StepLimiter = nullptr;
  const DeformationResult<3> estimate = DeformFoldoverFree<3>(std::move(cornerPoints), moving, fixed, opposite);
  std::vector<Vec3d> cornerImages(corners.size());
  for (std::size_t k = 0; k < corners.size(); ++k)
  {
    cornerImages[k] = transform.worldToIndex(RowVector(estimate.Positions, Eigen::Index(k)));
  }

  struct ThreadPart
  {
    std::vector<Coord> Voxels;
    double Stretch{ 0.0 };
  };
  tbb::enumerable_thread_specific<ThreadPart> parts;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size()),
                    [&](const tbb::blocked_range<std::size_t> & range)
                    {
                      ThreadPart & part = parts.local();
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                      {
                        Vec3d q[8];
                        for (int c = 0; c < 8; ++c)
                        {
                          q[c] = cornerImages[std::size_t(leafCorners[i][std::size_t(c)])];
                        }
                        for (int c = 0; c < 8; ++c)
                        {
                          for (int axis = 0; axis < 3; ++axis)
                          {
                            if (!(c & (1 << axis)))
                            {
                              part.Stretch = std::max(part.Stretch, (q[c | (1 << axis)] - q[c]).length() / LeafDim);
                            }
                          }
                        }
                        const Coord origin = leaves[i]->origin();
                        for (auto voxel = leaves[i]->cbeginValueOn(); voxel; ++voxel)
                        {
                          const Vec3d t = (voxel.getCoord() - origin).asVec3d() + Vec3d(0.5);
                          const Vec3d u = t / double(LeafDim);
                          Vec3d p(0.0);
                          for (int c = 0; c < 8; ++c)
                          {
                            const double w = ((c & 1) ? u[0] : 1.0 - u[0]) * ((c & 2) ? u[1] : 1.0 - u[1]) *
                                             ((c & 4) ? u[2] : 1.0 - u[2]);
                            p += w * q[c];
                          }
                          part.Voxels.push_back(Rounded(p));
                        }
                      }
                    });
  MaskTree region(false);
  double stretch = 0.0;
  {
    openvdb::tree::ValueAccessor<MaskTree> accessor(region);
    for (ThreadPart & part : parts)
    {
      stretch = std::max(stretch, part.Stretch);
      for (const Coord & voxel : part.Voxels)
      {
        accessor.setValueOn(voxel);
      }
      std::vector<Coord>().swap(part.Voxels);
    }
  }
  // Images of neighbouring voxels up to `stretch` apart round to voxels with gaps of at most ceil(stretch) - 1.
  dilation = std::max(0, int(std::ceil(stretch)) - 1) + options.MarginVoxels;
  openvdb::tools::dilateActiveValues(
    region, dilation, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::EXPAND_TILES);
  region.voxelizeActiveTiles();
  if (options.Log)
  {
    std::ostringstream line;
    line << "output region estimate: opposite map on " << corners.size() << " leaf corners ("
         << estimate.Iterations.size() << " iterations), largest leaf stretch " << std::setprecision(3) << stretch
         << ", dilated by " << dilation << " voxels: " << Count(region.activeVoxelCount()) << " candidate voxels";
    options.Log(line.str());
  }
  return region;
}

constexpr double StencilWeightThreshold = 1e-6;
constexpr int RenormalizationIterations = 8;

/** The warped value at index-space point p of the input and whether an active input voxel contributed to it. */
template <typename TAccessor, typename TValue>
double
SampleInput(const TAccessor & accessor,
            const Vec3d & p,
            SparseInterpolation interpolation,
            bool & touchesActive,
            bool & allActive)
{
  TValue value{};
  if (interpolation == SparseInterpolation::Nearest)
  {
    touchesActive = allActive = accessor.probeValue(Rounded(p), value);
    return double(value);
  }
  if constexpr (std::is_floating_point<TValue>::value)
  {
    if (interpolation == SparseInterpolation::Quadratic)
    {
      touchesActive = allActive = openvdb::tools::QuadraticSampler::sample(accessor, p, value);
      return double(value);
    }
  }
  const Coord base(int(std::floor(p[0])), int(std::floor(p[1])), int(std::floor(p[2])));
  const Vec3d f = p - base.asVec3d();
  double sum = 0.0;
  touchesActive = false;
  allActive = true;
  for (int c = 0; c < 8; ++c)
  {
    const double w = ((c & 1) ? f[0] : 1.0 - f[0]) * ((c & 2) ? f[1] : 1.0 - f[1]) * ((c & 4) ? f[2] : 1.0 - f[2]);
    const bool on = accessor.probeValue(base.offsetBy(c & 1, (c >> 1) & 1, (c >> 2) & 1), value);
    // A voxel without weight does not reach the sample (rounding leaves weights of 1e-12 where a map is a whole-voxel
    // shift): the identity and such shifts keep the input's active set.
    touchesActive = touchesActive || (on && w > StencilWeightThreshold);
    allActive = allActive && (on || w <= StencilWeightThreshold);
    sum += w * double(value);
  }
  return sum;
}

template <typename TValue>
TValue
ToValue(double value)
{
  if constexpr (std::is_integral<TValue>::value)
  {
    const double low = double(std::numeric_limits<TValue>::lowest());
    const double high = double(std::numeric_limits<TValue>::max());
    return TValue(std::round(std::clamp(value, low, high)));
  }
  else
  {
    return TValue(value);
  }
}

/** A grid named `name` of `tree` (built on the candidates) cut to the active voxels of `output`, with its transform. */
template <typename TResultGrid, typename TOutputGrid>
typename TResultGrid::Ptr
GridOnActiveVoxels(const std::shared_ptr<typename TResultGrid::TreeType> & tree,
                   const TOutputGrid & output,
                   const std::string & name)
{
  tree->topologyIntersection(output.tree());
  openvdb::tools::pruneInactive(*tree);
  auto grid = TResultGrid::create(tree);
  grid->setTransform(output.transform().copy());
  grid->setName(name);
  return grid;
}

template <typename TGrid>
SparseWarpResult
WarpTypedGrid(const TGrid & input,
              const PointMatrix<3> & fixed,
              const PointMatrix<3> & moving,
              SparseWarpOptions options)
{
  using TreeType = typename TGrid::TreeType;
  using ValueType = typename TGrid::ValueType;
  const auto start = Clock::now();
  SparseWarpResult result;
  const openvdb::math::Transform & transform = input.transform();
  if (!transform.isLinear())
  {
    throw InputError("the grid's transform is not linear (frustum grids cannot be warped here)");
  }
  const bool levelSet = input.getGridClass() == openvdb::GRID_LEVEL_SET;
  if (levelSet && !std::is_floating_point<ValueType>::value)
  {
    throw InputError("a level set must hold float or double values");
  }
  if (options.Interpolation == SparseInterpolation::Quadratic && !std::is_floating_point<ValueType>::value)
  {
    throw InputError("quadratic interpolation needs a float or double grid (label grids: nearest)");
  }
  const ValueType background = input.background();
  result.InputActiveVoxels = std::size_t(input.activeVoxelCount());
  if (result.InputActiveVoxels == 0)
  {
    throw InputError("the grid has no active voxels");
  }
  const Vec3d voxelSize = transform.voxelSize();
  if (!(options.Deformation.Tolerance > 0.0))
  {
    options.Deformation.Tolerance = 1e-3 * std::min({ voxelSize[0], voxelSize[1], voxelSize[2] });
  }
  result.Tolerance = options.Deformation.Tolerance;

  // A landmark far outside the active region is almost always a coordinate-system mistake (RAS read as LPS).
  const openvdb::CoordBBox activeBox = input.evalActiveVoxelBoundingBox();
  const auto checkLandmarks = [&](const PointMatrix<3> & landmarks, const char * which)
  {
    for (Eigen::Index k = 0; k < landmarks.rows(); ++k)
    {
      const Vec3d index = transform.worldToIndex(RowVector(landmarks, k));
      for (int d = 0; d < 3; ++d)
      {
        const double margin = 2.0 + 0.5 * double(activeBox.dim()[d]);
        if (!(index[d] >= double(activeBox.min()[d]) - margin && index[d] <= double(activeBox.max()[d]) + margin))
        {
          std::ostringstream message;
          message << which << " landmark " << k + 1 << " at (" << landmarks(k, 0) << ", " << landmarks(k, 1) << ", "
                  << landmarks(k, 2) << ") lies far outside the grid's active voxels (index bounding box "
                  << activeBox.min() << " to " << activeBox.max() << ", the landmark at index " << index
                  << "); is it in RAS instead of LPS?";
          throw InputError(message.str());
        }
      }
    }
  };
  checkLandmarks(fixed, "fixed");
  checkLandmarks(moving, "moving");
  options.Deformation.Validate();

  MaskTree inputMask(input.tree(), false, openvdb::TopologyCopy());
  inputMask.voxelizeActiveTiles();
  int dilation = 0;
  SparseWarpOptions estimateOptions = options;
  if (levelSet && options.RenormalizeLevelSet)
  {
    // Renormalization grows the band by a layer (below): one more layer of candidates.
    estimateOptions.MarginVoxels += 1;
  }
  MaskTree candidates = EstimateOutputRegion(inputMask, transform, fixed, moving, estimateOptions, dilation);
  // One active voxel of every input leaf: their exact preimages under T must be candidates.
  PointMatrix<3> probes(Eigen::Index(inputMask.leafCount()), 3);
  {
    Eigen::Index row = 0;
    for (auto leaf = inputMask.cbeginLeaf(); leaf; ++leaf, ++row)
    {
      const Vec3d world = transform.indexToWorld(leaf->cbeginValueOn().getCoord());
      probes.row(row) << world[0], world[1], world[2];
    }
  }
  result.EstimateSeconds = SecondsSince(start);

  typename TGrid::Ptr output;
  Eigen::VectorXd logDet;
  // T(x) of the last round's candidates, kept for the displacement grid.
  PointMatrix<3> images;
  std::unique_ptr<LeafRows> rows;
  const auto log = [&options](const std::string & line)
  {
    if (options.Log)
    {
      options.Log(line);
    }
  };
  for (unsigned int round = 1;; ++round)
  {
    const auto solveStart = Clock::now();
    rows = std::make_unique<LeafRows>(candidates);
    log("round " + std::to_string(round) + ": solving on " + Count(std::size_t(rows->Rows())) + " candidate voxels");
    DeformationResult<3> deformation =
      DeformFoldoverFree<3>(CandidatePoints(*rows, transform), fixed, moving, options.Deformation);
    result.SolveSeconds += SecondsSince(solveStart);

    const auto resampleStart = Clock::now();
    auto tree = std::make_shared<TreeType>(candidates, background, openvdb::TopologyCopy());
    {
      const PointMatrix<3> & positions = deformation.Positions;
      const SparseInterpolation interpolation = options.Interpolation;
      const double band = double(background);
      rows->ForEachLeaf(
        [&](std::size_t, const MaskTree::LeafNodeType & leaf, Eigen::Index row)
        {
          openvdb::tree::ValueAccessor<const TreeType> accessor(input.tree());
          auto * target = tree->probeLeaf(leaf.origin());
          for (auto voxel = leaf.cbeginValueOn(); voxel; ++voxel, ++row)
          {
            const Vec3d p = transform.worldToIndex(RowVector(positions, row));
            bool active = false;
            bool allActive = false;
            double value = SampleInput<decltype(accessor), ValueType>(accessor, p, interpolation, active, allActive);
            if (levelSet)
            {
              // Inactive voxels of a level set hold +-background, not distances: a value is a distance only when
              // its whole stencil lies in the band. Outside it only the side of the surface matters.
              active = allActive && std::abs(value) < band;
              if (!active)
              {
                value = value < 0.0 ? -band : band;
              }
            }
            else if (!active)
            {
              value = double(background);
            }
            const openvdb::Index offset = voxel.pos();
            target->setValueOnly(offset, ToValue<ValueType>(value));
            if (!active)
            {
              target->setValueOff(offset);
            }
          }
        });
    }
    output = input.copyWithNewTree();
    output->setTree(tree);
    if (levelSet)
    {
      openvdb::tools::pruneLevelSet(output->tree());
      openvdb::tools::signedFloodFill(output->tree());
    }
    else
    {
      openvdb::tools::pruneInactive(output->tree());
    }
    result.LevelSetRenormalized = false;
    if constexpr (std::is_floating_point<ValueType>::value)
    {
      if (levelSet && options.RenormalizeLevelSet && output->activeVoxelCount() > 0)
      {
        if (!transform.hasUniformScale())
        {
          log("level set not renormalized: its voxels are not cubes (OpenVDB's level sets assume they are)");
        }
        else
        {
          const auto renormalizeStart = Clock::now();
          // The band lost a layer where stencils left it (whole-stencil rule above): one layer back, then the Eikonal
          // equation iterated in the band (OpenVDB's tracker), voxels beyond the background trimmed. Cost follows
          // the band; a rebuild through a mesh (levelSetRebuild) gives the same zero level at ten times the time.
          openvdb::tools::LevelSetTracker<TGrid> tracker(*output);
          tracker.setNormCount(RenormalizationIterations);
          tracker.dilate(1);
          tracker.normalize();
          tracker.prune();
          result.LevelSetRenormalized = true;
          result.RenormalizeSeconds += SecondsSince(renormalizeStart);
        }
      }
    }
    result.ResampleSeconds += SecondsSince(resampleStart);

    // Closed: every active voxel's 26 neighbours were candidates, and the probes' preimages are candidates.
    MaskTree missing(output->tree(), false, openvdb::TopologyCopy());
    missing.voxelizeActiveTiles();
    openvdb::tools::dilateActiveValues(missing, 1, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::EXPAND_TILES);
    {
      Eigen::Index failures = 0;
      const PointMatrix<3> preimages = deformation.Map.InverseTransformPoints(probes, 1e-6, &failures);
      openvdb::tree::ValueAccessor<MaskTree> accessor(missing);
      for (Eigen::Index k = 0; k < preimages.rows(); ++k)
      {
        accessor.setValueOn(Rounded(transform.worldToIndex(RowVector(preimages, k))));
      }
    }
    missing.topologyDifference(candidates);
    result.UncoveredVoxels = std::size_t(missing.activeVoxelCount());
    logDet = std::move(deformation.LogJacobianDeterminant);
    if (options.ComputeDisplacement)
    {
      images = std::move(deformation.Positions);
    }
    result.Map = std::move(deformation.Map);
    result.Iterations = std::move(deformation.Iterations);
    result.Converged = deformation.Converged;
    result.Residual = deformation.Residual;
    result.StopReason = deformation.StopReason;
    result.RegionRounds = round;
    if (result.UncoveredVoxels == 0)
    {
      break;
    }
    if (round >= options.MaximumRegionRounds)
    {
      log("the output region did not close after " + std::to_string(round) +
          " rounds: " + Count(result.UncoveredVoxels) + " voxels outside the candidates");
      break;
    }
    log("round " + std::to_string(round) + ": " + Count(result.UncoveredVoxels) +
        " voxels next to the output lie outside the candidates; growing the region");
    openvdb::tools::dilateActiveValues(
      missing, dilation, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::EXPAND_TILES);
    candidates.topologyUnion(missing);
    candidates.voxelizeActiveTiles();
  }

  const auto finishStart = Clock::now();
  result.CandidateVoxels = std::size_t(rows->Rows());
  result.OutputActiveVoxels = std::size_t(output->activeVoxelCount());
  const openvdb::CoordBBox outputBox = output->evalActiveVoxelBoundingBox();
  result.BoundingBoxVoxels = outputBox.empty() ? 0 : std::size_t(outputBox.volume());
  if (logDet.size() > 0)
  {
    result.MinimumJacobianDeterminant = std::exp(logDet.minCoeff());
    result.MaximumJacobianDeterminant = std::exp(logDet.maxCoeff());
  }

  // det J and the displacement on the candidates, then cut to the output's active voxels.
  auto jacobianTree = std::make_shared<openvdb::FloatTree>(candidates, 0.0f, openvdb::TopologyCopy());
  std::shared_ptr<openvdb::Vec3fTree> displacementTree;
  if (options.ComputeDisplacement)
  {
    displacementTree = std::make_shared<openvdb::Vec3fTree>(candidates, openvdb::Vec3f(0.0f), openvdb::TopologyCopy());
  }
  rows->ForEachLeaf(
    [&](std::size_t, const MaskTree::LeafNodeType & leaf, Eigen::Index row)
    {
      auto * jacobianLeaf = jacobianTree->probeLeaf(leaf.origin());
      auto * displacementLeaf = displacementTree ? displacementTree->probeLeaf(leaf.origin()) : nullptr;
      for (auto voxel = leaf.cbeginValueOn(); voxel; ++voxel, ++row)
      {
        jacobianLeaf->setValueOnly(voxel.pos(), float(std::exp(logDet(row))));
        if (displacementLeaf)
        {
          const Vec3d x = transform.indexToWorld(voxel.getCoord());
          displacementLeaf->setValueOnly(voxel.pos(),
                                         openvdb::Vec3f(Vec3d(images(row, 0), images(row, 1), images(row, 2)) - x));
        }
      }
    });
  result.JacobianDeterminant = GridOnActiveVoxels<openvdb::FloatGrid>(jacobianTree, *output, "jacobian_determinant");
  result.JacobianDeterminant->setGridClass(openvdb::GRID_FOG_VOLUME);
  for (auto value = result.JacobianDeterminant->cbeginValueOn(); value; ++value)
  {
    if (!(*value > 0.0f) || !std::isfinite(*value))
    {
      result.FoldedVoxels += value.isVoxelValue() ? 1 : std::size_t(value.getVoxelCount());
    }
  }
  if (displacementTree)
  {
    result.Displacement = GridOnActiveVoxels<openvdb::Vec3fGrid>(displacementTree, *output, "displacement");
    result.Displacement->setVectorType(openvdb::VEC_CONTRAVARIANT_ABSOLUTE);
  }
  result.Output = output;
  result.ResampleSeconds += SecondsSince(finishStart);
  return result;
}
} // namespace

SparseWarpResult
WarpSparseGrid(const openvdb::GridBase & input,
               const PointMatrix<3> & fixed,
               const PointMatrix<3> & moving,
               const SparseWarpOptions & options)
{
  InitializeOpenVDB();
  if (options.MarginVoxels < 0 || options.MaximumRegionRounds < 1)
  {
    throw InputError("sparse warp options: MarginVoxels must be >= 0 and MaximumRegionRounds >= 1");
  }
  if (const auto * grid = dynamic_cast<const openvdb::FloatGrid *>(&input))
  {
    return WarpTypedGrid(*grid, fixed, moving, options);
  }
  if (const auto * grid = dynamic_cast<const openvdb::DoubleGrid *>(&input))
  {
    return WarpTypedGrid(*grid, fixed, moving, options);
  }
  if (const auto * grid = dynamic_cast<const openvdb::Int32Grid *>(&input))
  {
    return WarpTypedGrid(*grid, fixed, moving, options);
  }
  throw InputError("grid '" + input.getName() + "' has type " + input.type() +
                   "; warping supports float, double and int32 grids");
}

} // namespace foldfree
