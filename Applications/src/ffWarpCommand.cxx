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
#include "ffLandmarkImageWarp.h"
#include "ffReportJSON.h"
#include "ffLandmarkFileIO.h"
#include "ffVersion.h"
#ifdef FOLDFREE_HAS_SPARSE
#  include "ffSparseWarp.h"
#  include "ffVDBImageFiles.h"
#endif
#ifdef FOLDFREE_HAS_VISUALIZATION
#  include "ffScalarVolumeFromImage.h"
#  include "ffQCReportPages.h"
#  include "ffQCReportSupport.h"
#  include "ffWarpSnapshots.h"
#endif


#include "ffCommandLine.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <functional>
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

/** The landmark pairs of a warp as ITK points, with the files they came from (named in errors and the report). */
/** The certified domain of the map itself, as the JSON map file's metadata records it. */
template <unsigned int VDimension>
nlohmann::json
CertifiedDomainJSON(const LandmarkImageWarpResult<VDimension> & result)
{
  return nlohmann::json::parse(
    CertificateSummaryJSON(result.Filter->GetTransform()->GetCompositeMap().GetCertificate()));
}

template <unsigned int VDimension>
struct WarpLandmarks
{
  std::vector<itk::Point<double, VDimension>> Fixed;
  std::vector<itk::Point<double, VDimension>> Target;
  std::string FixedSource;
  std::string MovingSource;
};

template <unsigned int VDimension>
WarpLandmarks<VDimension>
CheckedWarpLandmarks(const WarpSettings & settings, const LandmarkPairs & landmarks)
{
  WarpLandmarks<VDimension> result;
  result.FixedSource = settings.Landmarks.empty() ? settings.FixedLandmarks : settings.Landmarks;
  result.MovingSource = settings.Landmarks.empty() ? settings.MovingLandmarks : settings.Landmarks;
  result.Fixed = ToITKPoints<VDimension>(landmarks.Fixed, result.FixedSource);
  result.Target = ToITKPoints<VDimension>(landmarks.Moving, result.MovingSource);
  try
  {
    ValidateConstraintPairs<VDimension>(landmarks.Fixed.leftCols(VDimension), landmarks.Moving.leftCols(VDimension));
  }
  catch (const InputError & error)
  {
    // The solver's message names the points (1-based rows); this names the files they came from.
    const std::string & fixed = result.FixedSource;
    const std::string & moving = result.MovingSource;
    throw InputError((fixed == moving ? "'" + fixed + "'" : "'" + fixed + "' and '" + moving + "'") + ": " +
                     error.what());
  }
  return result;
}

/** The library's warp, its landmark errors naming the file the landmark came from. */
template <unsigned int VDimension>
LandmarkImageWarpResult<VDimension>
SolveWarp(const WarpSettings & settings,
          const WarpLandmarks<VDimension> & landmarks,
          const LandmarkImageWarpSettings & warpSettings,
          const itk::Image<float, VDimension> * moving,
          const itk::Image<float, VDimension> * reference,
          std::ostream & err)
{
  std::unique_ptr<ProgressBar> progress;
  std::function<void(const IterationRecord &)> observer;
  std::function<void(double)> onProgress;
  if (!settings.Quiet)
  {
    progress = std::make_unique<ProgressBar>(err, "foldfree warp");
    observer = [&err, &progress](const IterationRecord & record)
    { ProgressLine(err, WarpIterationLine(record), progress.get()); };
    onProgress = [&progress](double fraction) { progress->Update(fraction); };
  }
  try
  {
    return WarpImageWithLandmarks<VDimension>(
      moving, reference, landmarks.Fixed, landmarks.Target, warpSettings, observer, onProgress);
  }
  catch (const itk::ExceptionObject & error)
  {
    // The filter's checks of the landmarks against the images name the landmark: add the file it came from.
    const std::string message = ITKErrorMessage(error);
    const bool aboutLandmarks = message.rfind("fixed landmark", 0) == 0 || message.rfind("moving landmark", 0) == 0;
    const std::string & source = message.rfind("fixed", 0) == 0 ? landmarks.FixedSource : landmarks.MovingSource;
    throw InputError(aboutLandmarks ? "'" + source + "': " + message : message);
  }
}

