// Colin27 landmark-warp benchmark (DESIGN.md "Measuring"): this project's FoldoverFreeLandmarkWarpImageFilter
// against itk::ThinPlateSplineKernelTransform + itk::ResampleImageFilter, on the same landmarks and the same grid,
// in the same run. Per case and method: wall time, the time ratio to ITK's thin-plate spline, folded voxels of the
// displacement field (central differences and the digital-diffeomorphism criterion, counted by the same analysis
// for both), min det J, max landmark residual, iterations and peak RSS. See README.md beside this file.
//
// Exit status: 0 when every FoldFree run converged, has no voxel with central-difference det J <= 0 and lands
// every landmark within 1e-3 mm; 1 when one does not; 2 for bad arguments or input; 77 when Colin27 (Debian
// mricron-data) is not installed (CTest's skip code).
#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffBenchmarkSupport.h"
#include "ffInputError.h"
#include "ffInstructionSet.h"
#include "ffLandmarkFileIO.h"
#include "ffTestingHelpers.h"

#include "itkImageFileReader.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMath.h"
#include "itkMultiThreaderBase.h"
#include "itkResampleImageFilter.h"
#include "itkThinPlateSplineKernelTransform.h"
#include "itkTransformToDisplacementFieldFilter.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
constexpr unsigned int Dimension = 3;
using ImageType = itk::Image<float, Dimension>;
using PointType = ImageType::PointType;
using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, float>;
using FieldType = FilterType::DisplacementFieldType;
using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType>;
using TPSType = itk::ThinPlateSplineKernelTransform<double, Dimension>;
using Clock = std::chrono::steady_clock;

// The checks the smoke test relies on (this project's promise, not a tuning target).
constexpr double MaximumLandmarkResidual = 1e-3; // mm
// The stencils of a voxel reach its 26 neighbours, at most sqrt(3) mm away on Colin27's 1 mm grid.
constexpr double NextToLandmark = 1.8; // mm

using foldfree::benchmark::LoadAverage;
using foldfree::benchmark::PeakRSSMegabytes;

constexpr const char * MethodITK = "itk";
constexpr const char * MethodFoldFree = "foldfree";
constexpr const char * MethodFoldFreeDD = "foldfree-dd";
// Before wave 2, for the same-run comparison: Eq. 4.15 at every voxel centre, no cell certificate, no repair.
constexpr const char * MethodFoldFreePoints = "foldfree-points";

double
Seconds(Clock::time_point from, Clock::time_point to)
{
  return std::chrono::duration<double>(to - from).count();
}

// ---------------------------------------------------------------------------------------------------------------
// Cases

struct Case
{
  std::string Name;
  std::string Description;
  std::vector<PointType> Fixed;
  std::vector<PointType> Moving;
};

/** Uniform doubles from std::mt19937_64, whose output the standard fixes (std::uniform_real_distribution's is not),
 * so that a seed gives the same landmarks with any standard library. */
class Uniform
{
public:
  explicit Uniform(std::uint64_t seed) : m_Engine(seed) {}

  double
  operator()(double low, double high)
  {
    return low + (high - low) * (double(m_Engine() >> 11) * 0x1.0p-53);
  }

private:
  std::mt19937_64 m_Engine;
};

using RASPoint = std::array<double, 3>;

PointType
RASToLPS(const RASPoint & ras)
{
  PointType lps;
  lps[0] = -ras[0];
  lps[1] = -ras[1];
  lps[2] = ras[2];
  return lps;
}

