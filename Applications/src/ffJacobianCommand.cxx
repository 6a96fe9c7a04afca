// foldfree jacobian: det J, folded voxels and SDlogJ of a displacement field written by any tool, or of a transform
// (ITK transform file, FoldFree JSON map) sampled on a reference grid.
#include "ffJacobianCommand.h"
#include "ffCommand.h"
#include "ffITKTransformInput.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffReportJSON.h"
#include "ffVersion.h"
#ifdef FOLDFREE_HAS_VISUALIZATION
#  include "ffQCReportPages.h"
#  include "ffQCReportSupport.h"
#  include "ffScalarVolumeFromImage.h"
#endif

#include "itkDisplacementFieldJacobianAnalysis.h"

#include "ffCommandLine.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

namespace foldfree
{
namespace
{
struct JacobianSettings
{
  std::string Field;
  std::string Reference;
  std::string Jacobian;
  std::string DigitalImage;
  std::string Mask;
  std::string Report;
  std::string QCReport;
  bool Force{ false };
  bool Quiet{ false };
};

using Clock = std::chrono::steady_clock;

template <unsigned int VDimension, typename TFieldImage>
typename itk::Image<unsigned char, VDimension>::Pointer
ReadMask(const std::string & path, const TFieldImage * field)
{
  const ImageInformation information = ReadImageInformation(path, "--mask");
  if (information.Dimension != VDimension)
  {
    throw InputError("--mask '" + path + "' is " + std::to_string(information.Dimension) + "-D but the field is " +
                     std::to_string(VDimension) + "-D");
  }
  using FloatImageType = itk::Image<float, VDimension>;
  const typename FloatImageType::Pointer values = ReadImage<FloatImageType>(path, "--mask");
  const auto fieldSize = field->GetLargestPossibleRegion().GetSize();
  const auto maskSize = values->GetLargestPossibleRegion().GetSize();
  if (fieldSize != maskSize)
  {
    std::ostringstream message;
    message << "--mask '" << path << "': its size " << maskSize << " differs from the field's " << fieldSize;
    throw InputError(message.str());
  }
  // ITK's own tolerances (ImageToImageFilter::VerifyInputInformation), checked here to name the file.
  const double coordinateTolerance = 1e-6 * field->GetSpacing()[0];
  bool same = true;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    same = same && std::abs(values->GetOrigin()[d] - field->GetOrigin()[d]) <= coordinateTolerance &&
           std::abs(values->GetSpacing()[d] - field->GetSpacing()[d]) <= coordinateTolerance;
    for (unsigned int c = 0; c < VDimension; ++c)
    {
      same = same && std::abs(values->GetDirection()(d, c) - field->GetDirection()(d, c)) <= 1e-6;
    }
  }
  if (!same)
  {
    std::ostringstream message;
    message << "--mask '" << path << "': its grid (origin " << values->GetOrigin() << ", spacing "
            << values->GetSpacing() << ") differs from the field's (origin " << field->GetOrigin() << ", spacing "
            << field->GetSpacing() << ") or so does its direction; the mask must lie on the field's grid";
    throw InputError(message.str());
  }
  using MaskType = itk::Image<unsigned char, VDimension>;
  auto mask = MaskType::New();
  mask->CopyInformation(field);
  mask->SetRegions(field->GetLargestPossibleRegion());
  mask->Allocate();
  itk::ImageRegionConstIterator<FloatImageType> from(values, values->GetLargestPossibleRegion());
  itk::ImageRegionIterator<MaskType> to(mask, mask->GetLargestPossibleRegion());
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    to.Set(from.Get() != 0.0f ? 1 : 0);
  }
  return mask;
}

template <unsigned int VDimension>
typename itk::Image<float, VDimension>::Pointer
ToFloat(const itk::Image<double, VDimension> * image)
{
  using FloatImageType = itk::Image<float, VDimension>;
  auto result = FloatImageType::New();
  result->CopyInformation(image);
  result->SetRegions(image->GetLargestPossibleRegion());
  result->Allocate();
  itk::ImageRegionConstIterator<itk::Image<double, VDimension>> from(image, image->GetLargestPossibleRegion());
  itk::ImageRegionIterator<FloatImageType> to(result, result->GetLargestPossibleRegion());
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    to.Set(static_cast<float>(from.Get()));
  }
  return result;
}

/** det J statistics as the analysis reports them for its central differences, over the voxels where `mask` (if
 * any) is non-zero: min, max, folded (det J <= 0), and the mean and population SD of log(clamp(det J, 1e-9, 1e9)). */
