#include "ffImageCommandSupport.h"
#include "ffJacobianCommand.h"
#include "ffCommand.h"

#include "ffCompositeMapJSON.h"
#include "ffITKTransformInput.h"
#include "ffImageVoxelCentres.h"

#include "ffCommandRun.h"
#include "ffTestingHelpers.h"
#include "ffReportSchemaTesting.h"

#include "itkAffineTransform.h"
#include "itkBSplineTransform.h"
#include "itkTransformFileWriter.h"

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkVector.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

namespace
{
namespace fs = std::filesystem;

using foldfree::testing::CommandRun;

CommandRun
RunJacobian(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunJacobianCommand, args);
}

template <typename TImage>
void
Write(const TImage * image, const fs::path & path)
{
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(path.string());
  writer->Update();
}

nlohmann::json
ReadJson(const fs::path & path)
{
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

/** A grid with spacing, origin and a direction that is not the identity (Colin27's diag(-1,-1,1) in 3-D). */
template <typename TImage>
typename TImage::Pointer
MakeGrid(const typename TImage::SizeType & size)
{
  constexpr unsigned int N = TImage::ImageDimension;
  auto image = TImage::New();
  typename TImage::RegionType region;
  region.SetSize(size);
  image->SetRegions(region);
  const double spacing[3] = { 0.9, 1.1, 1.3 };
  const double origin[3] = { 4.0, 5.5, -7.0 };
  typename TImage::SpacingType s;
  typename TImage::PointType o;
  typename TImage::DirectionType direction;
  direction.SetIdentity();
  for (unsigned int d = 0; d < N; ++d)
  {
    s[d] = spacing[d];
    o[d] = origin[d];
    // diag(-1, -1, 1) in 3-D; in 2-D a rotation by 90 degrees (also not the identity, and det +1).
    if (N == 3)
    {
      direction(d, d) = d < 2 ? -1.0 : 1.0;
    }
  }
  if (N == 2)
  {
    direction(0, 0) = 0.0;
    direction(0, 1) = -1.0;
    direction(1, 0) = 1.0;
    direction(1, 1) = 0.0;
  }
  image->SetSpacing(s);
  image->SetOrigin(o);
  image->SetDirection(direction);
  image->Allocate();
  return image;
}

/** u(x) = (A - I) x + b at every voxel centre x: phi(x) = A x + b, det J = det A everywhere. */
template <typename TComponent, unsigned int VDimension>
typename itk::Image<itk::Vector<TComponent, VDimension>, VDimension>::Pointer
AffineField(const Eigen::Matrix<double, VDimension, VDimension> & a,
            const Eigen::Matrix<double, VDimension, 1> & b,
            unsigned int size)
{
  using FieldType = itk::Image<itk::Vector<TComponent, VDimension>, VDimension>;
  typename FieldType::SizeType gridSize;
  gridSize.Fill(size);
  auto field = MakeGrid<FieldType>(gridSize);
  for (itk::ImageRegionIteratorWithIndex<FieldType> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    typename FieldType::PointType point;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    Eigen::Matrix<double, VDimension, 1> x;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      x(d) = point[d];
    }
    const Eigen::Matrix<double, VDimension, 1> u = a * x + b - x;
    typename FieldType::PixelType value;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      value[d] = static_cast<TComponent>(u(d));
    }
    it.Set(value);
  }
  return field;
}

Eigen::Matrix3d
AffineMatrix()
{
  Eigen::Matrix3d a;
  a << 1.1, 0.2, 0.0, -0.1, 0.9, 0.15, 0.05, 0.0, 1.2;
  return a;
}

/** Index positions along axis 0 of the folded field: a slab where the map runs backwards (see FoldedSlabField). */
constexpr double SlabPositions[12] = { 0, 1, 2, 3, 4, 3.5, 3, 6, 7, 8, 9, 10 };

/** phi(x) = M q(index) + origin with q = (p(i), j, k), M = direction * diag(spacing): in index terms the map moves
 * only along axis 0, to p(i) = SlabPositions[i]. det J is the index-space derivative of p:
 *  - central differences (p(i+1) - p(i-1)) / 2: 1, 1, 1, 1, 0.25, -0.5, 1.25, 2, 1, 1, 1 and 1 (one-sided at the
 *    ends): only i = 5 has det J <= 0; min -0.5, max 2;
 *  - forward differences p(i+1) - p(i): 1, 1, 1, 1, -0.5, -0.5, 3, 1, 1, 1, 1. A voxel is digitally folded if the
 *    forward or the backward difference is <= 0 (every corner stencil and both central tetrahedra reduce to one of
 *    them for this map): i = 4, 5, 6.
 * So 1 slab folds by central differences and 3 by the digital-diffeomorphism test, whatever the direction. A filter
 * that ignored the direction (diag(-1, -1, 1) here) would get 2 - p' instead: min 0 and max 2.5. */
