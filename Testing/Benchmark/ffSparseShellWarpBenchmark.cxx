// A thin spherical shell (an OpenVDB narrow-band level set) warped onto landmarks: the sparse path
// (foldfree::WarpSparseGrid) against the dense paths on the same shell as an N^3 image (this project's
// itk::FoldoverFreeLandmarkWarpImageFilter and ITK's thin-plate spline with itk::ResampleImageFilter), each in its
// own child process so that its peak memory is its own (wait4's ru_maxrss). Testing/Benchmark/README.md says how to
// run it and what the columns mean.
#include "ffBenchmarkSupport.h"
#include "ffSparseGridWarp.h"

#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMultiThreaderBase.h"
#include "itkResampleImageFilter.h"
#include "itkThinPlateSplineKernelTransform.h"

#include <nlohmann/json.hpp>
#include <openvdb/tools/LevelSetSphere.h>
#include <tbb/global_control.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;
using ImageType = itk::Image<float, 3>;
using PointType = ImageType::PointType;
using foldfree::PointMatrix;

constexpr double HalfWidth = 1.5;    // voxels each side of the surface (OpenVDB needs more than 1): 3 voxels thick
constexpr double RadiusShare = 0.49; // of the box side: the shell's bounding box is the box
constexpr int ShellLandmarks = 24;

double
Seconds(Clock::time_point from)
{
  return std::chrono::duration<double>(Clock::now() - from).count();
}

/** 24 landmarks on the sphere (a Fibonacci spiral) moved by up to 5 % of the radius along a smooth field, and the 8
 * corners of the box held; index coordinates are world coordinates (voxel size 1, origin 0). */
void
ShellLandmarkPairs(int size, PointMatrix<3> & fixed, PointMatrix<3> & moving)
{
  const double radius = RadiusShare * size;
  const Eigen::RowVector3d centre = Eigen::RowVector3d::Constant(0.5 * size);
  fixed.resize(ShellLandmarks + 8, 3);
  moving.resize(ShellLandmarks + 8, 3);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < ShellLandmarks; ++k)
  {
    const double z = 1.0 - 2.0 * (k + 0.5) / ShellLandmarks;
    const double ring = std::sqrt(1.0 - z * z);
    const Eigen::RowVector3d direction(ring * std::cos(golden * k), ring * std::sin(golden * k), z);
    fixed.row(k) = centre + radius * direction;
    Eigen::RowVector3d push(
      std::sin(2.1 * direction.x() + 0.3), std::cos(1.7 * direction.y() + 0.5), std::sin(1.3 * direction.z() + 1.1));
    moving.row(k) = fixed.row(k) + 0.05 * radius * push.normalized();
  }
  for (int c = 0; c < 8; ++c)
  {
    for (int d = 0; d < 3; ++d)
    {
      fixed(ShellLandmarks + c, d) = moving(ShellLandmarks + c, d) = ((c >> d) & 1) ? size - 1 : 0;
    }
  }
}

openvdb::FloatGrid::Ptr
Shell(int size)
{
  foldfree::InitializeOpenVDB();
  const float radius = float(RadiusShare * size);
  auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
    radius, openvdb::Vec3f(0.5f * float(size)), 1.0f, float(HalfWidth));
  grid->setName("shell");
  return grid;
}

/** The shell as a dense N^3 image (the level set's values, +-background off the band). */
ImageType::Pointer
DenseShell(int size)
{
  const auto grid = Shell(size);
  auto image = ImageType::New();
  ImageType::SizeType extent;
  extent.Fill(itk::SizeValueType(size));
  image->SetRegions(extent);
  image->Allocate();
  auto accessor = grid->getConstAccessor();
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(accessor.getValue(openvdb::Coord{ int(index[0]), int(index[1]), int(index[2]) }));
  }
  return image;
}

std::vector<PointType>
ToPoints(const PointMatrix<3> & matrix)
{
  std::vector<PointType> points(std::size_t(matrix.rows()));
  for (Eigen::Index k = 0; k < matrix.rows(); ++k)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      points[std::size_t(k)][d] = matrix(k, d);
    }
  }
  return points;
}

