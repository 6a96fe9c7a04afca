// foldfree warp: landmark-based foldover-free warping of a volume (or 2-D image) with ITK IO.
#include "ffWarpCommand.h"
#include "ffConstraintValidation.h"
#include "ffTransformFileOutput.h"
#include "ffWarpSettings.h"
#include "ffCommand.h"
#include "ffFileExtension.h"
#include "ffCompositeMapJSON.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffIterationReport.h"
#include "ffLandmarkFileIO.h"
#include "ffVersion.h"
#ifdef FOLDFREE_HAS_SPARSE
#  include "ffSparseWarp.h"
#endif
#ifdef FOLDFREE_HAS_VISUALIZATION
#  include "ffScalarVolumeFromImage.h"
#  include "ffWarpSnapshots.h"
#endif

#include "itkBSplineInterpolateImageFunction.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkNearestNeighborInterpolateImageFunction.h"

#include "ffCommandLine.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <limits>
#include <iomanip>
#include <memory>
#include <optional>

namespace foldfree
{
namespace
{
LandmarkPairing
PairingOf(const WarpSettings & settings)
{
  return settings.PairByOrder ? LandmarkPairing::ByOrder : LandmarkPairing::Automatic;
}


using Clock = std::chrono::steady_clock;

template <unsigned int VDimension>
std::vector<itk::Point<double, VDimension>>
ToITKPoints(const Eigen::MatrixXd & points, const std::string & what)
{
  std::vector<itk::Point<double, VDimension>> result(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index k = 0; k < points.rows(); ++k)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      result[std::size_t(k)][d] = points(k, d);
    }
    // A 2-D image lives in the z = 0 plane of the landmark files' 3-D space.
    for (Eigen::Index d = VDimension; d < points.cols(); ++d)
    {
      if (std::abs(points(k, d)) > 1e-6)
      {
        throw InputError(what + ": landmark " + std::to_string(k + 1) + " has coordinate " + std::to_string(d) + " = " +
                         std::to_string(points(k, d)) + ", but the image is " + std::to_string(VDimension) +
                         "-D (its landmarks must lie in the plane z = 0)");
      }
    }
  }
  return result;
}

// The written field's fold counts, by the measures a user applies to it, and what the solve did about them.
template <typename TFilter>
std::string
WrittenFieldSummary(const std::string & mode, const TFilter & filter)
{
  std::ostringstream text;
  text << "written field: " << filter.GetCentralDifferenceFoldedVoxels()
       << " voxels with central-difference det J <= 0 (det J "
       << filter.GetMinimumCentralDifferenceJacobianDeterminant() << " to "
       << filter.GetMaximumCentralDifferenceJacobianDeterminant() << "), " << filter.GetDigitallyFoldedVoxels()
       << " failing the strict finite-difference test (Liu et al. 2024)";
  if (filter.GetRepaired())
  {
    text << "; solved again with every voxel checked, since the first solve's grid failed a test";
  }
  if (mode == "enforce" || filter.GetRepaired())
  {
    const auto & statistics = filter.GetDigitalDiffeomorphismStatistics();
    text << " (" << statistics.Halvings << " step halvings, " << statistics.UnconstrainedSteps
         << " steps the check could not constrain)";
  }
  return text.str() + "\n";
}

template <typename TFilter>
std::string
CertificateSummaryLine(const TFilter & filter)
{
  const auto & certificate = filter.GetCertificate();
  std::ostringstream text;
  text << "certified: det J > 0 at every point of the output box (" << certificate.Cells
       << " cells); singular values of J in [" << certificate.SingularValueLower << ", "
       << certificate.SingularValueUpper << "] (bound K = " << certificate.MaximumDistortion << ")";
  if (certificate.ConeCells > 0)
  {
    text << ", except " << certificate.ConeCells << " cells at the biharmonic kernel's cone points, where J is ["
         << certificate.ConeSingularValueLower << ", " << certificate.ConeSingularValueUpper << "]";
  }
  return text.str() + "\n";
}

