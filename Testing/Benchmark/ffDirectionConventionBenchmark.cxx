// Direction-convention benchmark (issue 18): the Jacobian determinant of one displacement field, computed five ways,
// to show what a tool that ignores the image direction reports on an image whose direction is not the identity.
// Default field: FoldFree's Colin27 warp (Debian mricron-data ch2.nii.gz, direction diag(-1,-1,1)) with the bundled
// swap landmarks Data/Landmarks/colin27-{fixed,moving}.fcsv and kernel gaussian:30, computed in this process as
// Applications/Scripts/warp-colin27.sh does with `foldfree warp`; or any 3-D field file given with --field.
//
// The geometry. A voxel with index i is at x = O + D S i (O origin, D direction, S = diag(spacing)). The map is
// phi(x) = x + u(x), and its Jacobian is J = I + du/dx with du/dx = (du/di) (di/dx) and di/dx = S^-1 D^-1, which is
// S^-1 D^T for an orthonormal D. Here du/di is the 3 x 3 matrix whose column k is the finite difference of the
// vectors along index axis k.
//
// The opinions, all on the same field, each as a det J image on the field's grid:
//  (a) itk_filter_as_is: itk::DisplacementFieldJacobianDeterminantFilter on the field as it is. ITK 5.2's filter
//      computes I + (du/di) S^-1 and leaves D out. Writing G = du/dx, that is I + G D, and det(I + G D) is not
//      det(I + G) unless D = I. `plastimatch jacobian` runs this same filter on the field as ITK reads it (direction
//      included), so (a) is what plastimatch reports.
//  (b) the same filter given a field on which it is right. This is the like-for-like comparison: the finite
//      differences are the same numbers as in (c), and only the convention differs.
//      (b1) itk_filter_vectors_in_grid_axes: the same grid with identity direction and every vector rotated into
//           the grid's axes, u' = D^T u. That copy is the same map rigidly rotated about O into the frame whose
//           coordinate axes are the grid axes: x' = O + D^T (x - O), so u'(x') = D^T u(x). Then
//           (du'/di) S^-1 = D^T G D, and det(I + D^T G D) = det(D^T (I + G) D) = det(I + G) at every voxel. No
//           interpolation is involved, so this works for any direction, oblique ones included.
//      (b2) itk_filter_identity_direction_grid: the field stored as a tool that works in index space needs it, on a
//           grid whose direction is the identity. When D is diagonal with entries +-1 (Colin27, and every LPS/RAS
//           flip), this is an exact reordering: itk::FlipImageFilter (FlipAboutOrigin off) reverses the axes with
//           D_kk = -1, the direction becomes D F = I, and each voxel keeps its physical position and its vector. It
//           is the same map in the same space, and the filter is right on it. This is the fix a user can apply
//           before a direction-ignoring tool (--write-identity-direction-field writes this copy; plastimatch
//           confirms it). For an oblique D, getting an identity-direction grid needs interpolation, which changes
//           the field itself, so (b2) is skipped there and (b1) stands alone.
//      Both differ from (c) on the border voxels only: the ITK filter's zero-flux boundary takes half the one-sided
//      difference there, while (c) and (d) take the full one.
//  (c) foldfree_analysis: itk::DisplacementFieldJacobianAnalysis (FoldFree's, direction-correct). It computes
//      dphi/dx = I + (du/di) (D S)^-1, with central differences and one-sided ones on the border.
//  (d) hand_central_differences: an independent, single-threaded loop that writes out J = I + (du/di) S^-1 D^T
//      (S^-1 D^-1 if D is not orthonormal), with the same border rule as (c).
//
// Output: a table, and the JSON summary on stdout (also written to --json FILE). For each opinion it gives the
// folded voxels (det J <= 0, on the whole grid and in the interior), the min and max det J, and the largest
// difference from (c).
//
// Exit status: 0 when (b1), (b2) and (d) agree with (c) (to 1e-6 in the interior; (d) on every voxel) and, for the
// in-process Colin27 field, when FoldFree's field folds no voxel; 1 when one of them does not; 2 for bad arguments
// or input; 77 when Colin27 (Debian mricron-data) is needed but not installed (CTest's skip code).
#include "itkDisplacementFieldJacobianAnalysis.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"

