#pragma once

// A planar domain deformed onto positional constraints, as a library user calls it: the constraint points inserted
// into the mesh, the foldover-free deformation (Sec. 5.2.1), optionally the local/global baselines of Fig. 5-2 to
// compare with, and a report of all of it in the shared schema (Documentation/foldfree-report.schema.json).
#include "ffFoldoverFreeShapeDeformation.h"
#include "ffPlanarConstraintFile.h"
#include "ffPlanarMeshes.h"
#include "ffReportJSON.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace foldfree
{

/** Settings of DeformPlanarDomain. */
struct PlanarDeformationSettings
{
  /** The solver's options, but for the tolerance (Tolerance below replaces Options.Tolerance). */
  ShapeDeformationOptions Options{};
  /** Constraint tolerance in the mesh's units; <= 0 means 1e-3 of the domain's larger side. */
  double Tolerance{ 0.0 };
  /** Also run the ARAP and eigenvalue-clamping baselines (they fold; off in production). */
  bool CompareBaselines{ false };
  /** Unit of the mesh coordinates in the report: "pixel" for images and shapes, "model" for meshes. */
  std::string Unit{ "model" };
  /** Names the constraints in InsertPoints' errors, e.g. "--constraints 'xy.csv'". */
  std::string ConstraintContext{ "constraints" };
};

/** What the baselines did to the same mesh and constraints. */
struct PlanarDeformationBaselines
{
  DeformationDistortion ARAP;
  DeformationDistortion EigenvalueClamping;
};

/** The deformation of a planar domain and what it did. */
struct PlanarDeformationResult
{
  ShapeDeformationResult Deformation;
  /** The mesh vertex of each constraint, and its target. */
  std::vector<int> ConstraintVertices;
  PointMatrix<2> Targets;
  /** Vertices of the input mesh, and the mesh's size once the constraint points were inserted. */
  Eigen::Index InputVertices{ 0 };
  Eigen::Index MeshVertices{ 0 };
  Eigen::Index MeshTriangles{ 0 };
  LocalStepBound Bound{ LocalStepBound::RotationAndStretch };
  double Tolerance{ 0.0 };
  std::string Unit{ "model" };
  std::optional<PlanarDeformationBaselines> Baselines;
  double SolveSeconds{ 0.0 };
  double BaselineSeconds{ 0.0 };

  /** "solve", "constraints", "quality" (triangles of the deformed mesh), "vertices", "constraint_count",
   * "constraint_vertices_inserted", "triangles", "bound", "local_global_iterations", "local_global_residual",
   * "finishing_iterations", "added_vertices", "distortion", and "baselines" when they ran. */
  nlohmann::json
  ToJSON() const;
};

/** A planar mesh from a triangle surface in z = 0: the triangles consistently oriented, turned counter-clockwise if
 * they all run the other way (`reversed` says so, so an output can keep the input's orientation). Throws InputError
 * beginning with `context` for a surface off z = 0, a non-manifold one, or a degenerate or flipped triangle. */
PlanarMesh
PlanarMeshFromSurface(const PointMatrix<3> & vertices,
                      const TriangleMatrix & triangles,
                      const std::string & context,
                      bool & reversed);

/** Deforms `mesh` (counter-clockwise, no flipped triangle) so that each constraint source moves to its target:
 * the sources are inserted as vertices (InsertPoints, snapping within 1e-9 of the domain), then
 * DeformShapeFoldoverFree, then the baselines when asked. Throws InputError as those do. */
PlanarDeformationResult
DeformPlanarDomain(PlanarMesh mesh, const PlanarConstraints & constraints, const PlanarDeformationSettings & settings);

/** "rotation-stretch" or "alpha". */
std::string
LocalStepBoundName(LocalStepBound bound);

/** A foldover-free shape deformation as the report's solve: the local/global steps (delta = the step fraction,
 * min_step_det = the smallest area ratio) followed by the finishing RBF iteration's records. */
SolveReport
ShapeSolveReport(const ShapeDeformationResult & deformation, LocalStepBound bound, double tolerance, std::string unit);

/** |Y_c - target| of each constraint. */
ConstraintReport
ShapeConstraintReport(const ShapeDeformationResult & deformation,
                      const std::vector<int> & constraints,
                      const PointMatrix<2> & targets);

/** det J of every triangle of the deformed mesh (its area ratio deformed / rest); folded = det J <= 0. */
QualityReport
ShapeQualityReport(const ShapeDeformationResult & deformation);

/** flipped_triangles, mean_condition_number, max_condition_number, arap_energy. */
nlohmann::json
ToJSON(const DeformationDistortion & distortion);

} // namespace foldfree