nlohmann::json
RunSparse(int size)
{
  PointMatrix<3> fixed;
  PointMatrix<3> moving;
  ShellLandmarkPairs(size, fixed, moving);
  const auto grid = Shell(size);
  const double inputMB = foldfree::benchmark::PeakRSSMegabytes();
  const auto start = Clock::now();
  const foldfree::SparseWarpResult result = foldfree::WarpSparseGrid(*grid, fixed, moving);
  const double seconds = Seconds(start);
  double residual = 0.0;
  for (Eigen::Index k = 0; k < fixed.rows(); ++k)
  {
    residual =
      std::max(residual, (result.Map.TransformPoint(fixed.row(k).transpose()) - moving.row(k).transpose()).norm());
  }
  return { { "method", "foldfree-sparse" },
           { "seconds", seconds },
           { "seconds_region", result.EstimateSeconds },
           { "seconds_solve", result.SolveSeconds },
           { "seconds_resample", result.ResampleSeconds },
           { "seconds_renormalize", result.RenormalizeSeconds },
           { "input_peak_mb", inputMB },
           { "voxels_in", result.InputActiveVoxels },
           { "voxels_solved", result.CandidateVoxels },
           { "voxels_out", result.OutputActiveVoxels },
           { "bounding_box_voxels", result.BoundingBoxVoxels },
           { "region_rounds", result.RegionRounds },
           { "uncovered_voxels", result.UncoveredVoxels },
           { "renormalized", result.LevelSetRenormalized },
           { "iterations", result.Iterations.size() },
           { "converged", result.Converged },
           { "folded", result.FoldedVoxels },
           { "min_det_j", result.MinimumJacobianDeterminant },
           { "residual", residual } };
}

/** What both dense methods start from: the landmarks, the shell as an image, and the memory that already took. */
struct DenseCase
{
  PointMatrix<3> Fixed;
  PointMatrix<3> Moving;
  ImageType::Pointer Image;
  double InputMB{ 0.0 };

  explicit DenseCase(int size)
  {
    ShellLandmarkPairs(size, Fixed, Moving);
    Image = DenseShell(size);
    InputMB = foldfree::benchmark::PeakRSSMegabytes();
  }
};

nlohmann::json
RunDense(int size)
{
  const DenseCase input(size);
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, float>;
  const auto start = Clock::now();
  auto filter = FilterType::New();
  filter->SetMovingImage(input.Image);
  filter->SetFixedLandmarks(ToPoints(input.Fixed));
  filter->SetMovingLandmarks(ToPoints(input.Moving));
  filter->SetDefaultPixelValue(float(HalfWidth));
  filter->Update();
  const double seconds = Seconds(start);
  return { { "method", "foldfree-dense" },
           { "seconds", seconds },
           { "seconds_solve", filter->GetSolveSeconds() },
           { "seconds_resample", filter->GetResampleSeconds() },
           { "input_peak_mb", input.InputMB },
           { "voxels_solved", input.Image->GetLargestPossibleRegion().GetNumberOfPixels() },
           { "iterations", filter->GetIterations().size() },
           { "converged", filter->GetConverged() },
           { "folded", filter->GetFoldedVoxels() },
           { "min_det_j", filter->GetMinimumJacobianDeterminant() },
           { "residual", filter->GetResidual() } };
}

nlohmann::json
RunTPS(int size)
{
  const DenseCase input(size);
  using TPSType = itk::ThinPlateSplineKernelTransform<double, 3>;
  const auto start = Clock::now();
  auto tps = TPSType::New();
  auto source = TPSType::PointSetType::New();
  auto target = TPSType::PointSetType::New();
  const auto fixedPoints = ToPoints(input.Fixed);
  const auto movingPoints = ToPoints(input.Moving);
  for (std::size_t k = 0; k < fixedPoints.size(); ++k)
  {
    source->SetPoint(k, fixedPoints[k]);
    target->SetPoint(k, movingPoints[k]);
  }
  tps->SetSourceLandmarks(source);
  tps->SetTargetLandmarks(target);
  tps->ComputeWMatrix();
  auto resample = itk::ResampleImageFilter<ImageType, ImageType, double, double>::New();
  resample->SetInput(input.Image);
  resample->SetTransform(tps);
  resample->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
  resample->SetReferenceImage(input.Image);
  resample->UseReferenceImageOn();
  resample->SetDefaultPixelValue(float(HalfWidth));
  resample->Update();
  const double seconds = Seconds(start);
  double residual = 0.0;
  for (std::size_t k = 0; k < fixedPoints.size(); ++k)
  {
    residual = std::max(residual, tps->TransformPoint(fixedPoints[k]).EuclideanDistanceTo(movingPoints[k]));
  }
  return { { "method", "itk-tps" },
           { "seconds", seconds },
           { "input_peak_mb", input.InputMB },
           { "voxels_solved", input.Image->GetLargestPossibleRegion().GetNumberOfPixels() },
           { "residual", residual } };
}

