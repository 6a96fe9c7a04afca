// `foldfree warp` in-process on small synthetic volumes: outputs, conventions, report, and every bad-input case.
#include "ffCommand.h"
#include "ffWarpCommand.h"

#include "ffCompositeMapJSON.h"
#include "ffLandmarkFileIO.h"
#include "ffCommandRun.h"
#include "ffTestImages.h"
#include "ffTestingHelpers.h"
#include "ffReportSchemaTesting.h"

#include "itkDisplacementFieldTransform.h"
#include "itkFoldoverFreeRBFTransform.h"
#include "itkFoldoverFreeTransformFactory.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkTransformFileReader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
namespace fs = std::filesystem;
using ImageType = itk::Image<unsigned char, 3>;

using foldfree::testing::CommandRun;
using foldfree::testing::FilesIn;

CommandRun
RunWarp(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunWarpCommand, args);
}

// A 32^3 uint8 volume with Colin27's orientation (direction diag(-1,-1,1)), spacing 1.5 mm, origin (24, 24, -24):
// LPS x and y run from 24 down to -22.5, z from -24 up to 22.5.
std::string
WriteVolume(const fs::path & directory, const std::string & name = "moving.nii.gz")
{
  auto image = foldfree::testing::FlippedAxesImage<ImageType>(32, { 1.5, 1.5, 1.5 }, { 24.0, 24.0, -24.0 });
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(static_cast<unsigned char>(20 * ((index[0] / 4 + index[1] / 4 + index[2] / 4) % 10)));
  }
  const std::string path = (directory / name).string();
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->Update();
  return path;
}

// Slicer RAS landmarks: LPS = (-x, -y, z). Two of them, 12 mm apart, swap places; four corners stay.
void
WriteSwapLandmarks(const fs::path & directory)
{
  const std::string header = "# Markups fiducial file version = 4.11\n# CoordinateSystem = RAS\n"
                             "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
  const char * fixedRows[] = { "-6,0,0", "6,0,0", "-15,-15,-15", "15,15,-15", "15,-15,15", "-15,15,15" };
  const char * movingRows[] = { "6,0,0", "-6,0,0", "-15,-15,-15", "15,15,-15", "15,-15,15", "-15,15,15" };
  std::ofstream fixed(directory / "fixed.fcsv");
  std::ofstream moving(directory / "moving.fcsv");
  fixed << header;
  moving << header;
  for (int k = 0; k < 6; ++k)
  {
    fixed << "F_" << k << "," << fixedRows[k] << ",0,0,0,1,1,1,0,L" << k << ",,\n";
    moving << "F_" << k << "," << movingRows[k] << ",0,0,0,1,1,1,0,L" << k << ",,\n";
  }
}

int
ComponentTypeOf(const std::string & path)
{
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  io->SetFileName(path);
  io->ReadImageInformation();
  return static_cast<int>(io->GetComponentType());
}
} // namespace

