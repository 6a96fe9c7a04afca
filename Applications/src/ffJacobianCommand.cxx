// foldfree jacobian: det J, folded voxels and SDlogJ of a displacement field written by any tool, or of a transform
// (ITK transform file, FoldFree JSON map) sampled on a reference grid.
#include "ffJacobianCommand.h"
#include "ffCommand.h"
#include "ffITKTransformInput.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffVersion.h"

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

template <unsigned int VDimension>
int
RunJacobian(const JacobianSettings & settings,
            const JacobianInput<VDimension> & input,
            std::ostream & out,
            std::ostream & err)
{
  using FieldType = itk::Image<itk::Vector<double, VDimension>, VDimension>;
  using DeterminantImageType = itk::Image<double, VDimension>;
  using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType, DeterminantImageType>;
  const auto start = Clock::now();
  StagedOutputs staged;

  const typename FieldType::Pointer field = input.Field;
  const bool analytic = input.AnalyticDeterminant.IsNotNull();
  typename AnalysisType::MaskImageType::Pointer mask;
  if (!settings.Mask.empty())
  {
    mask = ReadMask<VDimension>(settings.Mask, field.GetPointer());
  }
  const double readSeconds = SecondsSince(start);

  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(field);
  if (mask)
  {
    analysis->SetMaskImage(mask);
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
  DeterminantStatistics analyticStatistics;
  if (analytic)
  {
    analyticStatistics = Statistics<VDimension>(input.AnalyticDeterminant.GetPointer(), mask.GetPointer());
  }
  const double analysisSeconds = SecondsSince(analysisStart);
  progress.reset();

  const auto writeStart = Clock::now();
  if (!settings.Jacobian.empty())
  {
    WriteImage(
      ToFloat<VDimension>(analytic ? input.AnalyticDeterminant.GetPointer() : analysis->GetJacobianDeterminantImage())
        .GetPointer(),
      staged.Stage(settings.Jacobian),
      settings.Jacobian);
  }
  if (!settings.DigitalImage.empty())
  {
    WriteImage(ToFloat<VDimension>(analysis->GetDigitalDiffeomorphismImage()).GetPointer(),
               staged.Stage(settings.DigitalImage),
               settings.DigitalImage);
  }

  const auto size = field->GetLargestPossibleRegion().GetSize();
  const std::size_t voxels = field->GetLargestPossibleRegion().GetNumberOfPixels();
  const std::size_t inStatistics = analysis->GetNumberOfVoxelsInStatistics();
  const auto fraction = [inStatistics](std::size_t count) { return double(count) / double(inStatistics); };
  const char * volumeUnits = VDimension == 3 ? "mm^3" : "mm^2";

  nlohmann::json report;
  report["command"] = "jacobian";
  report["version"] = VersionString();
  report["field"] = settings.Field;
  report["input_kind"] = TransformInputKindName(input.Kind);
  report["reference"] = settings.Reference.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Reference);
  report["transform"] = input.Description.empty() ? nlohmann::json(nullptr) : nlohmann::json(input.Description);
  report["mask"] = settings.Mask.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Mask);
  report["dimension"] = VDimension;
  report["component_type"] =
    input.ComponentTypeName.empty() ? nlohmann::json(nullptr) : nlohmann::json(input.ComponentTypeName);
  report["size"] = nlohmann::json::array();
  report["spacing"] = nlohmann::json::array();
  report["origin"] = nlohmann::json::array();
  report["direction"] = nlohmann::json::array();
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    report["size"].push_back(size[d]);
    report["spacing"].push_back(field->GetSpacing()[d]);
    report["origin"].push_back(field->GetOrigin()[d]);
    nlohmann::json row = nlohmann::json::array();
    for (unsigned int c = 0; c < VDimension; ++c)
    {
      row.push_back(field->GetDirection()(d, c));
    }
    report["direction"].push_back(row);
  }
  report["voxels"] = voxels;
  report["voxels_in_statistics"] = inStatistics;
  report["min_det_j"] = analysis->GetMinimumJacobianDeterminant();
  report["max_det_j"] = analysis->GetMaximumJacobianDeterminant();
  report["folded_voxels_central_difference"] = analysis->GetCentralDifferenceFoldedVoxels();
  report["folded_fraction_central_difference"] = fraction(analysis->GetCentralDifferenceFoldedVoxels());
  report["folded_voxels_digital_diffeomorphism"] = analysis->GetDigitalDiffeomorphismFoldedVoxels();
  report["folded_fraction_digital_diffeomorphism"] = fraction(analysis->GetDigitalDiffeomorphismFoldedVoxels());
  report["min_digital_diffeomorphism_det"] = analysis->GetMinimumDigitalDiffeomorphismDeterminant();
  report["non_diffeomorphic_volume"] = analysis->GetNonDiffeomorphicVolume();
  report["non_diffeomorphic_volume_units"] = volumeUnits;
  report["mean_log_j"] = analysis->GetMeanLogJacobian();
  report["sd_log_j"] = analysis->GetSDLogJacobian();
  report["jacobian_image"] = analytic ? "analytic" : "central differences";
  if (analytic)
  {
    report["analytic_det_j"] = {
      { "min", analyticStatistics.Minimum },          { "max", analyticStatistics.Maximum },
      { "folded_voxels", analyticStatistics.Folded }, { "folded_fraction", fraction(analyticStatistics.Folded) },
      { "mean_log_j", analyticStatistics.MeanLog },   { "sd_log_j", analyticStatistics.SDLog }
    };
  }
  else
  {
    report["analytic_det_j"] = nullptr;
  }
  report["outputs"] = { { "jacobian", settings.Jacobian }, { "digital_image", settings.DigitalImage } };
  report["seconds"] = { { "read", readSeconds },
                        { "analysis", analysisSeconds },
                        { "write", SecondsSince(writeStart) },
                        { "total", SecondsSince(start) } };
  if (!settings.Report.empty())
  {
    WriteText(staged.Stage(settings.Report), report.dump(2) + "\n", settings.Report);
  }
  staged.Commit();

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
  app.add_flag("-f,--force", settings.Force, "Overwrite existing output files");
  app.add_flag("-q,--quiet", settings.Quiet, "No progress bar");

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
      CheckDistinctPaths({ settings.Field, settings.Mask, settings.Reference },
                         { settings.Jacobian, settings.DigitalImage, settings.Report });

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