itk::Image<itk::Vector<float, 3>, 3>::Pointer
FoldedSlabField()
{
  using FieldType = itk::Image<itk::Vector<float, 3>, 3>;
  auto field = MakeGrid<FieldType>({ { 12, 6, 5 } });
  const auto & direction = field->GetDirection();
  const auto & spacing = field->GetSpacing();
  for (itk::ImageRegionIteratorWithIndex<FieldType> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex()[0];
    // u = phi(x) - x = M (q - index) = (p(i) - i) * spacing[0] * (column 0 of the direction).
    const double shift = (SlabPositions[i] - double(i)) * spacing[0];
    FieldType::PixelType value;
    for (unsigned int d = 0; d < 3; ++d)
    {
      value[d] = static_cast<float>(shift * direction(d, 0));
    }
    it.Set(value);
  }
  return field;
}

class JacobianCommand : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Directory = foldfree::testing::TestOutputDirectory(
      std::string("JacobianCommand.") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }

  std::string
  Path(const std::string & name) const
  {
    return (m_Directory / name).string();
  }

  std::vector<std::string>
  Files() const
  {
    std::vector<std::string> names;
    for (const auto & entry : fs::directory_iterator(m_Directory))
    {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path m_Directory;
};

TEST_F(JacobianCommand, AffineFieldHasDetAEverywhereAndNoFolds)
{
  const Eigen::Matrix3d a = AffineMatrix();
  const double detA = a.determinant();
  const Eigen::Vector3d b(1.5, -2.0, 0.5);
  // double vectors in MetaImage (exact), float vectors in NIfTI (as ANTs writes them).
  Write(AffineField<double, 3>(a, b, 12).GetPointer(), Path("affine.mha"));
  Write(AffineField<float, 3>(a, b, 12).GetPointer(), Path("affine.nii.gz"));
  for (const auto & [name, tolerance] : { std::pair<std::string, double>{ "affine.mha", 1e-9 },
                                          std::pair<std::string, double>{ "affine.nii.gz", 1e-5 } })
  {
    SCOPED_TRACE(name);
    const std::string report = Path(name + ".json");
    const CommandRun run = RunJacobian({ "--field", Path(name), "--report", report, "--quiet" });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
    EXPECT_NE(run.Out.find("12 x 12 x 12 = 1728 voxels"), std::string::npos) << run.Out;
    EXPECT_NE(run.Out.find("folded voxels (det J <= 0): 0 "), std::string::npos) << run.Out;
    FOLDFREE_EXPECT_REPORT_VALID(report);
    const nlohmann::json json = ReadJson(report);
    EXPECT_EQ(json.at("command").get<std::string>(), "jacobian");
    EXPECT_EQ(json.at("inputs").at("field").get<std::string>(), Path(name));
    EXPECT_EQ(json.at("quality").at("folded").get<int>(), 0);
    EXPECT_EQ(json.at("dimension").get<int>(), 3);
    EXPECT_EQ(json.at("voxels").get<int>(), 1728);
    EXPECT_EQ(json.at("voxels_in_statistics").get<int>(), 1728);
    // Finite differences of an affine map are exact: det J = det A at every voxel, by every stencil.
    EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), detA, tolerance);
    EXPECT_NEAR(json.at("quality").at("max_det_j").get<double>(), detA, tolerance);
    EXPECT_NEAR(json.at("min_digital_diffeomorphism_det").get<double>(), detA, tolerance);
    EXPECT_EQ(json.at("folded_voxels_central_difference").get<int>(), 0);
    EXPECT_EQ(json.at("folded_voxels_digital_diffeomorphism").get<int>(), 0);
    EXPECT_EQ(json.at("non_diffeomorphic_volume").get<double>(), 0.0);
    EXPECT_EQ(json.at("non_diffeomorphic_volume_units").get<std::string>(), "mm^3");
    // log det J is constant: SDlogJ 0, mean log(det A).
    EXPECT_NEAR(json.at("sd_log_j").get<double>(), 0.0, 1e-5);
    EXPECT_NEAR(json.at("mean_log_j").get<double>(), std::log(detA), tolerance);
    EXPECT_NEAR(json.at("spacing")[2].get<double>(), 1.3, 1e-6);
    EXPECT_NEAR(json.at("direction")[0][0].get<double>(), -1.0, 1e-12);
  }
}