TEST(WarpCommand, WritesEveryOutputWithITKConventions)
{
  const auto directory = foldfree::testing::TestOutputDirectory("WarpCommand.Outputs");
  const std::string moving = WriteVolume(directory);
  WriteSwapLandmarks(directory);
  const auto path = [&directory](const char * name) { return (directory / name).string(); };
  const CommandRun run =
    RunWarp({ "--moving",
              moving,
              "--fixed-landmarks",
              path("fixed.fcsv"),
              "--moving-landmarks",
              path("moving.fcsv"),
              "--output",
              path("warped.nii.gz"),
              "--displacement-field",
              path("field.nii.gz"),
              "--inverse-displacement-field",
              path("inverse.mha"),
              "--jacobian",
              path("jacobian.nrrd"),
              "--transform",
              path("transform.json"),
              "--report",
              path("report.json"),
              "--kernel",
              "gaussian:20", // wide against the 12 mm pair: the written field passes the strict test
              "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NE(run.Out.find("wrote:"), std::string::npos) << run.Out;
  EXPECT_NE(run.Out.find(path("field.nii.gz")), std::string::npos) << run.Out;

  // The warped image keeps the moving image's pixel type.
  EXPECT_EQ(ComponentTypeOf(path("warped.nii.gz")), static_cast<int>(itk::IOComponentEnum::UCHAR));

  std::ifstream reportFile(path("report.json"));
  const nlohmann::json report = nlohmann::json::parse(reportFile);
  FOLDFREE_EXPECT_REPORT_VALID(path("report.json"));
  EXPECT_EQ(report.at("command").get<std::string>(), "warp");
  EXPECT_EQ(report.at("inputs").at("moving").get<std::string>(), moving);
  EXPECT_EQ(report.at("outputs").at("displacement_field").get<std::string>(), path("field.nii.gz"));
  EXPECT_TRUE(report.at("outputs").at("displacement_transform").is_null());
  EXPECT_GT(report.at("seconds").at("total").get<double>(), 0.0);
  const nlohmann::json & solve = report.at("solve");
  EXPECT_TRUE(solve.at("converged").get<bool>());
  EXPECT_EQ(solve.at("unit").get<std::string>(), "mm");
  EXPECT_EQ(solve.at("kernel").get<std::string>(), "gaussian (sigma 20)");
  // The quality is the written field's, by central differences at every voxel.
  EXPECT_EQ(report.at("quality").at("element").get<std::string>(), "voxel");
  EXPECT_EQ(report.at("quality").at("elements").get<int>(), 32 * 32 * 32);
  EXPECT_EQ(report.at("quality").at("folded").get<int>(), 0);
  EXPECT_GT(report.at("quality").at("min_det_j").get<double>(), 0.0);
  EXPECT_GT(report.at("analytic_det_j").at("min").get<double>(), 0.0);
  EXPECT_EQ(report.at("analytic_det_j").at("folded_voxels").get<int>(), 0);
  EXPECT_EQ(report.at("landmark_pairs").get<int>(), 6);
  EXPECT_EQ(report.at("voxels").get<int>(), 32 * 32 * 32);
  const nlohmann::json & constraints = report.at("constraints");
  EXPECT_LT(constraints.at("max_residual").get<double>(), solve.at("tolerance").get<double>());
  EXPECT_DOUBLE_EQ(solve.at("tolerance").get<double>(), 1.5e-3);
  ASSERT_FALSE(solve.at("iterations").empty());
  EXPECT_EQ(solve.at("iteration_count").get<std::size_t>(), solve.at("iterations").size());
  EXPECT_GT(solve.at("iterations")[0].at("delta").get<double>(), 0.0);
  EXPECT_EQ(constraints.at("count").get<int>(), 6);
  EXPECT_EQ(constraints.at("residuals").size(), 6u);
  EXPECT_EQ(constraints.at("labels")[0].get<std::string>(), "L0");
  EXPECT_EQ(report.at("inverse_failures").get<int>(), 0);
  EXPECT_EQ(report.at("digital_diffeomorphism").at("mode").get<std::string>(), "repair");
  // The counts are the written field's, measured; this swap with the Gaussian passes both tests.
  EXPECT_EQ(report.at("digital_diffeomorphism").at("folded_voxels").get<int>(), 0);
  EXPECT_TRUE(report.at("certificate").at("enabled").get<bool>());
  EXPECT_GT(report.at("certificate").at("cells").get<int>(), 0);
  EXPECT_GT(report.at("certificate").at("singularValueLower").get<double>(), 0.0);

  // The field is ITK's convention (fixed -> moving, LPS mm): re-applied through DisplacementFieldTransform, each
  // fixed landmark on a voxel centre goes to its moving landmark. Fixed landmark 1 is RAS (-6, 0, 0) = LPS
  // (6, 0, 0) = index (12, 16, 16); it must map to LPS (-6, 0, 0).
  using FieldType = itk::Image<itk::Vector<double, 3>, 3>;
  auto reader = itk::ImageFileReader<FieldType>::New();
  reader->SetFileName(path("field.nii.gz"));
  reader->Update();
  auto fieldTransform = itk::DisplacementFieldTransform<double, 3>::New();
  fieldTransform->SetDisplacementField(reader->GetOutput());
  itk::Point<double, 3> landmark;
  landmark[0] = 6.0, landmark[1] = 0.0, landmark[2] = 0.0;
  const auto mapped = fieldTransform->TransformPoint(landmark);
  EXPECT_NEAR(mapped[0], -6.0, 1e-3);
  EXPECT_NEAR(mapped[1], 0.0, 1e-3);
  EXPECT_NEAR(mapped[2], 0.0, 1e-3);

  // The inverse field takes the moving landmark back to the fixed one.
  auto inverseReader = itk::ImageFileReader<FieldType>::New();
  inverseReader->SetFileName(path("inverse.mha"));
  inverseReader->Update();
  auto inverseTransform = itk::DisplacementFieldTransform<double, 3>::New();
  inverseTransform->SetDisplacementField(inverseReader->GetOutput());
  const auto back = inverseTransform->TransformPoint(mapped);
  EXPECT_NEAR(back[0], 6.0, 2e-3);

  // The saved map reproduces the field.
  const auto map = foldfree::ReadCompositeMap<3>(path("transform.json"));
  foldfree::VectorType<3> x(6.0, 0.0, 0.0);
  EXPECT_NEAR(map.TransformPoint(x)(0), -6.0, 1e-3);

  // Nothing is left behind but the outputs and the inputs.
  EXPECT_EQ(FilesIn(directory),
            (std::vector<std::string>{ "field.nii.gz",
                                       "fixed.fcsv",
                                       "inverse.mha",
                                       "jacobian.nrrd",
                                       "moving.fcsv",
                                       "moving.nii.gz",
                                       "report.json",
                                       "transform.json",
                                       "warped.nii.gz" }));

  // Outputs are not overwritten without --force.
  const CommandRun again = RunWarp({ "--moving",
                                     moving,
                                     "--fixed-landmarks",
                                     path("fixed.fcsv"),
                                     "--moving-landmarks",
                                     path("moving.fcsv"),
                                     "--output",
                                     path("warped.nii.gz"),
                                     "--quiet" });
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("already exists"), std::string::npos) << again.Err;
  EXPECT_NE(again.Err.find("--force"), std::string::npos) << again.Err;
}

TEST(WarpCommand, HelpDocumentsEveryOption)
{
  const CommandRun run = RunWarp({ "--help" });
  EXPECT_EQ(run.Code, foldfree::ExitSuccess);
  for (const char * option : { "--moving",
                               "--reference",
                               "--landmarks",
                               "--fixed-landmarks",
                               "--moving-landmarks",
                               "--output",
                               "--displacement-field",
                               "--inverse-displacement-field",
                               "--jacobian",
                               "--transform",
                               "--report",
                               "--kernel",
                               "--interpolation",
                               "--tolerance",
                               "--safety-factor",
                               "--max-iterations",
                               "--no-reroute",
                               "--pair-by-order",
                               "--digital-diffeomorphism",
                               "--max-distortion",
                               "--no-certificate",
                               "--default-value",
                               "--threads",
                               "--force",
                               "--quiet",
                               "LPS",
                               "RAS" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option;
  }
}

// A written field that fails a finite-difference test is reported with its count and makes the run exit non-zero: the
// default biharmonic kernel on this swap leaves voxels at its cone points that fail the strict test.
TEST(WarpCommand, ExitsNonZeroWhenTheWrittenFieldFailsTheStrictTest)
{
  const auto directory = foldfree::testing::TestOutputDirectory("WarpCommand.StrictFailure");
  const std::string moving = WriteVolume(directory);
  WriteSwapLandmarks(directory);
  const auto path = [&directory](const char * name) { return (directory / name).string(); };
  const CommandRun run = RunWarp({ "--moving",
                                   moving,
                                   "--fixed-landmarks",
                                   path("fixed.fcsv"),
                                   "--moving-landmarks",
                                   path("moving.fcsv"),
                                   "--output",
                                   path("warped.nii.gz"),
                                   "--report",
                                   path("report.json"),
                                   "--quiet" });
  EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out << run.Err;
  EXPECT_NE(run.Err.find("failing the strict finite-difference test"), std::string::npos) << run.Err;
  const nlohmann::json report = nlohmann::json::parse(foldfree::testing::ReadText(path("report.json")));
  FOLDFREE_EXPECT_REPORT_VALID(path("report.json"));
  const int failures = report.at("digital_diffeomorphism").at("folded_voxels").get<int>();
  EXPECT_GT(failures, 0);
  EXPECT_NE(run.Err.find(std::to_string(failures) + " failing"), std::string::npos) << run.Err;
  EXPECT_TRUE(report.at("digital_diffeomorphism").at("repaired").get<bool>());
  EXPECT_EQ(report.at("quality").at("folded").get<int>(), 0);
}

// DESIGN.md "Behaviour on bad input": a clear message naming the file or field, a non-zero exit, no output file.
TEST(WarpCommand, BadInputFailsWithAMessageAndNoOutput)
{
  const auto directory = foldfree::testing::TestOutputDirectory("WarpCommand.BadInput");
  const std::string moving = WriteVolume(directory);
  WriteSwapLandmarks(directory);
  const auto path = [&directory](const std::string & name) { return (directory / name).string(); };
  const auto write = [&path](const std::string & name, const std::string & text)
  {
    std::ofstream(path(name)) << text;
    return path(name);
  };
  const std::string pairsHeader = "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n";
  const std::string corners =
    "-15,-15,-15,-15,-15,-15\n15,15,-15,15,15,-15\n15,-15,15,15,-15,15\n-15,15,15,-15,15,15\n";
  const std::string coincident = write("coincident.csv", pairsHeader + corners + "1,2,3,2,2,3\n1,2,3,0,2,3\n");
  const std::string nan = write("nan.csv", pairsHeader + corners + "1,nan,3,2,2,3\n");
  const std::string outside = write("outside.csv", pairsHeader + corners + "1,2,3,200,2,3\n");
  const std::string coplanar =
    write("coplanar.csv", pairsHeader + "0,0,0,1,0,0\n10,0,0,10,1,0\n0,10,0,0,10,1\n10,10,0,10,10,0\n");
  const std::string fewer = write("fewer.fcsv",
                                  "# CoordinateSystem = RAS\n# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,"
                                  "associatedNodeID\nF_0,-6,0,0,0,0,0,1,1,1,0,L0,,\n");
  const std::string notAnImage = write("notanimage.nii.gz", "this is not a NIfTI file");
  // moving.fcsv with the label of its second point renamed.
  std::string renamedText = foldfree::testing::ReadText(path("moving.fcsv"));
  renamedText.replace(renamedText.find(",L1,"), 4, ",X1,");
  const std::string renamed = write("renamed.fcsv", renamedText);
  const std::string output = path("out.nii.gz");

  struct BadCase
  {
    const char * Name;
    std::vector<std::string> Args;
    std::string Expected;
  };
  const std::vector<BadCase> cases = {
    { "missing moving image", { "--moving", path("absent.nii.gz"), "--landmarks", coincident }, "absent.nii.gz" },
    { "unreadable moving image", { "--moving", notAnImage, "--landmarks", coincident }, "notanimage.nii.gz" },
    { "missing landmark file", { "--moving", moving, "--landmarks", path("absent.csv") }, "absent.csv" },
    { "count mismatch",
      { "--moving", moving, "--fixed-landmarks", path("fixed.fcsv"), "--moving-landmarks", fewer },
      "count mismatch" },
    { "coincident landmarks", { "--moving", moving, "--landmarks", coincident }, "coincide" },
    { "NaN coordinate", { "--moving", moving, "--landmarks", nan }, "nan.csv" },
    { "landmark outside the image", { "--moving", moving, "--landmarks", outside }, "outside" },
    { "coplanar landmarks", { "--moving", moving, "--landmarks", coplanar }, "lie on one plane" },
    { "gaussian without sigma",
      { "--moving", moving, "--landmarks", outside, "--kernel", "gaussian" },
      "gaussian and wendland need a width" },
    { "negative sigma", { "--moving", moving, "--landmarks", outside, "--kernel", "gaussian:-3" }, "--kernel" },
    { "unknown kernel", { "--moving", moving, "--landmarks", outside, "--kernel", "cubic" }, "unknown kernel" },
    { "output folder missing",
      { "--moving", moving, "--landmarks", outside, "--output", path("no/such/folder/out.nii.gz") },
      "does not exist" },
    { "output is the input", { "--moving", moving, "--landmarks", outside, "--output", moving, "--force" }, "input" },
    { "report is the landmark file",
      { "--moving", moving, "--landmarks", outside, "--output", output, "--report", outside, "--force" },
      "is also an input" },
    { "report is the moving landmark file",
      { "--moving",
        moving,
        "--fixed-landmarks",
        path("fixed.fcsv"),
        "--moving-landmarks",
        path("moving.fcsv"),
        "--output",
        output,
        "--report",
        path("moving.fcsv"),
        "--force" },
      "is also an input" },
    { "one label renamed",
      { "--moving", moving, "--fixed-landmarks", path("fixed.fcsv"), "--moving-landmarks", renamed },
      "'L1' only in" },
  };
  for (const BadCase & bad : cases)
  {
    const auto before = FilesIn(directory);
    std::vector<std::string> args = bad.Args;
    if (std::find(args.begin(), args.end(), "--output") == args.end())
    {
      args.insert(args.end(), { "--output", output, "--report", path("report.json"), "-d", path("field.nii.gz") });
    }
    args.push_back("--quiet");
    const CommandRun run = RunWarp(args);
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << bad.Name << ": " << run.Err;
    EXPECT_NE(run.Err.find(bad.Expected), std::string::npos) << bad.Name << ": " << run.Err;
    EXPECT_EQ(FilesIn(directory), before) << bad.Name << " left a file behind";
  }

  // Usage errors: exit 2, nothing written.
  const CommandRun noLandmarks = RunWarp({ "--moving", moving, "--output", output });
  EXPECT_EQ(noLandmarks.Code, foldfree::ExitUsage) << noLandmarks.Err;
  const CommandRun both = RunWarp(
    { "--moving", moving, "--output", output, "--landmarks", coincident, "--fixed-landmarks", path("fixed.fcsv") });
  EXPECT_EQ(both.Code, foldfree::ExitUsage) << both.Err;
  for (const char * value : { "nan", "inf" })
  {
    const CommandRun nonFinite =
      RunWarp({ "--moving", moving, "--output", output, "--landmarks", outside, "--tolerance", value });
    EXPECT_EQ(nonFinite.Code, foldfree::ExitUsage) << nonFinite.Err;
    EXPECT_NE(nonFinite.Err.find("--tolerance"), std::string::npos) << nonFinite.Err;
  }
  EXPECT_FALSE(fs::exists(output));

  // The renamed label pairs by order when asked to (and then warps).
  const CommandRun byOrder = RunWarp({ "--moving",
                                       moving,
                                       "--fixed-landmarks",
                                       path("fixed.fcsv"),
                                       "--moving-landmarks",
                                       renamed,
                                       "--pair-by-order",
                                       "--kernel",
                                       "gaussian:20",
                                       "--output",
                                       output,
                                       "--quiet" });
  EXPECT_EQ(byOrder.Code, foldfree::ExitSuccess) << byOrder.Err;
  EXPECT_TRUE(fs::exists(output));
}

// A 2-D image: ITK's brain slice (a palette PNG from insighttoolkit5-examples, warped as its luminance) with a
// 2-D landmark pair CSV, B-spline interpolation, every output in 2-D.
TEST(WarpCommand, TwoDimensionalSliceWithBSplineInterpolation)
{
  const std::string slice = foldfree::testing::PackageFile("insighttoolkit5-examples", "BrainProtonDensitySlice.png");
  ASSERT_FALSE(slice.empty()) << "install insighttoolkit5-examples";
  const auto directory = foldfree::testing::TestOutputDirectory("WarpCommand.Slice2D");
  const auto path = [&directory](const char * name) { return (directory / name).string(); };
  std::ofstream(path("pairs.csv")) << "fixed_x,fixed_y,moving_x,moving_y,label\n"
                                      "80,100,100,100,swap-a\n100,100,80,100,swap-b\n"
                                      "20,20,20,20,a\n160,20,160,20,b\n20,200,20,200,c\n160,200,160,200,d\n";
  const CommandRun run = RunWarp({ "--moving",
                                   slice,
                                   "--landmarks",
                                   path("pairs.csv"),
                                   "--output",
                                   path("warped.png"),
                                   "--displacement-field",
                                   path("field.nii.gz"),
                                   "--jacobian",
                                   path("jacobian.mha"),
                                   "--interpolation",
                                   "bspline",
                                   "--kernel",
                                   "tps", // smooth: the biharmonic cone points fail the strict test on this swap
                                   "--report",
                                   path("report.json"),
                                   "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NE(run.Out.find("luminance"), std::string::npos) << run.Out;
  std::ifstream reportFile(path("report.json"));
  const nlohmann::json report = nlohmann::json::parse(reportFile);
  EXPECT_EQ(report.at("dimension").get<int>(), 2);
  EXPECT_EQ(report.at("voxels").get<int>(), 181 * 217);
  FOLDFREE_EXPECT_REPORT_VALID(path("report.json"));
  EXPECT_TRUE(report.at("solve").at("converged").get<bool>());
  EXPECT_EQ(report.at("quality").at("folded").get<int>(), 0);
  EXPECT_GT(report.at("quality").at("min_det_j").get<double>(), 0.0);
  EXPECT_LT(report.at("constraints").at("max_residual").get<double>(), 1e-3);

  using SliceType = itk::Image<unsigned char, 2>;
  auto reader = itk::ImageFileReader<SliceType>::New();
  reader->SetFileName(path("warped.png"));
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetLargestPossibleRegion().GetSize()[0], 181u);
  using JacobianType = itk::Image<float, 2>;
  auto jacobian = itk::ImageFileReader<JacobianType>::New();
  jacobian->SetFileName(path("jacobian.mha"));
  jacobian->Update();
  float smallest = 1.0f;
  for (itk::ImageRegionConstIterator<JacobianType> it(jacobian->GetOutput(),
                                                      jacobian->GetOutput()->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    smallest = std::min(smallest, it.Get());
  }
  EXPECT_GT(smallest, 0.0f);
  // The swap moves the material at (80, 100) to (100, 100): output(80, 100) = moving(T(80, 100)) = moving(100, 100).
  auto original = itk::ImageFileReader<SliceType>::New();
  original->SetFileName(slice);
  original->Update();
  SliceType::IndexType at80 = { { 80, 100 } };
  SliceType::IndexType at100 = { { 100, 100 } };
  EXPECT_NEAR(reader->GetOutput()->GetPixel(at80), original->GetOutput()->GetPixel(at100), 1);
  EXPECT_NEAR(reader->GetOutput()->GetPixel(at100), original->GetOutput()->GetPixel(at80), 1);
}

// Issue 18's acceptance on the real Colin27 (Debian mricron-data): the map saved as ITK transform files and read back
// by stock ITK reproduces `foldfree warp` -- FoldFree's own transform (.h5, .tfm) exactly, the
// DisplacementFieldTransform .h5 (what Slicer and ANTs load) to 1e-4 of the intensity range.
TEST(WarpCommand, ITKTransformFilesReadByStockITKReproduceTheColin27Warp)
{
  using FloatImageType = itk::Image<float, 3>;
  const auto directory = foldfree::testing::TestOutputDirectory("WarpCommand.Colin27ITKTransforms");
  const auto path = [&directory](const char * name) { return (directory / name).string(); };
  // A float copy of ch2.nii.gz, so the warped output is float too (no rounding to uint8 between the two warps).
  auto colin27 = itk::ImageFileReader<FloatImageType>::New();
  colin27->SetFileName(foldfree::testing::PackageFile("mricron-data", "ch2.nii.gz"));
  colin27->Update();
  auto copy = itk::ImageFileWriter<FloatImageType>::New();
  copy->SetInput(colin27->GetOutput());
  copy->SetFileName(path("colin27-float.nii.gz"));
  copy->Update();
  const CommandRun run = RunWarp({ "--moving",
                                   path("colin27-float.nii.gz"),
                                   "--fixed-landmarks",
                                   foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                   "--moving-landmarks",
                                   foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"),
                                   "--kernel",
                                   "gaussian:30",
                                   "--output",
                                   path("warped.nii.gz"),
                                   "--transform",
                                   path("transform.h5"),
                                   "--displacement-transform",
                                   path("displacement.h5"),
                                   "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NE(run.Out.find("displacement transform"), std::string::npos) << run.Out;
  auto warpedReader = itk::ImageFileReader<FloatImageType>::New();
  warpedReader->SetFileName(path("warped.nii.gz"));
  warpedReader->Update();
  const FloatImageType * warped = warpedReader->GetOutput();
  float low = std::numeric_limits<float>::max();
  float high = -low;
  for (itk::ImageRegionConstIterator<FloatImageType> it(warped, warped->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    low = std::min(low, it.Get());
    high = std::max(high, it.Get());
  }
  ASSERT_GT(high, low);

  const auto resampleWith = [&](const std::string & file) -> FloatImageType::Pointer
  {
    auto reader = itk::TransformFileReaderTemplate<double>::New();
    reader->SetFileName(file);
    reader->Update();
    using TransformType = itk::Transform<double, 3, 3>;
    auto * transform = dynamic_cast<TransformType *>(reader->GetTransformList()->front().GetPointer());
    EXPECT_NE(transform, nullptr) << file;
    if (transform == nullptr)
    {
      return nullptr;
    }
    auto resample = itk::ResampleImageFilter<FloatImageType, FloatImageType, double, double>::New();
    resample->SetInput(colin27->GetOutput());
    resample->SetTransform(transform);
    resample->SetInterpolator(itk::LinearInterpolateImageFunction<FloatImageType, double>::New());
    resample->SetOutputParametersFromImage(colin27->GetOutput());
    resample->Update();
    return resample->GetOutput();
  };
  const auto largestDifference = [&](const FloatImageType * image)
  {
    double largest = 0.0;
    itk::ImageRegionConstIterator<FloatImageType> a(image, image->GetBufferedRegion());
    itk::ImageRegionConstIterator<FloatImageType> b(warped, warped->GetBufferedRegion());
    for (; !a.IsAtEnd(); ++a, ++b)
    {
      largest = std::max(largest, std::abs(double(a.Get()) - double(b.Get())));
    }
    return largest;
  };

  // The DisplacementFieldTransform, read by stock ITK (no FoldFree registration needed).
  const auto throughField = resampleWith(path("displacement.h5"));
  ASSERT_TRUE(throughField);
  const double fieldDifference = largestDifference(throughField);
  EXPECT_LE(fieldDifference, 1e-4 * (double(high) - double(low))) << "intensity range " << low << " to " << high;
  std::cout << "Colin27 resampled through the DisplacementFieldTransform .h5: largest difference " << fieldDifference
            << " (intensity range " << high - low << ")" << std::endl;

  // FoldFree's own transform file: the exact map. warp resamples through its float field (exact at the voxel
  // centres to float rounding), so the two agree to the same bound.
  itk::RegisterFoldoverFreeTransforms();
  const auto throughMap = resampleWith(path("transform.h5"));
  ASSERT_TRUE(throughMap);
  const double mapDifference = largestDifference(throughMap);
  EXPECT_LE(mapDifference, 1e-4 * (double(high) - double(low)));
  std::cout << "Colin27 resampled through FoldFree's transform .h5: largest difference " << mapDifference << std::endl;
}

TEST(WarpCommand, TransformOutputsOfUnknownFormatAreRefusedBeforeAnyWork)
{
  const auto directory = foldfree::testing::TestOutputDirectory("WarpCommand.TransformFormats");
  const std::string moving = WriteVolume(directory);
  WriteSwapLandmarks(directory);
  const auto path = [&directory](const char * name) { return (directory / name).string(); };
  const std::vector<std::string> common{
    "--moving",          moving,     "--fixed-landmarks",   path("fixed.fcsv"), "--moving-landmarks",
    path("moving.fcsv"), "--output", path("warped.nii.gz"), "--quiet"
  };
  const auto runWith = [&](std::vector<std::string> extra)
  {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunWarp(args);
  };
  CommandRun run = runWith({ "--transform", path("map.xfm") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("--transform '" + path("map.xfm") + "': unknown transform extension"), std::string::npos)
    << run.Err;
  run = runWith({ "--displacement-transform", path("field.nii.gz") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("is written as .h5"), std::string::npos) << run.Err;
  // Refused before the solve: nothing but the inputs in the folder.
  EXPECT_EQ(FilesIn(directory), (std::vector<std::string>{ "fixed.fcsv", "moving.fcsv", "moving.nii.gz" }));

  // .tfm is ITK's text format; the inverse displacement transform maps the moving landmark back.
  run = runWith({ "--transform",
                  path("map.tfm"),
                  "--inverse-displacement-transform",
                  path("inverse.h5"),
                  "--kernel",
                  "gaussian:20" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  itk::RegisterFoldoverFreeTransforms();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path("map.tfm"));
  reader->Update();
  const auto * map =
    dynamic_cast<const itk::FoldoverFreeRBFTransform<double, 3> *>(reader->GetTransformList()->front().GetPointer());
  ASSERT_NE(map, nullptr);
  itk::Point<double, 3> fixedLandmark;
  fixedLandmark[0] = 6.0, fixedLandmark[1] = 0.0, fixedLandmark[2] = 0.0;
  const auto mapped = map->TransformPoint(fixedLandmark);
  EXPECT_NEAR(mapped[0], -6.0, 1.5e-3);
  auto inverseReader = itk::TransformFileReaderTemplate<double>::New();
  inverseReader->SetFileName(path("inverse.h5"));
  inverseReader->Update();
  const auto * inverse = dynamic_cast<const itk::DisplacementFieldTransform<double, 3> *>(
    inverseReader->GetTransformList()->front().GetPointer());
  ASSERT_NE(inverse, nullptr);
  EXPECT_NEAR(inverse->TransformPoint(mapped)[0], 6.0, 2e-3);
}