double
Distance(const RASPoint & a, const RASPoint & b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

bool
FarFromAll(const RASPoint & p, const std::vector<RASPoint> & others, double minimumDistance)
{
  return std::all_of(
    others.begin(), others.end(), [&](const RASPoint & q) { return Distance(p, q) >= minimumDistance; });
}

/** `count` points in the ellipsoid inscribed in Colin27's brain box, RAS x in [-55, 55], y in [-90, 50], z in
 * [-40, 70] (the box's corners are outside the brain), pairwise at least `minimumDistance` apart. */
std::vector<RASPoint>
RandomBrainPoints(std::size_t count, double minimumDistance, Uniform & uniform)
{
  const RASPoint low{ -55.0, -90.0, -40.0 };
  const RASPoint high{ 55.0, 50.0, 70.0 };
  std::vector<RASPoint> points;
  for (int attempt = 0; points.size() < count; ++attempt)
  {
    if (attempt > 1000000)
    {
      throw std::logic_error("could not place the benchmark landmarks: too many or too far apart");
    }
    RASPoint p{};
    double radius = 0.0;
    for (int d = 0; d < 3; ++d)
    {
      p[d] = uniform(low[d], high[d]);
      const double t = (p[d] - 0.5 * (low[d] + high[d])) / (0.5 * (high[d] - low[d]));
      radius += t * t;
    }
    if (radius <= 1.0 && FarFromAll(p, points, minimumDistance))
    {
      points.push_back(p);
    }
  }
  return points;
}

/** 12 landmarks >= 20 mm apart, each displaced by exactly 5 mm along a direction field that turns smoothly with
 * position (scale 60 mm): v = (sin(y/60 + 0.3), cos(z/60 + 0.7), sin(x/60 + 1.1)) in RAS, normalised (its last
 * component is > 0.17 in the box, so v never vanishes). */
Case
Smooth12()
{
  Uniform uniform(20240612);
  Case c;
  c.Name = "smooth12";
  c.Description = "12 landmarks, smooth 5 mm displacements";
  for (const RASPoint & p : RandomBrainPoints(12, 20.0, uniform))
  {
    RASPoint v{ std::sin(p[1] / 60.0 + 0.3), std::cos(p[2] / 60.0 + 0.7), std::sin(p[0] / 60.0 + 1.1) };
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const RASPoint q{ p[0] + 5.0 * v[0] / norm, p[1] + 5.0 * v[1] / norm, p[2] + 5.0 * v[2] / norm };
    c.Fixed.push_back(RASToLPS(p));
    c.Moving.push_back(RASToLPS(q));
  }
  return c;
}

/** 60 landmarks >= 8 mm apart, each displaced 3-8 mm in a uniformly random direction; the displaced landmarks are
 * also kept >= 8 mm apart (targets closer than that would ask any map for a huge local compression). */
Case
Random60()
{
  Uniform uniform(60060);
  Case c;
  c.Name = "random60";
  c.Description = "60 landmarks, random 3-8 mm displacements";
  const std::vector<RASPoint> fixed = RandomBrainPoints(60, 8.0, uniform);
  std::vector<RASPoint> moving;
  for (const RASPoint & p : fixed)
  {
    for (int attempt = 0;; ++attempt)
    {
      if (attempt > 100000)
      {
        throw std::logic_error("could not displace the random60 landmarks 8 mm apart");
      }
      const double z = uniform(-1.0, 1.0);
      const double phi = uniform(0.0, 2.0 * itk::Math::pi);
      const double length = uniform(3.0, 8.0);
      const double r = std::sqrt(1.0 - z * z);
      const RASPoint q{ p[0] + length * r * std::cos(phi), p[1] + length * r * std::sin(phi), p[2] + length * z };
      if (FarFromAll(q, moving, 8.0))
      {
        moving.push_back(q);
        break;
      }
    }
  }
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    c.Fixed.push_back(RASToLPS(fixed[k]));
    c.Moving.push_back(RASToLPS(moving[k]));
  }
  return c;
}

std::vector<PointType>
ToPoints(const Eigen::MatrixXd & matrix)
{
  std::vector<PointType> points(static_cast<std::size_t>(matrix.rows()));
  for (Eigen::Index k = 0; k < matrix.rows(); ++k)
  {
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      points[std::size_t(k)][d] = matrix(k, d);
    }
  }
  return points;
}

