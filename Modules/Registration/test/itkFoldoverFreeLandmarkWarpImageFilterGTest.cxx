// The warp filter on the real Colin27 brain (Debian mricron-data) with the bundled landmark set, in which two
// landmarks 20 mm apart swap places: ITK's thin-plate spline folds there, this project's map must not.
#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffImageVoxelCentres.h"
#include "ffLandmarkFileIO.h"
#include "ffTestingHelpers.h"

#include "itkDisplacementFieldJacobianDeterminantFilter.h"
#include "itkDisplacementFieldTransform.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkThinPlateSplineKernelTransform.h"
#include "itkTransformToDisplacementFieldFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <set>

namespace
{
constexpr unsigned int Dimension = 3;
using ImageType = itk::Image<float, Dimension>;
using LabelImageType = itk::Image<unsigned char, Dimension>;
using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, float>;
using FieldType = FilterType::DisplacementFieldType;
using PointType = ImageType::PointType;
using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType>;

template <typename TImage>
typename TImage::Pointer
ReadColin27File(const std::string & name)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(foldfree::testing::PackageFile("mricron-data", name));
  reader->Update();
  return reader->GetOutput();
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

// One warp of Colin27 shared by the tests (7.1 M voxels; a few seconds).
class Colin27Warp : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Moving = ReadColin27File<ImageType>("ch2.nii.gz");
    const auto pairs = foldfree::ReadLandmarkPairs(foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                                   foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"));
    s_Fixed = ToPoints(pairs.Fixed);
    s_Target = ToPoints(pairs.Moving);
    s_Filter = FilterType::New();
    s_Filter->SetMovingImage(s_Moving);
    s_Filter->SetFixedLandmarks(s_Fixed);
    s_Filter->SetMovingLandmarks(s_Target);
    // The main job's kernel: wide against the landmark spacing, so the written field passes the strict test without a
    // repeated solve (the biharmonic kernel's cone points do not: WarpCommand.ExitsNonZeroWhenTheWrittenFieldFails...).
    auto options = s_Filter->GetOptions();
    options.Kernel = { foldfree::KernelType::Gaussian, 30.0 };
    s_Filter->SetOptions(options);
    s_Filter->Update();
  }

  static void
  TearDownTestSuite()
  {
    s_Filter = nullptr;
    s_Moving = nullptr;
  }

  static ImageType::Pointer s_Moving;
  static FilterType::Pointer s_Filter;
  static std::vector<PointType> s_Fixed;
  static std::vector<PointType> s_Target;
};
ImageType::Pointer Colin27Warp::s_Moving;
FilterType::Pointer Colin27Warp::s_Filter;
std::vector<PointType> Colin27Warp::s_Fixed;
std::vector<PointType> Colin27Warp::s_Target;
} // namespace