struct DeterminantStatistics
{
  double Minimum{ std::numeric_limits<double>::infinity() };
  double Maximum{ -std::numeric_limits<double>::infinity() };
  std::size_t Folded{ 0 };
  std::size_t Voxels{ 0 };
  double MeanLog{ 0.0 };
  double SDLog{ 0.0 };
};

template <unsigned int VDimension>
DeterminantStatistics
Statistics(const itk::Image<double, VDimension> * determinant, const itk::Image<unsigned char, VDimension> * mask)
{
  DeterminantStatistics statistics;
  const double * values = determinant->GetBufferPointer();
  const unsigned char * inside = mask ? mask->GetBufferPointer() : nullptr;
  const std::size_t voxels = determinant->GetBufferedRegion().GetNumberOfPixels();
  double sum = 0.0;
  double sumSquares = 0.0;
  for (std::size_t i = 0; i < voxels; ++i)
  {
    if (inside != nullptr && inside[i] == 0)
    {
      continue;
    }
    const double value = values[i];
    statistics.Minimum = std::min(statistics.Minimum, value);
    statistics.Maximum = std::max(statistics.Maximum, value);
    statistics.Folded += value <= 0.0 ? 1 : 0;
    const double logValue = std::log(std::clamp(value, 1e-9, 1e9));
    sum += logValue;
    sumSquares += logValue * logValue;
    ++statistics.Voxels;
  }
  if (statistics.Voxels > 0)
  {
    statistics.MeanLog = sum / double(statistics.Voxels);
    statistics.SDLog =
      std::sqrt(std::max(0.0, sumSquares / double(statistics.Voxels) - statistics.MeanLog * statistics.MeanLog));
  }
  return statistics;
}

/** What is measured: a field read from --field, or a transform input sampled on --reference. */
template <unsigned int VDimension>
struct JacobianInput
{
  typename itk::Image<itk::Vector<double, VDimension>, VDimension>::Pointer Field;
  /** det J from the transform's own Jacobian at the voxel centres; null for the field route. */
  typename itk::Image<double, VDimension>::Pointer AnalyticDeterminant;
  TransformInputKind Kind{ TransformInputKind::DisplacementField };
  std::string ComponentTypeName; // of a field file; "" for a sampled transform
  std::string Description;       // of a sampled transform
};

/** The analysis of a field and, for a sampled transform, the statistics of its analytic det J. */
template <unsigned int VDimension>
struct JacobianMeasurement
{
  using FieldType = itk::Image<itk::Vector<double, VDimension>, VDimension>;
  using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType, itk::Image<double, VDimension>>;
  typename AnalysisType::Pointer Analysis;
  typename AnalysisType::MaskImageType::Pointer Mask;
  DeterminantStatistics AnalyticStatistics;
  double ReadSeconds{ 0.0 };
  double AnalysisSeconds{ 0.0 };

  double
  Fraction(std::size_t count) const
  {
    return double(count) / double(Analysis->GetNumberOfVoxelsInStatistics());
  }
};

template <unsigned int VDimension>
JacobianMeasurement<VDimension>
MeasureJacobian(const JacobianSettings & settings, const JacobianInput<VDimension> & input, std::ostream & err)
{
  const auto start = Clock::now();
  JacobianMeasurement<VDimension> measurement;
  if (!settings.Mask.empty())
  {
    measurement.Mask = ReadMask<VDimension>(settings.Mask, input.Field.GetPointer());
  }
  measurement.ReadSeconds = SecondsSince(start);
  auto analysis = JacobianMeasurement<VDimension>::AnalysisType::New();
  measurement.Analysis = analysis;
  analysis->SetDisplacementField(input.Field);
  if (measurement.Mask)
  {
    analysis->SetMaskImage(measurement.Mask);
  }
  analysis->SetGenerateDigitalDiffeomorphismImage(!settings.DigitalImage.empty());
  std::unique_ptr<ProgressBar> progress;
  if (!settings.Quiet)
  {
    progress = std::make_unique<ProgressBar>(err, "foldfree jacobian");
    ObserveProgress(*progress, analysis);
  }
  const auto analysisStart = Clock::now();
  try
  {
    analysis->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError("--field '" + settings.Field + "': " + error.GetDescription());
  }
  if (input.AnalyticDeterminant)
  {
    measurement.AnalyticStatistics =
      Statistics<VDimension>(input.AnalyticDeterminant.GetPointer(), measurement.Mask.GetPointer());
  }
  measurement.AnalysisSeconds = SecondsSince(analysisStart);
  return measurement;
}

