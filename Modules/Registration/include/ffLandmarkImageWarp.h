#pragma once

// One call from images and landmark pairs to a foldover-free warp and its report: what `foldfree warp` does between
// reading its files and writing them, for a library user who holds ITK images. The filter does the work
// (itkFoldoverFreeLandmarkWarpImageFilter.h); this adds the residuals at the landmarks, the optional inverse field, the
// measures of the written field and their JSON (Documentation/foldfree-report.schema.json).
#include "ffCompositeMapJSON.h"
#include "ffInverseDisplacementField.h"
#include "ffReportJSON.h"

#include "itkBSplineInterpolateImageFunction.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkNearestNeighborInterpolateImageFunction.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace foldfree
{

/** How to warp: the solve's options (Tolerance 0 means the filter's default, 1e-3 of the smallest output spacing),
 * the interpolation of the moving image, and what is done about the written field's digital folds. */
struct LandmarkImageWarpSettings
{
  FoldoverFreeDeformationOptions Options{};
  /** "linear", "nearest" (label maps) or "bspline" (cubic). */
  std::string Interpolation{ "linear" };
  double DefaultValue{ 0.0 };
  /** "repair": solve again checking every voxel when the first grid fails the strict test; "enforce": check every
   * voxel from the start; "report" (or "off"): measure only. */
  std::string DigitalDiffeomorphism{ "repair" };
  /** Also compute the inverse field v(y) = T^-1(y) - y on the moving image's grid, each point to InverseTolerance. */
  bool InverseField{ false };
  double InverseTolerance{ 1e-10 };
  /** Labels of the landmark pairs (may be empty), kept with the residuals in the report. */
  std::vector<std::string> Labels{};
};

/** The warp and its outputs: the filter holds the warped image, displacement field, analytic det J image and the map
 * (GetTransform()->GetCompositeMap()); the reports say how the solve ended and what was written. */
template <unsigned int VDimension>
struct LandmarkImageWarpResult
{
  using ImageType = itk::Image<float, VDimension>;
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, float>;
  using InverseFieldType = itk::Image<itk::Vector<float, VDimension>, VDimension>;

  typename FilterType::Pointer Filter;
  /** Null unless LandmarkImageWarpSettings::InverseField. */
  typename InverseFieldType::Pointer InverseField;
  Eigen::Index InverseFailures{ 0 };
  double InverseSeconds{ 0.0 };
  std::string DigitalDiffeomorphism;
  std::vector<std::string> Labels;
  SolveReport Solve;
  /** |T(fixed_i) - moving_i| from the map itself, mm: sampling the field would be off where it bends (DESIGN.md). */
  ConstraintReport Constraints;
  /** Central differences of the written displacement field, at every output voxel. */
  QualityReport Quality;

  /** max |T(fixed_i) - moving_i|, mm (not finite if a residual is). */
  double
  LargestResidual() const
  {
    return Constraints.MaximumResidual();
  }

  /** The written field folds (central differences or the strict test of Liu et al. 2024). */
  bool
  WrittenFieldFolds() const
  {
    return Filter->GetCentralDifferenceFoldedVoxels() + Filter->GetDigitallyFoldedVoxels() > 0;
  }

  /** solve, constraints (with labels), quality, analytic_det_j, digital_diffeomorphism, certificate,
   * inverse_failures (with the inverse field) and seconds {solve, resample, inverse}. */
  nlohmann::json
  ToJSON() const
  {
    nlohmann::json constraints = Constraints.ToJSON();
    constraints["labels"] = Labels;
    const auto & digital = Filter->GetDigitalDiffeomorphismStatistics();
    nlohmann::json json = { { "solve", Solve.ToJSON() },
                            { "constraints", constraints },
                            { "quality", Quality.ToJSON() },
                            { "analytic_det_j",
                              { { "min", ReportNumber(Filter->GetMinimumJacobianDeterminant()) },
                                { "max", ReportNumber(Filter->GetMaximumJacobianDeterminant()) },
                                { "folded_voxels", Filter->GetFoldedVoxels() },
                                { "measure", "the map's Jacobian at the voxel centres" } } },
                            { "digital_diffeomorphism",
                              { { "mode", DigitalDiffeomorphism },
                                { "repaired", Filter->GetRepaired() },
                                { "folded_voxels", Filter->GetDigitallyFoldedVoxels() },
                                { "halvings", digital.Halvings },
                                { "unconstrained_steps", digital.UnconstrainedSteps } } },
                            { "certificate", nlohmann::json::parse(CertificateSummaryJSON(Filter->GetCertificate())) },
                            { "seconds",
                              { { "solve", Filter->GetSolveSeconds() },
                                { "resample", Filter->GetResampleSeconds() },
                                { "inverse", InverseSeconds } } } };
    if (InverseField)
    {
      json["inverse_failures"] = InverseFailures;
    }
    return json;
  }
};

/** Warps `moving` onto the landmarks: output(x) = moving(T(x)) on the grid of `reference` (or of `moving` when it is
 * null), with T foldover-free and T(fixed_i) = target_i within the tolerance (thesis Ch. 4). `observer` sees each
 * step, `progress` the filter's progress in [0, 1]. The filter's exceptions (bad landmarks, an image it cannot warp)
 * propagate as itk::ExceptionObject. */
template <unsigned int VDimension>
LandmarkImageWarpResult<VDimension>
WarpImageWithLandmarks(const itk::Image<float, VDimension> * moving,
                       const itk::Image<float, VDimension> * reference,
                       const std::vector<itk::Point<double, VDimension>> & fixed,
                       const std::vector<itk::Point<double, VDimension>> & target,
                       const LandmarkImageWarpSettings & settings,
                       const std::function<void(const IterationRecord &)> & observer = {},
                       const std::function<void(double)> & progress = {})
{
  using ImageType = itk::Image<float, VDimension>;
  LandmarkImageWarpResult<VDimension> result;
  result.DigitalDiffeomorphism = settings.DigitalDiffeomorphism;
  result.Labels = settings.Labels;
  auto filter = LandmarkImageWarpResult<VDimension>::FilterType::New();
  result.Filter = filter;
  filter->SetMovingImage(moving);
  if (reference != nullptr)
  {
    filter->SetReferenceImage(reference);
    filter->UseReferenceImageOn();
  }
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(target);
  filter->SetDefaultPixelValue(static_cast<float>(settings.DefaultValue));
  if (settings.Interpolation == "nearest")
  {
    filter->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<ImageType, double>::New());
  }
  else if (settings.Interpolation == "bspline")
  {
    filter->SetInterpolator(itk::BSplineInterpolateImageFunction<ImageType, double, double>::New());
  }
  FoldoverFreeDeformationOptions options = settings.Options;
  options.Observer = observer;
  filter->SetOptions(options);
  filter->SetEnforceDigitalDiffeomorphism(settings.DigitalDiffeomorphism == "enforce");
  filter->SetRepairDigitalFolds(settings.DigitalDiffeomorphism == "repair");
  if (progress)
  {
    auto * process = filter.GetPointer();
    filter->AddObserver(itk::ProgressEvent(),
                        [progress, process](const itk::EventObject &) { progress(process->GetProgress()); });
  }
  filter->Update();

  const auto * transform = filter->GetTransform();
  const FoldoverFreeDeformationOptions & solved = transform->GetOptions();
  result.Solve.Kernel = solved.Kernel.Describe();
  result.Solve.SafetyFactor = solved.SafetyFactor;
  result.Solve.Tolerance = solved.Tolerance; // the one solved with: the filter's default when Options had 0
  result.Solve.Unit = "mm";
  result.Solve.Converged = filter->GetConverged();
  result.Solve.StopReason = filter->GetStopReason();
  result.Solve.Iterations = filter->GetIterations();
  result.Solve.ReroutedPairs = transform->GetReroutedPairs();
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    result.Constraints.Residuals.push_back(transform->TransformPoint(fixed[k]).EuclideanDistanceTo(target[k]));
  }
  result.Quality.Element = "voxel";
  result.Quality.Elements = filter->GetOutput()->GetLargestPossibleRegion().GetNumberOfPixels();
  result.Quality.Folded = filter->GetCentralDifferenceFoldedVoxels();
  result.Quality.MinimumDeterminant = filter->GetMinimumCentralDifferenceJacobianDeterminant();
  result.Quality.MaximumDeterminant = filter->GetMaximumCentralDifferenceJacobianDeterminant();
  result.Quality.Measure = "central differences of the written displacement field";

  if (settings.InverseField)
  {
    const auto start = std::chrono::steady_clock::now();
    result.InverseField = InverseDisplacementField<VDimension>(
      transform->GetCompositeMap(), moving, settings.InverseTolerance, result.InverseFailures);
    result.InverseSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return result;
}

} // namespace foldfree
