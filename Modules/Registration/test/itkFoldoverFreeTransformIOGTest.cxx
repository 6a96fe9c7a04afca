// Solve once, apply anywhere: the map through ITK's transform files (.h5, .tfm, .txt), through stock ITK filters in
// streamed pieces, and with ITK's work units reaching the solve's threads.
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkFoldoverFreeRBFTransform.h"
#include "itkFoldoverFreeTransformFactory.h"
#include "itkTransformJacobianDeterminantImageSource.h"

#include "ffCompositeMapParameters.h"
#include "ffInputError.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkStreamingImageFilter.h"
#include "itkTransformFileReader.h"
#include "itkTransformFileWriter.h"
#include "itkTransformToDisplacementFieldFilter.h"

#include "ffTestImages.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <dirent.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

namespace
{
constexpr unsigned int Dimension = 3;
using TransformType = itk::FoldoverFreeRBFTransform<double, Dimension>;
using PointType = TransformType::InputPointType;
using ImageType = itk::Image<float, Dimension>;

// A 36^3 image of 2 mm voxels whose axes are flipped (direction not the identity), with blocks of intensity.
ImageType::Pointer
MovingImage()
{
  auto image = foldfree::testing::FlippedAxesImage<ImageType>(36, { 2.0, 1.8, 2.1 }, { 36.0, 32.0, -37.0 });
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(float((index[0] / 4 + index[1] / 5 + index[2] / 3) % 7) + 0.25f * float(index[0] % 3));
  }
  return image;
}

void
Landmarks(std::vector<PointType> & fixed, std::vector<PointType> & moving)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> position(-22.0, 22.0);
  std::uniform_real_distribution<double> displacement(-5.0, 5.0);
  for (int k = 0; k < 8; ++k)
  {
    PointType p;
    PointType q;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      p[d] = position(random);
      q[d] = p[d] + displacement(random);
    }
    fixed.push_back(p);
    moving.push_back(q);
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

TransformType::Pointer
UnsolvedTransform(const ImageType * grid)
{
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  Landmarks(fixed, moving);
  auto transform = TransformType::New();
  transform->SetFixedLandmarks(PointSet(fixed));
  transform->SetMovingLandmarks(PointSet(moving));
  transform->SetKernel({ foldfree::KernelType::Gaussian, 25.0 });
  transform->SetTolerance(1e-4);
  transform->SetCertifiedDomainFromImage(grid);
  return transform;
}

// Solved once for the suite (a certified solve takes seconds); tests get clones.
TransformType::Pointer
SolvedTransform()
{
  static TransformType::Pointer solved;
  if (solved.IsNull())
  {
    const auto image = MovingImage();
    solved = UnsolvedTransform(image);
    solved->ComputeTransform();
  }
  TransformType::Pointer clone = solved->Clone();
  return clone;
}

std::vector<PointType>
RandomPoints(std::size_t count, double halfWidth)
{
  std::mt19937 random(2026);
  std::uniform_real_distribution<double> coordinate(-halfWidth, halfWidth);
  std::vector<PointType> points(count);
  for (auto & point : points)
  {
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      point[d] = coordinate(random);
    }
  }
  return points;
}

std::vector<PointType>
VoxelCentres(const ImageType * image)
{
  std::vector<PointType> points;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    PointType point;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    points.push_back(point);
  }
  return points;
}

std::string
OutputPath(const std::string & name)
{
  return std::string(FOLDFREE_TEST_OUTPUT_DIR) + "/TransformIO_" + name;
}

template <typename TImage>
void
ExpectIdentical(const TImage * a, const TImage * b, const std::string & what)
{
  ASSERT_EQ(a->GetBufferedRegion(), b->GetBufferedRegion()) << what;
  itk::ImageRegionConstIterator<TImage> itA(a, a->GetBufferedRegion());
  itk::ImageRegionConstIterator<TImage> itB(b, b->GetBufferedRegion());
  std::size_t different = 0;
  for (; !itA.IsAtEnd(); ++itA, ++itB)
  {
    different += !(itA.Get() == itB.Get());
  }
  EXPECT_EQ(different, 0u) << what;
}