#include "ffBenchmarkSupport.h"
#include "ffLandmarkFileIO.h"
#include "ffTestingHelpers.h"

#include "itkDisplacementFieldJacobianDeterminantFilter.h"
#include "itkFlipImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOBase.h"
#include "itkMultiThreaderBase.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
constexpr unsigned int Dimension = 3;
using ImageType = itk::Image<float, Dimension>;
using WarpFilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType, float>;
// Every opinion reads the same double-valued vectors: a float field (what foldfree warp writes) converts exactly.
using VectorType = itk::Vector<double, Dimension>;
using FieldType = itk::Image<VectorType, Dimension>;
using DeterminantImageType = itk::Image<double, Dimension>;
using ITKJacobianFilterType = itk::DisplacementFieldJacobianDeterminantFilter<FieldType, double, DeterminantImageType>;
using AnalysisType = itk::DisplacementFieldJacobianAnalysis<FieldType, DeterminantImageType>;
using Matrix3 = std::array<std::array<double, Dimension>, Dimension>;
using Clock = std::chrono::steady_clock;

constexpr const char * ColinKernel = "gaussian:30";
// (b1), (b2) and (d) agree with (c) to rounding when the conventions are right; a convention error is of order 1.
constexpr double AgreementTolerance = 1e-6;

