// A warp of a volume larger than a dense warp could hold: a synthetic N^3 uint8 volume warped by a solved
// FoldoverFreeRBFTransform (or, for the peer, ITK's thin-plate spline on the same landmarks) through stock
// itk::ResampleImageFilter into a streaming itk::ImageFileWriter (.mha), D pieces. Reports the peak resident memory,
// the times and the machine's state as JSON; run each method in its own process, the peak is per process.
//
//   ffStreamingWarpBenchmark [--side N] [--divisions D] [--method foldfree|itk-tps] [--output FILE.mha] [--threads T]
//   ffStreamingWarpBenchmark --smoke    (side 64: the streamed file equals one unstreamed resampling, voxel for voxel)
//
// Exit 0 on success, 1 when a check fails, 2 on bad arguments.
#include "itkFoldoverFreeRBFTransform.h"

#include "ffBenchmarkSupport.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include "itkResampleImageFilter.h"
#include "itkThinPlateSplineKernelTransform.h"

#include <nlohmann/json.hpp>

#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace
{
constexpr unsigned int Dimension = 3;
using ImageType = itk::Image<unsigned char, Dimension>;
using PointType = ImageType::PointType;
using Clock = std::chrono::steady_clock;

double
Seconds(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// 1 mm voxels centred on the origin; a pattern of blocks, so that the warped file is not all one value.
ImageType::Pointer
SyntheticVolume(itk::SizeValueType side)
{
  auto image = ImageType::New();
  ImageType::SizeType size;
  size.Fill(side);
  image->SetRegions(size);
  PointType origin;
  origin.Fill(-0.5 * double(side - 1));
  image->SetOrigin(origin);
  image->Allocate();
  const itk::SizeValueType block = std::max<itk::SizeValueType>(side / 16, 1);
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(static_cast<unsigned char>(25 * ((index[0] / block + index[1] / block + index[2] / block) % 10) +
                                      (index[0] % 5)));
  }
  return image;
}

// Ten landmarks inside the middle half of the volume, moved by up to 4% of the side, plus two that swap places a
// tenth of the side apart (where ITK's thin-plate spline folds).
void
Landmarks(double side, std::vector<PointType> & fixed, std::vector<PointType> & moving)
{
  std::mt19937 random(18);
  std::uniform_real_distribution<double> position(-0.25 * side, 0.25 * side);
  std::uniform_real_distribution<double> displacement(-0.04 * side, 0.04 * side);
  for (int k = 0; k < 10; ++k)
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
  PointType a;
  PointType b;
  a.Fill(0.0);
  b.Fill(0.0);
  a[0] = -0.05 * side;
  b[0] = 0.05 * side;
  a[1] = b[1] = 0.3 * side;
  fixed.push_back(a);
  moving.push_back(b);
  fixed.push_back(b);
  moving.push_back(a);
}

using TransformBaseType = itk::Transform<double, Dimension, Dimension>;

TransformBaseType::Pointer
SolvedFoldoverFree(const ImageType * image,
                   const std::vector<PointType> & fixed,
                   const std::vector<PointType> & moving,
                   nlohmann::json & report)
{
  using TransformType = itk::FoldoverFreeRBFTransform<double, Dimension>;
  const auto pointSet = [](const std::vector<PointType> & points)
  {
    auto set = TransformType::PointSetType::New();
    auto container = TransformType::PointSetType::PointsContainer::New();
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      container->InsertElement(k, points[k]);
    }
    set->SetPoints(container);
    return set;
  };
  auto transform = TransformType::New();
  transform->SetFixedLandmarks(pointSet(fixed));
  transform->SetMovingLandmarks(pointSet(moving));
  transform->SetKernel({ foldfree::KernelType::Gaussian, 0.15 * double(image->GetLargestPossibleRegion().GetSize(0)) });
  transform->SetCertifiedDomainFromImage(image);
  const auto start = Clock::now();
  transform->ComputeTransform();
  report["solve_seconds"] = Seconds(start);
  report["converged"] = transform->GetConverged();
  report["iterations"] = transform->GetIterations().size();
  report["residual_mm"] = transform->GetResidual();
  report["certified_singular_value_lower"] = transform->GetCertificate().SingularValueLower;
  TransformBaseType::Pointer base = transform.GetPointer();
  return base;
}

TransformBaseType::Pointer
SolvedThinPlateSpline(const std::vector<PointType> & fixed,
                      const std::vector<PointType> & moving,
                      nlohmann::json & report)
{
  using TransformType = itk::ThinPlateSplineKernelTransform<double, Dimension>;
  auto transform = TransformType::New();
  auto source = TransformType::PointSetType::New();
  auto target = TransformType::PointSetType::New();
  auto sourcePoints = TransformType::PointSetType::PointsContainer::New();
  auto targetPoints = TransformType::PointSetType::PointsContainer::New();
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    sourcePoints->InsertElement(k, fixed[k]);
    targetPoints->InsertElement(k, moving[k]);
  }
  source->SetPoints(sourcePoints);
  target->SetPoints(targetPoints);
  transform->SetSourceLandmarks(source);
  transform->SetTargetLandmarks(target);
  const auto start = Clock::now();
  transform->ComputeWMatrix();
  report["solve_seconds"] = Seconds(start);
  TransformBaseType::Pointer base = transform.GetPointer();
  return base;
}