/** Writes the image, field, det J, transform files and inverse field the options name, staged. */
template <unsigned int VDimension>
void
WriteWarpOutputs(const WarpSettings & settings,
                 const LandmarkImageWarpResult<VDimension> & result,
                 const ImageInformation & movingInformation,
                 const nlohmann::json & metadata,
                 StagedOutputs & staged)
{
  auto * filter = result.Filter.GetPointer();
  // A .vdb output of a dense warp: the sparse grid of its voxels (checked before the work: 3-D, Sparse module).
  const auto writeVolume = [&staged](const auto * image, const std::string & path, const char * grid, float background)
  {
#ifdef FOLDFREE_HAS_SPARSE
    if constexpr (VDimension == 3)
    {
      WriteImageAsVDB(image, staged.Stage(path), path, grid, background);
      return;
    }
#endif
    (void)image, (void)background, (void)grid;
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
  const auto writeField = [&staged](const auto * field, const std::string & path, const std::string & transformPath)
  {
    if (!path.empty())
    {
      WriteImage(field, staged.Stage(path), path);
    }
    if (!transformPath.empty())
    {
      WriteDisplacementFieldTransformFile(field, staged.Stage(transformPath), transformPath);
    }
  };
  writeField(filter->GetDisplacementField(), settings.DisplacementField, settings.DisplacementTransform);
  if (result.InverseField)
  {
    writeField(
      result.InverseField.GetPointer(), settings.InverseDisplacementField, settings.InverseDisplacementTransform);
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
  if (!settings.Transform.empty())
  {
    const auto & map = filter->GetTransform()->GetCompositeMap();
    if (TransformOutputKind(settings.Transform, "--transform") == TransformFileKind::ITK)
    {
      WriteFoldoverFreeTransformFile<VDimension>(map, staged.Stage(settings.Transform), settings.Transform);
    }
    else
    {
      WriteCompositeMap<VDimension>(staged.Stage(settings.Transform), map, VersionString(), metadata.dump());
    }
  }
}

/** A path option in the report's inputs/outputs: null when not given. */
nlohmann::json
PathOrNull(const std::string & path)
{
  return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
}

template <unsigned int VDimension>
void
PrintWarpSummary(std::ostream & out,
                 const WarpSettings & settings,
                 const LandmarkImageWarpResult<VDimension> & result,
                 const ImageInformation & movingInformation,
                 const std::vector<std::string> & snapshots,
                 double seconds)
{
  const auto & filter = *result.Filter;
  out << "foldfree warp: " << result.Constraints.Residuals.size() << " landmark pairs, " << result.Quality.Elements
      << " voxels, kernel " << result.Solve.Kernel
      << (movingInformation.Colour ? " (colour image warped as its luminance)" : "") << "\n"
      << (filter.GetConverged() ? "converged" : "NOT converged") << " after " << filter.GetIterations().size()
      << " iterations (" << filter.GetStopReason() << "); max landmark residual " << std::setprecision(3)
      << result.LargestResidual() << " mm (tolerance " << result.Solve.Tolerance << " mm)\n"
      << "det J (analytic, at the voxel centres): min " << filter.GetMinimumJacobianDeterminant() << ", max "
      << filter.GetMaximumJacobianDeterminant() << ", folded voxels " << filter.GetFoldedVoxels() << "\n"
      << CertificateSummaryLine(filter) << WrittenFieldSummary(settings.DigitalDiffeomorphism, filter) << "time: solve "
      << std::setprecision(3) << filter.GetSolveSeconds() << " s, resample " << filter.GetResampleSeconds()
      << " s, total " << seconds << " s\n";
  std::vector<std::pair<std::string, std::string>> written{
    { "warped image", settings.Output },
    { "displacement field", settings.DisplacementField },
    { "inverse field", settings.InverseDisplacementField },
    { "Jacobian determinant", settings.Jacobian },
    { "transform", settings.Transform },
    { "displacement transform", settings.DisplacementTransform },
    { "inverse displacement transform", settings.InverseDisplacementTransform },
    { "report", settings.Report },
    { "QC report", settings.QCReport }
  };
  for (const std::string & snapshot : snapshots)
  {
    written.emplace_back("picture", snapshot);
  }
  PrintWrittenFiles(out, written);
}

/** The pictures of --snapshots (3-D, Visualization module); none without it. */
template <unsigned int VDimension>
std::vector<std::string>
WriteSnapshotsOf(const WarpSettings & settings,
                 const LandmarkImageWarpResult<VDimension> & result,
                 const LandmarkPairs & landmarks,
                 StagedOutputs & staged)
{
#ifdef FOLDFREE_HAS_VISUALIZATION
  if constexpr (VDimension == 3)
  {
    if (!settings.Snapshots.empty())
    {
      WarpSnapshotOptions snapshotOptions;
      snapshotOptions.Threshold = settings.SnapshotThreshold;
      return WriteWarpSnapshots(settings.Snapshots,
                                ScalarVolumeFromImage(result.Filter->GetOutput()),
                                ScalarVolumeFromImage(result.Filter->GetJacobianDeterminantImage()),
                                landmarks.Fixed,
                                snapshotOptions,
                                staged);
    }
  }
#endif
  (void)settings, (void)result, (void)landmarks, (void)staged;
  return {};
}

/** The page of --qc-report (3-D, Visualization module), built from the JSON report; records its path, size and time
 * there. */
template <unsigned int VDimension>
void
WriteQCReportOf(const WarpSettings & settings,
                nlohmann::json & report,
                const itk::Image<float, VDimension> * moving,
                const LandmarkImageWarpResult<VDimension> & result,
                const WarpLandmarks<VDimension> & landmarks,
                StagedOutputs & staged)
{
#ifdef FOLDFREE_HAS_VISUALIZATION
  if constexpr (VDimension == 3)
  {
    if (!settings.QCReport.empty())
    {
      const auto start = Clock::now();
      VolumeQCLandmarks points;
      const auto count = static_cast<Eigen::Index>(landmarks.Fixed.size());
      points.Fixed.resize(count, 3);
      points.Moving.resize(count, 3);
      points.Reached.resize(count, 3);
      for (Eigen::Index l = 0; l < count; ++l)
      {
        const auto reached = result.Filter->GetTransform()->TransformPoint(landmarks.Fixed[std::size_t(l)]);
        for (unsigned int d = 0; d < 3; ++d)
        {
          points.Fixed(l, d) = landmarks.Fixed[std::size_t(l)][d];
          points.Moving(l, d) = landmarks.Target[std::size_t(l)][d];
          points.Reached(l, d) = reached[d];
        }
      }
      points.Residuals = ReportResiduals(report);
      points.Labels = result.Labels;
      WriteWarpQCReport(settings.QCReport,
                        report,
                        start,
                        ScalarVolumeFromImage(moving),
                        ScalarVolumeFromImage(result.Filter->GetOutput()),
                        ScalarVolumeFromImage(result.Filter->GetJacobianDeterminantImage()),
                        points,
                        staged);
      return;
    }
  }
#endif
  (void)settings, (void)report, (void)moving, (void)result, (void)landmarks, (void)staged;
}

/** Non-zero, with the reason on `err`, when the written field folds or a landmark was not reached. */
template <unsigned int VDimension>
int
WarpExitCode(const LandmarkImageWarpResult<VDimension> & result, std::ostream & err)
{
  const auto & filter = *result.Filter;
  if (result.WrittenFieldFolds())
  {
    err << "foldfree warp: the written displacement field folds: " << filter.GetCentralDifferenceFoldedVoxels()
        << " voxels with central-difference det J <= 0 and " << filter.GetDigitallyFoldedVoxels()
        << " failing the strict finite-difference test; see the report\n";
    return ExitFailure;
  }
  if (!filter.GetConverged())
  {
    err << "foldfree warp: the landmarks were not all reached (largest residual " << result.LargestResidual()
        << " mm); the outputs are written and fold-free, but see the report\n";
    return ExitFailure;
  }
  return ExitSuccess;
}

template <unsigned int VDimension>
int
RunWarp(const WarpSettings & settings,
        const LandmarkPairs & pairs,
        const FoldoverFreeDeformationOptions & options,
        const ImageInformation & movingInformation,
        std::ostream & out,
        std::ostream & err)
{
  using ImageType = itk::Image<float, VDimension>;
  const auto start = Clock::now();
  StagedOutputs staged;
  const typename ImageType::Pointer moving = ReadImage<ImageType>(settings.Moving, "--moving");
  typename ImageType::Pointer reference;
  if (!settings.Reference.empty())
  {
    reference = ReadImage<ImageType>(settings.Reference, "--reference");
  }
  const WarpLandmarks<VDimension> landmarks = CheckedWarpLandmarks<VDimension>(settings, pairs);
  const double readSeconds = SecondsSince(start);

  LandmarkImageWarpSettings warpSettings;
  warpSettings.Options = options;
  warpSettings.Options.Tolerance = settings.Tolerance.value_or(0.0); // 0: 1e-3 of the smallest output spacing
  warpSettings.Interpolation = settings.Interpolation;
  warpSettings.DefaultValue = settings.DefaultValue;
  warpSettings.DigitalDiffeomorphism = settings.DigitalDiffeomorphism;
  warpSettings.InverseField =
    !settings.InverseDisplacementField.empty() || !settings.InverseDisplacementTransform.empty();
  warpSettings.Labels = pairs.Labels;
  const LandmarkImageWarpResult<VDimension> result =
    SolveWarp<VDimension>(settings, landmarks, warpSettings, moving.GetPointer(), reference.GetPointer(), err);

  nlohmann::json report = WarpReportEnvelope(settings, landmarks.FixedSource, landmarks.MovingSource);
  report.update(result.ToJSON());
  report["dimension"] = VDimension;
  report["voxels"] = result.Quality.Elements;
  report["landmark_pairs"] = landmarks.Fixed.size();
  const nlohmann::json metadata = { { "kernel", result.Solve.Kernel },
                                    { "fixed_landmarks", landmarks.FixedSource },
                                    { "moving_landmarks", landmarks.MovingSource },
                                    { "landmark_pairs", landmarks.Fixed.size() },
                                    { "moving_image", settings.Moving },
                                    { "residual_mm", result.LargestResidual() },
                                    { "certifiedDomain", CertifiedDomainJSON(result) } };
  const auto writeStart = Clock::now();
  WriteWarpOutputs<VDimension>(settings, result, movingInformation, metadata, staged);
  report["seconds"]["read"] = readSeconds;
  report["seconds"]["write"] = SecondsSince(writeStart);
  const auto snapshotStart = Clock::now();
  const std::vector<std::string> snapshots = WriteSnapshotsOf<VDimension>(settings, result, pairs, staged);
  if (!settings.Snapshots.empty())
  {
    report["seconds"]["snapshots"] = SecondsSince(snapshotStart);
    report["outputs"]["snapshots"] = snapshots;
  }
  report["seconds"]["total"] = SecondsSince(start);
  WriteQCReportOf<VDimension>(settings, report, moving.GetPointer(), result, landmarks, staged);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintWarpSummary<VDimension>(out, settings, result, movingInformation, snapshots, SecondsSince(start));
  return WarpExitCode(result, err);
}
/** The options of `foldfree warp`, bound to `settings`. */
void
AddWarpOptions(CLI::App & app, WarpSettings & settings)
{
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
    "surface-{left,superior}.png (where the map expands and compresses: det J = 1.1 and 0.9 isosurfaces "
    "inside the image's isosurface, translucent); needs an X display (xvfb-run -a)");
  app.add_option("--qc-report",
                 settings.QCReport,
                 QCReportHelp("the landmark table, slices through each landmark and through the smallest det J "
                              "before/after the map (flicker or side by side) with det J in colour and L/R, A/P, S/I "
                              "at the sides, the det J histogram and a 3-D view of where the map expands and "
                              "compresses (3-D images; the 3-D view needs an X display, xvfb-run -a)"));
  app.add_option(
    "--snapshot-threshold",
    settings.SnapshotThreshold,
    "Isosurface value of the translucent context surface in the surface pictures (default: the mean of the "
    "non-zero voxels)");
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
}

/** Every output path and format the options name, checked before any work. */
void
CheckWarpOutputs(const WarpSettings & settings)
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
  CheckQCReportPath(settings.QCReport, settings.Force);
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
      settings.Report,
      settings.QCReport });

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
}