/** The bundled set: two landmarks 20 mm apart swap places, 8 others hold still or move a little. */
Case
Swap()
{
  const auto pairs = foldfree::ReadLandmarkPairs(foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                                 foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"));
  Case c;
  c.Name = "swap";
  c.Description = "Data/Landmarks/colin27-{fixed,moving}.fcsv: 2 landmarks 20 mm apart swap, 8 around";
  c.Fixed = ToPoints(pairs.Fixed);
  c.Moving = ToPoints(pairs.Moving);
  return c;
}

double
MaximumDisplacement(const Case & c)
{
  double maximum = 0.0;
  for (std::size_t k = 0; k < c.Fixed.size(); ++k)
  {
    maximum = std::max(maximum, c.Fixed[k].EuclideanDistanceTo(c.Moving[k]));
  }
  return maximum;
}

// ---------------------------------------------------------------------------------------------------------------
// Methods

struct Result
{
  std::string Method;
  /** The radial-term path the FoldFree run took (ffInstructionSet.h); empty for ITK. */
  std::string InstructionSet;
  double Seconds{ 0.0 };
  double PeakRSSAfterWarp{ 0.0 };
  double PeakRSSAfterAnalysis{ 0.0 };
  itk::SizeValueType CentralDifferenceFolded{ 0 };
  itk::SizeValueType DigitalFolded{ 0 };
  double MinimumJacobian{ 0.0 };
  double MinimumDigitalDeterminant{ 0.0 };
  double NonDiffeomorphicVolume{ 0.0 };
  /** Farthest digitally folded voxel from its nearest fixed landmark, mm (0 without folds). */
  double DigitalFoldDistanceToLandmark{ 0.0 };
  /** Digitally folded voxels within NextToLandmark of a fixed landmark (the stencils touching its voxel). */
  itk::SizeValueType DigitalFoldsNextToLandmark{ 0 };
  double MaximumResidual{ 0.0 };
  // FoldFree only.
  bool IsFoldFree{ false };
  bool Converged{ true };
  std::string StopReason;
  std::size_t Iterations{ 0 };
  double SolveSeconds{ 0.0 };
  double ResampleSeconds{ 0.0 };
  double SetupSeconds{ 0.0 };
  double EvaluateSeconds{ 0.0 };
  double LimitAndMoveSeconds{ 0.0 };
  unsigned int Halvings{ 0 };
  unsigned int UnconstrainedSteps{ 0 };
  /** The limiter's own count of digitally folded voxels after its last unconstrained step. */
  long LimiterFoldedVoxels{ 0 };
  itk::SizeValueType FilterFoldedVoxels{ 0 };
  std::vector<foldfree::IterationRecord> Steps;
  double AnalyticMinimumJacobian{ 0.0 };
};

/** Folds of `field` by central differences and by the digital-diffeomorphism test, and how far the digitally folded
 * voxels lie from the fixed landmarks (folds at a landmark's kernel cusp versus folds elsewhere). */
void
Analyse(const FieldType * field, const std::vector<PointType> & fixed, Result & result)
{
  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(field);
  analysis->GenerateDigitalDiffeomorphismImageOn();
  analysis->Update();
  result.CentralDifferenceFolded = analysis->GetCentralDifferenceFoldedVoxels();
  result.DigitalFolded = analysis->GetDigitalDiffeomorphismFoldedVoxels();
  result.MinimumJacobian = analysis->GetMinimumJacobianDeterminant();
  result.MinimumDigitalDeterminant = analysis->GetMinimumDigitalDiffeomorphismDeterminant();
  result.NonDiffeomorphicVolume = analysis->GetNonDiffeomorphicVolume();
  const auto * digital = analysis->GetDigitalDiffeomorphismImage();
  itk::ImageRegionConstIteratorWithIndex<AnalysisType::OutputImageType> it(digital,
                                                                           digital->GetLargestPossibleRegion());
  PointType x;
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() <= 0.0)
    {
      digital->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      double nearest = std::numeric_limits<double>::infinity();
      for (const PointType & landmark : fixed)
      {
        nearest = std::min(nearest, x.EuclideanDistanceTo(landmark));
      }
      result.DigitalFoldDistanceToLandmark = std::max(result.DigitalFoldDistanceToLandmark, nearest);
      result.DigitalFoldsNextToLandmark += nearest <= NextToLandmark ? 1 : 0;
    }
  }
}

/** ITK's peer: thin-plate spline (source = fixed, target = moving) + linear resampling onto the Colin27 grid. Timed:
 * the transform set-up (ComputeWMatrix) and the resampling. Not timed: the field and its analysis. */
Result
RunITK(const ImageType * image, const Case & c)
{
  Result result;
  result.Method = MethodITK;
  const auto start = Clock::now();
  auto tps = TPSType::New();
  auto source = TPSType::PointSetType::New();
  auto target = TPSType::PointSetType::New();
  for (std::size_t k = 0; k < c.Fixed.size(); ++k)
  {
    source->SetPoint(k, c.Fixed[k]);
    target->SetPoint(k, c.Moving[k]);
  }
  tps->SetSourceLandmarks(source);
  tps->SetTargetLandmarks(target);
  tps->ComputeWMatrix();
  {
    using ResampleType = itk::ResampleImageFilter<ImageType, ImageType, double, double>;
    auto resample = ResampleType::New();
    resample->SetInput(image);
    resample->SetTransform(tps);
    resample->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
    resample->SetReferenceImage(image);
    resample->UseReferenceImageOn();
    resample->SetDefaultPixelValue(0.0f);
    resample->Update();
    result.Seconds = Seconds(start, Clock::now());
    result.PeakRSSAfterWarp = PeakRSSMegabytes();
  }
  for (std::size_t k = 0; k < c.Fixed.size(); ++k)
  {
    result.MaximumResidual =
      std::max(result.MaximumResidual, tps->TransformPoint(c.Fixed[k]).EuclideanDistanceTo(c.Moving[k]));
  }
  using ToFieldType = itk::TransformToDisplacementFieldFilter<FieldType, double>;
  auto toField = ToFieldType::New();
  toField->SetTransform(tps);
  toField->SetReferenceImage(image);
  toField->UseReferenceImageOn();
  toField->Update();
  Analyse(toField->GetOutput(), c.Fixed, result);
  result.PeakRSSAfterAnalysis = PeakRSSMegabytes();
  return result;
}