// CPU ticks (user + system) of every thread of this process, by thread id.
std::map<std::string, long>
ThreadTicks()
{
  std::map<std::string, long> ticks;
  DIR * tasks = opendir("/proc/self/task");
  if (tasks == nullptr)
  {
    return ticks;
  }
  while (const dirent * entry = readdir(tasks))
  {
    const std::string id = entry->d_name;
    if (id == "." || id == "..")
    {
      continue;
    }
    std::ifstream stat("/proc/self/task/" + id + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    // Fields after the command name (which may hold spaces) in parentheses: utime and stime are fields 14 and 15.
    const auto close = text.rfind(')');
    if (close == std::string::npos)
    {
      continue;
    }
    std::istringstream rest(text.substr(close + 2));
    std::string field;
    long utime = 0;
    long stime = 0;
    for (int k = 3; k <= 15 && rest >> field; ++k)
    {
      if (k == 14)
      {
        utime = std::stol(field);
      }
      if (k == 15)
      {
        stime = std::stol(field);
      }
    }
    ticks[id] = utime + stime;
  }
  closedir(tasks);
  return ticks;
}

// Threads that used at least `minimumTicks` of CPU while `work` ran.
template <typename TWork>
std::size_t
BusyThreads(TWork && work, long minimumTicks)
{
  // Let worker threads of earlier parallel work stop spinning before the count starts.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto before = ThreadTicks();
  work();
  const auto after = ThreadTicks();
  std::size_t busy = 0;
  for (const auto & [id, ticks] : after)
  {
    const auto found = before.find(id);
    busy += (ticks - (found == before.end() ? 0 : found->second)) >= minimumTicks;
  }
  return busy;
}
} // namespace