TEST_F(JacobianCommand, WritesTheDeterminantImagesOnTheFieldsGrid)
{
  const Eigen::Matrix3d a = AffineMatrix();
  const auto field = AffineField<double, 3>(a, Eigen::Vector3d(0.0, 1.0, 2.0), 12);
  Write(field.GetPointer(), Path("affine.mha"));
  const std::string jacobian = Path("detj.nii.gz");
  const std::string digital = Path("digital.mha");
  const CommandRun run = RunJacobian({ "-i", Path("affine.mha"), "-j", jacobian, "--digital-image", digital, "-q" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NE(run.Out.find(jacobian), std::string::npos) << run.Out;

  using ImageType = itk::Image<float, 3>;
  for (const std::string & path : { jacobian, digital })
  {
    SCOPED_TRACE(path);
    auto reader = itk::ImageFileReader<ImageType>::New();
    reader->SetFileName(path);
    reader->Update();
    const ImageType * image = reader->GetOutput();
    EXPECT_EQ(image->GetLargestPossibleRegion().GetSize(), field->GetLargestPossibleRegion().GetSize());
    for (unsigned int d = 0; d < 3; ++d)
    {
      // NIfTI stores the geometry in float.
      EXPECT_NEAR(image->GetSpacing()[d], field->GetSpacing()[d], 1e-6);
      EXPECT_NEAR(image->GetOrigin()[d], field->GetOrigin()[d], 1e-5);
      for (unsigned int c = 0; c < 3; ++c)
      {
        EXPECT_NEAR(image->GetDirection()(d, c), field->GetDirection()(d, c), 1e-6);
      }
    }
    float low = 1e9f;
    float high = -1e9f;
    for (itk::ImageRegionConstIterator<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      low = std::min(low, it.Get());
      high = std::max(high, it.Get());
    }
    EXPECT_NEAR(low, a.determinant(), 1e-6);
    EXPECT_NEAR(high, a.determinant(), 1e-6);
  }
}

TEST_F(JacobianCommand, CountsTheFoldedSlabBothWays)
{
  Write(FoldedSlabField().GetPointer(), Path("slab.nii.gz"));
  const std::string report = Path("slab.json");
  const std::string digital = Path("digital.nii.gz");
  const std::string jacobian = Path("detj.mha");
  const CommandRun run = RunJacobian(
    { "--field", Path("slab.nii.gz"), "--report", report, "--digital-image", digital, "-j", jacobian, "--quiet" });
  // Folds are a measurement, not an error.
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  FOLDFREE_EXPECT_REPORT_VALID(report);
  const nlohmann::json json = ReadJson(report);
  constexpr int slab = 6 * 5;
  EXPECT_EQ(json.at("quality").at("folded").get<int>(), 1 * slab);
  EXPECT_EQ(json.at("voxels").get<int>(), 12 * slab);
  EXPECT_EQ(json.at("folded_voxels_central_difference").get<int>(), 1 * slab);
  EXPECT_EQ(json.at("folded_voxels_digital_diffeomorphism").get<int>(), 3 * slab);
  EXPECT_NEAR(json.at("folded_fraction_digital_diffeomorphism").get<double>(), 3.0 / 12.0, 1e-12);
  EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), -0.5, 1e-5);
  EXPECT_NEAR(json.at("quality").at("max_det_j").get<double>(), 2.0, 1e-5);
  EXPECT_NEAR(json.at("min_digital_diffeomorphism_det").get<double>(), -0.5, 1e-5);
  EXPECT_GT(json.at("non_diffeomorphic_volume").get<double>(), 0.0);
  EXPECT_GT(json.at("sd_log_j").get<double>(), 1.0); // log(1e-9) at the folded slab
  EXPECT_NE(run.Out.find("folded voxels (det J <= 0): 30 "), std::string::npos) << run.Out;
  EXPECT_NE(run.Out.find("folded voxels 90 "), std::string::npos) << run.Out;

  // The stencil-minimum image is <= 0 exactly on slabs i = 4, 5, 6.
  using ImageType = itk::Image<float, 3>;
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(digital);
  reader->Update();
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(reader->GetOutput(),
                                                            reader->GetOutput()->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto i = it.GetIndex()[0];
    EXPECT_EQ(it.Get() <= 0.0f, i >= 4 && i <= 6) << it.GetIndex();
  }
  // det J by central differences of p along axis 0 (one-sided at the ends), voxel by voxel.
  reader->SetFileName(jacobian);
  reader->Update();
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(reader->GetOutput(),
                                                            reader->GetOutput()->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto i = it.GetIndex()[0];
    const double expected = i == 0    ? SlabPositions[1] - SlabPositions[0]
                            : i == 11 ? SlabPositions[11] - SlabPositions[10]
                                      : 0.5 * (SlabPositions[i + 1] - SlabPositions[i - 1]);
    EXPECT_NEAR(it.Get(), expected, 1e-5) << it.GetIndex();
  }
}

