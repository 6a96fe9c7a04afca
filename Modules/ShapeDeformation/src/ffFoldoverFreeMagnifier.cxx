#include "ffFoldoverFreeMagnifier.h"

#include "ffInputError.h"
#include "ffPoissonCloning.h"
#include "ffTriangleMeshBackwardMap.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace foldfree
{
namespace
{
Eigen::ArrayXXd
ToArray(const PlanarImage * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  Eigen::ArrayXXd array = Eigen::ArrayXXd::Zero(Eigen::Index(size[1]), Eigen::Index(size[0]));
  const float * buffer = image->GetBufferPointer();
  for (Eigen::Index r = 0; r < array.rows(); ++r)
  {
    for (Eigen::Index c = 0; c < array.cols(); ++c)
    {
      array(r, c) = buffer[r * array.cols() + c];
    }
  }
  return array;
}

void
FromArray(const Eigen::ArrayXXd & array, PlanarImage * image)
{
  float * buffer = image->GetBufferPointer();
  for (Eigen::Index r = 0; r < array.rows(); ++r)
  {
    for (Eigen::Index c = 0; c < array.cols(); ++c)
    {
      buffer[r * array.cols() + c] = float(array(r, c));
    }
  }
}

// The view field's mesh, with the ROI's boundary (every ~step pixels) and the image border as constraints.
void
ConstrainViewField(MagnifierPlan & plan, PlanarMesh & mesh, int width, int height, const Eigen::RowVector2d & centre)
{
  const MagnifierSettings & settings = plan.Settings;
  const double x = settings.ROI[0], y = settings.ROI[1], w = settings.ROI[2], h = settings.ROI[3];
  std::vector<Eigen::RowVector2d> roiPoints;
  const int alongX = std::max(2, int(std::ceil(w / settings.Step)));
  const int alongY = std::max(2, int(std::ceil(h / settings.Step)));
  for (int i = 0; i < alongX; ++i)
  {
    roiPoints.emplace_back(x + w * i / alongX, y);
    roiPoints.emplace_back(x + w * (alongX - i) / alongX, y + h);
  }
  for (int j = 0; j < alongY; ++j)
  {
    roiPoints.emplace_back(x + w, y + h * j / alongY);
    roiPoints.emplace_back(x, y + h * (alongY - j) / alongY);
  }
  PointMatrix<2> roi(Eigen::Index(roiPoints.size()), 2);
  for (std::size_t k = 0; k < roiPoints.size(); ++k)
  {
    roi.row(Eigen::Index(k)) = roiPoints[k];
  }
  plan.Constraints = InsertPoints(mesh, roi, 1e-9, "--roi");
  plan.Targets.resize(Eigen::Index(plan.Constraints.size()), 2);
  for (std::size_t k = 0; k < plan.Constraints.size(); ++k)
  {
    plan.Targets.row(Eigen::Index(k)) = centre + settings.Zoom * (roi.row(Eigen::Index(k)) - centre);
  }
  plan.RoiConstraints = Eigen::Index(plan.Constraints.size());
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    const Eigen::RowVector2d p = mesh.Vertices.row(v);
    if (p.x() <= 0.0 || p.y() <= 0.0 || p.x() >= width - 1.0 || p.y() >= height - 1.0)
    {
      plan.Constraints.push_back(int(v));
      plan.Targets.conservativeResize(plan.Targets.rows() + 1, 2);
      plan.Targets.row(plan.Targets.rows() - 1) = p;
    }
  }
}

// The zoom measured on the deformed mesh, and the distortion of the view field outside the enlarged ROI.
void
MeasureMagnification(MagnifierPlan & plan)
{
  const ShapeDeformationResult & deformation = plan.Deformation;
  Eigen::RowVector2d before = Eigen::RowVector2d::Constant(INFINITY), beforeHigh = -before;
  Eigen::RowVector2d after = before, afterHigh = -before;
  for (Eigen::Index k = 0; k < plan.RoiConstraints; ++k)
  {
    before = before.cwiseMin(deformation.RestVertices.row(plan.Constraints[std::size_t(k)]));
    beforeHigh = beforeHigh.cwiseMax(deformation.RestVertices.row(plan.Constraints[std::size_t(k)]));
    after = after.cwiseMin(deformation.Positions.row(plan.Constraints[std::size_t(k)]));
    afterHigh = afterHigh.cwiseMax(deformation.Positions.row(plan.Constraints[std::size_t(k)]));
  }
  plan.MeasuredZoom = (afterHigh - after).cwiseQuotient(beforeHigh - before);
  std::vector<int> outside;
  for (Eigen::Index t = 0; t < deformation.Triangles.rows(); ++t)
  {
    Eigen::RowVector2d centroid = Eigen::RowVector2d::Zero();
    for (int c = 0; c < 3; ++c)
    {
      centroid += deformation.Positions.row(deformation.Triangles(t, c)) / 3.0;
    }
    if ((centroid.array() < plan.Low.array()).any() || (centroid.array() > plan.High.array()).any())
    {
      outside.push_back(int(t));
    }
  }
  TriangleMatrix outsideTriangles(Eigen::Index(outside.size()), 3);
  for (std::size_t k = 0; k < outside.size(); ++k)
  {
    outsideTriangles.row(Eigen::Index(k)) = deformation.Triangles.row(outside[k]);
  }
  plan.OutsideTriangles = outside.size();
  plan.OutsideDistortion = MeasureDistortion(deformation.RestVertices, deformation.Positions, outsideTriangles);
}

// Where each pixel of the enlarged patch comes from in the ROI: the inverse of the zoom about the centre.
void
PlacePatch(MagnifierPlan & plan, const Eigen::RowVector2d & centre)
{
  plan.PatchColumn = int(std::ceil(plan.Low.x()));
  plan.PatchRow = int(std::ceil(plan.Low.y()));
  plan.PatchWidth = int(std::floor(plan.High.x())) - plan.PatchColumn + 1;
  plan.PatchHeight = int(std::floor(plan.High.y())) - plan.PatchRow + 1;
  plan.PatchSources.resize(Eigen::Index(plan.PatchWidth) * plan.PatchHeight, 2);
  for (int r = 0; r < plan.PatchHeight; ++r)
  {
    for (int c = 0; c < plan.PatchWidth; ++c)
    {
      const Eigen::RowVector2d pixel(plan.PatchColumn + c, plan.PatchRow + r);
      plan.PatchSources.row(Eigen::Index(r) * plan.PatchWidth + c) = centre + (pixel - centre) / plan.Settings.Zoom;
    }
  }
}
} // namespace

