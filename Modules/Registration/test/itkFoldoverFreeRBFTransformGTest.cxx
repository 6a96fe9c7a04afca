#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkFoldoverFreeRBFTransform.h"
#include "itkDisplacementFieldJacobianAnalysis.h"

#include "ffDigitalDiffeomorphism.h"

#include "itkDisplacementFieldTransform.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"

#include "ffTestImages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <sstream>

namespace
{
using TransformType = itk::FoldoverFreeRBFTransform<double, 3>;
using PointType = TransformType::InputPointType;

// Landmarks scattered in a 60 mm box with random displacements of up to 8 mm, plus a swap of two landmarks
// 20 mm apart: ITK's TPS folds on the swap (DESIGN.md), so the solver must reroute.
void
MakeLandmarks(std::vector<PointType> & fixed, std::vector<PointType> & moving, bool swap)
{
  std::mt19937 random(31);
  std::uniform_real_distribution<double> position(-30.0, 30.0);
  std::uniform_real_distribution<double> displacement(-8.0, 8.0);
  for (int k = 0; k < 12; ++k)
  {
    PointType p;
    PointType q;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = position(random);
      q[d] = p[d] + displacement(random);
    }
    fixed.push_back(p);
    moving.push_back(q);
  }
  if (swap)
  {
    PointType a;
    PointType b;
    a[0] = -10.0, a[1] = 0.0, a[2] = 0.0;
    b[0] = 10.0, b[1] = 0.0, b[2] = 0.0;
    fixed.push_back(a);
    moving.push_back(b);
    fixed.push_back(b);
    moving.push_back(a);
  }
}

TransformType::PointSetType::Pointer
PointSet(const std::vector<PointType> & points)
{
  auto set = TransformType::PointSetType::New();
  auto container = TransformType::PointSetType::PointsContainer::New();
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    container->InsertElement(k, points[k]);
  }
  set->SetPoints(container);
  return set;
}

// The certified solve takes seconds: each configuration is solved once, every test gets a clone.
TransformType::Pointer
ComputedTransform(bool swap)
{
  static TransformType::Pointer solved[2];
  if (solved[swap].IsNull())
  {
    std::vector<PointType> fixed;
    std::vector<PointType> moving;
    MakeLandmarks(fixed, moving, swap);
    auto transform = TransformType::New();
    transform->SetFixedLandmarks(PointSet(fixed));
    transform->SetMovingLandmarks(PointSet(moving));
    transform->ComputeTransform();
    solved[swap] = transform;
  }
  TransformType::Pointer clone = solved[swap]->Clone();
  return clone;
}
} // namespace

TEST(FoldoverFreeRBFTransform, MapsSourceLandmarksOntoTargets)
{
  for (bool swap : { false, true })
  {
    std::vector<PointType> fixed;
    std::vector<PointType> moving;
    MakeLandmarks(fixed, moving, swap);
    const auto transform = ComputedTransform(swap);
    ASSERT_TRUE(transform->GetConverged());
    EXPECT_GT(transform->GetIterations().size(), 1u);
    // The swapped landmarks cross each other: they are rerouted, and the count survives a clone.
    if (swap)
    {
      EXPECT_GE(transform->GetReroutedPairs(), 1u);
    }
    for (std::size_t k = 0; k < fixed.size(); ++k)
    {
      EXPECT_LT(transform->TransformPoint(fixed[k]).EuclideanDistanceTo(moving[k]), 1e-3) << "landmark " << k;
    }
  }
}

TEST(FoldoverFreeRBFTransform, JacobianMatchesCentralDifferencesAndIsPositiveOnTheSampleGrid)
{
  const auto transform = ComputedTransform(true);
  std::mt19937 random(32);
  std::uniform_real_distribution<double> position(-35.0, 35.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    PointType x;
    for (unsigned int d = 0; d < 3; ++d)
    {
      x[d] = position(random);
    }
    TransformType::JacobianPositionType J;
    transform->ComputeJacobianWithRespectToPosition(x, J);
    EXPECT_GT(vnl_determinant(J.as_ref()), 0.0) << x;
    const double h = 1e-5;
    for (unsigned int j = 0; j < 3; ++j)
    {
      PointType forward = x;
      PointType backward = x;
      forward[j] += h;
      backward[j] -= h;
      const auto numeric = (transform->TransformPoint(forward) - transform->TransformPoint(backward)) / (2.0 * h);
      for (unsigned int i = 0; i < 3; ++i)
      {
        EXPECT_NEAR(numeric[i], J(i, j), 1e-6 * J.frobenius_norm()) << x << " (" << i << "," << j << ")";
      }
    }
  }
}