/** The report (Documentation/foldfree-report.schema.json): the envelope, the grid, the counts of both fold tests,
 * SDlogJ, and "quality" from the central differences of the field. */
template <unsigned int VDimension>
nlohmann::json
JacobianReport(const JacobianSettings & settings,
               const JacobianInput<VDimension> & input,
               const JacobianMeasurement<VDimension> & measurement)
{
  const auto & analysis = *measurement.Analysis;
  const auto * field = input.Field.GetPointer();
  const auto orNull = [](const std::string & text)
  { return text.empty() ? nlohmann::json(nullptr) : nlohmann::json(text); };
  nlohmann::json report = ReportEnvelope("jacobian", VersionString());
  report["inputs"] = { { "field", settings.Field },
                       { "reference", orNull(settings.Reference) },
                       { "mask", orNull(settings.Mask) } };
  report["outputs"] = { { "jacobian", orNull(settings.Jacobian) }, { "digital_image", orNull(settings.DigitalImage) } };
  report["input_kind"] = TransformInputKindName(input.Kind);
  report["transform"] = orNull(input.Description);
  report["dimension"] = VDimension;
  report["component_type"] = orNull(input.ComponentTypeName);
  for (const char * key : { "size", "spacing", "origin", "direction" })
  {
    report[key] = nlohmann::json::array();
  }
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    report["size"].push_back(field->GetLargestPossibleRegion().GetSize()[d]);
    report["spacing"].push_back(field->GetSpacing()[d]);
    report["origin"].push_back(field->GetOrigin()[d]);
    nlohmann::json row = nlohmann::json::array();
    for (unsigned int c = 0; c < VDimension; ++c)
    {
      row.push_back(field->GetDirection()(d, c));
    }
    report["direction"].push_back(row);
  }
  report["voxels"] = field->GetLargestPossibleRegion().GetNumberOfPixels();
  report["voxels_in_statistics"] = analysis.GetNumberOfVoxelsInStatistics();
  QualityReport quality;
  quality.Element = "voxel";
  quality.Elements = analysis.GetNumberOfVoxelsInStatistics();
  quality.Folded = analysis.GetCentralDifferenceFoldedVoxels();
  quality.MinimumDeterminant = analysis.GetMinimumJacobianDeterminant();
  quality.MaximumDeterminant = analysis.GetMaximumJacobianDeterminant();
  quality.Measure = "central differences of the displacement field";
  report["quality"] = quality.ToJSON();
  report["folded_voxels_central_difference"] = analysis.GetCentralDifferenceFoldedVoxels();
  report["folded_fraction_central_difference"] = measurement.Fraction(analysis.GetCentralDifferenceFoldedVoxels());
  report["folded_voxels_digital_diffeomorphism"] = analysis.GetDigitalDiffeomorphismFoldedVoxels();
  report["folded_fraction_digital_diffeomorphism"] =
    measurement.Fraction(analysis.GetDigitalDiffeomorphismFoldedVoxels());
  report["min_digital_diffeomorphism_det"] = analysis.GetMinimumDigitalDiffeomorphismDeterminant();
  report["non_diffeomorphic_volume"] = analysis.GetNonDiffeomorphicVolume();
  report["non_diffeomorphic_volume_units"] = VDimension == 3 ? "mm^3" : "mm^2";
  report["mean_log_j"] = analysis.GetMeanLogJacobian();
  report["sd_log_j"] = analysis.GetSDLogJacobian();
  report["jacobian_image"] = input.AnalyticDeterminant ? "analytic" : "central differences";
  report["analytic_det_j"] = nullptr;
  if (input.AnalyticDeterminant)
  {
    const DeterminantStatistics & analytic = measurement.AnalyticStatistics;
    report["analytic_det_j"] = {
      { "min", analytic.Minimum },          { "max", analytic.Maximum },
      { "folded_voxels", analytic.Folded }, { "folded_fraction", measurement.Fraction(analytic.Folded) },
      { "mean_log_j", analytic.MeanLog },   { "sd_log_j", analytic.SDLog }
    };
  }
  report["seconds"] = { { "read", measurement.ReadSeconds }, { "analysis", measurement.AnalysisSeconds } };
  return report;
}