template <unsigned int VDimension>
int
RunWarp(const WarpSettings & settings,
        const LandmarkPairs & landmarks,
        const FoldoverFreeDeformationOptions & baseOptions,
        const ImageInformation & movingInformation,
        std::ostream & out,
        std::ostream & err)
{
  using ImageType = itk::Image<float, VDimension>;
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, float>;
  const auto start = Clock::now();
  StagedOutputs staged;

  const typename ImageType::Pointer moving = ReadImage<ImageType>(settings.Moving, "--moving");
  typename ImageType::Pointer reference;
  if (!settings.Reference.empty())
  {
    reference = ReadImage<ImageType>(settings.Reference, "--reference");
  }
  const std::string fixedSource = settings.Landmarks.empty() ? settings.FixedLandmarks : settings.Landmarks;
  const std::string movingSource = settings.Landmarks.empty() ? settings.MovingLandmarks : settings.Landmarks;
  const auto fixed = ToITKPoints<VDimension>(landmarks.Fixed, fixedSource);
  const auto target = ToITKPoints<VDimension>(landmarks.Moving, movingSource);
  try
  {
    ValidateConstraintPairs<VDimension>(landmarks.Fixed.leftCols(VDimension), landmarks.Moving.leftCols(VDimension));
  }
  catch (const InputError & error)
  {
    // The solver's message names the points (1-based rows); this names the files they came from.
    throw InputError(
      (fixedSource == movingSource ? "'" + fixedSource + "'" : "'" + fixedSource + "' and '" + movingSource + "'") +
      ": " + error.what());
  }
  const double readSeconds = SecondsSince(start);

  auto filter = FilterType::New();
  filter->SetMovingImage(moving);
  if (reference)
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
  FoldoverFreeDeformationOptions options = baseOptions;
  if (settings.Tolerance)
  {
    options.Tolerance = *settings.Tolerance;
  }
  std::unique_ptr<ProgressBar> progress;
  if (!settings.Quiet)
  {
    progress = std::make_unique<ProgressBar>(err, "foldfree warp");
    ObserveProgress(*progress, filter);
  }
  if (!settings.Quiet)
  {
    options.Observer = [&err, &progress](const IterationRecord & record)
    { ProgressLine(err, WarpIterationLine(record), progress.get()); };
  }
  filter->SetOptions(options);
  filter->SetEnforceDigitalDiffeomorphism(settings.DigitalDiffeomorphism == "enforce");
  filter->SetRepairDigitalFolds(settings.DigitalDiffeomorphism == "repair");
  try
  {
    filter->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    // The filter's checks of the landmarks against the images name the landmark: add the file it came from.
    const std::string message = ITKErrorMessage(error);
    const bool aboutLandmarks = message.rfind("fixed landmark", 0) == 0 || message.rfind("moving landmark", 0) == 0;
    throw InputError(
      aboutLandmarks ? "'" + (message.rfind("fixed", 0) == 0 ? fixedSource : movingSource) + "': " + message : message);
  }
  progress.reset();

  const auto * transform = filter->GetTransform();
  // The tolerance the filter solved with (its default is 1e-3 of the smallest output spacing).
  const double tolerance = transform->GetOptions().Tolerance;
  // Residuals from the map itself at the landmarks: sampling the field would be off where it bends (DESIGN.md).
  nlohmann::json residuals = nlohmann::json::array();
  double largestResidual = 0.0;
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    const double residual = transform->TransformPoint(fixed[k]).EuclideanDistanceTo(target[k]);
    largestResidual = std::max(largestResidual, residual);
    residuals.push_back({ { "landmark", k + 1 },
                          { "label", k < landmarks.Labels.size() ? landmarks.Labels[k] : std::string() },
                          { "residual_mm", residual } });
  }

  const auto writeStart = Clock::now();
  // A .vdb output of a dense warp: the sparse grid of its voxels (checked before the work: 3-D, Sparse module).
  const auto writeVolume =
    [&staged](const auto * image, const std::string & path, const char * gridName, float background)
  {
#ifdef FOLDFREE_HAS_SPARSE
    if constexpr (VDimension == 3)
    {
      WriteImageAsVDB(image, staged.Stage(path), path, gridName, background);
      return;
    }
#endif
    (void)image, (void)background, (void)gridName;
    throw InputError(path + ": cannot write a .vdb here");
  };
  if (LowerCaseExtension(settings.Output) == ".vdb")
  {
    writeVolume(filter->GetOutput(), settings.Output, "warped", static_cast<float>(settings.DefaultValue));
  }
  else
  {
    WriteImage(filter->GetOutput(), staged.Stage(settings.Output), movingInformation, settings.Output);
  }
  if (!settings.DisplacementField.empty())
  {
    WriteImage(filter->GetDisplacementField(), staged.Stage(settings.DisplacementField), settings.DisplacementField);
  }
  if (!settings.Jacobian.empty())
  {
    if (LowerCaseExtension(settings.Jacobian) == ".vdb")
    {
      writeVolume(filter->GetJacobianDeterminantImage(), settings.Jacobian, "jacobian_determinant", 0.0f);
    }
    else
    {
      WriteImage(filter->GetJacobianDeterminantImage(), staged.Stage(settings.Jacobian), settings.Jacobian);
    }
  }
  if (!settings.DisplacementTransform.empty())
  {
    WriteDisplacementFieldTransformFile(
      filter->GetDisplacementField(), staged.Stage(settings.DisplacementTransform), settings.DisplacementTransform);
  }
  double inverseSeconds = 0.0;
  Eigen::Index inverseFailures = 0;
  if (!settings.InverseDisplacementField.empty() || !settings.InverseDisplacementTransform.empty())
  {
    const auto inverseStart = Clock::now();
    const auto inverseField =
      InverseDisplacementField<VDimension>(transform->GetCompositeMap(), moving.GetPointer(), 1e-10, inverseFailures);
    inverseSeconds = SecondsSince(inverseStart);
    if (!settings.InverseDisplacementField.empty())
    {
      WriteImage(
        inverseField.GetPointer(), staged.Stage(settings.InverseDisplacementField), settings.InverseDisplacementField);
    }
    if (!settings.InverseDisplacementTransform.empty())
    {
      WriteDisplacementFieldTransformFile(inverseField.GetPointer(),
                                          staged.Stage(settings.InverseDisplacementTransform),
                                          settings.InverseDisplacementTransform);
    }
  }
  nlohmann::json metadata = { { "kernel", options.Kernel.Describe() }, { "fixed_landmarks", fixedSource },
                              { "moving_landmarks", movingSource },    { "landmark_pairs", fixed.size() },
                              { "moving_image", settings.Moving },     { "residual_mm", largestResidual } };
  metadata["certifiedDomain"] =
    nlohmann::json::parse(CertificateSummaryJSON(transform->GetCompositeMap().GetCertificate()));
  if (!settings.Transform.empty())
  {
    if (TransformOutputKind(settings.Transform, "--transform") == TransformFileKind::ITK)
    {
      WriteFoldoverFreeTransformFile<VDimension>(
        transform->GetCompositeMap(), staged.Stage(settings.Transform), settings.Transform);
    }
    else
    {
      WriteCompositeMap<VDimension>(
        staged.Stage(settings.Transform), transform->GetCompositeMap(), VersionString(), metadata.dump());
    }
  }
  const double writeSeconds = SecondsSince(writeStart);

  const auto & output = *filter->GetOutput();
  const std::size_t voxels = output.GetLargestPossibleRegion().GetNumberOfPixels();
  nlohmann::json report;
  report["command"] = "warp";
  report["version"] = VersionString();
  report["moving"] = settings.Moving;
  report["reference"] = settings.Reference.empty() ? settings.Moving : settings.Reference;
  report["fixed_landmarks"] = fixedSource;
  report["moving_landmarks"] = movingSource;
  report["dimension"] = VDimension;
  report["voxels"] = voxels;
  report["landmark_pairs"] = fixed.size();
  report["kernel"] = options.Kernel.Describe();
  report["interpolation"] = settings.Interpolation;
  report["safety_factor"] = options.SafetyFactor;
  report["tolerance_mm"] = tolerance;
  report["converged"] = filter->GetConverged();
  report["stop_reason"] = filter->GetStopReason();
  report["iterations"] = IterationRecordsJSON(filter->GetIterations(), "residual_mm");
  report["landmark_residuals"] = residuals;
  report["max_landmark_residual_mm"] = largestResidual;
  report["min_det_j"] = filter->GetMinimumJacobianDeterminant();
  report["max_det_j"] = filter->GetMaximumJacobianDeterminant();
  report["folded_voxels"] = filter->GetCentralDifferenceFoldedVoxels();
  report["analytic_folded_voxels"] = filter->GetFoldedVoxels();
  report["written_field"] = { { "central_difference_folded_voxels", filter->GetCentralDifferenceFoldedVoxels() },
                              { "min_det_j", filter->GetMinimumCentralDifferenceJacobianDeterminant() },
                              { "max_det_j", filter->GetMaximumCentralDifferenceJacobianDeterminant() },
                              { "strict_test_failures", filter->GetDigitallyFoldedVoxels() } };
  const auto & digital = filter->GetDigitalDiffeomorphismStatistics();
  report["digital_diffeomorphism"] = { { "mode", settings.DigitalDiffeomorphism },
                                       { "repaired", filter->GetRepaired() },
                                       { "folded_voxels", filter->GetDigitallyFoldedVoxels() },
                                       { "halvings", digital.Halvings },
                                       { "unconstrained_steps", digital.UnconstrainedSteps } };
  report["certificate"] = nlohmann::json::parse(CertificateSummaryJSON(filter->GetCertificate()));
  if (!settings.InverseDisplacementField.empty() || !settings.InverseDisplacementTransform.empty())
  {
    report["inverse_failures"] = inverseFailures;
  }
  report["outputs"] = { { "image", settings.Output },
                        { "displacement_field", settings.DisplacementField },
                        { "inverse_displacement_field", settings.InverseDisplacementField },
                        { "jacobian", settings.Jacobian },
                        { "transform", settings.Transform },
                        { "displacement_transform", settings.DisplacementTransform },
                        { "inverse_displacement_transform", settings.InverseDisplacementTransform } };
  report["seconds"] = { { "read", readSeconds },
                        { "solve", filter->GetSolveSeconds() },
                        { "resample", filter->GetResampleSeconds() },
                        { "inverse", inverseSeconds },
                        { "write", writeSeconds },
                        { "total", SecondsSince(start) } };
  std::vector<std::string> snapshots;