TEST(FoldoverFreeRBFTransform, InverseTransformUndoesTheMap)
{
  const auto transform = ComputedTransform(true);
  const auto inverseBase = transform->GetInverseTransform();
  ASSERT_NE(inverseBase, nullptr);
  const auto * inverse = dynamic_cast<const TransformType *>(inverseBase.GetPointer());
  ASSERT_NE(inverse, nullptr);
  EXPECT_TRUE(inverse->GetInverse());
  std::mt19937 random(33);
  std::uniform_real_distribution<double> position(-35.0, 35.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    PointType x;
    for (unsigned int d = 0; d < 3; ++d)
    {
      x[d] = position(random);
    }
    EXPECT_LT(inverse->TransformPoint(transform->TransformPoint(x)).EuclideanDistanceTo(x), 1e-8) << x;
    // The inverse's Jacobian at T(x) is the inverse of T's Jacobian at x.
    TransformType::JacobianPositionType forward;
    TransformType::JacobianPositionType backward;
    transform->ComputeJacobianWithRespectToPosition(x, forward);
    inverse->ComputeJacobianWithRespectToPosition(transform->TransformPoint(x), backward);
    const vnl_matrix<double> product = forward.as_matrix() * backward.as_matrix();
    vnl_matrix<double> identity(3, 3);
    identity.set_identity();
    EXPECT_LT((product - identity).frobenius_norm(), 1e-8);
  }
  // The inverse of the inverse is the forward map again.
  auto again = TransformType::New();
  ASSERT_TRUE(inverse->GetInverse(again));
  EXPECT_FALSE(again->GetInverse());
}

TEST(FoldoverFreeRBFTransform, HasNoParametersCloneAndPrint)
{
  const auto transform = ComputedTransform(false);
  EXPECT_EQ(transform->GetNumberOfParameters(), 0u);
  EXPECT_FALSE(transform->IsLinear());
  TransformType::ParametersType none(0);
  EXPECT_NO_THROW(transform->SetParameters(none));
  TransformType::ParametersType some(3);
  some.Fill(0.0);
  EXPECT_THROW(transform->SetParameters(some), itk::ExceptionObject);
  TransformType::JacobianType jacobian;
  transform->ComputeJacobianWithRespectToParameters(PointType(), jacobian);
  EXPECT_EQ(jacobian.rows(), 3u);
  EXPECT_EQ(jacobian.cols(), 0u);

  const auto clone = transform->Clone();
  PointType x;
  x[0] = 1.5, x[1] = -2.0, x[2] = 7.25;
  EXPECT_EQ(clone->TransformPoint(x), transform->TransformPoint(x));

  std::ostringstream printed;
  transform->Print(printed);
  EXPECT_NE(printed.str().find("Steps: " + std::to_string(transform->GetCompositeMap().GetNumberOfSteps())),
            std::string::npos)
    << printed.str();
  EXPECT_NE(printed.str().find("Kernel: biharmonic"), std::string::npos) << printed.str();
}

TEST(FoldoverFreeRBFTransform, RejectsBadLandmarksWithAnITKException)
{
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  MakeLandmarks(fixed, moving, false);
  auto transform = TransformType::New();
  transform->SetFixedLandmarks(PointSet(fixed));
  moving.pop_back();
  transform->SetMovingLandmarks(PointSet(moving));
  EXPECT_THROW(transform->ComputeTransform(), itk::ExceptionObject);

  fixed[1] = fixed[0];
  moving = fixed;
  transform->SetFixedLandmarks(PointSet(fixed));
  transform->SetMovingLandmarks(PointSet(moving));
  try
  {
    transform->ComputeTransform();
    FAIL() << "coincident landmarks accepted";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("coincide"), std::string::npos) << error.GetDescription();
  }
}