TEST_F(JacobianCommand, MaskRestrictsTheStatistics)
{
  Write(FoldedSlabField().GetPointer(), Path("slab.mha"));
  using MaskType = itk::Image<short, 3>;
  auto mask = MakeGrid<MaskType>({ { 12, 6, 5 } });
  for (itk::ImageRegionIteratorWithIndex<MaskType> it(mask, mask->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    // 256 would be 0 as an unsigned char: any non-zero value counts.
    it.Set(it.GetIndex()[0] <= 3 ? 256 : 0);
  }
  Write(mask.GetPointer(), Path("mask.nii.gz"));
  const std::string report = Path("masked.json");
  const CommandRun run =
    RunJacobian({ "--field", Path("slab.mha"), "--mask", Path("mask.nii.gz"), "--report", report, "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  const nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json.at("voxels_in_statistics").get<int>(), 4 * 6 * 5);
  EXPECT_EQ(json.at("folded_voxels_central_difference").get<int>(), 0);
  EXPECT_EQ(json.at("folded_voxels_digital_diffeomorphism").get<int>(), 0);
  EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), 1.0, 1e-5);
  EXPECT_EQ(json.at("inputs").at("mask").get<std::string>(), Path("mask.nii.gz"));
  EXPECT_EQ(json.at("quality").at("elements").get<int>(), 4 * 6 * 5);

  // A mask on another grid is refused, naming it.
  auto other = itk::Image<unsigned char, 3>::New();
  itk::Image<unsigned char, 3>::RegionType region;
  region.SetSize({ { 12, 6, 4 } });
  other->SetRegions(region);
  other->Allocate(true);
  Write(other.GetPointer(), Path("other-mask.mha"));
  const auto before = Files();
  const CommandRun refused = RunJacobian(
    { "--field", Path("slab.mha"), "--mask", Path("other-mask.mha"), "--report", Path("refused.json"), "-q" });
  EXPECT_EQ(refused.Code, foldfree::ExitFailure);
  EXPECT_NE(refused.Err.find(Path("other-mask.mha")), std::string::npos) << refused.Err;
  EXPECT_EQ(Files(), before);
}

TEST_F(JacobianCommand, TwoDimensionalFieldInNifti)
{
  Eigen::Matrix2d a;
  a << 0.8, 0.3, -0.2, 1.25;
  Write(AffineField<float, 2>(a, Eigen::Vector2d(1.0, -1.0), 9).GetPointer(), Path("affine2d.nii.gz"));
  const std::string report = Path("affine2d.json");
  const CommandRun run = RunJacobian({ "--field", Path("affine2d.nii.gz"), "--report", report, "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  const nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json.at("dimension").get<int>(), 2);
  EXPECT_EQ(json.at("voxels").get<int>(), 81);
  EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), a.determinant(), 1e-5);
  EXPECT_NEAR(json.at("quality").at("max_det_j").get<double>(), a.determinant(), 1e-5);
  EXPECT_EQ(json.at("folded_voxels_digital_diffeomorphism").get<int>(), 0);
  EXPECT_EQ(json.at("non_diffeomorphic_volume_units").get<std::string>(), "mm^2");
}

/** The NIfTI-1 header fields ANTs-style vector images are recognised by. */
struct NiftiHeader
{
  std::int16_t Dim[8]{};
  std::int16_t Intent{ 0 };
};

NiftiHeader
ReadNiftiHeader(const fs::path & path)
{
  std::ifstream file(path, std::ios::binary);
  char bytes[348];
  file.read(bytes, sizeof(bytes));
  NiftiHeader header;
  std::memcpy(header.Dim, bytes + 40, sizeof(header.Dim));
  std::memcpy(&header.Intent, bytes + 68, sizeof(header.Intent));
  return header;
}

TEST_F(JacobianCommand, ReadsTheFiveDimensionalNiftiVectorLayoutOfITKAndANTs)
{
  const Eigen::Matrix3d a = AffineMatrix();
  Write(AffineField<float, 3>(a, Eigen::Vector3d::Zero(), 6).GetPointer(), Path("ants.nii"));
  // ITK (hence ANTs) stores a 3-D vector image as dim = 5: x, y, z, t = 1, 3 components, intent vector (1007).
  const NiftiHeader header = ReadNiftiHeader(Path("ants.nii"));
  ASSERT_EQ(header.Dim[0], 5);
  EXPECT_EQ(header.Dim[4], 1);
  EXPECT_EQ(header.Dim[5], 3);
  EXPECT_EQ(header.Intent, 1007);
  const std::string report = Path("ants.json");
  const CommandRun run = RunJacobian({ "--field", Path("ants.nii"), "--report", report, "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NEAR(ReadJson(report).at("quality").at("min_det_j").get<double>(), a.determinant(), 1e-5);

  // The same file with intent "displacement vector" (1006, RAS vectors), which ITK 5.2 misreads: refused.
  std::string bytes = foldfree::testing::ReadText(Path("ants.nii"));
  const std::int16_t dispvect = 1006;
  std::memcpy(bytes.data() + 68, &dispvect, sizeof(dispvect));
  {
    std::ofstream file(Path("dispvect.nii"), std::ios::binary);
    file << bytes;
  }
  const CommandRun refused =
    RunJacobian({ "--field", Path("dispvect.nii"), "--report", Path("dispvect.json"), "--quiet" });
  EXPECT_EQ(refused.Code, foldfree::ExitFailure) << refused.Out;
  EXPECT_NE(refused.Err.find(Path("dispvect.nii")), std::string::npos) << refused.Err;
  EXPECT_NE(refused.Err.find("1006"), std::string::npos) << refused.Err;
  EXPECT_FALSE(fs::exists(Path("dispvect.json")));
}

TEST_F(JacobianCommand, BadInputFailsNamingTheFileWithoutOutputs)
{
  // A scalar image, and a 3-D image with 2 components per voxel.
  using ScalarType = itk::Image<float, 3>;
  auto scalar = MakeGrid<ScalarType>({ { 5, 5, 5 } });
  scalar->FillBuffer(1.0f);
  Write(scalar.GetPointer(), Path("scalar.nii.gz"));
  using TwoComponentType = itk::Image<itk::Vector<float, 2>, 3>;
  auto twoComponents = MakeGrid<TwoComponentType>({ { 5, 5, 5 } });
  twoComponents->FillBuffer(itk::Vector<float, 2>(0.0f));
  Write(twoComponents.GetPointer(), Path("two-components.mha"));
  {
    std::ofstream text(Path("not-an-image.nii.gz"));
    text << "hello\n";
  }
  const auto before = Files();

  const auto expectFailure = [&](const std::string & field, const std::string & what)
  {
    const CommandRun run = RunJacobian({ "--field",
                                         field,
                                         "--jacobian",
                                         Path("detj.nii.gz"),
                                         "--digital-image",
                                         Path("digital.nii.gz"),
                                         "--report",
                                         Path("report.json"),
                                         "--quiet" });
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out << run.Err;
    EXPECT_EQ(run.Err.rfind("foldfree jacobian: ", 0), 0u) << run.Err;
    EXPECT_NE(run.Err.find(field), std::string::npos) << run.Err;
    EXPECT_NE(run.Err.find(what), std::string::npos) << "expected '" << what << "' in\n" << run.Err;
    EXPECT_EQ(Files(), before) << run.Err;
  };
  expectFailure(Path("missing.nii.gz"), "no such file");
  expectFailure(Path("scalar.nii.gz"), "scalar image");
  expectFailure(Path("two-components.mha"), "2 components");
  expectFailure(Path("not-an-image.nii.gz"), "--field");

  // Outputs: existing without --force, missing folder, unknown image extension, output = input.
  const auto field = AffineField<double, 3>(AffineMatrix(), Eigen::Vector3d::Zero(), 5);
  Write(field.GetPointer(), Path("field.mha"));
  {
    std::ofstream existing(Path("existing.json"));
    existing << "keep\n";
  }
  const auto withField = Files();
  const auto expectOutputFailure = [&](const std::vector<std::string> & args, const std::string & named)
  {
    std::vector<std::string> all = { "--field", Path("field.mha"), "--quiet" };
    all.insert(all.end(), args.begin(), args.end());
    const CommandRun run = RunJacobian(all);
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out << run.Err;
    EXPECT_NE(run.Err.find(named), std::string::npos) << "expected '" << named << "' in\n" << run.Err;
    EXPECT_EQ(Files(), withField) << run.Err;
  };
  expectOutputFailure({ "--report", Path("existing.json"), "--jacobian", Path("j.mha") }, Path("existing.json"));
  EXPECT_EQ(foldfree::testing::ReadText(Path("existing.json")), "keep\n");
  expectOutputFailure({ "--jacobian", Path("missing-folder/j.mha") }, Path("missing-folder/j.mha"));
  expectOutputFailure({ "--jacobian", Path("j.unknown") }, Path("j.unknown"));
  expectOutputFailure({ "--jacobian", Path("field.mha"), "--force" }, Path("field.mha"));
  const CommandRun forced =
    RunJacobian({ "--field", Path("field.mha"), "--report", Path("existing.json"), "-f", "-q" });
  EXPECT_EQ(forced.Code, foldfree::ExitSuccess) << forced.Err;
  EXPECT_EQ(ReadJson(Path("existing.json")).at("voxels").get<int>(), 125);
}

// ITK's NIfTI reader fills what a truncated file lacks with 0 and succeeds, and a NaN field was measured as the
// identity: both are refused naming the file (and the voxel), as is a folder given as the field.
TEST_F(JacobianCommand, TruncatedNiftiNonFiniteFieldsAndFoldersAreRefused)
{
  const auto field = AffineField<float, 3>(AffineMatrix(), Eigen::Vector3d::Zero(), 16);
  Write(field.GetPointer(), Path("whole.nii"));
  Write(field.GetPointer(), Path("whole.nii.gz"));
  const auto keep = [this](const std::string & from, const std::string & to, double fraction)
  {
    const std::string bytes = foldfree::testing::ReadText(Path(from));
    std::ofstream file(Path(to), std::ios::binary);
    file << bytes.substr(0, std::size_t(fraction * double(bytes.size())));
  };
  keep("whole.nii", "cut.nii", 0.6);
  keep("whole.nii.gz", "cut.nii.gz", 0.6);
  auto poisoned = AffineField<float, 3>(AffineMatrix(), Eigen::Vector3d::Zero(), 16);
  itk::Vector<float, 3> nan;
  nan.Fill(std::numeric_limits<float>::quiet_NaN());
  poisoned->SetPixel({ { 3, 4, 5 } }, nan);
  Write(poisoned.GetPointer(), Path("nan.nii.gz"));
  Write(poisoned.GetPointer(), Path("nan.mha"));
  fs::create_directory(Path("folder.nii.gz"));
  for (const char * name : { "whole.nii", "whole.nii.gz" })
  {
    const CommandRun run = RunJacobian({ "--field", Path(name), "--quiet" });
    EXPECT_EQ(run.Code, foldfree::ExitSuccess) << name << ": " << run.Err;
  }
  const auto before = Files();
  for (const auto & [name, what] :
       std::vector<std::pair<std::string, std::string>>{ { "cut.nii", "bytes its NIfTI header declares" },
                                                         { "cut.nii.gz", "bytes its NIfTI header declares" },
                                                         { "nan.nii.gz", "voxel [3, 4, 5]" },
                                                         { "nan.mha", "voxel [3, 4, 5]" },
                                                         { "folder.nii.gz", "is a folder" } })
  {
    const CommandRun run = RunJacobian({ "--field", Path(name), "--report", Path("report.json"), "--quiet" });
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << name << ": " << run.Out << run.Err;
    EXPECT_NE(run.Err.find(Path(name)), std::string::npos) << run.Err;
    EXPECT_NE(run.Err.find(what), std::string::npos) << "expected '" << what << "' in\n" << run.Err;
    EXPECT_EQ(run.Err.find("no such file"), std::string::npos) << run.Err;
    EXPECT_EQ(Files(), before) << run.Err;
  }
}

// A full disk: ITK's NIfTI writer printed an error and the truncated file was renamed into place with exit 0 ("wrote
// det J image"). The folder is a 64 kB tmpfs, which needs root; elsewhere the test is skipped.
class SmallDisk
{
public:
  explicit SmallDisk(const fs::path & folder) : m_Folder(folder)
  {
    fs::create_directories(folder);
    const std::string command = "mount -t tmpfs -o size=64k tmpfs '" + folder.string() + "' 2>/dev/null";
    m_Mounted = geteuid() == 0 && std::system(command.c_str()) == 0;
  }
  ~SmallDisk()
  {
    if (m_Mounted)
    {
      const std::string command = "umount '" + m_Folder.string() + "'";
      [[maybe_unused]] const int ignored = std::system(command.c_str());
    }
  }
  SmallDisk(const SmallDisk &) = delete;
  SmallDisk &
  operator=(const SmallDisk &) = delete;
  bool
  Mounted() const
  {
    return m_Mounted;
  }

private:
  fs::path m_Folder;
  bool m_Mounted{ false };
};

TEST_F(JacobianCommand, AFullDiskIsAnErrorAndLeavesNoFile)
{
  const auto field = AffineField<float, 3>(AffineMatrix(), Eigen::Vector3d::Zero(), 40);
  Write(field.GetPointer(), Path("field.nii"));
  const SmallDisk disk(m_Directory / "small");
  if (!disk.Mounted())
  {
    GTEST_SKIP() << "mounting a 64 kB tmpfs needs root (mount -t tmpfs)";
  }
  const fs::path small = m_Directory / "small";
  // 40^3 float determinants are 256 kB uncompressed: four times the disk (the compressed formats would fit: the
  // determinant is constant).
  for (const char * name : { "detj.nii" })
  {
    const std::string output = (small / name).string();
    const CommandRun run = RunJacobian({ "--field", Path("field.nii"), "--jacobian", output, "--quiet" });
    EXPECT_EQ(run.Code, foldfree::ExitFailure) << name << ": " << run.Out << run.Err;
    EXPECT_NE(run.Err.find(output), std::string::npos) << run.Err;
    EXPECT_NE(run.Err.find("disk"), std::string::npos) << run.Err;
    EXPECT_EQ(run.Out.find("wrote"), std::string::npos) << run.Out;
    EXPECT_TRUE(fs::is_empty(small)) << name;
  }
  // A report on a disk with no room left.
  {
    std::ofstream filler(small / "filler", std::ios::binary);
    filler << std::string(70000, 'x');
  }
  const std::string report = (small / "report.json").string();
  const CommandRun run = RunJacobian({ "--field", Path("field.nii"), "--report", report, "--quiet" });
  EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out << run.Err;
  EXPECT_NE(run.Err.find(report), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(report));
  fs::remove(small / "filler");
  EXPECT_TRUE(fs::is_empty(small));
}

template <typename TImage>
typename TImage::Pointer
ReadImage(const std::string & path)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path);
  reader->Update();
  return reader->GetOutput();
}

void
WriteTransformFile(const itk::TransformBaseTemplate<double> * transform, const std::string & path)
{
  foldfree::RegisterTransformFileFormats();
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetInput(transform);
  writer->SetFileName(path);
  writer->Update();
}

/** A scalar reference image on MakeGrid's grid (spacing 0.9 x 1.1 x 1.3, direction diag(-1, -1, 1)). */
std::string
WriteReference(const std::string & path, unsigned int size)
{
  using ImageType = itk::Image<float, 3>;
  ImageType::SizeType gridSize;
  gridSize.Fill(size);
  auto image = MakeGrid<ImageType>(gridSize);
  image->FillBuffer(0.0f);
  Write(image.GetPointer(), path);
  return path;
}

TEST_F(JacobianCommand, AffineTransformFileOnAReferenceGridIsAnalytic)
{
  const Eigen::Matrix3d a = AffineMatrix();
  auto affine = itk::AffineTransform<double, 3>::New();
  itk::AffineTransform<double, 3>::MatrixType matrix;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      matrix(r, c) = a(r, c);
    }
  }
  affine->SetMatrix(matrix);
  const std::string reference = WriteReference(Path("reference.mha"), 7);
  for (const char * name : { "affine.tfm", "affine.h5" })
  {
    SCOPED_TRACE(name);
    WriteTransformFile(affine, Path(name));
    const std::string report = Path(std::string(name) + ".json");
    const std::string detJ = Path(std::string(name) + ".detj.mha");
    const CommandRun run = RunJacobian(
      { "--field", Path(name), "--reference", reference, "--jacobian", detJ, "--report", report, "--quiet" });
    ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
    EXPECT_NE(run.Out.find("ITK transform file (AffineTransform_double_3_3) sampled on the grid of"), std::string::npos)
      << run.Out;
    EXPECT_NE(run.Out.find("det J (analytic"), std::string::npos) << run.Out;
    FOLDFREE_EXPECT_REPORT_VALID(report);
    const nlohmann::json json = ReadJson(report);
    EXPECT_EQ(json.at("input_kind").get<std::string>(), "ITK transform file");
    EXPECT_EQ(json.at("inputs").at("reference").get<std::string>(), reference);
    EXPECT_EQ(json.at("jacobian_image").get<std::string>(), "analytic");
    EXPECT_EQ(json.at("voxels").get<int>(), 343);
    // det J = det A everywhere, analytically and by central differences of the sampled field.
    EXPECT_NEAR(json.at("analytic_det_j").at("min").get<double>(), a.determinant(), 1e-12);
    EXPECT_NEAR(json.at("analytic_det_j").at("max").get<double>(), a.determinant(), 1e-12);
    EXPECT_EQ(json.at("analytic_det_j").at("folded_voxels").get<int>(), 0);
    EXPECT_NEAR(json.at("analytic_det_j").at("sd_log_j").get<double>(), 0.0, 1e-7);
    EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), a.determinant(), 1e-9);
    EXPECT_NEAR(json.at("quality").at("max_det_j").get<double>(), a.determinant(), 1e-9);
    // On the reference's grid.
    EXPECT_NEAR(json.at("direction")[0][0].get<double>(), -1.0, 1e-12);
    const auto image = ReadImage<itk::Image<float, 3>>(detJ);
    EXPECT_EQ(image->GetLargestPossibleRegion().GetSize()[2], 7u);
    EXPECT_NEAR(image->GetSpacing()[1], 1.1, 1e-6);
    for (itk::ImageRegionConstIterator<itk::Image<float, 3>> it(image, image->GetLargestPossibleRegion());
         !it.IsAtEnd();
         ++it)
    {
      ASSERT_NEAR(it.Get(), a.determinant(), 1e-6);
    }
  }
}