TEST(CompositeMapParameters, RoundTripIsBitExactAndEveryCutOrDamageIsRefused)
{
  const auto transform = SolvedTransform();
  const auto & map = transform->GetCompositeMap();
  ASSERT_GT(map.GetNumberOfSteps(), 0u);
  const std::vector<double> parameters = foldfree::CompositeMapToParameters<Dimension>(map, false, 1e-10);
  foldfree::CompositeMapParameterFlags flags;
  const auto read = foldfree::ParametersToCompositeMap<Dimension>(parameters.data(), parameters.size(), &flags);
  EXPECT_FALSE(flags.Inverse);
  EXPECT_EQ(flags.InverseTolerance, 1e-10);
  ASSERT_EQ(read.GetNumberOfSteps(), map.GetNumberOfSteps());
  EXPECT_TRUE(read.GetCertificate().Enabled);
  EXPECT_EQ(read.GetCertificate().DomainLower, map.GetCertificate().DomainLower);
  for (const PointType & point : RandomPoints(2000, 40.0))
  {
    const foldfree::VectorType<Dimension> x(point[0], point[1], point[2]);
    EXPECT_EQ((read.TransformPoint(x) - map.TransformPoint(x)).cwiseAbs().maxCoeff(), 0.0);
  }
  // Every shorter array, and the array with one value more, is refused with the element named; never a crash.
  for (std::size_t size = 0; size <= parameters.size() + 1; ++size)
  {
    if (size == parameters.size())
    {
      continue;
    }
    std::vector<double> cut(parameters.begin(), parameters.begin() + std::min(size, parameters.size()));
    cut.resize(size, 0.0);
    try
    {
      foldfree::ParametersToCompositeMap<Dimension>(cut.data(), cut.size());
      ADD_FAILURE() << "an array of " << size << " values was accepted";
    }
    catch (const foldfree::InputError & error)
    {
      EXPECT_EQ(std::string(error.what()).rfind("FixedParameters[", 0), 0u) << error.what();
    }
  }
  // Damaged values: NaN anywhere, a negative count, a step length of 2, a 2-D array read as 3-D.
  const auto refuses = [](std::vector<double> damaged, const std::string & expected)
  {
    try
    {
      foldfree::ParametersToCompositeMap<Dimension>(damaged.data(), damaged.size());
      ADD_FAILURE() << "accepted; expected: " << expected;
    }
    catch (const foldfree::InputError & error)
    {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
  };
  for (std::size_t k = 0; k < parameters.size(); k += 7)
  {
    std::vector<double> damaged = parameters;
    damaged[k] = std::nan("");
    refuses(damaged, "FixedParameters[" + std::to_string(k) + "]");
  }
  std::vector<double> damaged = parameters;
  damaged[4] = -1.0;
  refuses(damaged, "number of steps");
  damaged = parameters;
  damaged[7] = 2.0;
  refuses(damaged, "step 1 step length");
  damaged = parameters;
  damaged[1] = 2.0;
  refuses(damaged, "dimension");
  damaged = parameters;
  damaged[8] = 1e300;
  refuses(damaged, "number of centres");
}

TEST(FoldoverFreeRBFTransformFile, RoundTripsThroughITKTransformFilesBitExactly)
{
  itk::RegisterFoldoverFreeTransforms();
  const auto transform = SolvedTransform();
  const auto image = MovingImage();
  const auto centres = VoxelCentres(image);
  const auto random = RandomPoints(10000, 45.0);
  for (const std::string extension : { ".h5", ".tfm", ".txt" })
  {
    const std::string path = OutputPath("solved" + extension);
    auto writer = itk::TransformFileWriterTemplate<double>::New();
    writer->SetInput(transform);
    writer->SetFileName(path);
    ASSERT_NO_THROW(writer->Update()) << extension;
    auto reader = itk::TransformFileReaderTemplate<double>::New();
    reader->SetFileName(path);
    ASSERT_NO_THROW(reader->Update()) << extension;
    ASSERT_EQ(reader->GetTransformList()->size(), 1u);
    const auto * read = dynamic_cast<const TransformType *>(reader->GetTransformList()->front().GetPointer());
    ASSERT_NE(read, nullptr) << reader->GetTransformList()->front()->GetNameOfClass();
    EXPECT_EQ(read->GetFixedParameters(), transform->GetFixedParameters()) << extension;
    double largest = 0.0;
    for (const auto * points : { &centres, &random })
    {
      for (const PointType & point : *points)
      {
        largest = std::max(largest, read->TransformPoint(point).EuclideanDistanceTo(transform->TransformPoint(point)));
      }
    }
    EXPECT_EQ(largest, 0.0) << extension << ": " << centres.size() << " voxel centres and 10^4 random points";
    EXPECT_TRUE(read->GetCertificate().Enabled) << extension;
  }
  // The inverse is saved as the inverse.
  const auto inverse = transform->GetInverseTransform();
  ASSERT_NE(inverse.GetPointer(), nullptr);
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetInput(inverse);
  writer->SetFileName(OutputPath("inverse.h5"));
  writer->Update();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(OutputPath("inverse.h5"));
  reader->Update();
  const auto * readInverse = dynamic_cast<const TransformType *>(reader->GetTransformList()->front().GetPointer());
  ASSERT_NE(readInverse, nullptr);
  EXPECT_TRUE(readInverse->GetInverse());
  for (std::size_t k = 0; k < 200; ++k)
  {
    const PointType & x = random[k];
    EXPECT_EQ(readInverse->TransformPoint(x).EuclideanDistanceTo(inverse->TransformPoint(x)), 0.0);
    EXPECT_LT(readInverse->TransformPoint(transform->TransformPoint(x)).EuclideanDistanceTo(x), 1e-8);
  }
}

TEST(FoldoverFreeRBFTransformFile, DamagedFixedParametersInATextFileAreRefusedNamingTheElement)
{
  itk::RegisterFoldoverFreeTransforms();
  const std::string path = OutputPath("damaged.tfm");
  {
    std::ofstream out(path);
    out << "#Insight Transform File V1.0\n#Transform 0\nTransform: FoldoverFreeRBFTransform_double_3_3\n"
        << "Parameters: \nFixedParameters: 1 3 0 1e-10 4 2 25 0.5\n";
  }
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path);
  try
  {
    reader->Update();
    FAIL() << "a cut map was read";
  }
  catch (const itk::ExceptionObject & error)
  {
    const std::string message = error.GetDescription();
    EXPECT_NE(message.find("FixedParameters["), std::string::npos) << message;
    EXPECT_NE(message.find("FixedParameters[4] (number of steps): a count of 4 does not fit"), std::string::npos)
      << message;
  }
}