// The filter on a small synthetic image: the field it writes is the transform's displacement, re-applying the field
// through itk::DisplacementFieldTransform reproduces the warped image, nearest neighbour keeps labels.
TEST(FoldoverFreeLandmarkWarpImageFilter, FieldEqualsTransformAndReappliesThroughITK)
{
  using ImageType = itk::Image<float, 3>;
  auto image = foldfree::testing::FlippedAxesImage<ImageType>(40, { 1.8, 1.6, 1.7 }, { 34.0, 30.0, -33.0 });
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(float((index[0] / 5 + index[1] / 7 + index[2] / 3) % 6));
  }

  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  MakeLandmarks(fixed, moving, true);
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, double>;
  auto filter = FilterType::New();
  filter->SetMovingImage(image);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<ImageType, double>::New());
  filter->SetDefaultPixelValue(-1.0f);
  std::vector<float> progress;
  filter->AddObserver(itk::ProgressEvent(),
                      [&progress, &filter](const itk::EventObject &) { progress.push_back(filter->GetProgress()); });
  filter->Update();
  ASSERT_TRUE(filter->GetConverged());
  // ITK progress events: several, never decreasing, ending at 1.
  ASSERT_GT(progress.size(), 3u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  EXPECT_EQ(filter->GetFoldedVoxels(), 0u);
  EXPECT_GT(filter->GetMinimumJacobianDeterminant(), 0.0);

  const auto * transform = filter->GetTransform();
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    EXPECT_LT(transform->TransformPoint(fixed[k]).EuclideanDistanceTo(moving[k]), 1e-3 * 1.6) << k;
  }

  auto * field = filter->GetDisplacementField();
  auto * jacobian = filter->GetJacobianDeterminantImage();
  EXPECT_EQ(field->GetDirection(), image->GetDirection());
  EXPECT_EQ(jacobian->GetOrigin(), image->GetOrigin());
  using FieldTransformType = itk::DisplacementFieldTransform<double, 3>;
  auto fieldTransform = FieldTransformType::New();
  fieldTransform->SetDisplacementField(field);
  double largestDifference = 0.0;
  double largestJacobianDifference = 0.0;
  std::set<float> labels;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(filter->GetOutput(), image->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    PointType x;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    const PointType viaTransform = transform->TransformPoint(x);
    largestDifference =
      std::max(largestDifference, viaTransform.EuclideanDistanceTo(fieldTransform->TransformPoint(x)));
    TransformType::JacobianPositionType J;
    transform->ComputeJacobianWithRespectToPosition(x, J);
    const double det = vnl_determinant(J.as_ref());
    largestJacobianDifference =
      std::max(largestJacobianDifference, std::abs(det - jacobian->GetPixel(it.GetIndex())) / det);
    ASSERT_GT(jacobian->GetPixel(it.GetIndex()), 0.0) << it.GetIndex();
    labels.insert(it.Get());
    // output(x) = moving(T(x)): nearest neighbour of the moving image at the transformed point.
    ImageType::IndexType nearest;
    if (image->TransformPhysicalPointToIndex(viaTransform, nearest))
    {
      EXPECT_EQ(it.Get(), image->GetPixel(nearest)) << it.GetIndex();
    }
  }
  EXPECT_LT(largestDifference, 1e-9);
  EXPECT_LT(largestJacobianDifference, 1e-9);
  for (float label : labels)
  {
    EXPECT_TRUE(label == -1.0f || (label >= 0.0f && label <= 5.0f && label == std::round(label))) << label;
  }

  // The same transform drives itk::ResampleImageFilter to the same image.
  using ResampleType = itk::ResampleImageFilter<ImageType, ImageType>;
  auto resample = ResampleType::New();
  resample->SetInput(image);
  resample->SetTransform(transform);
  resample->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<ImageType, double>::New());
  resample->SetDefaultPixelValue(-1.0f);
  resample->SetUseReferenceImage(true);
  resample->SetReferenceImage(image);
  resample->Update();
  std::size_t differing = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(resample->GetOutput(), image->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    differing += it.Get() != filter->GetOutput()->GetPixel(it.GetIndex());
  }
  // Nearest-neighbour ties at exactly half-voxel positions may round either way through 1e-12 differences.
  EXPECT_LE(differing, 5u);
}

TEST(FoldoverFreeLandmarkWarpImageFilter, RejectsLandmarksOutsideTheImage)
{
  using ImageType = itk::Image<float, 3>;
  auto image = ImageType::New();
  ImageType::SizeType size;
  size.Fill(20);
  image->SetRegions(size);
  image->Allocate(true);
  std::vector<PointType> fixed(5);
  for (int k = 0; k < 5; ++k)
  {
    fixed[k][0] = 2.0 + 3.0 * k, fixed[k][1] = 5.0 + (k % 2) * 6.0, fixed[k][2] = 4.0 + (k / 2) * 5.0;
  }
  std::vector<PointType> moving = fixed;
  moving[3][0] = -40.0;
  auto filter = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType>::New();
  filter->SetMovingImage(image);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  try
  {
    filter->Update();
    FAIL() << "landmark outside the image accepted";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("moving landmark 4"), std::string::npos)
      << error.GetDescription();
  }
}