/** Runs `method` at `size` in a child process: its JSON and the child's own peak resident memory. Nothing here
 * starts a thread before the fork, so each child begins with a clean process. */
nlohmann::json
RunInChild(const std::string & method, int size, unsigned int threads)
{
  int channel[2];
  if (pipe(channel) != 0)
  {
    throw std::runtime_error("pipe failed");
  }
  const pid_t child = fork();
  if (child == 0)
  {
    close(channel[0]);
    nlohmann::json result;
    try
    {
      tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
      result = method == "foldfree-sparse"  ? RunSparse(size)
               : method == "foldfree-dense" ? RunDense(size)
                                            : RunTPS(size);
    }
    catch (const std::exception & error)
    {
      result = { { "method", method }, { "error", error.what() } };
    }
    const std::string text = result.dump();
    const ssize_t written = write(channel[1], text.data(), text.size());
    close(channel[1]);
    _exit(written == ssize_t(text.size()) ? 0 : 1);
  }
  close(channel[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(channel[0], buffer, sizeof(buffer))) > 0;)
  {
    text.append(buffer, std::size_t(n));
  }
  close(channel[0]);
  int status = 0;
  rusage usage{};
  wait4(child, &status, 0, &usage);
  nlohmann::json result =
    text.empty() ? nlohmann::json{ { "method", method }, { "error", "the child died" } } : nlohmann::json::parse(text);
  result["size"] = size;
  result["peak_mb"] = double(usage.ru_maxrss) / 1024.0;
  return result;
}

struct Settings
{
  std::vector<int> Sizes{ 256, 1024 };
  int DenseMaximum{ 256 };
  unsigned int Threads{ 2 };
  bool Smoke{ false };
  std::string Output;
};

int
Usage(const char * program)
{
  std::cerr << "usage: " << program
            << " [--sizes N,N,...] [--dense-max N] [--threads N] [--output FILE.json] [--smoke]\n"
               "  --sizes      box sides of the shell runs (default 256,1024)\n"
               "  --dense-max  largest side also run densely, by this project's filter and ITK's TPS (default 256)\n"
               "  --threads    threads of each run (default 2)\n"
               "  --output     write every run as JSON\n"
               "  --smoke      side 96 only, and exit 1 unless the sparse warp is fold-free, closed, converged and\n"
               "               solved on fewer voxels than the dense one (the CTest check)\n";
  return 2;
}

std::string
Row(const nlohmann::json & r, double tpsSeconds, double densePeak)
{
  std::ostringstream line;
  line << std::left << std::setw(17) << r.value("method", std::string()) << std::right << std::setw(6)
       << r.value("size", 0);
  if (r.contains("error"))
  {
    line << "  error: " << r["error"].get<std::string>();
    return line.str();
  }
  line << std::fixed << std::setprecision(2) << std::setw(9) << r.value("seconds", 0.0) << std::setw(8);
  if (tpsSeconds > 0.0)
  {
    line << r.value("seconds", 0.0) / tpsSeconds;
  }
  else
  {
    line << "-";
  }
  line << std::setprecision(0) << std::setw(9) << r.value("peak_mb", 0.0) << std::setw(8);
  if (densePeak > 0.0)
  {
    line << std::setprecision(2) << r.value("peak_mb", 0.0) / densePeak;
  }
  else
  {
    line << "-";
  }
  line << std::setw(12) << r.value("voxels_solved", std::size_t(0)) << std::setw(6) << r.value("iterations", 0)
       << std::setw(7) << r.value("folded", std::size_t(0)) << std::scientific << std::setprecision(1) << std::setw(10)
       << r.value("residual", 0.0);
  return line.str();
}

} // namespace