#ifdef FOLDFREE_HAS_VISUALIZATION
  if (!settings.Snapshots.empty())
  {
    if constexpr (VDimension == 3)
    {
      const auto snapshotStart = Clock::now();
      WarpSnapshotOptions snapshotOptions;
      snapshotOptions.Threshold = settings.SnapshotThreshold;
      snapshots = WriteWarpSnapshots(settings.Snapshots,
                                     ScalarVolumeFromImage(filter->GetOutput()),
                                     ScalarVolumeFromImage(filter->GetJacobianDeterminantImage()),
                                     landmarks.Fixed,
                                     snapshotOptions,
                                     staged);
      report["seconds"]["snapshots"] = SecondsSince(snapshotStart);
    }
  }
  report["outputs"]["snapshots"] = snapshots;
#endif
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();

  out << "foldfree warp: " << fixed.size() << " landmark pairs, " << voxels << " voxels, kernel "
      << options.Kernel.Describe() << (movingInformation.Colour ? " (colour image warped as its luminance)" : "")
      << "\n"
      << (filter->GetConverged() ? "converged" : "NOT converged") << " after " << filter->GetIterations().size()
      << " iterations (" << filter->GetStopReason() << "); max landmark residual " << std::setprecision(3)
      << largestResidual << " mm (tolerance " << tolerance << " mm)\n"
      << "det J (analytic, at the voxel centres): min " << filter->GetMinimumJacobianDeterminant() << ", max "
      << filter->GetMaximumJacobianDeterminant() << ", folded voxels " << filter->GetFoldedVoxels() << "\n"
      << CertificateSummaryLine(*filter) << WrittenFieldSummary(settings.DigitalDiffeomorphism, *filter)
      << "time: solve " << std::setprecision(3) << filter->GetSolveSeconds() << " s, resample "
      << filter->GetResampleSeconds() << " s, total " << SecondsSince(start) << " s\n";
  std::vector<std::pair<std::string, std::string>> written{
    { "warped image", settings.Output },
    { "displacement field", settings.DisplacementField },
    { "inverse field", settings.InverseDisplacementField },
    { "Jacobian determinant", settings.Jacobian },
    { "transform", settings.Transform },
    { "displacement transform", settings.DisplacementTransform },
    { "inverse displacement transform", settings.InverseDisplacementTransform },
    { "report", settings.Report }
  };
  for (const std::string & snapshot : snapshots)
  {
    written.emplace_back("picture", snapshot);
  }
  PrintWrittenFiles(out, written);
  const auto foldedInField = filter->GetCentralDifferenceFoldedVoxels() + filter->GetDigitallyFoldedVoxels();
  if (foldedInField > 0)
  {
    err << "foldfree warp: the written displacement field folds: " << filter->GetCentralDifferenceFoldedVoxels()
        << " voxels with central-difference det J <= 0 and " << filter->GetDigitallyFoldedVoxels()
        << " failing the strict finite-difference test; see the report\n";
    return ExitFailure;
  }
  if (!filter->GetConverged())
  {
    err << "foldfree warp: the landmarks were not all reached (largest residual " << largestResidual
        << " mm); the outputs are written and fold-free, but see the report\n";
    return ExitFailure;
  }
  return ExitSuccess;
}
} // namespace