/** Times of the solver's phases, seen from the options' hooks: the StepLimiter hook runs after the RBF fit and the
 * step-length evaluation at every voxel and before the filter's digital-diffeomorphism limiter; the Observer runs
 * after the step has moved the voxels. */
struct PhaseClock
{
  std::vector<Clock::time_point> LimiterCalls;
  std::vector<Clock::time_point> Observed;
  std::vector<double> IterationSeconds;
};

/** This project's filter, whole Update() timed (solve with its det J guarantee, the optional digital check,
 * resampling of the image, the field and the Jacobian). */
Result
RunFoldFree(const ImageType * image, const Case & c, bool enforceDigitalDiffeomorphism, bool certified = true)
{
  Result result;
  result.Method = enforceDigitalDiffeomorphism ? MethodFoldFreeDD : (certified ? MethodFoldFree : MethodFoldFreePoints);
  result.IsFoldFree = true;
  auto filter = FilterType::New();
  filter->SetMovingImage(image);
  filter->SetFixedLandmarks(c.Fixed);
  filter->SetMovingLandmarks(c.Moving);
  filter->SetEnforceDigitalDiffeomorphism(enforceDigitalDiffeomorphism);
  filter->SetRepairDigitalFolds(certified);
  PhaseClock phases;
  FilterType::OptionsType options = filter->GetOptions();
  options.Certificate.Enabled = certified;
  options.StepLimiter = [&phases](double proposed, const foldfree::PointMatrixRef &, const foldfree::PointMatrixRef &)
  {
    phases.LimiterCalls.push_back(Clock::now());
    return proposed;
  };
  options.Observer = [&phases](const foldfree::IterationRecord & record)
  {
    phases.Observed.push_back(Clock::now());
    phases.IterationSeconds.push_back(record.Seconds);
  };
  filter->SetOptions(options);

  const auto start = Clock::now();
  filter->Update();
  result.Seconds = Seconds(start, Clock::now());
  result.PeakRSSAfterWarp = PeakRSSMegabytes();

  result.Converged = filter->GetConverged();
  result.StopReason = filter->GetStopReason();
  result.Iterations = filter->GetIterations().size();
  result.Steps = filter->GetIterations();
  result.SolveSeconds = filter->GetSolveSeconds();
  result.ResampleSeconds = filter->GetResampleSeconds();
  result.Halvings = filter->GetDigitalDiffeomorphismStatistics().Halvings;
  result.UnconstrainedSteps = filter->GetDigitalDiffeomorphismStatistics().UnconstrainedSteps;
  result.LimiterFoldedVoxels = long(filter->GetDigitalDiffeomorphismStatistics().FoldedVoxels);
  result.FilterFoldedVoxels = filter->GetFoldedVoxels();
  result.AnalyticMinimumJacobian = filter->GetMinimumJacobianDeterminant();
  double iterations = 0.0;
  if (phases.LimiterCalls.size() == phases.Observed.size())
  {
    for (std::size_t i = 0; i < phases.Observed.size(); ++i)
    {
      const auto iterationStart = phases.Observed[i] - std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(phases.IterationSeconds[i]));
      result.EvaluateSeconds += Seconds(iterationStart, phases.LimiterCalls[i]);
      result.LimitAndMoveSeconds += Seconds(phases.LimiterCalls[i], phases.Observed[i]);
      iterations += phases.IterationSeconds[i];
    }
  }
  result.SetupSeconds = result.SolveSeconds - iterations;

  const auto * transform = filter->GetTransform();
  for (std::size_t k = 0; k < c.Fixed.size(); ++k)
  {
    result.MaximumResidual =
      std::max(result.MaximumResidual, transform->TransformPoint(c.Fixed[k]).EuclideanDistanceTo(c.Moving[k]));
  }
  const std::size_t observedBefore = phases.Observed.size();
  Analyse(filter->GetDisplacementField(), c.Fixed, result);
  if (phases.Observed.size() != observedBefore)
  {
    std::cerr << "warning: the analysis re-ran the FoldFree filter" << std::endl;
  }
  result.PeakRSSAfterAnalysis = PeakRSSMegabytes();
  return result;
}

