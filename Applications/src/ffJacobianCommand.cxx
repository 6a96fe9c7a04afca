// foldfree jacobian: det J, folded voxels and SDlogJ of a displacement field written by any tool.
#include "ffJacobianCommand.h"
#include "ffCommand.h"
#include "ffImageCommandSupport.h"
#include "ffImageIO.h"
#include "ffInputError.h"
#include "ffVersion.h"

#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"
#include "itkMetaDataObject.h"

#include "ffCommandLine.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>

namespace foldfree
{
namespace
{
struct JacobianSettings
{
  std::string Field;
  std::string Jacobian;
  std::string DigitalImage;
  std::string Mask;
  std::string Report;
  bool Force{ false };
  bool Quiet{ false };
};

using Clock = std::chrono::steady_clock;

/** What the field file holds, from its header. */
struct FieldInformation
{
  unsigned int Dimension{ 0 };
  unsigned int Components{ 0 };
  std::string ComponentTypeName;
};

/** Reads the header of the displacement field and checks that it is a 2-D or 3-D image with one vector component per
 * dimension. NIfTI stores a vector image as 5-D (x, y, z, t = 1, components) with intent "vector"; ITK's reader
 * presents that as a 3-D vector image, and a 2-D field as 3-D with one slice, which is taken as 2-D here. */
FieldInformation
ReadFieldInformation(const std::string & path)
{
  const itk::ImageIOBase::Pointer io = ReadImageHeader(path, "--field");
  // NIfTI's displacement-vector intent (1006) holds RAS vectors, which ITK 5.2 reads as a scalar image; refuse it
  // rather than analyse the wrong numbers.
  std::string intent;
  if (itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), "intent_code", intent) && intent == "1006")
  {
    throw InputError("--field '" + path +
                     "': a NIfTI file with intent NIFTI_INTENT_DISPVECT (1006), whose vectors ITK 5.2 cannot read "
                     "correctly; convert it to an ITK vector image (intent 1007, LPS vectors, as ANTs writes) or to "
                     ".mha/.nrrd");
  }
  FieldInformation information;
  information.Components = io->GetNumberOfComponents();
  information.ComponentTypeName = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  const unsigned int fileDimension = io->GetNumberOfDimensions();
  unsigned int dimension = fileDimension;
  // Trailing axes of length 1 (a 2-D field stored as one slice) do not count, unless the components say otherwise.
  while (dimension > 2 && dimension > information.Components && io->GetDimensions(dimension - 1) == 1)
  {
    --dimension;
  }
  information.Dimension = dimension;
  if (information.Components == 1)
  {
    throw InputError("--field '" + path + "': a scalar image (" + std::to_string(fileDimension) +
                     "-D, one component per voxel), not a displacement field; a field has one vector component per "
                     "dimension (2 in 2-D, 3 in 3-D)");
  }
  if (dimension != 2 && dimension != 3)
  {
    throw InputError("--field '" + path + "': a " + std::to_string(dimension) + "-D image with " +
                     std::to_string(information.Components) +
                     " components per voxel; 2-D and 3-D displacement fields are supported");
  }
  if (information.Components != dimension)
  {
    throw InputError("--field '" + path + "': a " + std::to_string(dimension) + "-D image with " +
                     std::to_string(information.Components) + " components per voxel; a " + std::to_string(dimension) +
                     "-D displacement field has " + std::to_string(dimension) + " (u = T(x) - x in LPS mm)");
  }
  return information;
}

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

template <unsigned int VDimension>
int
RunJacobian(const JacobianSettings & settings,
            const FieldInformation & information,
            std::ostream & out,
            std::ostream & err)
{
  using FieldType = itk::Image<itk::Vector<double, VDimension>, VDimension>;
  using DeterminantImageType = itk::Image<double, VDimension>;
  using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType, DeterminantImageType>;
  const auto start = Clock::now();
  StagedOutputs staged;

  const typename FieldType::Pointer field = ReadImage<FieldType>(settings.Field, "--field");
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
  const double analysisSeconds = SecondsSince(analysisStart);
  progress.reset();

  const auto writeStart = Clock::now();
  if (!settings.Jacobian.empty())
  {
    WriteImage(ToFloat<VDimension>(analysis->GetJacobianDeterminantImage()).GetPointer(),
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
  report["mask"] = settings.Mask.empty() ? nlohmann::json(nullptr) : nlohmann::json(settings.Mask);
  report["dimension"] = VDimension;
  report["component_type"] = information.ComponentTypeName;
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
  out << std::setprecision(6) << "foldfree jacobian: '" << settings.Field << "', " << VDimension << "-D, "
      << sizeText.str() << " = " << voxels << " voxels, spacing " << spacingText.str() << " mm";
  if (mask)
  {
    out << "; " << inStatistics << " voxels in the mask '" << settings.Mask << "'";
  }
  out << "\n"
      << "det J (central differences): min " << analysis->GetMinimumJacobianDeterminant() << ", max "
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
  listed("det J image", settings.Jacobian);
  listed("digital-diffeomorphism image", settings.DigitalImage);
  listed("report", settings.Report);
  return ExitSuccess;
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
    "Exit status 0 whether or not folds are found (this is a measurement); 1 on bad input.",
    "foldfree jacobian"
  };
  app
    .add_option("-i,--field",
                settings.Field,
                "Displacement field: 2-D or 3-D vector image with 2 or 3 components (NIfTI .nii/.nii.gz as ITK and "
                "ANTs write it, MetaImage .mha/.mhd, NRRD .nrrd)")
    ->required();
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

  return RunReportingErrors("jacobian",
                            err,
                            [&]() -> int
                            {
                              const auto checkOutput =
                                [&settings](const std::string & path, const std::string & option, bool image)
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
                              CheckDistinctPaths({ settings.Field, settings.Mask },
                                                 { settings.Jacobian, settings.DigitalImage, settings.Report });

                              const FieldInformation information = ReadFieldInformation(settings.Field);
                              if (information.Dimension == 2)
                              {
                                return RunJacobian<2>(settings, information, out, err);
                              }
                              return RunJacobian<3>(settings, information, out, err);
                            });
}

} // namespace foldfree