template <unsigned int VDimension>
void
PrintJacobianSummary(std::ostream & out,
                     const JacobianSettings & settings,
                     const JacobianInput<VDimension> & input,
                     const JacobianMeasurement<VDimension> & measurement)
{
  const auto * analysis = measurement.Analysis.GetPointer();
  const auto * field = input.Field.GetPointer();
  const auto size = field->GetLargestPossibleRegion().GetSize();
  const std::size_t voxels = field->GetLargestPossibleRegion().GetNumberOfPixels();
  const std::size_t inStatistics = analysis->GetNumberOfVoxelsInStatistics();
  const auto fraction = [&measurement](std::size_t count) { return measurement.Fraction(count); };
  const char * volumeUnits = VDimension == 3 ? "mm^3" : "mm^2";
  const bool analytic = input.AnalyticDeterminant.IsNotNull();
  const DeterminantStatistics & analyticStatistics = measurement.AnalyticStatistics;
  const auto & mask = measurement.Mask;
  std::ostringstream sizeText;
  std::ostringstream spacingText;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    sizeText << (d ? " x " : "") << size[d];
    spacingText << (d ? " x " : "") << field->GetSpacing()[d];
  }
  out << std::setprecision(6) << "foldfree jacobian: '" << settings.Field << "', " << VDimension << "-D, ";
  if (!settings.Reference.empty())
  {
    out << TransformInputKindName(input.Kind) << " (" << input.Description << ") sampled on the grid of '"
        << settings.Reference << "', ";
  }
  out << sizeText.str() << " = " << voxels << " voxels, spacing " << spacingText.str() << " mm";
  if (mask)
  {
    out << "; " << inStatistics << " voxels in the mask '" << settings.Mask << "'";
  }
  out << "\n";
  if (analytic)
  {
    out << "det J (analytic, the transform's Jacobian at the voxel centres): min " << analyticStatistics.Minimum
        << ", max " << analyticStatistics.Maximum << "; folded voxels (det J <= 0): " << analyticStatistics.Folded
        << " (" << 100.0 * fraction(analyticStatistics.Folded) << " %); SDlogJ " << analyticStatistics.SDLog << "\n";
  }
  out << "det J (central differences): min " << analysis->GetMinimumJacobianDeterminant() << ", max "
      << analysis->GetMaximumJacobianDeterminant()
      << "; folded voxels (det J <= 0): " << analysis->GetCentralDifferenceFoldedVoxels() << " ("
      << 100.0 * fraction(analysis->GetCentralDifferenceFoldedVoxels()) << " %)\n"
      << "digital diffeomorphism test (Liu et al. 2024): folded voxels "
      << analysis->GetDigitalDiffeomorphismFoldedVoxels() << " ("
      << 100.0 * fraction(analysis->GetDigitalDiffeomorphismFoldedVoxels()) << " %), min stencil det "
      << analysis->GetMinimumDigitalDiffeomorphismDeterminant() << ", non-diffeomorphic "
      << (VDimension == 3 ? "volume " : "area ") << analysis->GetNonDiffeomorphicVolume() << " " << volumeUnits << "\n"
      << "SDlogJ " << analysis->GetSDLogJacobian() << " (mean log J " << analysis->GetMeanLogJacobian() << ")\n";
  const auto listed = [&out](const char * what, const std::string & path)
  {
    if (!path.empty())
    {
      out << "wrote " << what << " '" << path << "'\n";
    }
  };
  listed(analytic ? "det J image (analytic)" : "det J image", settings.Jacobian);
  listed("digital-diffeomorphism image", settings.DigitalImage);
  listed("report", settings.Report);
  listed("QC report", settings.QCReport);
}

/** The page of --qc-report (3-D), built from the JSON report; records its path, size and time there. */
template <unsigned int VDimension>
void
WriteJacobianQCReportOf(const JacobianSettings & settings,
                        const JacobianInput<VDimension> & input,
                        const JacobianMeasurement<VDimension> & measurement,
                        nlohmann::json & report,
                        StagedOutputs & staged)
{
#ifdef FOLDFREE_HAS_VISUALIZATION
  if constexpr (VDimension == 3)
  {
    if (!settings.QCReport.empty())
    {
      const auto start = Clock::now();
      const auto * determinant = input.AnalyticDeterminant ? input.AnalyticDeterminant.GetPointer()
                                                           : measurement.Analysis->GetJacobianDeterminantImage();
      WriteJacobianQCReport(settings.QCReport, report, start, ScalarVolumeFromImage(determinant), staged);
      return;
    }
  }
#endif
  (void)settings, (void)input, (void)measurement, (void)report, (void)staged;
}