FoldoverFreeDeformationOptions
DeformationOptionsOf(const WarpSettings & settings)
{
  FoldoverFreeDeformationOptions options;
  options.Kernel = ParseKernelOption(settings.Kernel, "--kernel");
  options.SafetyFactor = settings.SafetyFactor;
  options.MaximumIterations = settings.MaximumIterations;
  options.RerouteCrossingPaths = !settings.NoReroute;
  options.Tolerance = 0.0; // the filter's default: 1e-3 of the smallest output spacing
  options.Certificate.MaximumDistortion = settings.MaximumDistortion;
  return options;
}

/** The dense (ITK image) warp: reads the headers and the landmarks, then warps in 2-D or 3-D. */
int
RunDenseWarp(const WarpSettings & settings,
             FoldoverFreeDeformationOptions options,
             std::ostream & out,
             std::ostream & err)
{
  // The dense warp certifies the whole output box (the .vdb path still checks its candidate voxels).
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
  if (!settings.QCReport.empty() && moving.Dimension != 3)
  {
    throw InputError("--qc-report: the page is drawn of 3-D warps; '" + settings.Moving + "' is " +
                     std::to_string(moving.Dimension) + "-D");
  }
  const ImageInformation reference =
    settings.Reference.empty() ? moving : ReadImageInformation(settings.Reference, "--reference");
  if (reference.Dimension != moving.Dimension)
  {
    throw InputError("--reference '" + settings.Reference + "' is " + std::to_string(reference.Dimension) +
                     "-D but --moving '" + settings.Moving + "' is " + std::to_string(moving.Dimension) + "-D");
  }
  const LandmarkPairs landmarks =
    settings.Landmarks.empty()
      ? ReadLandmarkPairs(
          settings.FixedLandmarks, settings.MovingLandmarks, &reference.Geometry, &moving.Geometry, PairingOf(settings))
      : ReadLandmarkPairs(settings.Landmarks);
  CheckLandmarkFitCost(std::size_t(landmarks.Fixed.rows()), moving.Dimension, out, "warp");
  if (moving.Dimension == 2)
  {
    return RunWarp<2>(settings, landmarks, options, moving, out, err);
  }
  return RunWarp<3>(settings, landmarks, options, moving, out, err);
}
} // namespace