TEST(FoldoverFreeRBFTransformStreaming, StockFiltersGiveIdenticalPiecesWith1And8And27Divisions)
{
  const auto transform = SolvedTransform();
  const auto image = MovingImage();
  using ResampleType = itk::ResampleImageFilter<ImageType, ImageType, double, double>;
  using FieldType = itk::Image<itk::Vector<double, Dimension>, Dimension>;
  using FieldSourceType = itk::TransformToDisplacementFieldFilter<FieldType, double>;
  using JacobianSourceType = itk::TransformJacobianDeterminantImageSource<ImageType, double>;
  std::vector<ImageType::Pointer> warped;
  std::vector<FieldType::Pointer> fields;
  std::vector<ImageType::Pointer> jacobians;
  for (unsigned int divisions : { 1u, 8u, 27u })
  {
    auto resample = ResampleType::New();
    resample->SetInput(image);
    resample->SetTransform(transform);
    resample->SetOutputParametersFromImage(image);
    auto streamer = itk::StreamingImageFilter<ImageType, ImageType>::New();
    streamer->SetInput(resample->GetOutput());
    streamer->SetNumberOfStreamDivisions(divisions);
    streamer->Update();
    warped.push_back(streamer->GetOutput());

    auto fieldSource = FieldSourceType::New();
    fieldSource->SetTransform(transform);
    fieldSource->SetReferenceImage(image);
    fieldSource->UseReferenceImageOn();
    auto fieldStreamer = itk::StreamingImageFilter<FieldType, FieldType>::New();
    fieldStreamer->SetInput(fieldSource->GetOutput());
    fieldStreamer->SetNumberOfStreamDivisions(divisions);
    fieldStreamer->Update();
    fields.push_back(fieldStreamer->GetOutput());

    auto jacobianSource = JacobianSourceType::New();
    jacobianSource->SetTransform(transform);
    jacobianSource->SetOutputParametersFromImage(image);
    auto jacobianStreamer = itk::StreamingImageFilter<ImageType, ImageType>::New();
    jacobianStreamer->SetInput(jacobianSource->GetOutput());
    jacobianStreamer->SetNumberOfStreamDivisions(divisions);
    jacobianStreamer->Update();
    jacobians.push_back(jacobianStreamer->GetOutput());
  }
  for (std::size_t k = 1; k < warped.size(); ++k)
  {
    ExpectIdentical<ImageType>(warped[0], warped[k], "resampled, piece set " + std::to_string(k));
    ExpectIdentical<FieldType>(fields[0], fields[k], "field, piece set " + std::to_string(k));
    ExpectIdentical<ImageType>(jacobians[0], jacobians[k], "det J, piece set " + std::to_string(k));
  }
  // The analytic det J agrees with the generic route (ComputeJacobianWithRespectToPosition) and is positive.
  TransformType::JacobianPositionType jacobian;
  std::size_t positive = 0;
  std::size_t voxels = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(jacobians[0], jacobians[0]->GetBufferedRegion());
       !it.IsAtEnd();
       ++it, ++voxels)
  {
    positive += it.Get() > 0.0f;
    if (voxels % 97 == 0)
    {
      PointType point;
      jacobians[0]->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      transform->ComputeJacobianWithRespectToPosition(point, jacobian);
      EXPECT_NEAR(it.Get(), vnl_det(jacobian), 1e-5 * std::abs(vnl_det(jacobian)));
    }
  }
  EXPECT_EQ(positive, voxels);

  // The field of the det J pass (ComputeDisplacementFieldOn, the block form of the map) is
  // TransformToDisplacementFieldFilter's (TransformPoint per voxel) to rounding.
  using BothSourceType = itk::TransformJacobianDeterminantImageSource<ImageType, double, FieldType>;
  auto both = BothSourceType::New();
  both->SetTransform(transform);
  both->SetOutputParametersFromImage(image);
  both->ComputeDisplacementFieldOn();
  both->Update();
  ExpectIdentical<ImageType>(jacobians[0], both->GetOutput(), "det J with the field");
  double largest = 0.0;
  itk::ImageRegionConstIterator<FieldType> a(both->GetDisplacementField(), fields[0]->GetBufferedRegion());
  itk::ImageRegionConstIterator<FieldType> b(fields[0], fields[0]->GetBufferedRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    largest = std::max(largest, (a.Get() - b.Get()).GetNorm());
  }
  EXPECT_LT(largest, 1e-10);
}