template <unsigned int VDimension>
int
RunJacobian(const JacobianSettings & settings,
            const JacobianInput<VDimension> & input,
            std::ostream & out,
            std::ostream & err)
{
  if (!settings.QCReport.empty() && VDimension != 3)
  {
    throw InputError("--qc-report: the page is drawn of 3-D fields; '" + settings.Field + "' is " +
                     std::to_string(VDimension) + "-D");
  }
  const auto start = Clock::now();
  StagedOutputs staged;
  const JacobianMeasurement<VDimension> measurement = MeasureJacobian<VDimension>(settings, input, err);
  const auto writeStart = Clock::now();
  if (!settings.Jacobian.empty())
  {
    const auto * determinant = input.AnalyticDeterminant ? input.AnalyticDeterminant.GetPointer()
                                                         : measurement.Analysis->GetJacobianDeterminantImage();
    WriteImage(ToFloat<VDimension>(determinant).GetPointer(), staged.Stage(settings.Jacobian), settings.Jacobian);
  }
  if (!settings.DigitalImage.empty())
  {
    WriteImage(ToFloat<VDimension>(measurement.Analysis->GetDigitalDiffeomorphismImage()).GetPointer(),
               staged.Stage(settings.DigitalImage),
               settings.DigitalImage);
  }
  nlohmann::json report = JacobianReport<VDimension>(settings, input, measurement);
  report["seconds"]["write"] = SecondsSince(writeStart);
  report["seconds"]["total"] = SecondsSince(start);
  WriteJacobianQCReportOf<VDimension>(settings, input, measurement, report, staged);
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();
  PrintJacobianSummary<VDimension>(out, settings, input, measurement);
  return ExitSuccess;
}

template <unsigned int VDimension>
int
RunFieldFileOf(const JacobianSettings & settings,
               const DisplacementFieldInformation & information,
               std::ostream & out,
               std::ostream & err)
{
  JacobianInput<VDimension> input;
  input.Field = ReadImage<itk::Image<itk::Vector<double, VDimension>, VDimension>>(settings.Field, "--field");
  input.ComponentTypeName = information.ComponentTypeName;
  return RunJacobian<VDimension>(settings, input, out, err);
}

int
RunFieldFile(const JacobianSettings & settings, std::ostream & out, std::ostream & err)
{
  const DisplacementFieldInformation information = ReadDisplacementFieldInformation(settings.Field, "--field");
  return information.Dimension == 2 ? RunFieldFileOf<2>(settings, information, out, err)
                                    : RunFieldFileOf<3>(settings, information, out, err);
}

template <unsigned int VDimension>
int
RunSampled(const JacobianSettings & settings, TransformInputKind kind, std::ostream & out, std::ostream & err)
{
  const typename itk::ImageBase<VDimension>::Pointer grid =
    ReadReferenceGrid<VDimension>(settings.Reference, "--reference");
  SampledTransform<VDimension> sampled =
    SampleTransformInput<VDimension>(settings.Field, "--field", kind, grid.GetPointer());
  JacobianInput<VDimension> input;
  input.Field = sampled.Field;
  input.AnalyticDeterminant = sampled.AnalyticDeterminant;
  input.Kind = kind;
  input.Description = sampled.Description;
  return RunJacobian<VDimension>(settings, input, out, err);
}
void
AddJacobianOptions(CLI::App & app, JacobianSettings & settings)
{
  app
    .add_option("-i,--field",
                settings.Field,
                "Displacement field: 2-D or 3-D vector image with 2 or 3 components (NIfTI .nii/.nii.gz as ITK and "
                "ANTs write it, MetaImage .mha/.mhd, NRRD .nrrd); or, with --reference, an ITK transform file (.h5, "
                ".tfm, .txt, .mat) or a FoldFree JSON map")
    ->required();
  app.add_option("--reference",
                 settings.Reference,
                 "Image whose grid (size, origin, spacing, direction) a transform input is sampled on (needed for a "
                 "transform file or JSON map; optional for a field, which it resamples)");
  app.add_option(
    "-j,--jacobian", settings.Jacobian, "Write the central-difference det J image (float, the field's grid)");
  app.add_option("--digital-image",
                 settings.DigitalImage,
                 "Write per voxel the minimum over its digital-diffeomorphism stencil determinants (float; <= 0 where "
                 "the voxel folds)");
  app.add_option("-m,--mask",
                 settings.Mask,
                 "Restrict the statistics (not the images) to the non-zero voxels of this scalar image on the field's "
                 "grid");
  app.add_option("-r,--report", settings.Report, "JSON report with every figure printed, the grid and the outputs");
#ifdef FOLDFREE_HAS_VISUALIZATION
  app.add_option(
    "--qc-report",
    settings.QCReport,
    QCReportHelp("slices through the smallest det J (whole field of view, L/R, A/P, S/I at the sides), the "
                 "det J histogram and a 3-D view of where the field expands and compresses (3-D fields; "
                 "the 3-D view needs an X display)"));
#endif
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress bar");
}
} // namespace