ImageType::Pointer
ReadVolume(const std::string & path)
{
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->Update();
  return reader->GetOutput();
}
} // namespace

int
main(int argc, char * argv[])
{
  itk::SizeValueType side = 1024;
  unsigned int divisions = 64;
  std::string method = "foldfree";
  std::string output;
  unsigned int threads = 0;
  bool smoke = false;
  for (int k = 1; k < argc; ++k)
  {
    const std::string argument = argv[k];
    const auto value = [&]() -> std::string
    {
      if (k + 1 >= argc)
      {
        std::cerr << "ffStreamingWarpBenchmark: " << argument << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    try
    {
      if (argument == "--side")
      {
        side = std::stoul(value());
      }
      else if (argument == "--divisions")
      {
        divisions = unsigned(std::stoul(value()));
      }
      else if (argument == "--method")
      {
        method = value();
      }
      else if (argument == "--output")
      {
        output = value();
      }
      else if (argument == "--threads")
      {
        threads = unsigned(std::stoul(value()));
      }
      else if (argument == "--smoke")
      {
        smoke = true;
        side = 64;
        divisions = 8;
      }
      else
      {
        std::cerr << "ffStreamingWarpBenchmark: unknown argument " << argument << "\n";
        return 2;
      }
    }
    catch (const std::exception &)
    {
      std::cerr << "ffStreamingWarpBenchmark: " << argument << " needs a positive whole number\n";
      return 2;
    }
  }
  if (side < 16 || divisions < 1 || (method != "foldfree" && method != "itk-tps"))
  {
    std::cerr << "ffStreamingWarpBenchmark: --side >= 16, --divisions >= 1, --method foldfree or itk-tps\n";
    return 2;
  }
  std::unique_ptr<tbb::global_control> parallelism;
  if (threads > 0)
  {
    parallelism = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  }
  const bool temporaryOutput = output.empty();
  if (temporaryOutput)
  {
    output =
      (std::filesystem::temp_directory_path() / ("ffStreamingWarpBenchmark-" + std::to_string(::getpid()) + ".mha"))
        .string();
  }

  nlohmann::json report;
  report["method"] = method;
  report["side"] = side;
  report["voxels"] = double(side) * double(side) * double(side);
  report["divisions"] = divisions;
  report["threads"] = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["load_average_before"] = foldfree::benchmark::LoadAverage();
  const double baseline = foldfree::benchmark::PeakRSSMegabytes();
  report["peak_rss_mb_at_start"] = baseline;

  auto start = Clock::now();
  const auto image = SyntheticVolume(side);
  report["make_input_seconds"] = Seconds(start);
  report["input_mb"] = double(image->GetLargestPossibleRegion().GetNumberOfPixels()) / (1024.0 * 1024.0);
  std::vector<PointType> fixed;
  std::vector<PointType> moving;
  Landmarks(double(side), fixed, moving);
  report["landmark_pairs"] = fixed.size();
  const auto transform = method == "foldfree" ? SolvedFoldoverFree(image, fixed, moving, report)
                                              : SolvedThinPlateSpline(fixed, moving, report);
  report["peak_rss_mb_after_solve"] = foldfree::benchmark::PeakRSSMegabytes();

  using ResampleType = itk::ResampleImageFilter<ImageType, ImageType, double, double>;
  auto resample = ResampleType::New();
  resample->SetInput(image);
  resample->SetTransform(transform);
  resample->SetOutputParametersFromImage(image);
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(resample->GetOutput());
  writer->SetFileName(output);
  writer->SetNumberOfStreamDivisions(divisions);
  start = Clock::now();
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << "ffStreamingWarpBenchmark: " << error.GetDescription() << "\n";
    return 1;
  }
  report["warp_and_write_seconds"] = Seconds(start);
  const double peak = foldfree::benchmark::PeakRSSMegabytes();
  report["peak_rss_mb"] = peak;
  report["peak_over_input"] = peak / report["input_mb"].get<double>();
  report["output_bytes"] = double(std::filesystem::file_size(output));
  report["load_average_after"] = foldfree::benchmark::LoadAverage();

  int status = 0;
  if (smoke)
  {
    // The streamed file, read back, equals one resampling of the whole grid.
    resample->GetOutput()->SetRequestedRegionToLargestPossibleRegion();
    resample->UpdateLargestPossibleRegion();
    const auto written = ReadVolume(output);
    std::size_t different = 0;
    itk::ImageRegionConstIterator<ImageType> a(written, written->GetBufferedRegion());
    itk::ImageRegionConstIterator<ImageType> b(resample->GetOutput(), resample->GetOutput()->GetBufferedRegion());
    for (; !a.IsAtEnd(); ++a, ++b)
    {
      different += a.Get() != b.Get();
    }
    report["smoke_different_voxels"] = different;
    if (different != 0 || (method == "foldfree" && !report["converged"].get<bool>()))
    {
      status = 1;
    }
  }
  if (temporaryOutput)
  {
    std::filesystem::remove(output);
  }
  std::cout << report.dump(2) << std::endl;
  return status;
}