TEST_F(JacobianCommand, JsonMapOnAReferenceGridHasTheMapsOwnDeterminants)
{
  // One Wendland step with a large weight: det J varies over the grid (checked below).
  foldfree::RBFInterpolant<3> step;
  foldfree::RadialKernel kernel;
  kernel.Type = foldfree::KernelType::Wendland;
  kernel.Parameter = 6.0;
  foldfree::PointMatrix<3> centres(1, 3);
  centres << 1.0, 0.5, -3.5; // inside the reference grid
  foldfree::PointMatrix<3> weights(1, 3);
  weights << 1.5, -0.5, 0.25;
  step.SetCoefficients(kernel, centres, weights, 0.05 * Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0, 0));
  foldfree::CompositeMap<3> map;
  map.AppendStep(step, 0.5);
  const std::string transform = Path("T.json");
  foldfree::WriteCompositeMap<3>(transform, map, "test");
  const std::string reference = WriteReference(Path("reference.nii.gz"), 8);
  const std::string detJ = Path("detj.mha");
  const std::string report = Path("report.json");
  const CommandRun run =
    RunJacobian({ "-i", transform, "--reference", reference, "-j", detJ, "-r", report, "--quiet" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;

  // The independent numbers: the map's own det J at the reference's voxel centres.
  auto grid = ReadImage<itk::Image<float, 3>>(reference);
  const foldfree::PointMatrix<3> points = foldfree::ImageVoxelCentres<3>(grid.GetPointer());
  const Eigen::VectorXd expected = map.JacobianDeterminants(points);
  EXPECT_GT(expected.maxCoeff() - expected.minCoeff(), 0.01);
  const nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json.at("input_kind").get<std::string>(), "FoldFree JSON map");
  EXPECT_NEAR(json.at("analytic_det_j").at("min").get<double>(), expected.minCoeff(), 1e-12);
  EXPECT_NEAR(json.at("analytic_det_j").at("max").get<double>(), expected.maxCoeff(), 1e-12);
  const auto image = ReadImage<itk::Image<float, 3>>(detJ);
  Eigen::Index row = 0;
  for (itk::ImageRegionConstIterator<itk::Image<float, 3>> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it, ++row)
  {
    ASSERT_NEAR(it.Get(), expected[row], 1e-6) << "voxel " << row;
  }
}

