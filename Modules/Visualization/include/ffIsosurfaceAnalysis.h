#pragma once

// What `foldfree isosurface` computes, callable without the command line: the surface of a label region or a
// threshold, the numbers that show a fold, the values of a second volume at its vertices, and slice pictures.
#include "ffSurfaceChecks.h"
#include "ffSurfaceRendering.h"
#include "ffTriangleSurface.h"
#include "ffVolumeSurface.h"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>

namespace foldfree
{

/** The surface checks as a report record: vertices, triangles, edges, components, euler_characteristic,
 * boundary_edges, non_manifold_edges, degenerate_triangles, closed, consistently_oriented, self_intersecting_pairs. */
nlohmann::json
ToJSON(const SurfaceCheckReport & check);

/** Settings of AnalyzeIsosurface: exactly one of Label and Threshold. */
struct IsosurfaceSettings
{
  std::optional<double> Label;
  std::optional<double> Threshold;
  /** Windowed-sinc smoothing iterations (0: none). */
  unsigned int SmoothIterations{ 0 };
};

/** \class IsosurfaceAnalysis
 * \brief The extracted surface and what it was measured by.
 * \ingroup FoldFreeVisualization
 */
struct IsosurfaceAnalysis
{
  /** With the colour volume's values as point data named after it. */
  TriangleSurface Surface;
  SurfaceCheckReport Check;
  double EnclosedVolume{ 0.0 };
  /** "label 1" or "threshold 0.5". */
  std::string What;
  std::optional<double> Label;
  std::optional<double> Threshold;
  unsigned int SmoothIterations{ 0 };
  /** The colour volume sampled (trilinear) at the vertices; empty without one. */
  Eigen::VectorXd Scalars;
  double ExtractSeconds{ 0.0 };
  double CheckSeconds{ 0.0 };

  /** The checks (ToJSON(SurfaceCheckReport)) and label, threshold, smooth_iterations, enclosed_volume, color_by
   * (min, max, vertices_at_or_below_0; null without a colour volume). */
  nlohmann::json
  ToJSON() const;
};

/** Extracts the surface (ExtractLabelSurface or ExtractIsosurface, then SmoothSurface), samples `colour` at its
 * vertices when it has values (as point data `colourName`), and checks it (self-intersections included). Throws
 * InputError beginning with `context` and the label or threshold, e.g. "--image 'x.nii.gz' (label 1): ...". */
IsosurfaceAnalysis
AnalyzeIsosurface(const ScalarVolume & volume,
                  const ScalarVolume & colour,
                  const std::string & colourName,
                  const IsosurfaceSettings & settings,
                  const std::string & context);

/** True when `a` and `b` lie on the same grid (size, and origin, spacing and direction to 1e-6). */
bool
SameVolumeGrid(const ScalarVolume & a, const ScalarVolume & b);

/** Writes the axial, coronal and sagittal slices of `volume` (WriteSlicePNG) through the centre of `landmarks`, or of
 * the volume when there are none, to `paths` in that order; `options` gives the overlay range and the rest. */
void
WriteOrthogonalSlicePNGs(const ScalarVolume & volume,
                         const ScalarVolume & overlay,
                         const PointMatrix<3> & landmarks,
                         const SliceImageOptions & options,
                         const std::array<std::string, 3> & paths);

} // namespace foldfree
