#pragma once

// What `foldfree tetwarp` computes, callable without the command line: a label region or closed surfaces become a
// TetGen mesh, and the mesh is deformed onto landmarks with the per-tetrahedron check; the result serialises itself
// in the report schema (ffReportJSON.h).
#include "ffReportJSON.h"
#include "ffTetrahedralMesh.h"
#include "ffTetrahedralMeshDeformation.h"
#include "ffTetrahedralize.h"
#include "ffVolumeSurface.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** RAS <-> LPS: x and y change sign (an involution with determinant +1, so orientation and volumes are kept). */
void
FlipRASAndLPS(PointMatrix<3> & points);

/** \class TetrahedralMeshInput
 * \brief The mesh to deform and where it came from: read as it is, or made by TetGen.
 * \ingroup FoldFreeTetMesh
 */
struct TetrahedralMeshInput
{
  TetrahedralMesh Mesh;
  bool Tetrahedralized{ false };
  TetrahedralizationReport TetGen;
  std::string Description;

  /** "tetgen": switches, input_components, enclosed_regions, material_regions, seconds; null when read. */
  nlohmann::json
  TetGenJSON() const;
};

/** Settings of the label region -> surface -> TetGen pipeline. */
struct LabelTetrahedralizationSettings
{
  double Label{ 1.0 };
  /** Windowed-sinc smoothing iterations of the marching-cubes surface (0: none). */
  unsigned int SmoothIterations{ 0 };
  TetrahedralizationOptions TetGen;
};

/** Tetrahedralizes the closed `surfaces` (several for nested walls or layers). Throws InputError naming `source`. */
TetrahedralMeshInput
TetrahedralizeClosedSurfaces(const std::vector<TriangleSurface> & surfaces,
                             const TetrahedralizationOptions & options,
                             const std::string & source);

/** The region `settings.Label` of a label volume: its marching-cubes surface (smoothed if asked), one line about it
 * on `log`, then TetGen. Throws InputError naming `source` (e.g. "--label-image 'x.nii.gz' label 1") when the label
 * is absent or the surface cannot be meshed. */
TetrahedralMeshInput
TetrahedralizeLabelRegion(const ScalarVolume & labels,
                          const LabelTetrahedralizationSettings & settings,
                          const std::string & source,
                          std::ostream & log);

/** Self-intersecting triangle pairs of `boundary` with its vertices moved to `positions` (the deformed mesh's
 * vertices): where one wall would have passed through another. */
Eigen::Index
BoundarySelfIntersections(const TriangleSurface & boundary, const PointMatrix<3> & positions);

/** The quality of a deformed mesh as measured on its elements: the signed volume ratio (deformed / undeformed) of
 * every tetrahedron, folded when <= 0. */
QualityReport
TetrahedronVolumeQuality(const Eigen::VectorXd & volumeRatios);

/** Settings of WarpTetrahedralMesh. */
struct TetrahedralMeshWarpSettings
{
  /** Kernel, safety factor, iteration limit, rerouting, observer; set Tolerance to 0 for 1e-3 of the mean edge length
   * (FoldoverFreeDeformationOptions' own default is absolute). */
  FoldoverFreeDeformationOptions Deformation;
  /** Unit of the mesh coordinates for the report: "mm" (a label image) or "model" (mesh files). */
  std::string Unit{ "model" };
  /** Also apply the single-solve RBF (the baseline) and measure it the same way. */
  bool CompareOneShot{ false };
  /** Fraction done in [0, 1], on a log scale of the residual (as the ITK filters report it). */
  std::function<void(double)> Progress;
};

/** \class TetrahedralMeshWarpResult
 * \brief The deformed mesh, how it was reached and the numbers it is checked by.
 * \ingroup FoldFreeTetMesh
 */
struct TetrahedralMeshWarpResult
{
  TetrahedralMeshDeformationResult Deformed;
  SolveReport Solve;
  ConstraintReport Constraints;
  QualityReport Quality;
  /** The undeformed mesh's size. */
  Eigen::Index Vertices{ 0 };
  Eigen::Index Tetrahedra{ 0 };
  int Regions{ 1 };
  double MeanEdgeLength{ 0.0 };
  /** The region boundary and interface surfaces of the undeformed mesh (vertex indices of the mesh). */
  TriangleSurface Boundary;
  Eigen::Index BoundaryIntersections{ 0 };
  /** det J of the smooth map at the vertices. */
  Eigen::VectorXd VertexJacobian;
  double DeformSeconds{ 0.0 };
  /** With CompareOneShot. */
  std::optional<OneShotMeshDeformation> OneShot;
  QualityReport OneShotQuality;
  Eigen::Index OneShotBoundaryIntersections{ 0 };
  double OneShotSeconds{ 0.0 };

  /** solve, constraints, quality (of the deformed tetrahedra), mesh (vertices, tetrahedra, regions,
   * mean_edge_length, boundary_triangles), min/max_volume_ratio, min_det_j_vertices, min_det_j_centroids,
   * limited_steps, step_halvings, boundary_self_intersecting_pairs, and baselines.one_shot when compared. */
  nlohmann::json
  ToJSON() const;
};

/** Deforms `mesh` so that every `fixed` point lands on its `moving` point (DeformTetrahedralMesh), then measures the
 * result: landmark residuals through the composite map, the volume ratios, the boundary self-intersections, and the
 * one-shot baseline when asked. Throws InputError as DeformTetrahedralMesh does. */
TetrahedralMeshWarpResult
WarpTetrahedralMesh(const TetrahedralMesh & mesh,
                    const PointMatrix<3> & fixed,
                    const PointMatrix<3> & moving,
                    const TetrahedralMeshWarpSettings & settings);

} // namespace foldfree