TEST_F(JacobianCommand, BSplineFileTakesTheFieldRoute)
{
  // ITK 5.2's BSplineTransform has no ComputeJacobianWithRespectToPosition: central differences of the field.
  auto bspline = itk::BSplineTransform<double, 3, 3>::New();
  itk::BSplineTransform<double, 3, 3>::PhysicalDimensionsType extent;
  extent.Fill(20.0);
  bspline->SetTransformDomainPhysicalDimensions(extent);
  itk::BSplineTransform<double, 3, 3>::OriginType origin;
  origin[0] = -10.0;
  origin[1] = -8.0;
  origin[2] = -22.0;
  bspline->SetTransformDomainOrigin(origin);
  bspline->SetIdentity();
  WriteTransformFile(bspline, Path("bspline.h5"));
  const std::string report = Path("report.json");
  const CommandRun run = RunJacobian({ "--field",
                                       Path("bspline.h5"),
                                       "--reference",
                                       WriteReference(Path("reference.mha"), 6),
                                       "--report",
                                       report,
                                       "-q" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_EQ(run.Out.find("det J (analytic"), std::string::npos) << run.Out;
  const nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json.at("jacobian_image").get<std::string>(), "central differences");
  EXPECT_TRUE(json.at("analytic_det_j").is_null());
  EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(json.at("quality").at("max_det_j").get<double>(), 1.0, 1e-12);
}

TEST_F(JacobianCommand, FieldWithAReferenceIsResampledOntoIt)
{
  const Eigen::Matrix3d a = AffineMatrix();
  Write(AffineField<double, 3>(a, Eigen::Vector3d(1.5, -2.0, 0.5), 12).GetPointer(), Path("affine.mha"));
  const std::string report = Path("report.json");
  // The reference's 5^3 voxels lie inside the field's 12^3: linear interpolation of an affine field is exact there.
  const CommandRun run = RunJacobian({ "--field",
                                       Path("affine.mha"),
                                       "--reference",
                                       WriteReference(Path("reference.mha"), 5),
                                       "--report",
                                       report,
                                       "-q" });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  const nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json.at("voxels").get<int>(), 125);
  EXPECT_EQ(json.at("input_kind").get<std::string>(), "displacement field");
  EXPECT_NEAR(json.at("quality").at("min_det_j").get<double>(), a.determinant(), 1e-9);
  EXPECT_NEAR(json.at("quality").at("max_det_j").get<double>(), a.determinant(), 1e-9);
}