int
main(int argc, char * argv[])
{
  Settings settings;
  for (int i = 1; i < argc; ++i)
  {
    const std::string argument = argv[i];
    const auto value = [&]() -> std::string
    {
      if (i + 1 >= argc)
      {
        throw std::invalid_argument(argument + " needs a value");
      }
      return argv[++i];
    };
    try
    {
      if (argument == "--sizes")
      {
        settings.Sizes.clear();
        std::stringstream list(value());
        for (std::string item; std::getline(list, item, ',');)
        {
          settings.Sizes.push_back(std::stoi(item));
        }
      }
      else if (argument == "--dense-max")
      {
        settings.DenseMaximum = std::stoi(value());
      }
      else if (argument == "--threads")
      {
        settings.Threads = unsigned(std::stoul(value()));
      }
      else if (argument == "--output")
      {
        settings.Output = value();
      }
      else if (argument == "--smoke")
      {
        settings.Smoke = true;
        settings.Sizes = { 96 };
        settings.DenseMaximum = 96;
      }
      else
      {
        return Usage(argv[0]);
      }
    }
    catch (const std::exception &)
    {
      return Usage(argv[0]);
    }
  }
  for (int size : settings.Sizes)
  {
    if (size < 32 || size > 4096)
    {
      std::cerr << "--sizes: each side must lie in [32, 4096]\n";
      return 2;
    }
  }

  std::cout << "thin shell (level set, half width " << HalfWidth << " voxel, radius " << RadiusShare
            << " of the side), " << ShellLandmarks << " landmarks on it moved by up to 5 % of the radius, 8 corners "
            << "held; " << settings.Threads << " threads; load " << foldfree::benchmark::LoadAverage() << "\n"
            << "method             side  seconds  /tps  peak MB  /dense   voxels solved  iter folded  residual\n";
  nlohmann::json runs = nlohmann::json::array();
  bool failed = false;
  for (int size : settings.Sizes)
  {
    double tpsSeconds = 0.0;
    double densePeak = 0.0;
    std::vector<nlohmann::json> sizeRuns;
    if (size <= settings.DenseMaximum)
    {
      sizeRuns.push_back(RunInChild("itk-tps", size, settings.Threads));
      tpsSeconds = sizeRuns.back().value("seconds", 0.0);
      sizeRuns.push_back(RunInChild("foldfree-dense", size, settings.Threads));
      densePeak = sizeRuns.back().value("peak_mb", 0.0);
    }
    sizeRuns.push_back(RunInChild("foldfree-sparse", size, settings.Threads));
    for (const auto & run : sizeRuns)
    {
      std::cout << Row(run, tpsSeconds, densePeak) << "\n";
      runs.push_back(run);
    }
    const nlohmann::json & sparse = sizeRuns.back();
    std::cout << "  sparse: " << sparse.value("voxels_in", 0) << " active voxels in, " << sparse.value("voxels_out", 0)
              << " out, of a " << sparse.value("bounding_box_voxels", std::size_t(0)) << "-voxel bounding box; "
              << sparse.value("region_rounds", 0) << " round(s); region " << std::fixed << std::setprecision(2)
              << sparse.value("seconds_region", 0.0) << " s, solve " << sparse.value("seconds_solve", 0.0)
              << " s, resample " << sparse.value("seconds_resample", 0.0) - sparse.value("seconds_renormalize", 0.0)
              << " s, renormalize " << sparse.value("seconds_renormalize", 0.0) << " s\n";
    if (densePeak > 0.0 && size == settings.DenseMaximum)
    {
      for (int larger : settings.Sizes)
      {
        if (larger > size)
        {
          const double scale = std::pow(double(larger) / size, 3.0);
          std::cout << "  dense at side " << larger << ": about " << std::setprecision(0) << densePeak * scale / 1024.0
                    << " GB (this run's peak scaled by the voxel count; the machine has 24 GB)\n";
        }
      }
    }
    if (settings.Smoke)
    {
      const bool ok =
        !sparse.contains("error") && sparse.value("converged", false) && sparse.value("folded", std::size_t(1)) == 0 &&
        sparse.value("uncovered_voxels", std::size_t(1)) == 0 &&
        sparse.value("voxels_solved", std::size_t(0)) < sizeRuns[1].value("voxels_solved", std::size_t(0)) &&
        sizeRuns[1].value("converged", false) && sizeRuns[1].value("folded", std::size_t(1)) == 0;
      if (!ok)
      {
        std::cerr << "smoke check failed: " << sparse.dump() << "\n";
        failed = true;
      }
    }
  }
  if (!settings.Output.empty())
  {
    std::ofstream(settings.Output) << nlohmann::json{ { "runs", runs } }.dump(2) << "\n";
  }
  return failed ? 1 : 0;
}