// The step limiter's criterion (Core, on sample positions) and itk::DisplacementFieldJacobianAnalysis (on a
// field) are written independently; on rough random fields with Colin27's direction they must count the same
// digitally folded voxels.
TEST(DigitalDiffeomorphismCriterion, CoreAndITKAnalysisAgree)
{
  using FieldType = itk::Image<itk::Vector<double, 3>, 3>;
  auto field = FieldType::New();
  FieldType::SizeType size;
  size[0] = 14, size[1] = 11, size[2] = 9;
  field->SetRegions(size);
  FieldType::SpacingType spacing;
  spacing[0] = 0.9, spacing[1] = 1.1, spacing[2] = 1.3;
  field->SetSpacing(spacing);
  FieldType::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = -1.0;
  direction(1, 1) = -1.0;
  field->SetDirection(direction);
  field->Allocate();
  std::mt19937 random(34);
  for (double amplitude : { 0.1, 0.3, 0.5 })
  {
    std::uniform_real_distribution<double> noise(-amplitude, amplitude);
    foldfree::PointMatrix<3> positions(static_cast<Eigen::Index>(field->GetLargestPossibleRegion().GetNumberOfPixels()),
                                       3);
    for (itk::ImageRegionIteratorWithIndex<FieldType> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      FieldType::PixelType u;
      PointType x;
      field->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      const auto offset = static_cast<Eigen::Index>(field->ComputeOffset(it.GetIndex()));
      for (unsigned int d = 0; d < 3; ++d)
      {
        u[d] = noise(random);
        positions(offset, d) = x[d] + u[d];
      }
      it.Set(u);
    }
    field->Modified();
    auto analysis = itk::DisplacementFieldJacobianAnalysis<FieldType>::New();
    analysis->SetDisplacementField(field);
    analysis->Update();
    foldfree::SampleGrid<3> grid;
    grid.Size = { 14, 11, 9 };
    grid.OrientationSign = 1.0; // det diag(-1, -1, 1) = +1
    const Eigen::Index core = foldfree::CountDigitallyFoldedVoxels<3>(grid, positions);
    EXPECT_EQ(core, Eigen::Index(analysis->GetDigitalDiffeomorphismFoldedVoxels())) << "amplitude " << amplitude;
    if (amplitude > 0.4)
    {
      EXPECT_GT(core, 0);
    }
  }
}

TEST(FoldoverFreeLandmarkWarpImageFilter, ExplicitOutputGridAndReferenceImage)
{
  using ImageType = itk::Image<float, 3>;
  auto moving = ImageType::New();
  ImageType::SizeType size;
  size.Fill(30);
  moving->SetRegions(size);
  ImageType::PointType origin;
  origin.Fill(-40.0);
  moving->SetOrigin(origin);
  ImageType::SpacingType spacing;
  spacing.Fill(80.0 / 29.0);
  moving->SetSpacing(spacing);
  moving->Allocate(true);
  std::vector<PointType> fixed;
  std::vector<PointType> target;
  MakeLandmarks(fixed, target, false);

  // An explicit grid: 25 x 20 x 15 voxels of 3 mm, identity direction.
  auto filter = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType>::New();
  filter->SetMovingImage(moving);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(target);
  ImageType::SizeType outputSize;
  outputSize[0] = 25, outputSize[1] = 22, outputSize[2] = 23;
  ImageType::SpacingType outputSpacing;
  outputSpacing.Fill(3.0);
  ImageType::PointType outputOrigin;
  outputOrigin.Fill(-33.0);
  filter->SetOutputSize(outputSize);
  filter->SetOutputSpacing(outputSpacing);
  filter->SetOutputOrigin(outputOrigin);
  filter->Update();
  for (const itk::ImageBase<3> * output : std::initializer_list<const itk::ImageBase<3> *>{
         filter->GetOutput(), filter->GetDisplacementField(), filter->GetJacobianDeterminantImage() })
  {
    EXPECT_EQ(output->GetLargestPossibleRegion().GetSize(), outputSize);
    EXPECT_EQ(output->GetSpacing(), outputSpacing);
    EXPECT_EQ(output->GetOrigin(), outputOrigin);
  }
  EXPECT_TRUE(filter->GetConverged());
  EXPECT_EQ(filter->GetFoldedVoxels(), 0u);

  // A reference image takes precedence over the explicit grid.
  auto reference = ImageType::New();
  ImageType::SizeType referenceSize;
  referenceSize.Fill(18);
  reference->SetRegions(referenceSize);
  reference->SetOrigin(origin);
  ImageType::SpacingType referenceSpacing;
  referenceSpacing.Fill(80.0 / 17.0);
  reference->SetSpacing(referenceSpacing);
  filter->SetReferenceImage(reference);
  filter->UseReferenceImageOn();
  filter->Update();
  EXPECT_EQ(filter->GetOutput()->GetLargestPossibleRegion().GetSize(), referenceSize);
  EXPECT_EQ(filter->GetDisplacementField()->GetSpacing(), referenceSpacing);
}