// ---------------------------------------------------------------------------------------------------------------
// Output

nlohmann::json
ToJSON(const Result & r)
{
  nlohmann::json j;
  j["method"] = r.Method;
  if (!r.InstructionSet.empty())
  {
    j["instruction_set"] = r.InstructionSet;
  }
  j["seconds"] = r.Seconds;
  j["peak_rss_mb_after_warp"] = r.PeakRSSAfterWarp;
  j["peak_rss_mb_after_analysis"] = r.PeakRSSAfterAnalysis;
  j["folded_voxels_central_difference"] = r.CentralDifferenceFolded;
  j["folded_voxels_digital_diffeomorphism"] = r.DigitalFolded;
  j["min_det_j_central_difference"] = r.MinimumJacobian;
  j["min_digital_diffeomorphism_determinant"] = r.MinimumDigitalDeterminant;
  j["non_diffeomorphic_volume_mm3"] = r.NonDiffeomorphicVolume;
  j["digital_fold_max_distance_to_fixed_landmark_mm"] = r.DigitalFoldDistanceToLandmark;
  j["digital_folds_within_1_8_mm_of_fixed_landmark"] = r.DigitalFoldsNextToLandmark;
  j["max_landmark_residual_mm"] = r.MaximumResidual;
  if (r.IsFoldFree)
  {
    j["converged"] = r.Converged;
    j["stop_reason"] = r.StopReason;
    j["iterations"] = r.Iterations;
    j["solve_seconds"] = r.SolveSeconds;
    j["resample_seconds"] = r.ResampleSeconds;
    j["setup_seconds"] = r.SetupSeconds;
    j["evaluate_seconds"] = r.EvaluateSeconds;
    j["limit_and_move_seconds"] = r.LimitAndMoveSeconds;
    j["digital_diffeomorphism_halvings"] = r.Halvings;
    j["digital_diffeomorphism_unconstrained_steps"] = r.UnconstrainedSteps;
    j["digital_diffeomorphism_limiter_folded_voxels"] = r.LimiterFoldedVoxels;
    j["filter_folded_voxels"] = r.FilterFoldedVoxels;
    j["analytic_min_det_j"] = r.AnalyticMinimumJacobian;
    for (const foldfree::IterationRecord & step : r.Steps)
    {
      j["steps"].push_back({ { "step_length", step.StepLength },
                             { "step_length_bound", step.StepLengthBound },
                             { "residual_mm", step.Residual },
                             { "min_step_det", step.MinimumStepDeterminant },
                             { "rerouted_pairs", step.ReroutedPairs },
                             { "seconds", step.Seconds } });
    }
  }
  return j;
}

/** "foldfree@x86-64-v4": the method and the path it took. */
std::string
Label(const Result & r)
{
  return r.InstructionSet.empty() ? r.Method : r.Method + "@" + r.InstructionSet;
}

const Result *
Find(const std::vector<Result> & results, const std::string & method)
{
  for (const Result & r : results)
  {
    if (r.Method == method)
    {
      return &r;
    }
  }
  return nullptr;
}