nlohmann::json
WarpReportEnvelope(const WarpSettings & settings, const std::string & fixedSource, const std::string & movingSource)
{
  nlohmann::json report = ReportEnvelope("warp", VersionString());
  report["inputs"] = { { "moving", settings.Moving },
                       { "reference", settings.Reference.empty() ? settings.Moving : settings.Reference },
                       { "fixed_landmarks", fixedSource },
                       { "moving_landmarks", movingSource } };
  report["outputs"] = { { "image", settings.Output },
                        { "displacement_field", PathOrNull(settings.DisplacementField) },
                        { "inverse_displacement_field", PathOrNull(settings.InverseDisplacementField) },
                        { "jacobian", PathOrNull(settings.Jacobian) },
                        { "transform", PathOrNull(settings.Transform) },
                        { "displacement_transform", PathOrNull(settings.DisplacementTransform) },
                        { "inverse_displacement_transform", PathOrNull(settings.InverseDisplacementTransform) },
                        { "qc_report", PathOrNull(settings.QCReport) } };
  report["interpolation"] = settings.Interpolation;
  return report;
}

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
  AddWarpOptions(app, settings);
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
      CheckWarpOutputs(settings);
      const FoldoverFreeDeformationOptions options = DeformationOptionsOf(settings);
      std::unique_ptr<tbb::global_control> threads;
      if (settings.Threads > 0)
      {
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, settings.Threads);
        itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(settings.Threads);
      }
#ifdef FOLDFREE_HAS_SPARSE
      if (LowerCaseExtension(settings.Moving) == ".vdb")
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
      return RunDenseWarp(settings, options, out, err);
    });
}

} // namespace foldfree