int
RunWarpCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  WarpSettings settings;
  CLI::App app{ "Warp a moving image onto landmarks with a map that never folds: det J > 0 at every output voxel, and\n"
                "every fixed landmark maps onto its moving landmark within the tolerance (thesis Ch. 4).\n"
                "ITK's convention: the map T takes output (fixed) points to moving points, output(x) = moving(T(x)).\n"
                "Coordinates are ITK physical space (LPS, mm); Slicer .fcsv/.mrk.json files are converted from RAS\n"
                "unless they say LPS.",
                "foldfree warp" };
  app
    .add_option("-m,--moving",
                settings.Moving,
                "Image to warp (NIfTI .nii/.nii.gz, MetaImage .mha/.mhd, NRRD, ...), or an OpenVDB .vdb file: its grid "
                "(float, double or int32; fog volume, level set or labels) is warped sparsely, at a cost that follows "
                "its active voxels, with the landmarks in the grid's world coordinates")
    ->required();
  app.add_option("--grid", settings.Grid, "The grid of a .vdb --moving file to warp (default: the file's first grid)");
  app.add_option("--reference",
                 settings.Reference,
                 "Image whose grid (origin, spacing, size, direction) the output takes (default: the moving image's)");
  auto * pairs =
    app.add_option("-l,--landmarks",
                   settings.Landmarks,
                   "Landmark pair CSV: header fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z[,label] (LPS mm)");
  auto * fixedLandmarks = app.add_option(
    "--fixed-landmarks",
    settings.FixedLandmarks,
    "Landmarks in the fixed (output) space: Slicer .fcsv or .mrk.json, CSV with header x,y,z, or elastix .pts "
    "(point or index; index refers to the reference grid)");
  auto * movingLandmarks = app.add_option("--moving-landmarks",
                                          settings.MovingLandmarks,
                                          "Where each fixed landmark must map to, in the moving image (same formats; "
                                          "paired by label or order, see --pair-by-order; .pts index refers to the "
                                          "moving image)");
  pairs->excludes(fixedLandmarks)->excludes(movingLandmarks);
  fixedLandmarks->needs(movingLandmarks);
  movingLandmarks->needs(fixedLandmarks);
  app
    .add_flag("--pair-by-order",
              settings.PairByOrder,
              "Pair the fixed and moving landmarks by their order in the files, whatever their labels (default: by "
              "label when both files label every point with the same unique labels, by order when they share no "
              "label; labels that match only in part are an error naming them)")
    ->needs(fixedLandmarks);
  app
    .add_option("-o,--output",
                settings.Output,
                "Warped image (same pixel type as the moving image); .vdb writes an OpenVDB grid (of a dense warp: "
                "the voxels that differ from --default-value; of a .vdb grid: the warped grid, which an image "
                "extension writes densely over its active bounding box instead)")
    ->required();
  app.add_option("-d,--displacement-field",
                 settings.DisplacementField,
                 "Displacement field u(x) = T(x) - x on the output grid, vector image in LPS mm (ITK/ANTs/Slicer "
                 "convention; use as itk::DisplacementFieldTransform or with antsApplyTransforms); of a .vdb warp: "
                 "a Vec3f grid (.vdb) on the output's active voxels");
  app.add_option("--inverse-displacement-field",
                 settings.InverseDisplacementField,
                 "Inverse field v(y) = T^-1(y) - y on the moving image's grid (each step inverted to 1e-10 mm)");
  app.add_option("-j,--jacobian",
                 settings.Jacobian,
                 "Jacobian determinant det dT/dx at every output voxel (analytic, float); .vdb writes it as a grid "
                 "(of a .vdb warp: at the output's active voxels)");
  app.add_option(
    "-t,--transform",
    settings.Transform,
    "Save the map itself, exact and resolution-independent: .h5, .tfm or .txt as an ITK transform file "
    "(itk::FoldoverFreeRBFTransform; read it with itk::TransformFileReader after "
    "itk::RegisterFoldoverFreeTransforms()), .json as FoldFree's map file (Documentation/TransformFile.md); "
    "both are read by foldfree transform-points and jacobian");
  app.add_option("--displacement-transform",
                 settings.DisplacementTransform,
                 "The displacement field as an itk::DisplacementFieldTransform (.h5, double): the transform file 3D "
                 "Slicer and ANTs (antsApplyTransforms -t) load as they are; sampled on the output grid, so exact at "
                 "the voxel centres and linearly interpolated between them");
  app.add_option("--inverse-displacement-transform",
                 settings.InverseDisplacementTransform,
                 "The inverse field (as --inverse-displacement-field, on the moving image's grid) as an "
                 "itk::DisplacementFieldTransform .h5: maps moving-space points to fixed space (ANTs' InverseWarp)");