TEST(FoldoverFreeLandmarkWarpImageFilterStreaming, SolvesOnceAndStreamsPiecesIdenticalToOneRun)
{
  const auto image = MovingImage();
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  Landmarks(fixed, moving);
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, double>;
  const auto makeFilter = [&]
  {
    auto made = FilterType::New();
    made->SetMovingImage(image);
    made->SetFixedLandmarks(fixed);
    made->SetMovingLandmarks(moving);
    made->SetKernel({ foldfree::KernelType::Gaussian, 25.0 });
    made->RepairDigitalFoldsOff();
    return made;
  };
  std::vector<ImageType::Pointer> warped;
  FilterType::Pointer filter;
  for (unsigned int divisions : { 1u, 8u, 27u })
  {
    filter = makeFilter();
    std::size_t iterationEvents = 0;
    std::size_t lastIteration = 0;
    const FilterType * observed = filter;
    filter->AddObserver(itk::IterationEvent(),
                        [&](const itk::EventObject &)
                        {
                          ++iterationEvents;
                          lastIteration = observed->GetCurrentIteration().Iteration;
                        });
    auto streamer = itk::StreamingImageFilter<ImageType, ImageType>::New();
    streamer->SetInput(filter->GetOutput());
    streamer->SetNumberOfStreamDivisions(divisions);
    streamer->Update();
    warped.push_back(streamer->GetOutput());
    ASSERT_TRUE(filter->GetConverged());
    // One solve for all pieces: one IterationEvent per step of it.
    EXPECT_EQ(iterationEvents, filter->GetIterations().size()) << divisions << " pieces";
    EXPECT_EQ(lastIteration, filter->GetIterations().back().Iteration);
    // The last piece was smaller than the grid: the filter honoured the requested region.
    if (divisions > 1)
    {
      EXPECT_LT(filter->GetOutput()->GetBufferedRegion().GetNumberOfPixels(),
                image->GetLargestPossibleRegion().GetNumberOfPixels());
      EXPECT_FALSE(filter->GetWrittenFieldMeasured());
    }
    else
    {
      EXPECT_TRUE(filter->GetWrittenFieldMeasured());
    }
  }
  ExpectIdentical<ImageType>(warped[0], warped[1], "8 pieces");
  ExpectIdentical<ImageType>(warped[0], warped[2], "27 pieces");

  // The same as stock ITK with the filter's transform.
  auto resample = itk::ResampleImageFilter<ImageType, ImageType, double, double>::New();
  resample->SetInput(image);
  resample->SetTransform(filter->GetTransform());
  resample->SetOutputParametersFromImage(image);
  resample->Update();
  ExpectIdentical<ImageType>(warped[0], resample->GetOutput(), "ResampleImageFilter with GetTransform()");

  // With the repair on (the default) the filter needs the whole grid, and says so by computing it.
  filter = makeFilter();
  filter->RepairDigitalFoldsOn();
  auto streamer = itk::StreamingImageFilter<ImageType, ImageType>::New();
  streamer->SetInput(filter->GetOutput());
  streamer->SetNumberOfStreamDivisions(8);
  streamer->Update();
  EXPECT_EQ(filter->GetOutput()->GetBufferedRegion(), image->GetLargestPossibleRegion());
  EXPECT_TRUE(filter->GetWrittenFieldMeasured());
  EXPECT_EQ(filter->GetCentralDifferenceFoldedVoxels(), 0u);
  ExpectIdentical<ImageType>(warped[0], streamer->GetOutput(), "whole grid with the repair on");
}