TEST_F(JacobianCommand, TransformWithoutAReferenceIsAUsageErrorNamingTheOption)
{
  auto affine = itk::AffineTransform<double, 3>::New();
  WriteTransformFile(affine, Path("affine.tfm"));
  foldfree::WriteCompositeMap<3>(Path("T.json"), foldfree::CompositeMap<3>(), "test");
  const auto before = Files();
  for (const char * name : { "affine.tfm", "T.json" })
  {
    const CommandRun run = RunJacobian({ "--field", Path(name), "--report", Path("report.json") });
    EXPECT_EQ(run.Code, foldfree::ExitUsage) << run.Out << run.Err;
    EXPECT_NE(run.Err.find("--reference"), std::string::npos) << run.Err;
    EXPECT_NE(run.Err.find(Path(name)), std::string::npos) << run.Err;
  }
  EXPECT_EQ(Files(), before);
  // A 2-D reference for a 3-D transform, and a damaged transform file, name the file.
  using PlaneType = itk::Image<float, 2>;
  auto plane = MakeGrid<PlaneType>({ { 4, 4 } });
  plane->FillBuffer(0.0f);
  Write(plane.GetPointer(), Path("plane.mha"));
  CommandRun run = RunJacobian({ "--field", Path("affine.tfm"), "--reference", Path("plane.mha") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("affine.tfm"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("2-D"), std::string::npos) << run.Err;
  std::ofstream(Path("damaged.h5")) << "\x89HDF\r\n\x1a\n not really";
  run = RunJacobian({ "--field", Path("damaged.h5"), "--reference", WriteReference(Path("reference.mha"), 3) });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_EQ(run.Err.rfind("foldfree jacobian: --field '" + Path("damaged.h5") + "'", 0), 0u) << run.Err;
}

TEST(JacobianCommandHelp, ExplainsEveryOptionAndTheConvention)
{
  const CommandRun run = RunJacobian({ "--help" });
  EXPECT_EQ(run.Code, foldfree::ExitSuccess);
  for (const char * option :
       { "--field", "--reference", "--jacobian", "--digital-image", "--mask", "--report", "--force", "--quiet" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option << " missing from\n" << run.Out;
  }
  EXPECT_NE(run.Out.find("direction-correct"), std::string::npos) << run.Out;
  EXPECT_NE(run.Out.find("DisplacementFieldJacobianDeterminantFilter"), std::string::npos) << run.Out;
  EXPECT_NE(run.Out.find("u(x) = T(x) - x"), std::string::npos) << run.Out;
  EXPECT_EQ(RunJacobian({}).Code, foldfree::ExitUsage);
}

} // namespace

TEST(CommandMessages, LeaveOutLibraryAddressesAndScopes)
{
  EXPECT_EQ(foldfree::WithoutLibraryInternals("--moving 'a.mha': cannot read the image header: ITK ERROR: "
                                              "MetaImageIO(0x55d0c8a0e4f0): File cannot be read: a.mha"),
            "--moving 'a.mha': cannot read the image header: File cannot be read: a.mha");
  EXPECT_EQ(foldfree::WithoutLibraryInternals("itk::ERROR: NrrdImageIO(0x1f): bad encoding"), "bad encoding");
  EXPECT_EQ(foldfree::WithoutLibraryInternals("component type itk::CommonEnums::IOComponent::UNKNOWNCOMPONENTTYPE"),
            "component type UNKNOWNCOMPONENTTYPE");
  EXPECT_EQ(foldfree::WithoutLibraryInternals("vtkPoints (0x60b00003f860): Number of components is different"),
            "Number of components is different");
  EXPECT_EQ(foldfree::WithoutLibraryInternals("point (1, 2) at 0x12 (hex) stays"), "point (1, 2) at 0x12 (hex) stays");
  EXPECT_EQ(foldfree::WithoutLibraryInternals("out/.foldfree-partial-4711-warped.nii.gz: cannot write"),
            "out/warped.nii.gz: cannot write");
}