TEST_F(Colin27Warp, LandmarksAreInLPSAndTheImageHasColin27sDirection)
{
  // Slicer's RAS (-50, -20, 10) is LPS (50, 20, 10); Colin27's NIfTI sform is RAS, so ITK's direction is
  // diag(-1, -1, 1) with origin (90, 125, -71).
  EXPECT_DOUBLE_EQ(s_Fixed[0][0], 50.0);
  EXPECT_DOUBLE_EQ(s_Fixed[0][1], 20.0);
  EXPECT_DOUBLE_EQ(s_Fixed[0][2], 10.0);
  EXPECT_DOUBLE_EQ(s_Moving->GetDirection()(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(s_Moving->GetDirection()(1, 1), -1.0);
  EXPECT_DOUBLE_EQ(s_Moving->GetDirection()(2, 2), 1.0);
  EXPECT_EQ(s_Moving->GetLargestPossibleRegion().GetNumberOfPixels(), 181u * 217u * 181u);
}

TEST_F(Colin27Warp, ITKThinPlateSplineFoldsOnTheSameLandmarks)
{
  using TPSType = itk::ThinPlateSplineKernelTransform<double, Dimension>;
  auto tps = TPSType::New();
  auto source = TPSType::PointSetType::New();
  auto target = TPSType::PointSetType::New();
  for (std::size_t k = 0; k < s_Fixed.size(); ++k)
  {
    source->SetPoint(k, s_Fixed[k]);
    target->SetPoint(k, s_Target[k]);
  }
  tps->SetSourceLandmarks(source);
  tps->SetTargetLandmarks(target);
  tps->ComputeWMatrix();
  using ToFieldType = itk::TransformToDisplacementFieldFilter<FieldType, double>;
  auto toField = ToFieldType::New();
  toField->SetTransform(tps);
  toField->SetReferenceImage(s_Moving);
  toField->UseReferenceImageOn();
  toField->Update();
  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(toField->GetOutput());
  analysis->Update();
  // DESIGN.md measured 5,962 folded voxels for a 20 mm swap.
  EXPECT_GT(analysis->GetCentralDifferenceFoldedVoxels(), 1000u);
  EXPECT_LT(analysis->GetMinimumJacobianDeterminant(), 0.0);
}

TEST_F(Colin27Warp, NoVoxelFoldsAndEveryLandmarkLands)
{
  ASSERT_TRUE(s_Filter->GetConverged()) << s_Filter->GetStopReason();
  EXPECT_EQ(s_Filter->GetFoldedVoxels(), 0u);
  const auto * jacobian = s_Filter->GetJacobianDeterminantImage();
  std::size_t nonPositive = 0;
  for (itk::ImageRegionConstIterator<FilterType::JacobianImageType> it(jacobian, jacobian->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    nonPositive += !(it.Get() > 0.0f);
  }
  EXPECT_EQ(nonPositive, 0u);
  EXPECT_GT(s_Filter->GetMinimumJacobianDeterminant(), 0.0);
  // Residuals from the transform at the landmarks: the field sampled trilinearly would be off by up to ~1 mm.
  const auto * transform = s_Filter->GetTransform();
  for (std::size_t k = 0; k < s_Fixed.size(); ++k)
  {
    EXPECT_LT(transform->TransformPoint(s_Fixed[k]).EuclideanDistanceTo(s_Target[k]), 1e-3) << "landmark " << k + 1;
  }
}

TEST_F(Colin27Warp, TransformThroughITKEqualsTheDisplacementField)
{
  const auto * transform = s_Filter->GetTransform();
  const auto * field = s_Filter->GetDisplacementField();
  double largest = 0.0;
  std::size_t checked = 0;
  for (itk::ImageRegionConstIteratorWithIndex<FieldType> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    if (index[0] % 3 || index[1] % 3 || index[2] % 3)
    {
      continue;
    }
    PointType x;
    field->TransformIndexToPhysicalPoint(index, x);
    largest = std::max(largest, (transform->TransformPoint(x) - (x + it.Get())).GetNorm());
    ++checked;
  }
  EXPECT_GT(checked, 250000u);
  // The field is float: 1e-5 mm is a few units in the last place of a 20 mm displacement.
  EXPECT_LT(largest, 1e-5);
}

TEST_F(Colin27Warp, FieldHasNoCentralDifferenceFoldsAndTheStrictTestMatchesTheReport)
{
  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(s_Filter->GetDisplacementField());
  analysis->Update();
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_GT(analysis->GetMinimumJacobianDeterminant(), 0.0);
  // The filter measures its own field; its counts and the ITK analysis of the written float field agree. With the
  // Gaussian (sigma 30 mm) the certified solve's grid passes the strict test at once (measured: 0 of 7.1 M voxels;
  // the wave-1 biharmonic solve failed it on 143).
  EXPECT_FALSE(s_Filter->GetRepaired());
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), s_Filter->GetDigitallyFoldedVoxels());
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 0u);
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), s_Filter->GetCentralDifferenceFoldedVoxels());

  // Where the map is smooth (away from the biharmonic kernel's cusps at the landmarks), central differences of
  // the field agree with the analytic Jacobian from the chain rule.
  const auto * analytic = s_Filter->GetJacobianDeterminantImage();
  const auto * numeric = analysis->GetJacobianDeterminantImage();
  double largest = 0.0;
  std::size_t compared = 0;
  for (itk::ImageRegionConstIteratorWithIndex<FilterType::JacobianImageType> it(analytic,
                                                                                analytic->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    if (index[0] % 2 || index[1] % 2 || index[2] % 2)
    {
      continue;
    }
    PointType x;
    analytic->TransformIndexToPhysicalPoint(index, x);
    const auto size = analytic->GetLargestPossibleRegion().GetSize();
    bool inside = true;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      inside = inside && index[d] > 0 && index[d] + 1 < itk::IndexValueType(size[d]);
    }
    if (!inside)
    {
      continue;
    }
    // Smooth here: det J changes by less than 2 % to each of the six neighbours (so a 1 mm central difference
    // resolves the map), and no landmark (a cusp of the biharmonic kernel) is within 3 mm.
    bool smooth = std::none_of(s_Fixed.begin(),
                               s_Fixed.end(),
                               [&x](const PointType & landmark) { return x.EuclideanDistanceTo(landmark) < 3.0; });
    for (unsigned int d = 0; d < Dimension && smooth; ++d)
    {
      for (int side : { -1, 1 })
      {
        auto neighbour = index;
        neighbour[d] += side;
        smooth = smooth && std::abs(analytic->GetPixel(neighbour) - it.Get()) < 0.02f * it.Get();
      }
    }
    if (!smooth)
    {
      continue;
    }
    largest = std::max(largest, std::abs(double(numeric->GetPixel(index)) - double(it.Get())) / double(it.Get()));
    ++compared;
  }
  EXPECT_GT(compared, 500000u);
  // A 1 mm central difference is off by O(h^2 u''') of the analytic value: measured 2.3 % at worst with the fixture's
  // Gaussian (sigma 30 mm), 1 % with the wave-1 biharmonic map.
  EXPECT_LT(largest, 3e-2);
}

