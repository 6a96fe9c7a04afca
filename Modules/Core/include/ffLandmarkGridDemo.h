#pragma once

// What `foldfree demo` computes, callable without the command line: a regular grid around a landmark pair table
// deformed by the foldover-free iteration, measured at its points, against the one-shot RBF on the same grid.
#include "ffFoldoverFreeDeformation.h"
#include "ffLandmarkPairTable.h"
#include "ffReportJSON.h"

#include <nlohmann/json.hpp>

#include <optional>

namespace foldfree
{

/** Settings of DeformLandmarkGrid. */
struct LandmarkGridDemoSettings
{
  /** Grid points per axis, and how far the grid reaches beyond the landmarks' bounding box (landmark units). */
  int GridSize{ 41 };
  double Margin{ 10.0 };
  /** Kernel, safety factor, iteration limit, rerouting, observer. The Tolerance is replaced by `Tolerance`. */
  FoldoverFreeDeformationOptions Deformation;
  /** Default (DESIGN.md): 1e-3 of the grid spacing. */
  std::optional<double> Tolerance;
  /** The one-shot RBF (single solve) on the same grid, the comparison the demo exists for. */
  bool CompareOneShot{ true };
};

/** The grid DeformLandmarkGrid samples: its point count and spacing (the largest over the axes). */
struct LandmarkGridGeometry
{
  Eigen::Index Samples{ 0 };
  double Spacing{ 1.0 };
};

LandmarkGridGeometry
LandmarkGridAround(const LandmarkPairTable & table, const LandmarkGridDemoSettings & settings);

/** \class LandmarkGridDemoResult
 * \brief How the solve went, how close the landmarks came, and det J at the grid points.
 * \ingroup FoldFreeCore
 */
struct LandmarkGridDemoResult
{
  unsigned int Dimension{ 3 };
  LandmarkGridGeometry Grid;
  SolveReport Solve;
  /** |T(fixed_i) - moving_i| through the composite map, not the solver's bookkeeping. */
  ConstraintReport Constraints;
  /** Of the grid points: folded where det J is not finite and positive. */
  QualityReport Quality;
  /** The one-shot RBF's det J at the same points, when compared. */
  std::optional<QualityReport> OneShot;
  double Seconds{ 0.0 };

  /** dimension, samples, grid_spacing, solve, constraints, quality, baselines.one_shot (a quality record). */
  nlohmann::json
  ToJSON() const;
};

/** Deforms the grid of LandmarkGridAround with DeformFoldoverFree (2-D or 3-D, as the table) and measures it. Throws
 * InputError as FoldoverFreeDeformation::Solve does. */
LandmarkGridDemoResult
DeformLandmarkGrid(const LandmarkPairTable & table, const LandmarkGridDemoSettings & settings);

} // namespace foldfree