std::string
PlanarInterpolationName(PlanarInterpolation interpolation)
{
  switch (interpolation)
  {
    case PlanarInterpolation::Nearest:
      return "nearest";
    case PlanarInterpolation::Linear:
      return "linear";
    case PlanarInterpolation::BSpline:
      return "bspline";
    case PlanarInterpolation::WindowedSinc:
      return "sinc";
  }
  return "linear";
}

void
CheckMagnifierZoom(double zoom)
{
  if (!(zoom > 1.0) || !std::isfinite(zoom))
  {
    throw InputError("--zoom " + std::to_string(zoom) + ": the magnifier enlarges, the zoom must be > 1");
  }
}

MagnifierPlan
PlanMagnification(int width, int height, const MagnifierSettings & settings)
{
  CheckMagnifierZoom(settings.Zoom);
  if (settings.ROI.size() != 4)
  {
    throw InputError("--roi: X,Y,W,H are 4 numbers, not " + std::to_string(settings.ROI.size()));
  }
  MagnifierPlan plan;
  plan.Settings = settings;
  const double x = settings.ROI[0], y = settings.ROI[1], w = settings.ROI[2], h = settings.ROI[3];
  if (!(w >= 4.0 && h >= 4.0) || !(x >= 0.0 && y >= 0.0 && x + w <= width - 1 && y + h <= height - 1))
  {
    throw InputError("--roi " + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(w) + "," +
                     std::to_string(h) + ": the region must be at least 4 x 4 pixels and lie inside the " +
                     std::to_string(width) + " x " + std::to_string(height) + " image");
  }
  const Eigen::RowVector2d centre(x + 0.5 * w, y + 0.5 * h);
  const double zoomedWidth = settings.Zoom * w, zoomedHeight = settings.Zoom * h;
  plan.Low = centre - 0.5 * Eigen::RowVector2d(zoomedWidth, zoomedHeight);
  plan.High = centre + 0.5 * Eigen::RowVector2d(zoomedWidth, zoomedHeight);
  // The enlarged ROI must leave a band of at least two grid cells to the image border for the view field to absorb
  // the enlargement.
  if (!(plan.Low.minCoeff() >= 2.0 * settings.Step && plan.High.x() <= width - 1 - 2.0 * settings.Step &&
        plan.High.y() <= height - 1 - 2.0 * settings.Step))
  {
    throw InputError("--zoom " + std::to_string(settings.Zoom) + ": the enlarged ROI (" + std::to_string(zoomedWidth) +
                     " x " + std::to_string(zoomedHeight) + " pixels) must stay two --step cells inside the image");
  }
  PlanarMesh mesh = TriangulateRectangle(width - 1.0, height - 1.0, settings.Step);
  ConstrainViewField(plan, mesh, width, height, centre);
  ShapeDeformationOptions options;
  options.Tolerance = 1e-3;
  const auto solveStart = std::chrono::steady_clock::now();
  plan.Deformation = DeformShapeFoldoverFree(mesh.Vertices, mesh.Triangles, plan.Constraints, plan.Targets, options);
  plan.SolveSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - solveStart).count();
  MeasureMagnification(plan);
  plan.WarpSources = BackwardMapPixels(
    plan.Deformation.RestVertices, plan.Deformation.Positions, plan.Deformation.Triangles, width, height);
  PlacePatch(plan, centre);
  return plan;
}