TEST_F(Colin27Warp, ITKsJacobianFilterIgnoresTheImageDirection)
{
  // ITK 5.2's DisplacementFieldJacobianDeterminantFilter differentiates along index axes; with Colin27's
  // direction diag(-1, -1, 1) that is wrong wherever the field's x/y derivatives do not vanish.
  using ITKJacobianFilter = itk::DisplacementFieldJacobianDeterminantFilter<FieldType, float>;
  auto itkJacobian = ITKJacobianFilter::New();
  itkJacobian->SetInput(s_Filter->GetDisplacementField());
  itkJacobian->SetUseImageSpacingOn();
  itkJacobian->Update();
  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(s_Filter->GetDisplacementField());
  analysis->Update();
  const auto * ours = analysis->GetJacobianDeterminantImage();
  double largestITKError = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<ITKJacobianFilter::OutputImageType> it(
         itkJacobian->GetOutput(), itkJacobian->GetOutput()->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    largestITKError = std::max(largestITKError, std::abs(double(it.Get()) - double(ours->GetPixel(it.GetIndex()))));
  }
  EXPECT_GT(largestITKError, 0.1);
}

TEST_F(Colin27Warp, InverseMapsEveryVoxelCentreAndLandmarkBack)
{
  const auto & map = s_Filter->GetTransform()->GetCompositeMap();
  const foldfree::PointMatrix<Dimension> centres = foldfree::ImageVoxelCentres<Dimension>(s_Moving.GetPointer());
  const foldfree::PointMatrix<Dimension> images = map.TransformPoints(centres);
  Eigen::Index failures = -1;
  const foldfree::PointMatrix<Dimension> back = map.InverseTransformPoints(images, 1e-10, &failures);
  EXPECT_EQ(failures, 0);
  const double largest = (back - centres).rowwise().norm().maxCoeff();
  RecordProperty("largest_round_trip_error_mm", std::to_string(largest));
  std::cout << "forward then inverse: largest error " << largest << " mm over " << centres.rows() << " voxels\n";
  EXPECT_LT(largest, 1e-4);

  const auto inverse = s_Filter->GetTransform()->GetInverseTransform();
  ASSERT_NE(inverse, nullptr);
  for (std::size_t k = 0; k < s_Fixed.size(); ++k)
  {
    EXPECT_LT(
      inverse->TransformPoint(s_Filter->GetTransform()->TransformPoint(s_Fixed[k])).EuclideanDistanceTo(s_Fixed[k]),
      1e-4);
    // And the inverse takes each moving landmark to its fixed landmark within the solver's tolerance.
    EXPECT_LT(inverse->TransformPoint(s_Target[k]).EuclideanDistanceTo(s_Fixed[k]), 2e-3) << k + 1;
  }
}