void
PrintCase(const Case & c, const std::vector<Result> & results)
{
  const Result * itkResult = Find(results, MethodITK);
  std::printf(
    "\n== %s: %s (max displacement %.1f mm)\n", c.Name.c_str(), c.Description.c_str(), MaximumDisplacement(c));
  std::printf("%-26s %8s %7s %10s %10s %9s %12s %6s %9s\n",
              "method@instruction-set",
              "seconds",
              "ratio",
              "folded-cd",
              "folded-dd",
              "min-detJ",
              "max-resid-mm",
              "iters",
              "peak-MB");
  for (const Result & r : results)
  {
    char ratio[32] = "-";
    if (itkResult && itkResult->Seconds > 0.0)
    {
      std::snprintf(ratio, sizeof(ratio), "%.2f", r.Seconds / itkResult->Seconds);
    }
    char iterations[32] = "-";
    if (r.IsFoldFree)
    {
      std::snprintf(iterations, sizeof(iterations), "%zu", r.Iterations);
    }
    std::printf("%-26s %8.2f %7s %10lu %10lu %9.3g %12.1e %6s %9.0f\n",
                Label(r).c_str(),
                r.Seconds,
                ratio,
                static_cast<unsigned long>(r.CentralDifferenceFolded),
                static_cast<unsigned long>(r.DigitalFolded),
                r.MinimumJacobian,
                r.MaximumResidual,
                iterations,
                r.PeakRSSAfterWarp);
  }
  for (const Result & r : results)
  {
    if (r.DigitalFolded > 0)
    {
      std::printf("  %s: digitally folded voxels: %lu within %.1f mm of a fixed landmark, farthest %.1f mm; "
                  "non-diffeomorphic volume %.3g mm^3, min stencil det %.3g\n",
                  r.Method.c_str(),
                  static_cast<unsigned long>(r.DigitalFoldsNextToLandmark),
                  NextToLandmark,
                  r.DigitalFoldDistanceToLandmark,
                  r.NonDiffeomorphicVolume,
                  r.MinimumDigitalDeterminant);
    }
  }
  for (const Result & r : results)
  {
    if (!r.IsFoldFree)
    {
      continue;
    }
    const std::string outcome = r.Converged ? "converged" : "NOT converged: " + r.StopReason;
    const double other = r.Seconds - r.SolveSeconds - r.ResampleSeconds;
    std::printf("  %s: Update %.2f s = setup %.2f + RBF fit/evaluate %.2f + limit/move %.2f + resample %.2f + other "
                "%.2f; analytic min det J %.3g, filter folded %lu; %s\n",
                Label(r).c_str(),
                r.Seconds,
                r.SetupSeconds,
                r.EvaluateSeconds,
                r.LimitAndMoveSeconds,
                r.ResampleSeconds,
                other,
                r.AnalyticMinimumJacobian,
                static_cast<unsigned long>(r.FilterFoldedVoxels),
                outcome.c_str());
    if (r.Method == MethodFoldFreeDD)
    {
      std::printf(
        "    digital check: %u halvings, %u unconstrained steps (limiter's count after the last: %ld folded)\n",
        r.Halvings,
        r.UnconstrainedSteps,
        r.LimiterFoldedVoxels);
    }
  }
  const Result * withDD = Find(results, MethodFoldFreeDD);
  const Result * withoutDD = Find(results, MethodFoldFree);
  std::printf("%s time ratio:", c.Name.c_str());
  if (itkResult && withDD)
  {
    std::printf(" foldfree-dd / ITK TPS = %.2f", withDD->Seconds / itkResult->Seconds);
  }
  if (itkResult)
  {
    bool separate = withDD != nullptr;
    for (const Result & r : results)
    {
      if (r.Method == MethodFoldFree)
      {
        std::printf("%s %s / ITK TPS = %.2f", separate ? "," : "", Label(r).c_str(), r.Seconds / itkResult->Seconds);
        separate = true;
      }
    }
  }
  if (withDD && withoutDD && withoutDD->Iterations > 0)
  {
    // Limit/move without the check is the moving of the voxels alone; scale it to the same number of steps. The
    // rest of the difference is the extra iterations that shortened steps need.
    const double moveOnly = withoutDD->LimitAndMoveSeconds * double(withDD->Iterations) / double(withoutDD->Iterations);
    std::printf("; digital check costs %+.2f s (%+.0f%%): checks ~%.2f s, %+ld iterations",
                withDD->Seconds - withoutDD->Seconds,
                100.0 * (withDD->Seconds - withoutDD->Seconds) / withoutDD->Seconds,
                withDD->LimitAndMoveSeconds - moveOnly,
                long(withDD->Iterations) - long(withoutDD->Iterations));
  }
  std::printf("\n");
  std::fflush(stdout);
}

/** The promise the smoke test checks: no fold by central differences, every landmark reached, converged. */
std::vector<std::string>
Failures(const Case & c, const Result & r)
{
  std::vector<std::string> failures;
  if (!r.IsFoldFree)
  {
    return failures;
  }
  const std::string where = c.Name + "/" + Label(r) + ": ";
  if (!r.Converged)
  {
    failures.push_back(where + "did not converge (" + r.StopReason + ")");
  }
  if (r.CentralDifferenceFolded > 0)
  {
    failures.push_back(where + std::to_string(r.CentralDifferenceFolded) +
                       " voxels with central-difference det J <= 0");
  }
  if (!(r.MaximumResidual <= MaximumLandmarkResidual))
  {
    std::ostringstream message;
    message << where << "max landmark residual " << r.MaximumResidual << " mm > " << MaximumLandmarkResidual << " mm";
    failures.push_back(message.str());
  }
  return failures;
}

// ---------------------------------------------------------------------------------------------------------------
// Command line

