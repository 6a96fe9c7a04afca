#pragma once

// What `foldfree texmap` computes, callable without the command line: the convex embedding, the foldover-free
// re-parameterization with interior constraints, its stretch, and the baselines only when asked for.
#include "ffConstrainedReparameterization.h"
#include "ffDiskEmbedding.h"
#include "ffReportJSON.h"
#include "ffStretchMetrics.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace foldfree
{

/** Settings of ComputeConstrainedTextureMap. */
struct TextureMapSettings
{
  /** The convex domain the outer boundary is first laid on. */
  ConvexBoundary Boundary{ ConvexBoundary::Circle };
  /** Kernel, tolerance (uv units), iteration limit, observer, Steiner subdivision. */
  ReparameterizationOptions Reparameterization;
  /** Also compute the baselines (the one-shot RBF of Tang et al. 2003 and the constrained harmonic map) and count
   * their flips. Off by default: the production path computes the method only. */
  bool CompareBaselines{ false };
  /** How errors name the mesh and the constraints, e.g. "--mesh 'face.off'". */
  std::string MeshContext{ "the mesh" };
  std::string ConstraintsContext{ "the constraints" };
};

/** \class TextureMapResult
 * \brief The texture coordinates (input vertices first, Steiner vertices after) and the numbers they are checked by.
 * \ingroup FoldFreeParameterization
 */
struct TextureMapResult
{
  Eigen::Index InputVertices{ 0 };
  Eigen::Index InputTriangles{ 0 };
  std::size_t BoundaryLoops{ 0 };
  ReparameterizationResult Map;
  SolveReport Solve;
  ConstraintReport Constraints;
  /** Of the written triangles: flipped when their uv area is <= 0. */
  QualityReport Quality;
  StretchMetrics Stretch;
  /** Of the convex embedding, before the constraints. */
  StretchMetrics InitialStretch;
  std::optional<BaselineParameterization> OneShot;
  std::optional<BaselineParameterization> Harmonic;
  double EmbeddingSeconds{ 0.0 };
  double SolveSeconds{ 0.0 };
  double BaselineSeconds{ 0.0 };

  /** solve, constraints, quality, vertices, triangles, boundary_loops, stretch_l2, stretch_linf, initial_stretch_l2,
   * added_vertices, subdivision_rounds, anchored_boundary_vertices, and baselines (one_shot_rbf,
   * constrained_harmonic: flipped_triangles, max_residual) only when they were computed. */
  nlohmann::json
  ToJSON() const;
};

/** The quality of a parameterization as written: per triangle the ratio of its uv area to its surface area, relative
 * to the whole mesh's ratio (1: area kept up to the global scale); a triangle with uv area <= 0 is folded. */
QualityReport
TextureTriangleQuality(const PointMatrix<3> & vertices, const PointMatrix<2> & uv, const TriangleMatrix & triangles);

/** Embeds the disk-like mesh (EmbedDisk), checks the constraints (ValidateTextureConstraints), then
 * ReparameterizeWithConstraints; the baselines when settings.CompareBaselines. Throws InputError beginning with the
 * contexts of `settings`. */
TextureMapResult
ComputeConstrainedTextureMap(const PointMatrix<3> & vertices,
                             const TriangleMatrix & triangles,
                             const std::vector<int> & constraints,
                             const PointMatrix<2> & targets,
                             const TextureMapSettings & settings);

} // namespace foldfree