MagnifiedFrame
MagnifyFrame(const PlanarImage * input, const MagnifierPlan & plan)
{
  MagnifiedFrame frame;
  const PlanarImage::Pointer warped =
    ResampleAtSources(input, plan.WarpSources, input, plan.Settings.FieldInterpolation, 0.0);
  auto patchGrid = PlanarImage::New();
  PlanarImage::SizeType patchSize;
  patchSize[0] = itk::SizeValueType(plan.PatchWidth);
  patchSize[1] = itk::SizeValueType(plan.PatchHeight);
  patchGrid->SetRegions(patchSize);
  const PlanarImage::Pointer patch =
    ResampleAtSources(input, plan.PatchSources, patchGrid, plan.Settings.Interpolation, 0.0);
  const Eigen::ArrayXXd background = ToArray(warped);
  const Eigen::ArrayXXd patchArray = ToArray(patch);
  Eigen::ArrayXXd naive = background;
  naive.block(plan.PatchRow, plan.PatchColumn, plan.PatchHeight, plan.PatchWidth) = patchArray;
  const Eigen::ArrayXXd blended =
    plan.Settings.Blend ? PoissonClone(background, patchArray, plan.PatchRow, plan.PatchColumn) : naive;
  frame.FieldSeam = SeamGradientJump(background, plan.PatchRow, plan.PatchColumn, plan.PatchHeight, plan.PatchWidth);
  frame.NaiveSeam = SeamGradientJump(naive, plan.PatchRow, plan.PatchColumn, plan.PatchHeight, plan.PatchWidth);
  frame.BlendedSeam = SeamGradientJump(blended, plan.PatchRow, plan.PatchColumn, plan.PatchHeight, plan.PatchWidth);
  frame.Image = warped;
  FromArray(blended, frame.Image);
  return frame;
}

nlohmann::json
MagnifiedFrame::ToJSON() const
{
  return { { "seam_jump_view_field", FieldSeam }, { "seam_jump_pasted", NaiveSeam }, { "seam_jump", BlendedSeam } };
}

nlohmann::json
MagnifierPlan::ToJSON() const
{
  const ShapeDeformationResult & d = Deformation;
  return {
    { "solve", ShapeSolveReport(d, LocalStepBound::RotationAndStretch, 1e-3, "pixel").ToJSON() },
    { "constraints", ShapeConstraintReport(d, Constraints, Targets).ToJSON() },
    { "quality", ShapeQualityReport(d).ToJSON() },
    { "roi", Settings.ROI },
    { "zoom", Settings.Zoom },
    { "measured_zoom", { MeasuredZoom.x(), MeasuredZoom.y() } },
    { "enlarged_roi", { PatchColumn, PatchRow, PatchWidth, PatchHeight } },
    { "interpolation", PlanarInterpolationName(Settings.Interpolation) },
    { "field_interpolation", PlanarInterpolationName(Settings.FieldInterpolation) },
    { "blend", Settings.Blend ? "Poisson cloning (Eq. 5.11)" : "none (pasted)" },
    { "vertices", d.RestVertices.rows() },
    { "triangles", d.Triangles.rows() },
    { "roi_constraints", RoiConstraints },
    { "border_constraints", Eigen::Index(Constraints.size()) - RoiConstraints },
    { "distortion", foldfree::ToJSON(d.Distortion) },
    { "distortion_outside_roi",
      { { "triangles", OutsideTriangles },
        { "mean_condition_number", OutsideDistortion.MeanConditionNumber },
        { "max_condition_number", OutsideDistortion.MaximumConditionNumber } } },
  };
}

} // namespace foldfree