/** A bad command line (usage is printed); other errors are the input's or the library's. */
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct Settings
{
  std::vector<std::string> Cases{ "smooth12", "random60", "swap" };
  std::vector<std::string> Methods{ MethodITK, MethodFoldFree, MethodFoldFreePoints, MethodFoldFreeDD };
  int Threads{ 2 };
  std::string JSONPath;
  /** Each FoldFree method runs once per set; default the one the library picks (FOLDFREE_INSTRUCTION_SET or best). */
  std::vector<foldfree::InstructionSet> InstructionSets;
};

const char * const Usage =
  "usage: ffColin27WarpBenchmark [--case smooth12|random60|swap|all] [--method "
  "itk|foldfree|foldfree-points|foldfree-dd|all]\n"
  "                              [--threads N] [--instruction-set LIST|all] [--json FILE] [--smoke]\n"
  "  --case, --method  comma-separated lists; default all (every case and method in this one process)\n"
  "  --threads N       ITK and TBB threads (default 2)\n"
  "  --instruction-set baseline,x86-64-v3,x86-64-v4 or all (every path this CPU runs): each FoldFree method runs\n"
  "                    once per path, each with its ratio to the same run's ITK TPS (default: the path the library\n"
  "                    picks, i.e. FOLDFREE_INSTRUCTION_SET or the best)\n"
  "  --json FILE       write every figure to FILE\n"
  "  --smoke           the CTest configuration: --case smooth12 --method itk,foldfree\n";

std::vector<std::string>
SplitList(const std::string & text, const std::vector<std::string> & allowed, const std::string & option)
{
  if (text == "all")
  {
    return allowed;
  }
  std::vector<std::string> items;
  std::istringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
  {
    if (std::find(allowed.begin(), allowed.end(), item) == allowed.end())
    {
      throw UsageError(option + ": unknown value '" + item + "'");
    }
    items.push_back(item);
  }
  if (items.empty())
  {
    throw UsageError(option + ": empty list");
  }
  return items;
}

Settings
ParseArguments(int argc, char * argv[])
{
  Settings settings;
  const Settings defaults;
  for (int i = 1; i < argc; ++i)
  {
    const std::string argument = argv[i];
    const auto value = [&]() -> std::string
    {
      if (i + 1 >= argc)
      {
        throw UsageError(argument + " needs a value");
      }
      return argv[++i];
    };
    if (argument == "--case")
    {
      settings.Cases = SplitList(value(), defaults.Cases, argument);
    }
    else if (argument == "--method")
    {
      settings.Methods = SplitList(value(), defaults.Methods, argument);
    }
    else if (argument == "--threads")
    {
      const std::string text = value();
      std::size_t used = 0;
      int threads = 0;
      try
      {
        threads = std::stoi(text, &used);
      }
      catch (const std::exception &)
      {
        used = 0;
      }
      if (used != text.size() || threads < 1)
      {
        throw UsageError("--threads: '" + text + "' is not a positive integer");
      }
      settings.Threads = threads;
    }
    else if (argument == "--json")
    {
      settings.JSONPath = value();
    }
    else if (argument == "--instruction-set")
    {
      const std::string text = value();
      if (text == "all")
      {
        settings.InstructionSets = foldfree::SupportedInstructionSets();
        continue;
      }
      std::istringstream stream(text);
      std::string item;
      while (std::getline(stream, item, ','))
      {
        try
        {
          settings.InstructionSets.push_back(foldfree::ParseInstructionSet(item, argument));
          foldfree::SetInstructionSet(settings.InstructionSets.back());
        }
        catch (const foldfree::InputError & error)
        {
          throw UsageError(error.what());
        }
      }
    }
    else if (argument == "--smoke")
    {
      settings.Cases = { "smooth12" };
      settings.Methods = { MethodITK, MethodFoldFree };
    }
    else if (argument == "--help" || argument == "-h")
    {
      std::cout << Usage;
      std::exit(EXIT_SUCCESS);
    }
    else
    {
      throw UsageError("unknown argument '" + argument + "'");
    }
  }
  if (settings.InstructionSets.empty())
  {
    settings.InstructionSets = { foldfree::ActiveInstructionSet() };
  }
  return settings;
}

Case
MakeCase(const std::string & name)
{
  if (name == "smooth12")
  {
    return Smooth12();
  }
  if (name == "random60")
  {
    return Random60();
  }
  return Swap();
}