#ifdef FOLDFREE_HAS_VISUALIZATION
  app.add_option(
    "--snapshots",
    settings.Snapshots,
    "Write pictures of the result into this existing folder (3-D): slice-{axial,coronal,sagittal}.png (the "
    "warped image, det J in colour, folded voxels highlighted, the landmarks) and "
    "surface-{left,superior}.png (its isosurface coloured by det J); needs an X display (xvfb-run -a)");
  app.add_option("--snapshot-threshold",
                 settings.SnapshotThreshold,
                 "Isosurface value for the surface pictures (default: the mean of the non-zero voxels)");
#endif
  app.add_option("-r,--report",
                 settings.Report,
                 "JSON report: iterations, delta per step, landmark residuals, det J, "
                 "folded voxels, timings");
  app
    .add_option("-k,--kernel",
                settings.Kernel,
                "Radial basis function: biharmonic (r, ITK's 3-D thin-plate spline kernel), tps (r^2 log r), "
                "gaussian:SIGMA or wendland:RADIUS (mm)")
    ->capture_default_str();
  app
    .add_option("-i,--interpolation",
                settings.Interpolation,
                "linear, nearest (label maps), or bspline (cubic; for a .vdb grid OpenVDB's quadratic sampler, its "
                "highest order)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "linear", "nearest", "bspline" }));
  app
    .add_option("--tolerance",
                settings.Tolerance,
                "Stop when every landmark is this close to its target, mm (default: 1e-3 of the smallest spacing)")
    ->check(PositiveNumber);
  app.add_option("--safety-factor", settings.SafetyFactor, "s in delta = min(1, s * bound) (Eq. 4.15), in (0, 1)")
    ->capture_default_str()
    ->check(CLI::Range(1e-6, 0.999999));
  app.add_option("--max-iterations", settings.MaximumIterations, "Iteration limit")
    ->capture_default_str()
    ->check(CLI::Range(1u, 100000u));
  app.add_flag("--no-reroute", settings.NoReroute, "Do not reroute crossing landmark paths (may stop short)");
  app
    .add_option("--digital-diffeomorphism",
                settings.DigitalDiffeomorphism,
                "The written field is always measured by central differences and by the strict finite-difference "
                "test of Liu et al. 2024 (det J > 0 of the smooth map is certified everywhere in every mode), and a "
                "field that fails either makes the run exit non-zero. repair: when the first solve's grid fails, "
                "solve again checking every voxel in every step; enforce: check every voxel from the start (a pass "
                "over the voxels per step); report: measure only (off is the same)")
    ->capture_default_str()
    ->check(CLI::IsMember({ "repair", "enforce", "report", "off" }));
  app
    .add_option("--max-distortion",
                settings.MaximumDistortion,
                "K: every singular value of the map's Jacobian stays in [1/K, K] over the output box, as certified "
                "(steps are shortened to keep it; a run that needs more stops and says so). Default: no bound (the "
                "certified range is reported either way)")
    ->capture_default_str()
    ->check(CLI::Range(1.000001, 1e12));
  app.add_flag("--no-certificate",
               settings.NoCertificate,
               "Solve as before wave 2, for comparison: the step length (Eq. 4.15) checked at every voxel centre "
               "only, which does not certify the map between them (slower, and resolution-dependent)");
  app.add_option("--default-value", settings.DefaultValue, "Value of output voxels that map outside the moving image")
    ->capture_default_str();
  app.add_option("--threads", settings.Threads, "Number of threads (default: all cores)")->check(CLI::Range(1u, 1024u));
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress bar or per-iteration lines");

  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }
  if (settings.Landmarks.empty() && settings.FixedLandmarks.empty())
  {
    app.exit(CLI::RequiredError("--landmarks or --fixed-landmarks with --moving-landmarks"), out, err);
    return ExitUsage;
  }

  return RunReportingErrors(
    "warp",
    err,
    [&]() -> int
    {
      const auto checkOutput = [&settings](const std::string & path, const std::string & option)
      {
        if (!path.empty())
        {
          CheckOutputPath(path, settings.Force, option);
        }
      };
      checkOutput(settings.Output, "--output");
      checkOutput(settings.DisplacementField, "--displacement-field");
      checkOutput(settings.InverseDisplacementField, "--inverse-displacement-field");
      checkOutput(settings.Jacobian, "--jacobian");
      CheckImageOutputFormat(settings.Output, "--output");
      CheckImageOutputFormat(settings.DisplacementField, "--displacement-field");
      CheckImageOutputFormat(settings.InverseDisplacementField, "--inverse-displacement-field");
      CheckImageOutputFormat(settings.Jacobian, "--jacobian");
      checkOutput(settings.Transform, "--transform");
      if (!settings.Transform.empty())
      {
        TransformOutputKind(settings.Transform, "--transform");
      }
      checkOutput(settings.DisplacementTransform, "--displacement-transform");
      checkOutput(settings.InverseDisplacementTransform, "--inverse-displacement-transform");
      CheckDisplacementTransformOutput(settings.DisplacementTransform, "--displacement-transform");
      CheckDisplacementTransformOutput(settings.InverseDisplacementTransform, "--inverse-displacement-transform");
      checkOutput(settings.Report, "--report");
#ifdef FOLDFREE_HAS_VISUALIZATION
      if (!settings.Snapshots.empty())
      {
        CheckSnapshotFolder(settings.Snapshots, settings.Force);
      }
#endif
      CheckDistinctPaths(
        { settings.Moving, settings.Reference, settings.Landmarks, settings.FixedLandmarks, settings.MovingLandmarks },
        { settings.Output,
          settings.DisplacementField,
          settings.InverseDisplacementField,
          settings.Jacobian,
          settings.Transform,
          settings.DisplacementTransform,
          settings.InverseDisplacementTransform,
          settings.Report });

      const bool sparse = LowerCaseExtension(settings.Moving) == ".vdb";
      if (!settings.Grid.empty() && !sparse)
      {
        throw InputError("--grid '" + settings.Grid + "': --moving '" + settings.Moving + "' is not a .vdb file");
      }
#ifndef FOLDFREE_HAS_SPARSE
      for (const std::string & path : { settings.Moving, settings.Output, settings.Jacobian })
      {
        if (LowerCaseExtension(path) == ".vdb")
        {
          throw InputError("'" + path + "': this foldfree was built without the Sparse module (OpenVDB)");
        }
      }
#endif
      if (!sparse && LowerCaseExtension(settings.DisplacementField) == ".vdb")
      {
        throw InputError("--displacement-field '" + settings.DisplacementField +
                         "': the field of an image warp is written as a vector image (.nii.gz, .nrrd, .mha)");
      }

      FoldoverFreeDeformationOptions options;
      options.Kernel = ParseKernelOption(settings.Kernel, "--kernel");
      options.SafetyFactor = settings.SafetyFactor;
      options.MaximumIterations = settings.MaximumIterations;
      options.RerouteCrossingPaths = !settings.NoReroute;
      options.Tolerance = 0.0; // the filter's default: 1e-3 of the smallest output spacing
      options.Certificate.MaximumDistortion = settings.MaximumDistortion;

      std::unique_ptr<tbb::global_control> threads;
      if (settings.Threads > 0)
      {
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, settings.Threads);
        itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(settings.Threads);
      }

#ifdef FOLDFREE_HAS_SPARSE
      if (sparse)
      {
        CheckSparseWarpSettings(settings);
        const LandmarkPairs landmarks =
          settings.Landmarks.empty()
            ? ReadLandmarkPairs(settings.FixedLandmarks, settings.MovingLandmarks, nullptr, PairingOf(settings))
            : ReadLandmarkPairs(settings.Landmarks);
        CheckLandmarkFitCost(std::size_t(landmarks.Fixed.rows()), 3, out, "warp");
        return RunSparseWarp(settings, landmarks, options, out, err);
      }
#endif
      // The dense warp certifies the whole output box (the .vdb path above still checks its candidate voxels).
      options.Certificate.Enabled = !settings.NoCertificate;
      const ImageInformation moving = ReadImageInformation(settings.Moving, "--moving");
      if (moving.Dimension != 3)
      {
        for (const std::string & path : { settings.Output, settings.Jacobian })
        {
          if (LowerCaseExtension(path) == ".vdb")
          {
            throw InputError("'" + path + "': OpenVDB grids are 3-D, but --moving '" + settings.Moving + "' is " +
                             std::to_string(moving.Dimension) + "-D");
          }
        }
      }
      if (!settings.Snapshots.empty() && moving.Dimension != 3)
      {
        throw InputError("--snapshots: pictures are drawn of 3-D warps; '" + settings.Moving + "' is " +
                         std::to_string(moving.Dimension) + "-D");
      }
      const ImageInformation reference =
        settings.Reference.empty() ? moving : ReadImageInformation(settings.Reference, "--reference");
      if (reference.Dimension != moving.Dimension)
      {
        throw InputError("--reference '" + settings.Reference + "' is " + std::to_string(reference.Dimension) +
                         "-D but --moving '" + settings.Moving + "' is " + std::to_string(moving.Dimension) + "-D");
      }
      const LandmarkPairs landmarks = settings.Landmarks.empty() ? ReadLandmarkPairs(settings.FixedLandmarks,
                                                                                     settings.MovingLandmarks,
                                                                                     &reference.Geometry,
                                                                                     &moving.Geometry,
                                                                                     PairingOf(settings))
                                                                 : ReadLandmarkPairs(settings.Landmarks);
      CheckLandmarkFitCost(std::size_t(landmarks.Fixed.rows()), moving.Dimension, out, "warp");
      if (moving.Dimension == 2)
      {
        return RunWarp<2>(settings, landmarks, options, moving, out, err);
      }
      return RunWarp<3>(settings, landmarks, options, moving, out, err);
    });
}

} // namespace foldfree