double
SecondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/** /proc/cpuinfo's first "model name" (what lscpu prints as Model name). */
std::string
CPUName()
{
  std::ifstream file("/proc/cpuinfo");
  std::string line;
  while (std::getline(file, line))
  {
    if (line.rfind("model name", 0) == 0)
    {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------------------------
// The field

struct Field
{
  FieldType::Pointer Image;
  std::string Source;
  bool InProcessColin27{ false };
};

/** FoldFree's Colin27 field, as warp-colin27.sh makes it: ch2.nii.gz as the moving image (its grid is the output
 * grid), the bundled swap landmarks, gaussian:30, the filter's defaults otherwise (cell certificate, repair). */
std::optional<Field>
ComputeColin27Field()
{
  const std::string colin27 = foldfree::testing::PackageFile("mricron-data", "ch2.nii.gz");
  if (colin27.empty())
  {
    return std::nullopt;
  }
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(colin27);
  reader->Update();

  const auto pairs = foldfree::ReadLandmarkPairs(foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                                 foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"));
  std::vector<WarpFilterType::PointType> fixed(static_cast<std::size_t>(pairs.Fixed.rows()));
  std::vector<WarpFilterType::PointType> moving(fixed.size());
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      fixed[k][d] = pairs.Fixed(Eigen::Index(k), d);
      moving[k][d] = pairs.Moving(Eigen::Index(k), d);
    }
  }
  auto warp = WarpFilterType::New();
  warp->SetMovingImage(reader->GetOutput());
  warp->SetFixedLandmarks(fixed);
  warp->SetMovingLandmarks(moving);
  WarpFilterType::OptionsType options = warp->GetOptions();
  options.Kernel.Type = foldfree::KernelType::Gaussian;
  options.Kernel.Parameter = 30.0;
  warp->SetOptions(options);
  warp->SetRepairDigitalFolds(true); // foldfree warp's default --digital-diffeomorphism repair
  const auto start = Clock::now();
  warp->Update();
  std::printf("FoldFree warp of Colin27 (%s, %zu landmark pairs, kernel %s): %zu iterations, %s, %.2f s\n",
              colin27.c_str(),
              fixed.size(),
              ColinKernel,
              warp->GetIterations().size(),
              warp->GetConverged() ? "converged" : "NOT converged",
              SecondsSince(start));
  if (!warp->GetConverged())
  {
    throw std::runtime_error("the Colin27 warp did not converge: " + warp->GetStopReason());
  }

  const auto * source = warp->GetDisplacementField();
  auto image = FieldType::New();
  image->CopyInformation(source);
  image->SetRegions(source->GetLargestPossibleRegion());
  image->Allocate();
  const auto count = source->GetLargestPossibleRegion().GetNumberOfPixels();
  const auto * from = source->GetBufferPointer();
  auto * to = image->GetBufferPointer();
  for (itk::SizeValueType n = 0; n < count; ++n)
  {
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      to[n][d] = double(from[n][d]);
    }
  }
  return Field{ image,
                "in process: " + colin27 + " + Data/Landmarks/colin27-{fixed,moving}.fcsv, " + ColinKernel,
                true };
}

class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

Field
ReadField(const std::string & path)
{
  auto reader = itk::ImageFileReader<FieldType>::New();
  reader->SetFileName(path);
  try
  {
    reader->UpdateOutputInformation();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError("--field '" + path + "': " + error.GetDescription());
  }
  const itk::ImageIOBase * io = reader->GetImageIO();
  if (io->GetNumberOfDimensions() != Dimension || io->GetNumberOfComponents() != Dimension)
  {
    throw InputError("--field '" + path + "': a 3-D field with 3 components per voxel is needed, this file has " +
                     std::to_string(io->GetNumberOfDimensions()) + " dimensions and " +
                     std::to_string(io->GetNumberOfComponents()) + " components");
  }
  reader->Update();
  FieldType::Pointer image = reader->GetOutput();
  image->DisconnectPipeline();
  return Field{ image, path, false };
}

// ---------------------------------------------------------------------------------------------------------------
// Geometry helpers

Matrix3
DirectionMatrix(const FieldType * field)
{
  Matrix3 d{};
  for (unsigned int r = 0; r < Dimension; ++r)
  {
    for (unsigned int c = 0; c < Dimension; ++c)
    {
      d[r][c] = field->GetDirection()(r, c);
    }
  }
  return d;
}

double
Determinant(const Matrix3 & m)
{
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

bool
IsOrthonormal(const Matrix3 & d)
{
  for (unsigned int r = 0; r < Dimension; ++r)
  {
    for (unsigned int c = 0; c < Dimension; ++c)
    {
      double dot = 0.0;
      for (unsigned int k = 0; k < Dimension; ++k)
      {
        dot += d[k][r] * d[k][c];
      }
      if (std::abs(dot - (r == c ? 1.0 : 0.0)) > 1e-6)
      {
        return false;
      }
    }
  }
  return true;
}

bool
IsIdentity(const Matrix3 & d)
{
  for (unsigned int r = 0; r < Dimension; ++r)
  {
    for (unsigned int c = 0; c < Dimension; ++c)
    {
      if (std::abs(d[r][c] - (r == c ? 1.0 : 0.0)) > 1e-9)
      {
        return false;
      }
    }
  }
  return true;
}

/** Whether D is diagonal with entries +-1, the directions for which (b2) is an exact reordering. */
bool
IsDiagonalSigns(const Matrix3 & d)
{
  for (unsigned int r = 0; r < Dimension; ++r)
  {
    for (unsigned int c = 0; c < Dimension; ++c)
    {
      const double expected = r == c ? 1.0 : 0.0;
      if (std::abs(std::abs(d[r][c]) - expected) > 1e-9)
      {
        return false;
      }
    }
  }
  return true;
}

/** Calls f(linear offset, interior) for every voxel in buffer order; interior: not on a border face of an axis that
 * has more than one voxel (along an axis of length 1 every convention gives a zero derivative). */
void
ForEachVoxel(const FieldType::SizeType & size, const std::function<void(std::size_t, bool)> & f)
{
  std::size_t n = 0;
  for (itk::SizeValueType z = 0; z < size[2]; ++z)
  {
    const bool zInterior = size[2] == 1 || (z > 0 && z + 1 < size[2]);
    for (itk::SizeValueType y = 0; y < size[1]; ++y)
    {
      const bool yInterior = size[1] == 1 || (y > 0 && y + 1 < size[1]);
      for (itk::SizeValueType x = 0; x < size[0]; ++x, ++n)
      {
        const bool xInterior = size[0] == 1 || (x > 0 && x + 1 < size[0]);
        f(n, xInterior && yInterior && zInterior);
      }
    }
  }
}

DeterminantImageType::Pointer
NewDeterminantImage(const FieldType * field)
{
  auto image = DeterminantImageType::New();
  image->CopyInformation(field);
  image->SetRegions(field->GetLargestPossibleRegion());
  image->Allocate();
  return image;
}

// ---------------------------------------------------------------------------------------------------------------
// The opinions

struct Opinion
{
  std::string Name;
  std::string What;
  bool Ran{ false };
  std::string SkippedBecause;
  DeterminantImageType::Pointer Determinant;
  double Seconds{ 0.0 };
  // Filled by Summarise.
  itk::SizeValueType Folded{ 0 };
  itk::SizeValueType FoldedInterior{ 0 };
  double Minimum{ 0.0 };
  double Maximum{ 0.0 };
  double MaximumDifference{ 0.0 };
  double MaximumDifferenceInterior{ 0.0 };
  itk::SizeValueType SignDisagreements{ 0 };
};

/** (a) ITK's filter, direction ignored (what plastimatch jacobian runs). */
DeterminantImageType::Pointer
ITKFilter(const FieldType * field)
{
  auto filter = ITKJacobianFilterType::New();
  filter->SetInput(field);
  filter->SetUseImageSpacing(true); // the default; stated because plastimatch relies on it too
  filter->Update();
  DeterminantImageType::Pointer output = filter->GetOutput();
  output->DisconnectPipeline();
  return output;
}

/** (b1) The same map rotated into the frame of the grid axes: identity direction, u' = D^T u. */
FieldType::Pointer
VectorsInGridAxes(const FieldType * field)
{
  const Matrix3 d = DirectionMatrix(field);
  auto rotated = FieldType::New();
  rotated->CopyInformation(field);
  FieldType::DirectionType identity;
  identity.SetIdentity();
  rotated->SetDirection(identity);
  rotated->SetRegions(field->GetLargestPossibleRegion());
  rotated->Allocate();
  const std::size_t count = field->GetLargestPossibleRegion().GetNumberOfPixels();
  const VectorType * u = field->GetBufferPointer();
  VectorType * v = rotated->GetBufferPointer();
  for (std::size_t n = 0; n < count; ++n)
  {
    for (unsigned int r = 0; r < Dimension; ++r)
    {
      double sum = 0.0;
      for (unsigned int c = 0; c < Dimension; ++c)
      {
        sum += d[c][r] * u[n][c]; // (D^T u)_r
      }
      v[n][r] = sum;
    }
  }
  return rotated;
}

/** Which axes to reverse so that a diagonal +-1 direction becomes the identity. */
itk::FixedArray<bool, Dimension>
AxesToFlip(const Matrix3 & d)
{
  itk::FixedArray<bool, Dimension> flip;
  for (unsigned int k = 0; k < Dimension; ++k)
  {
    flip[k] = d[k][k] < 0.0;
  }
  return flip;
}

/** (b2) The same voxels re-stored on an identity-direction grid (exact for a diagonal +-1 direction). */
FieldType::Pointer
IdentityDirectionGrid(const FieldType * field)
{
  auto flip = itk::FlipImageFilter<FieldType>::New();
  flip->SetInput(field);
  flip->SetFlipAxes(AxesToFlip(DirectionMatrix(field)));
  flip->FlipAboutOriginOff(); // keep every voxel where it is in physical space; only the index order changes
  flip->Update();
  FieldType::Pointer output = flip->GetOutput();
  output->DisconnectPipeline();
  return output;
}

/** A det J image of the identity-direction copy, put back in the field's index order for the voxel comparison. */
DeterminantImageType::Pointer
BackToFieldOrder(const DeterminantImageType * determinant, const Matrix3 & fieldDirection)
{
  auto flip = itk::FlipImageFilter<DeterminantImageType>::New();
  flip->SetInput(determinant);
  flip->SetFlipAxes(AxesToFlip(fieldDirection));
  flip->FlipAboutOriginOff();
  flip->Update();
  DeterminantImageType::Pointer output = flip->GetOutput();
  output->DisconnectPipeline();
  return output;
}

/** (d) J = I + (du/di) S^-1 D^T, written out: central differences, one-sided on the border, zero along an axis of
 * length 1 (the rule of DisplacementFieldJacobianAnalysis). */
DeterminantImageType::Pointer
HandCentralDifferences(const FieldType * field)
{
  const auto size = field->GetLargestPossibleRegion().GetSize();
  const auto & spacing = field->GetSpacing();
  const Matrix3 d = DirectionMatrix(field);
  // indexPerMm = di/dx, row k: how index k changes per mm of x, y, z.
  Matrix3 indexPerMm{};
  if (IsOrthonormal(d))
  {
    for (unsigned int k = 0; k < Dimension; ++k)
    {
      for (unsigned int c = 0; c < Dimension; ++c)
      {
        indexPerMm[k][c] = d[c][k] / spacing[k]; // (S^-1 D^T)_kc
      }
    }
  }
  else
  {
    const vnl_matrix_fixed<double, Dimension, Dimension> inverse = field->GetDirection().GetInverse();
    for (unsigned int k = 0; k < Dimension; ++k)
    {
      for (unsigned int c = 0; c < Dimension; ++c)
      {
        indexPerMm[k][c] = inverse(k, c) / spacing[k]; // (S^-1 D^-1)_kc
      }
    }
  }

  auto output = NewDeterminantImage(field);
  const VectorType * u = field->GetBufferPointer();
  double * det = output->GetBufferPointer();
  const std::array<std::size_t, Dimension> stride{ 1, size[0], size[0] * size[1] };
  std::size_t n = 0;
  std::array<itk::SizeValueType, Dimension> index{};
  for (index[2] = 0; index[2] < size[2]; ++index[2])
  {
    for (index[1] = 0; index[1] < size[1]; ++index[1])
    {
      for (index[0] = 0; index[0] < size[0]; ++index[0], ++n)
      {
        // dudi[c][k] = du_c / di_k
        Matrix3 dudi{};
        for (unsigned int k = 0; k < Dimension; ++k)
        {
          if (size[k] == 1)
          {
            continue;
          }
          const bool first = index[k] == 0;
          const bool last = index[k] + 1 == size[k];
          const VectorType & next = u[last ? n : n + stride[k]];
          const VectorType & previous = u[first ? n : n - stride[k]];
          const double scale = (first || last) ? 1.0 : 0.5;
          for (unsigned int c = 0; c < Dimension; ++c)
          {
            dudi[c][k] = scale * (next[c] - previous[c]);
          }
        }
        Matrix3 jacobian{};
        for (unsigned int r = 0; r < Dimension; ++r)
        {
          for (unsigned int c = 0; c < Dimension; ++c)
          {
            double sum = r == c ? 1.0 : 0.0;
            for (unsigned int k = 0; k < Dimension; ++k)
            {
              sum += dudi[r][k] * indexPerMm[k][c];
            }
            jacobian[r][c] = sum;
          }
        }
        det[n] = Determinant(jacobian);
      }
    }
  }
  return output;
}

/** Counts and extremes of one opinion, and its differences from the reference (c) voxel by voxel. */
void
Summarise(Opinion & opinion, const DeterminantImageType * reference, const FieldType::SizeType & size)
{
  const double * det = opinion.Determinant->GetBufferPointer();
  const double * ref = reference->GetBufferPointer();
  opinion.Minimum = std::numeric_limits<double>::infinity();
  opinion.Maximum = -std::numeric_limits<double>::infinity();
  ForEachVoxel(size,
               [&](std::size_t n, bool interior)
               {
                 const double value = det[n];
                 const bool folded = value <= 0.0;
                 opinion.Folded += folded ? 1 : 0;
                 opinion.FoldedInterior += folded && interior ? 1 : 0;
                 opinion.Minimum = std::min(opinion.Minimum, value);
                 opinion.Maximum = std::max(opinion.Maximum, value);
                 const double difference = std::abs(value - ref[n]);
                 opinion.MaximumDifference = std::max(opinion.MaximumDifference, difference);
                 if (interior)
                 {
                   opinion.MaximumDifferenceInterior = std::max(opinion.MaximumDifferenceInterior, difference);
                 }
                 opinion.SignDisagreements += folded != (ref[n] <= 0.0) ? 1 : 0;
               });
}

void
WriteField(const FieldType * field, const std::string & path)
{
  auto writer = itk::ImageFileWriter<FieldType>::New();
  writer->SetInput(field);
  writer->SetFileName(path);
  writer->UseCompressionOn();
  writer->Update();
  std::printf("wrote %s\n", path.c_str());
}

// ---------------------------------------------------------------------------------------------------------------
// Command line

class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct Settings
{
  std::string FieldPath;
  int Threads{ 2 };
  std::string JSONPath;
  std::string WriteFieldPath;
  std::string WriteIdentityDirectionFieldPath;
};

const char * const Usage =
  "usage: ffDirectionConventionBenchmark [--field FILE] [--threads N] [--json FILE] [--write-field FILE]\n"
  "                                      [--write-identity-direction-field FILE]\n"
  "  --field FILE      a 3-D displacement field (ITK convention, LPS mm); default: FoldFree's Colin27 swap warp\n"
  "                    (gaussian:30), computed in this process (needs Debian mricron-data)\n"
  "  --threads N       ITK and TBB threads (default 2)\n"
  "  --json FILE       also write the JSON summary to FILE\n"
  "  --write-field FILE                      write the field analysed (e.g. to run another tool on it)\n"
  "  --write-identity-direction-field FILE   write opinion (b2)'s copy: the same voxels on an identity-direction\n"
  "                                          grid, on which direction-ignoring tools are right\n";

Settings
ParseArguments(int argc, char * argv[])
{
  Settings settings;
  for (int i = 1; i < argc; ++i)
  {
    const std::string argument = argv[i];
    const auto value = [&]() -> std::string
    {
      if (i + 1 >= argc)
      {
        throw UsageError(argument + " needs a value");
      }
      return argv[++i];
    };
    if (argument == "--field")
    {
      settings.FieldPath = value();
    }
    else if (argument == "--threads")
    {
      const std::string text = value();
      std::size_t used = 0;
      int threads = 0;
      try
      {
        threads = std::stoi(text, &used);
      }
      catch (const std::exception &)
      {
        used = 0;
      }
      if (used != text.size() || threads < 1)
      {
        throw UsageError("--threads: '" + text + "' is not a positive integer");
      }
      settings.Threads = threads;
    }
    else if (argument == "--json")
    {
      settings.JSONPath = value();
    }
    else if (argument == "--write-field")
    {
      settings.WriteFieldPath = value();
    }
    else if (argument == "--write-identity-direction-field")
    {
      settings.WriteIdentityDirectionFieldPath = value();
    }
    else if (argument == "--help" || argument == "-h")
    {
      std::cout << Usage;
      std::exit(EXIT_SUCCESS);
    }
    else
    {
      throw UsageError("unknown argument '" + argument + "'");
    }
  }
  return settings;
}

nlohmann::json
ToJSON(const Opinion & opinion)
{
  nlohmann::json j;
  j["what"] = opinion.What;
  if (!opinion.Ran)
  {
    j["skipped"] = opinion.SkippedBecause;
    return j;
  }
  j["folded_voxels"] = opinion.Folded;
  j["folded_voxels_interior"] = opinion.FoldedInterior;
  j["min_det_j"] = opinion.Minimum;
  j["max_det_j"] = opinion.Maximum;
  j["max_abs_difference_from_foldfree_analysis"] = opinion.MaximumDifference;
  j["max_abs_difference_from_foldfree_analysis_interior"] = opinion.MaximumDifferenceInterior;
  j["voxels_folded_in_one_but_not_the_other"] = opinion.SignDisagreements;
  j["seconds"] = opinion.Seconds;
  return j;
}

int
Run(const Settings & settings)
{
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(settings.Threads);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(settings.Threads));

  Field field;
  if (settings.FieldPath.empty())
  {
    auto colin = ComputeColin27Field();
    if (!colin)
    {
      std::cerr << "ch2.nii.gz (Colin27) not found: install the Debian package mricron-data, or give --field"
                << std::endl;
      return 77;
    }
    field = *colin;
  }
  else
  {
    field = ReadField(settings.FieldPath);
  }
  const FieldType * u = field.Image;
  if (!settings.WriteFieldPath.empty())
  {
    WriteField(u, settings.WriteFieldPath);
  }
  const auto size = u->GetLargestPossibleRegion().GetSize();
  const Matrix3 direction = DirectionMatrix(u);

  std::vector<Opinion> opinions(5);
  Opinion & asIs = opinions[0];
  Opinion & gridAxes = opinions[1];
  Opinion & identityGrid = opinions[2];
  Opinion & foldfreeAnalysis = opinions[3];
  Opinion & hand = opinions[4];
  asIs.Name = "itk_filter_as_is";
  asIs.What = "(a) itk::DisplacementFieldJacobianDeterminantFilter on the field as read: I + (du/di) S^-1, direction "
              "ignored (what plastimatch jacobian computes)";
  gridAxes.Name = "itk_filter_vectors_in_grid_axes";
  gridAxes.What = "(b1) the same filter on the same map rotated into the grid axes: identity direction, u' = D^T u";
  identityGrid.Name = "itk_filter_identity_direction_grid";
  identityGrid.What = "(b2) the same filter on the same voxels re-stored on an identity-direction grid (exact "
                      "reordering for a diagonal +-1 direction)";
  foldfreeAnalysis.Name = "foldfree_analysis";
  foldfreeAnalysis.What = "(c) itk::DisplacementFieldJacobianAnalysis (FoldFree): I + (du/di) (D S)^-1";
  hand.Name = "hand_central_differences";
  hand.What = "(d) hand-written central differences, J = I + (du/di) S^-1 D^T";

  // (c) first: the reference of the voxel comparisons.
  auto start = Clock::now();
  auto analysis = AnalysisType::New();
  analysis->SetDisplacementField(u);
  analysis->Update();
  foldfreeAnalysis.Determinant = analysis->GetJacobianDeterminantImage();
  foldfreeAnalysis.Seconds = SecondsSince(start);
  foldfreeAnalysis.Ran = true;

  start = Clock::now();
  asIs.Determinant = ITKFilter(u);
  asIs.Seconds = SecondsSince(start);
  asIs.Ran = true;

  start = Clock::now();
  {
    const auto rotated = VectorsInGridAxes(u);
    gridAxes.Determinant = ITKFilter(rotated);
  }
  gridAxes.Seconds = SecondsSince(start);
  gridAxes.Ran = true;

  if (IsDiagonalSigns(direction))
  {
    start = Clock::now();
    const auto flipped = IdentityDirectionGrid(u);
    identityGrid.Determinant = BackToFieldOrder(ITKFilter(flipped), direction);
    identityGrid.Seconds = SecondsSince(start);
    identityGrid.Ran = true;
    if (!settings.WriteIdentityDirectionFieldPath.empty())
    {
      WriteField(flipped, settings.WriteIdentityDirectionFieldPath);
    }
  }
  else
  {
    identityGrid.SkippedBecause = "the direction is not diagonal +-1: an identity-direction grid would need "
                                  "interpolation, which changes the field; (b1) is the comparison";
    if (!settings.WriteIdentityDirectionFieldPath.empty())
    {
      std::cerr << "--write-identity-direction-field: not written, " << identityGrid.SkippedBecause << std::endl;
    }
  }

  start = Clock::now();
  hand.Determinant = HandCentralDifferences(u);
  hand.Seconds = SecondsSince(start);
  hand.Ran = true;

  for (Opinion & opinion : opinions)
  {
    if (opinion.Ran)
    {
      Summarise(opinion, foldfreeAnalysis.Determinant, size);
    }
  }

  // The checks: the direction-correct opinions agree; FoldFree's own field does not fold.
  std::vector<std::string> failures;
  if (foldfreeAnalysis.Folded != analysis->GetCentralDifferenceFoldedVoxels() ||
      foldfreeAnalysis.Minimum != analysis->GetMinimumJacobianDeterminant() ||
      foldfreeAnalysis.Maximum != analysis->GetMaximumJacobianDeterminant())
  {
    failures.push_back("DisplacementFieldJacobianAnalysis's statistics differ from its own det J image");
  }
  if (!(hand.MaximumDifference <= AgreementTolerance))
  {
    failures.push_back("the hand-written det J differs from DisplacementFieldJacobianAnalysis's by " +
                       std::to_string(hand.MaximumDifference));
  }
  for (const Opinion * opinion : { &gridAxes, &identityGrid })
  {
    if (opinion->Ran && !(opinion->MaximumDifferenceInterior <= AgreementTolerance))
    {
      failures.push_back(opinion->Name + " differs from DisplacementFieldJacobianAnalysis in the interior by " +
                         std::to_string(opinion->MaximumDifferenceInterior));
    }
  }
  if (field.InProcessColin27 && foldfreeAnalysis.Folded > 0)
  {
    failures.push_back("FoldFree's Colin27 field has " + std::to_string(foldfreeAnalysis.Folded) +
                       " voxels with det J <= 0");
  }

  const auto & spacing = u->GetSpacing();
  std::printf("field %s: %lux%lux%lu, spacing %g x %g x %g mm, direction [[%g %g %g] [%g %g %g] [%g %g %g]]%s\n",
              field.Source.c_str(),
              static_cast<unsigned long>(size[0]),
              static_cast<unsigned long>(size[1]),
              static_cast<unsigned long>(size[2]),
              spacing[0],
              spacing[1],
              spacing[2],
              direction[0][0],
              direction[0][1],
              direction[0][2],
              direction[1][0],
              direction[1][1],
              direction[1][2],
              direction[2][0],
              direction[2][1],
              direction[2][2],
              IsIdentity(direction) ? " (identity: every convention agrees)" : " (not the identity)");
  std::printf("%-36s %10s %10s %11s %11s %12s %12s %9s\n",
              "det J by",
              "folded",
              "interior",
              "min",
              "max",
              "max|diff|",
              "interior",
              "seconds");
  for (const Opinion & opinion : opinions)
  {
    if (!opinion.Ran)
    {
      std::printf("%-36s skipped: %s\n", opinion.Name.c_str(), opinion.SkippedBecause.c_str());
      continue;
    }
    std::printf("%-36s %10lu %10lu %11.6g %11.6g %12.3g %12.3g %9.2f\n",
                opinion.Name.c_str(),
                static_cast<unsigned long>(opinion.Folded),
                static_cast<unsigned long>(opinion.FoldedInterior),
                opinion.Minimum,
                opinion.Maximum,
                opinion.MaximumDifference,
                opinion.MaximumDifferenceInterior,
                opinion.Seconds);
  }
  std::printf("folded: det J <= 0 (interior: not on a border face); max|diff|: from foldfree_analysis, voxel by "
              "voxel (the ITK filter's border rule differs: zero-flux, half the one-sided difference)\n");

  nlohmann::json report;
  report["field"] = { { "source", field.Source },
                      { "size", { size[0], size[1], size[2] } },
                      { "spacing_mm", { spacing[0], spacing[1], spacing[2] } },
                      { "direction", direction },
                      { "direction_is_identity", IsIdentity(direction) } };
  report["digital_diffeomorphism_folded_voxels_foldfree"] = analysis->GetDigitalDiffeomorphismFoldedVoxels();
  report["cpu"] = CPUName();
  report["threads"] = settings.Threads;
  report["load_average_at_end"] = foldfree::benchmark::LoadAverage();
  report["peak_rss_mb"] = foldfree::benchmark::PeakRSSMegabytes();
  for (const Opinion & opinion : opinions)
  {
    report["opinions"][opinion.Name] = ToJSON(opinion);
  }
  report["agreement_tolerance"] = AgreementTolerance;
  report["failures"] = failures;
  std::cout << report.dump(2) << std::endl;
  if (!settings.JSONPath.empty())
  {
    std::ofstream file(settings.JSONPath);
    file << report.dump(2) << '\n';
    if (!file)
    {
      std::cerr << settings.JSONPath << ": could not write the JSON summary" << std::endl;
      return 2;
    }
  }
  for (const std::string & failure : failures)
  {
    std::cerr << "FAIL " << failure << std::endl;
  }
  return failures.empty() ? EXIT_SUCCESS : EXIT_FAILURE;
}
} // namespace

int
main(int argc, char * argv[])
{
  try
  {
    return Run(ParseArguments(argc, argv));
  }
  catch (const UsageError & error)
  {
    std::cerr << "ffDirectionConventionBenchmark: " << error.what() << "\n" << Usage;
    return 2;
  }
  catch (const InputError & error)
  {
    std::cerr << "ffDirectionConventionBenchmark: " << error.what() << std::endl;
    return 2;
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << "ffDirectionConventionBenchmark: " << error.GetDescription() << std::endl;
    return 2;
  }
  catch (const std::exception & error)
  {
    std::cerr << "ffDirectionConventionBenchmark: " << error.what() << std::endl;
    return 2;
  }
}