int
Run(const Settings & settings)
{
  const std::string colin27 = foldfree::testing::PackageFile("mricron-data", "ch2.nii.gz");
  if (colin27.empty())
  {
    std::cerr << "ch2.nii.gz (Colin27) not found: install the Debian package mricron-data" << std::endl;
    return 77;
  }

  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(settings.Threads);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(settings.Threads));

  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(colin27);
  reader->Update();
  ImageType::Pointer image = reader->GetOutput();
  image->DisconnectPipeline();
  reader = nullptr;
  const double loadedRSS = PeakRSSMegabytes();

  const auto size = image->GetLargestPossibleRegion().GetSize();
  std::string flags;
  for (const std::string & flag : foldfree::CPUInstructionSetFlags())
  {
    flags += " " + flag;
  }
  std::printf("CPU: %s;%s\n", foldfree::CPUModelName().c_str(), flags.c_str());
  std::printf("Colin27 %s: %lux%lux%lu, %d threads (ITK and TBB), load average %s, peak RSS after reading %.0f MB\n",
              colin27.c_str(),
              static_cast<unsigned long>(size[0]),
              static_cast<unsigned long>(size[1]),
              static_cast<unsigned long>(size[2]),
              settings.Threads,
              LoadAverage().c_str(),
              loadedRSS);
  std::printf(
    "seconds: wall clock (ITK: TPS set-up + resample; foldfree: whole Update()); ratio: / ITK TPS, same run;\n"
    "folded-cd: det J <= 0 by central differences; folded-dd: digital-diffeomorphism folded voxels;\n"
    "min-detJ: central differences; peak-MB: process peak RSS right after the warp (monotone in one "
    "process: run --case/--method alone for one method's own peak)\n");

  nlohmann::json report;
  report["image"] = colin27;
  report["threads"] = settings.Threads;
  report["load_average_at_start"] = LoadAverage();
  report["cpu_model"] = foldfree::CPUModelName();
  report["cpu_instruction_set_flags"] = foldfree::CPUInstructionSetFlags();
  for (const foldfree::InstructionSet set : foldfree::SupportedInstructionSets())
  {
    report["instruction_sets_this_cpu_runs"].push_back(foldfree::InstructionSetName(set));
  }
  report["peak_rss_mb_after_reading"] = loadedRSS;
  std::vector<std::string> failures;
  for (const std::string & name : settings.Cases)
  {
    const Case c = MakeCase(name);
    std::vector<Result> results;
    for (const std::string & method : settings.Methods)
    {
      if (method == MethodITK)
      {
        results.push_back(RunITK(image, c));
      }
      else
      {
        for (const foldfree::InstructionSet set : settings.InstructionSets)
        {
          foldfree::SetInstructionSet(set);
          results.push_back(RunFoldFree(image, c, method == MethodFoldFreeDD, method != MethodFoldFreePoints));
          results.back().InstructionSet = foldfree::InstructionSetName(set);
          const auto found = Failures(c, results.back());
          failures.insert(failures.end(), found.begin(), found.end());
        }
        continue;
      }
      const auto found = Failures(c, results.back());
      failures.insert(failures.end(), found.begin(), found.end());
    }
    PrintCase(c, results);
    nlohmann::json caseReport;
    caseReport["description"] = c.Description;
    caseReport["landmarks"] = c.Fixed.size();
    caseReport["max_displacement_mm"] = MaximumDisplacement(c);
    for (const Result & r : results)
    {
      caseReport["methods"][Label(r)] = ToJSON(r);
    }
    const Result * itkResult = Find(results, MethodITK);
    for (const Result & r : results)
    {
      if (itkResult && r.IsFoldFree)
      {
        caseReport["time_ratio_to_itk"][Label(r)] = r.Seconds / itkResult->Seconds;
      }
    }
    report["cases"][c.Name] = caseReport;
  }
  report["failures"] = failures;

  if (!settings.JSONPath.empty())
  {
    std::ofstream file(settings.JSONPath);
    file << report.dump(2) << '\n';
    if (!file)
    {
      std::cerr << settings.JSONPath << ": could not write the JSON report" << std::endl;
      return 2;
    }
  }
  for (const std::string & failure : failures)
  {
    std::cerr << "FAIL " << failure << std::endl;
  }
  return failures.empty() ? EXIT_SUCCESS : EXIT_FAILURE;
}
} // namespace

int
main(int argc, char * argv[])
{
  try
  {
    return Run(ParseArguments(argc, argv));
  }
  catch (const UsageError & error)
  {
    std::cerr << "ffColin27WarpBenchmark: " << error.what() << "\n" << Usage;
    return 2;
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << "ffColin27WarpBenchmark: " << error.GetDescription() << std::endl;
    return 2;
  }
  catch (const std::exception & error)
  {
    std::cerr << "ffColin27WarpBenchmark: " << error.what() << std::endl;
    return 2;
  }
}