TEST_F(Colin27Warp, FieldReappliedThroughDisplacementFieldTransformReproducesTheWarp)
{
  using FieldTransformType = itk::DisplacementFieldTransform<double, Dimension>;
  using DoubleFieldType = FieldTransformType::DisplacementFieldType;
  // DisplacementFieldTransform<double> wants a double field: copy the float one.
  const auto * field = s_Filter->GetDisplacementField();
  auto copy = DoubleFieldType::New();
  copy->CopyInformation(field);
  copy->SetRegions(field->GetLargestPossibleRegion());
  copy->Allocate();
  itk::ImageRegionConstIterator<FieldType> from(field, field->GetLargestPossibleRegion());
  itk::ImageRegionIterator<DoubleFieldType> to(copy, copy->GetLargestPossibleRegion());
  for (; !from.IsAtEnd(); ++from, ++to)
  {
    DoubleFieldType::PixelType value;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      value[d] = from.Get()[d];
    }
    to.Set(value);
  }
  auto fieldTransform = FieldTransformType::New();
  fieldTransform->SetDisplacementField(copy);
  auto resample = itk::ResampleImageFilter<ImageType, ImageType>::New();
  resample->SetInput(s_Moving);
  resample->SetTransform(fieldTransform);
  resample->SetUseReferenceImage(true);
  resample->SetReferenceImage(s_Moving);
  resample->Update();
  double largest = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(resample->GetOutput(),
                                                            s_Moving->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    largest = std::max(largest, double(std::abs(it.Get() - s_Filter->GetOutput()->GetPixel(it.GetIndex()))));
  }
  // At the voxel centres the field transform returns the stored displacement exactly, so the only difference is
  // the float rounding of the displacement (1e-6 mm) times the intensity gradient (at most ~100 per mm here).
  EXPECT_LT(largest, 0.01);
}

TEST(Colin27SmoothKernelWarp, FieldPassesTheStrictDigitalDiffeomorphismTest)
{
  // A smooth kernel (Gaussian, sigma 30 mm) on the same swap: with the per-step digital-diffeomorphism check the
  // piecewise-linear map through the voxels never folds, under central differences or the 10-stencil test.
  const auto moving = ReadColin27File<ImageType>("ch2.nii.gz");
  const auto pairs = foldfree::ReadLandmarkPairs(foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                                 foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"));
  auto filter = FilterType::New();
  filter->SetMovingImage(moving);
  filter->SetFixedLandmarks(ToPoints(pairs.Fixed));
  filter->SetMovingLandmarks(ToPoints(pairs.Moving));
  auto options = filter->GetOptions();
  options.Kernel.Type = foldfree::KernelType::Gaussian;
  options.Kernel.Parameter = 30.0;
  filter->SetOptions(options);
  filter->EnforceDigitalDiffeomorphismOn();
  filter->Update();
  ASSERT_TRUE(filter->GetConverged()) << filter->GetStopReason();
  EXPECT_EQ(filter->GetDigitalDiffeomorphismStatistics().UnconstrainedSteps, 0u);
  EXPECT_EQ(filter->GetDigitallyFoldedVoxels(), 0u);
  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(filter->GetDisplacementField());
  analysis->Update();
  EXPECT_EQ(analysis->GetCentralDifferenceFoldedVoxels(), 0u);
  EXPECT_EQ(analysis->GetDigitalDiffeomorphismFoldedVoxels(), 0u);
  EXPECT_GT(analysis->GetMinimumDigitalDiffeomorphismDeterminant(), 0.0);
  const auto * transform = filter->GetTransform();
  const auto fixed = ToPoints(pairs.Fixed);
  const auto target = ToPoints(pairs.Moving);
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    EXPECT_LT(transform->TransformPoint(fixed[k]).EuclideanDistanceTo(target[k]), 1e-3) << "landmark " << k + 1;
  }
}

TEST(Colin27LabelWarp, NearestNeighbourKeepsOnlyExistingLabels)
{
  using LabelFilterType = itk::FoldoverFreeLandmarkWarpImageFilter<LabelImageType, LabelImageType, float>;
  const auto labels = ReadColin27File<LabelImageType>("aal.nii.gz");
  const auto pairs = foldfree::ReadLandmarkPairs(foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                                 foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"));
  auto filter = LabelFilterType::New();
  filter->SetMovingImage(labels);
  filter->SetFixedLandmarks(ToPoints(pairs.Fixed));
  filter->SetMovingLandmarks(ToPoints(pairs.Moving));
  filter->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<LabelImageType, double>::New());
  filter->Update();
  std::set<int> before;
  std::set<int> after;
  for (itk::ImageRegionConstIterator<LabelImageType> it(labels, labels->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    before.insert(it.Get());
  }
  for (itk::ImageRegionConstIterator<LabelImageType> it(filter->GetOutput(), labels->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    after.insert(it.Get());
  }
  EXPECT_GT(before.size(), 100u); // AAL: 116 regions and the background
  for (int label : after)
  {
    EXPECT_TRUE(before.count(label)) << "label " << label << " was created by interpolation";
  }
  EXPECT_GT(after.size(), before.size() - 3);
}