TEST(FoldoverFreeRBFTransformThreads, OneWorkUnitGivesTheSameMapOnOneThread)
{
  const auto image = MovingImage();
  auto single = UnsolvedTransform(image);
  single->SetNumberOfWorkUnits(1);
  EXPECT_EQ(single->GetNumberOfWorkUnits(), 1u);
  const std::size_t singleBusy = BusyThreads([&] { single->ComputeTransform(); }, 2);
  EXPECT_EQ(singleBusy, 1u) << "threads that used CPU during a solve with one work unit";

  const auto all = SolvedTransform();
  EXPECT_EQ(single->GetFixedParameters(), all->GetFixedParameters()) << "the map depends on the number of threads";

  if (std::thread::hardware_concurrency() >= 2 && itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads() >= 2)
  {
    auto parallel = UnsolvedTransform(image);
    const std::size_t parallelBusy = BusyThreads([&] { parallel->ComputeTransform(); }, 2);
    EXPECT_GE(parallelBusy, 2u) << "with " << parallel->GetNumberOfWorkUnits() << " work units";
  }

  // The filter passes its work units to the solve and to ITK's resampling.
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  Landmarks(fixed, moving);
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, double>;
  auto filter = FilterType::New();
  filter->SetMovingImage(image);
  filter->SetFixedLandmarks(fixed);
  filter->SetMovingLandmarks(moving);
  filter->SetKernel({ foldfree::KernelType::Gaussian, 25.0 });
  filter->SetTolerance(1e-4);
  filter->SetNumberOfWorkUnits(1);
  const std::size_t filterBusy = BusyThreads([&] { filter->Update(); }, 2);
  EXPECT_EQ(filterBusy, 1u) << "threads that used CPU during the filter's Update() with one work unit";
}

TEST(FoldoverFreeRBFTransformIdioms, SettersClampAndFeedTheOptionsAndPrintSelfNamesThem)
{
  auto transform = TransformType::New();
  transform->SetSafetyFactor(1.5);
  EXPECT_LT(transform->GetSafetyFactor(), 1.0);
  transform->SetMaximumNumberOfIterations(0);
  EXPECT_EQ(transform->GetMaximumNumberOfIterations(), 1u);
  transform->SetMaximumDistortion(0.5);
  EXPECT_EQ(transform->GetMaximumDistortion(), 1.0);
  transform->SetSafetyFactor(0.5);
  transform->SetTolerance(0.01);
  transform->RerouteCrossingPathsOff();
  transform->CertifyOff();
  const auto options = transform->GetOptions();
  EXPECT_EQ(options.SafetyFactor, 0.5);
  EXPECT_EQ(options.Tolerance, 0.01);
  EXPECT_FALSE(options.RerouteCrossingPaths);
  EXPECT_FALSE(options.Certificate.Enabled);
  std::ostringstream printed;
  transform->Print(printed);
  for (const char * name : { "SafetyFactor: 0.5",
                             "Tolerance: 0.01",
                             "RerouteCrossingPaths: Off",
                             "Certify: Off",
                             "NumberOfWorkUnits: ",
                             "FixedLandmarks: 0 points",
                             "MaximumNumberOfIterations: 1" })
  {
    EXPECT_NE(printed.str().find(name), std::string::npos) << name << "\n" << printed.str();
  }
  // The deprecated spellings still work.
  auto points = PointSet({ PointType() });
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  transform->SetSourceLandmarks(points);
  EXPECT_EQ(transform->GetSourceLandmarks(), points.GetPointer());
#pragma GCC diagnostic pop
  EXPECT_EQ(transform->GetFixedLandmarks(), points.GetPointer());
}
