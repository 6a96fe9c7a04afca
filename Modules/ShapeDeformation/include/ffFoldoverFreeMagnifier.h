#pragma once

// The image and video magnifier of thesis Sec. 5.3: a region of interest is enlarged inside its own image, the view
// field between the enlarged ROI and the fixed image border is deformed without a fold, and the enlarged patch is
// blended in by Poisson cloning (Eq. 5.11). One deformation serves every frame of a video.
#include "ffPlanarDeformation.h"
#include "ffPlanarImageWarp.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace foldfree
{

/** Settings of PlanMagnification and MagnifyFrame. */
struct MagnifierSettings
{
  /** X, Y, W, H: the region of interest in pixels (x = column, y = row). */
  std::vector<double> ROI;
  /** Enlargement of the ROI, > 1. */
  double Zoom{ 2.0 };
  /** Grid step of the view field's mesh in pixels. */
  double Step{ 8.0 };
  /** Upsampler of the enlarged ROI (the stand-in for the thesis' super-resolution). */
  PlanarInterpolation Interpolation{ PlanarInterpolation::BSpline };
  /** Sampling of the deformed view field around it. */
  PlanarInterpolation FieldInterpolation{ PlanarInterpolation::Linear };
  /** Poisson cloning of the patch; off pastes it (to compare). */
  bool Blend{ true };
};

/** The magnification shared by all frames of one size: the deformed view field and the enlarged patch. */
struct MagnifierPlan
{
  MagnifierSettings Settings;
  ShapeDeformationResult Deformation;
  /** The mesh vertices constrained: the ROI boundary's first (RoiConstraints of them), then the image border's. */
  std::vector<int> Constraints;
  PointMatrix<2> Targets;
  Eigen::Index RoiConstraints{ 0 };
  /** The enlarged ROI's corners (pixels). */
  Eigen::RowVector2d Low = Eigen::RowVector2d::Zero();
  Eigen::RowVector2d High = Eigen::RowVector2d::Zero();
  /** The zoom measured on the deformed mesh: the ROI boundary's extent after against before, along x and y. */
  Eigen::RowVector2d MeasuredZoom = Eigen::RowVector2d::Ones();
  /** Distortion of the view field outside the enlarged ROI, over OutsideTriangles triangles. */
  DeformationDistortion OutsideDistortion;
  std::size_t OutsideTriangles{ 0 };
  /** Per output pixel, where it comes from (the deformed view field). */
  PointMatrix<2> WarpSources;
  /** Per patch pixel, where it comes from in the ROI (the enlarged patch), and the patch's place in the output. */
  PointMatrix<2> PatchSources;
  int PatchRow{ 0 }, PatchColumn{ 0 }, PatchHeight{ 0 }, PatchWidth{ 0 };
  double SolveSeconds{ 0.0 };

  /** "solve" (unit pixel), "constraints" (ROI and border), "quality" (triangles), "roi", "zoom", "measured_zoom",
   * "enlarged_roi", "interpolation", "field_interpolation", "blend", "vertices", "triangles", "roi_constraints",
   * "border_constraints", "distortion", "distortion_outside_roi". */
  nlohmann::json
  ToJSON() const;
};

/** One magnified picture. */
struct MagnifiedFrame
{
  PlanarImage::Pointer Image;
  /** The seam measure (SeamGradientJump) of the deformed view field alone (no patch): the image's own structure
   * across the border; of the pasted patch; and of the result. */
  double FieldSeam{ 0.0 };
  double NaiveSeam{ 0.0 };
  double BlendedSeam{ 0.0 };

  /** "seam_jump_view_field", "seam_jump_pasted", "seam_jump". */
  nlohmann::json
  ToJSON() const;
};

/** Throws InputError naming --zoom unless 1 < zoom < inf (a caller checks it before reading any image). */
void
CheckMagnifierZoom(double zoom);

/** The magnification of a width x height image: the ROI's boundary (every ~Step pixels) moves to its enlargement
 * about the ROI's centre, the image border holds, and the grid mesh of the view field is deformed foldover-free
 * (DeformShapeFoldoverFree, tolerance 1e-3 pixel). Throws InputError (naming --zoom / --roi) for a zoom <= 1, a ROI
 * under 4 x 4 pixels or outside the image, or an enlarged ROI closer than two Step cells to the border. */
MagnifierPlan
PlanMagnification(int width, int height, const MagnifierSettings & settings);

/** `input` (of the plan's size) magnified: the view field resampled through the deformation, the patch upsampled,
 * and blended (or pasted). */
MagnifiedFrame
MagnifyFrame(const PlanarImage * input, const MagnifierPlan & plan);

/** The name ParsePlanarInterpolation accepts for `interpolation`. */
std::string
PlanarInterpolationName(PlanarInterpolation interpolation);

} // namespace foldfree