int
RunJacobianCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err)
{
  JacobianSettings settings;
  CLI::App app{
    "Measure a displacement field: Jacobian determinant det J of phi(x) = x + u(x), folded voxels and SDlogJ.\n"
    "The field is in ITK's convention, as foldfree warp, ANTs, elastix (transformix -def all), plastimatch and\n"
    "3D Slicer write it: a vector image with one component per dimension, u(x) = T(x) - x at each voxel centre x,\n"
    "in LPS mm. Derivatives are physical: the image direction and spacing are both taken into account\n"
    "(direction-correct, unlike ITK 5.2's DisplacementFieldJacobianDeterminantFilter, which ignores the direction).\n"
    "Folded voxels are counted two ways: det J <= 0 by central differences, and the digital-diffeomorphism test of\n"
    "Liu et al. (IJCV 2024: a voxel folds if any of its finite-difference stencils, 4 in 2-D and 10 in 3-D, has a\n"
    "determinant <= 0). SDlogJ is the standard deviation of log(clamp(det J, 1e-9, 1e9)) as in Learn2Reg.\n"
    "The input may also be a transform, sampled at the voxel centres of --reference IMAGE: an ITK transform file\n"
    "(.h5, .tfm, .txt, .mat; affine, BSpline, DisplacementFieldTransform, composite, FoldoverFreeRBFTransform) or a\n"
    "FoldFree JSON map (foldfree warp --transform). Its displacement field on that grid is analysed as above, and\n"
    "where the transform has a Jacobian of its own (linear transforms, FoldFree maps, composites of these) det J is\n"
    "also computed analytically there; --jacobian then writes the analytic det J. A displacement field with\n"
    "--reference is resampled onto that grid (linear interpolation, 0 outside the field).\n"
    "Exit status 0 whether or not folds are found (this is a measurement); 1 on bad input.",
    "foldfree jacobian"
  };
  AddJacobianOptions(app, settings);
  if (const auto done = ParseCommandLine(app, args, out, err))
  {
    return *done;
  }

  return RunReportingErrors(
    "jacobian",
    err,
    [&]() -> int
    {
      const auto checkOutput = [&settings](const std::string & path, const std::string & option, bool image)
      {
        if (!path.empty())
        {
          CheckOutputPath(path, settings.Force, option);
          if (image)
          {
            CheckImageOutputFormat(path, option);
          }
        }
      };
      checkOutput(settings.Jacobian, "--jacobian", true);
      checkOutput(settings.DigitalImage, "--digital-image", true);
      checkOutput(settings.Report, "--report", false);
#ifdef FOLDFREE_HAS_VISUALIZATION
      CheckQCReportPath(settings.QCReport, settings.Force);
#endif
      CheckDistinctPaths({ settings.Field, settings.Mask, settings.Reference },
                         { settings.Jacobian, settings.DigitalImage, settings.Report, settings.QCReport });

      const TransformInputKind kind = DetectTransformInputKind(settings.Field, "--field");
      if (kind != TransformInputKind::DisplacementField && settings.Reference.empty())
      {
        err << "foldfree jacobian: --field '" << settings.Field << "' is "
            << (kind == TransformInputKind::ITKTransformFile ? "an " : "a ") << TransformInputKindName(kind)
            << ", which has no grid of its own: give --reference IMAGE, the grid to sample "
               "it on\n";
        return ExitUsage;
      }
      if (settings.Reference.empty())
      {
        return RunFieldFile(settings, out, err);
      }
      return ReferenceGridDimension(settings.Reference, "--reference") == 2 ? RunSampled<2>(settings, kind, out, err)
                                                                            : RunSampled<3>(settings, kind, out, err);
    });
}

} // namespace foldfree
