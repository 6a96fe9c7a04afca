// SampleVolume and WriteSlicePNG (declared in ffSurfaceRendering.h), plus the staged PNG writer that
// ffSurfaceRendering.cxx shares. Plain CPU resampling: no render window, so no display is needed.
#include "ffInputError.h"
#include "ffSurfaceRendering.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <system_error>
#include <vector>

namespace foldfree
{

namespace detail
{

/** Encodes `image` (unsigned char, 1 to 4 components) as PNG in memory and writes it to "<stem>.tmp-<random>.png"
 * beside `path`, then renames it onto `path`, so that a failure never leaves a partial or stale picture under the
 * final name. Throws InputError naming `path`. Used by ffSurfaceRendering.cxx too. */
void
WritePNGStaged(vtkImageData * image, const std::string & path)
{
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
  {
    throw InputError(path + ": cannot write the picture: the folder '" + folder.string() + "' does not exist");
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray * bytes = writer->GetResult();
  if (bytes == nullptr || bytes->GetNumberOfValues() == 0)
  {
    throw InputError(path + ": cannot write the picture: PNG encoding failed");
  }
  std::random_device device;
  const std::filesystem::path staged = folder / (target.stem().string() + ".tmp-" + std::to_string(device()) + ".png");
  {
    std::ofstream stream(staged, std::ios::out | std::ios::trunc | std::ios::binary);
    if (stream)
    {
      stream.write(reinterpret_cast<const char *>(bytes->GetPointer(0)),
                   static_cast<std::streamsize>(bytes->GetNumberOfValues()));
      stream.flush();
    }
    if (!stream)
    {
      stream.close();
      std::filesystem::remove(staged, error);
      throw InputError(path + ": cannot write the picture: the folder '" + folder.string() + "' is not writable");
    }
  }
  std::filesystem::rename(staged, target, error);
  if (error)
  {
    std::error_code ignored;
    std::filesystem::remove(staged, ignored);
    throw InputError(path + ": cannot write the picture: " + error.message());
  }
}

} // namespace detail

namespace
{

using RGB = std::array<unsigned char, 3>;

/** Index-to-physical matrix Direction diag(Spacing). */
Eigen::Matrix3d
IndexToPhysical(const ScalarVolume & volume)
{
  return volume.Direction * volume.Spacing.asDiagonal();
}

/** Trilinear interpolation at continuous index `index`, or `outside` beyond the voxel centres at the border (a
 * rounding tolerance of 1e-6 voxel is allowed). A dimension of size 1 is sampled only on its one plane. */
double
Trilinear(const ScalarVolume & volume, const Eigen::Vector3d & index, double outside)
{
  constexpr double tolerance = 1e-6;
  std::array<int, 3> lower{};
  std::array<double, 3> fraction{};
  for (int d = 0; d < 3; ++d)
  {
    const double last = volume.Size[d] - 1;
    if (!(index[d] >= -tolerance && index[d] <= last + tolerance))
    {
      return outside;
    }
    const double clamped = std::clamp(index[d], 0.0, last);
    lower[d] = std::min(static_cast<int>(std::floor(clamped)), std::max(volume.Size[d] - 2, 0));
    fraction[d] = volume.Size[d] == 1 ? 0.0 : clamped - lower[d];
  }
  const std::size_t nx = static_cast<std::size_t>(volume.Size[0]);
  const std::size_t nxy = nx * static_cast<std::size_t>(volume.Size[1]);
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    double weight = 1.0;
    std::size_t offset = 0;
    for (int d = 0; d < 3; ++d)
    {
      const int step = (corner >> d) & 1;
      weight *= step ? fraction[d] : 1.0 - fraction[d];
      if (step && volume.Size[d] == 1)
      {
        weight = 0.0;
      }
      const std::size_t i = static_cast<std::size_t>(lower[d] + (volume.Size[d] == 1 ? 0 : step));
      offset += i * (d == 0 ? 1 : d == 1 ? nx : nxy);
    }
    if (weight != 0.0)
    {
      value += weight * static_cast<double>(volume.Values[offset]);
    }
  }
  return value;
}

/** Display axes of a slice in LPS: the normal axis, the axis that runs to the image right and the one that runs down
 * (both with their signs), following 3D Slicer's radiological convention. */
struct SliceAxes
{
  int Normal;
  Eigen::Vector3d Right;
  Eigen::Vector3d Down;
};

SliceAxes
AxesOf(SliceOrientation orientation)
{
  switch (orientation)
  {
    case SliceOrientation::Axial:
      // Seen from the feet: patient left (+x) on the right, anterior (-y) up.
      return { 2, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY() };
    case SliceOrientation::Coronal:
      // Seen from the front: patient left (+x) on the right, superior (+z) up.
      return { 1, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ() };
    case SliceOrientation::Sagittal:
      // Seen from the patient's left: anterior (-y) on the left, superior up.
      return { 0, Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ() };
  }
  return { 2, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY() };
}

/** Moreland's cool-to-warm diverging map (blue, light grey, red), linear in RGB between its three anchor colours
 * (close to the diverging-space map for a picture), at t in [0, 1]. */
Eigen::Vector3d
CoolWarm(double t)
{
  const Eigen::Vector3d cool(59.0 / 255.0, 76.0 / 255.0, 192.0 / 255.0);
  const Eigen::Vector3d middle(221.0 / 255.0, 221.0 / 255.0, 221.0 / 255.0);
  const Eigen::Vector3d warm(180.0 / 255.0, 4.0 / 255.0, 38.0 / 255.0);
  t = std::clamp(t, 0.0, 1.0);
  return t < 0.5 ? cool + (middle - cool) * (2.0 * t) : middle + (warm - middle) * (2.0 * t - 1.0);
}

unsigned char
ToByte(double value)
{
  return static_cast<unsigned char>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
}

double
Percentile(std::vector<double> values, double fraction)
{
  const std::size_t k = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

bool
SameGrid(const ScalarVolume & a, const ScalarVolume & b)
{
  const double scale = 1.0 + a.Spacing.cwiseAbs().maxCoeff() + a.Origin.cwiseAbs().maxCoeff();
  return a.Size == b.Size && (a.Origin - b.Origin).cwiseAbs().maxCoeff() <= 1e-6 * scale &&
         (a.Spacing - b.Spacing).cwiseAbs().maxCoeff() <= 1e-6 * scale &&
         (a.Direction - b.Direction).cwiseAbs().maxCoeff() <= 1e-6;
}

} // namespace

Eigen::VectorXd
SampleVolume(const ScalarVolume & volume, const PointMatrix<3> & points, double outside)
{
  ValidateScalarVolume(volume, "SampleVolume");
  const Eigen::Matrix3d physicalToIndex = IndexToPhysical(volume).inverse();
  Eigen::VectorXd values(points.rows());
  for (Eigen::Index p = 0; p < points.rows(); ++p)
  {
    const Eigen::Vector3d point = points.row(p).transpose();
    values[p] = point.allFinite() ? Trilinear(volume, physicalToIndex * (point - volume.Origin), outside) : outside;
  }
  return values;
}

void
WriteSlicePNG(const ScalarVolume & volume,
              const ScalarVolume & overlay,
              const PointMatrix<3> & landmarks,
              const SliceImageOptions & options,
              const std::string & path)
{
  ValidateScalarVolume(volume, path);
  const bool hasOverlay = overlay.Size[0] != 0 || overlay.Size[1] != 0 || overlay.Size[2] != 0;
  if (hasOverlay)
  {
    ValidateScalarVolume(overlay, path + ": overlay");
    if (!SameGrid(volume, overlay))
    {
      throw InputError(path + ": the overlay is not on the volume's grid (size, origin, spacing and direction must "
                              "match)");
    }
  }
  if (!(options.Zoom > 0.0) || !std::isfinite(options.Zoom))
  {
    throw InputError(path + ": the zoom must be positive (pixels per mm), not " + std::to_string(options.Zoom));
  }
  if (!std::isnan(options.Position) && !std::isfinite(options.Position))
  {
    throw InputError(path + ": the slice position must be finite");
  }

  const SliceAxes axes = AxesOf(options.Orientation);
  const Eigen::Matrix3d indexToPhysical = IndexToPhysical(volume);
  // The physical bounding box of the voxels (centres +- half a voxel), projected on the display axes.
  double uMin = INFINITY;
  double uMax = -INFINITY;
  double vMin = INFINITY;
  double vMax = -INFINITY;
  for (int corner = 0; corner < 8; ++corner)
  {
    Eigen::Vector3d index;
    for (int d = 0; d < 3; ++d)
    {
      index[d] = ((corner >> d) & 1) ? volume.Size[d] - 0.5 : -0.5;
    }
    const Eigen::Vector3d point = volume.Origin + indexToPhysical * index;
    uMin = std::min(uMin, point.dot(axes.Right));
    uMax = std::max(uMax, point.dot(axes.Right));
    vMin = std::min(vMin, point.dot(axes.Down));
    vMax = std::max(vMax, point.dot(axes.Down));
  }
  const double centreIndex[3] = { 0.5 * (volume.Size[0] - 1), 0.5 * (volume.Size[1] - 1), 0.5 * (volume.Size[2] - 1) };
  const double position =
    std::isnan(options.Position)
      ? (volume.Origin + indexToPhysical * Eigen::Vector3d(centreIndex[0], centreIndex[1], centreIndex[2]))[axes.Normal]
      : options.Position;

  const double widthMM = (uMax - uMin) * options.Zoom;
  const double heightMM = (vMax - vMin) * options.Zoom;
  if (widthMM > 16384.0 || heightMM > 16384.0)
  {
    throw InputError(path + ": the slice would be larger than 16384 pixels; lower the zoom");
  }
  const int width = std::max(1, static_cast<int>(std::ceil(widthMM - 1e-9)));
  const int height = std::max(1, static_cast<int>(std::ceil(heightMM - 1e-9)));

  // Pixel (column i, row j from the top) has its centre at u = uMin + (i + 1/2) / Zoom, v = vMin + (j + 1/2) / Zoom.
  PointMatrix<3> points(static_cast<Eigen::Index>(width) * height, 3);
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      Eigen::Vector3d point =
        axes.Right * (uMin + (i + 0.5) / options.Zoom) + axes.Down * (vMin + (j + 0.5) / options.Zoom);
      point[axes.Normal] = position;
      points.row(static_cast<Eigen::Index>(j) * width + i) = point.transpose();
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd grey = SampleVolume(volume, points, nan);
  const Eigen::VectorXd over = hasOverlay ? SampleVolume(overlay, points, nan) : Eigen::VectorXd();

  double greyMinimum = options.GreyMinimum;
  double greyMaximum = options.GreyMaximum;
  if (!(greyMinimum < greyMaximum))
  {
    std::vector<double> inside;
    inside.reserve(static_cast<std::size_t>(grey.size()));
    for (Eigen::Index k = 0; k < grey.size(); ++k)
    {
      if (!std::isnan(grey[k]))
      {
        inside.push_back(grey[k]);
      }
    }
    greyMinimum = inside.empty() ? 0.0 : Percentile(inside, 0.01);
    greyMaximum = inside.empty() ? 1.0 : Percentile(inside, 0.99);
    if (!(greyMinimum < greyMaximum))
    {
      greyMaximum = greyMinimum + 1.0;
    }
  }
  const double overlayRange = options.OverlayMaximum - options.OverlayMinimum;
  const double opacity = std::clamp(options.OverlayOpacity, 0.0, 1.0);
  const Eigen::Vector3d highlight(1.0, 0.0, 1.0);

  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto * pixels = static_cast<unsigned char *>(image->GetScalarPointer());
  // vtkPNGWriter puts the image's row y = 0 at the bottom of the picture, so display row j is row height - 1 - j.
  auto pixel = [&](int i, int j) { return pixels + 3 * (static_cast<std::size_t>(height - 1 - j) * width + i); };
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const Eigen::Index k = static_cast<Eigen::Index>(j) * width + i;
      Eigen::Vector3d colour = Eigen::Vector3d::Zero();
      if (!std::isnan(grey[k]))
      {
        colour.setConstant(std::clamp((grey[k] - greyMinimum) / (greyMaximum - greyMinimum), 0.0, 1.0));
        if (hasOverlay && !std::isnan(over[k]))
        {
          if (over[k] <= options.HighlightBelow)
          {
            // Folded voxels are drawn opaque, so that they show whatever the opacity of the overlay.
            colour = highlight;
          }
          else
          {
            const double t = overlayRange > 0.0 ? (over[k] - options.OverlayMinimum) / overlayRange : 0.5;
            colour = (1.0 - opacity) * colour + opacity * CoolWarm(t);
          }
        }
      }
      unsigned char * out = pixel(i, j);
      for (int c = 0; c < 3; ++c)
      {
        out[c] = ToByte(colour[c]);
      }
    }
  }

  // Landmarks within one voxel of the plane (the largest extent of a voxel edge along the normal): 7-pixel crosses.
  const double thickness = indexToPhysical.row(axes.Normal).cwiseAbs().maxCoeff();
  const RGB cross{ { 0, 255, 0 } };
  for (Eigen::Index l = 0; l < landmarks.rows(); ++l)
  {
    const Eigen::Vector3d point = landmarks.row(l).transpose();
    if (!point.allFinite() || std::abs(point[axes.Normal] - position) > thickness)
    {
      continue;
    }
    const int ci = static_cast<int>(std::floor((point.dot(axes.Right) - uMin) * options.Zoom));
    const int cj = static_cast<int>(std::floor((point.dot(axes.Down) - vMin) * options.Zoom));
    for (int offset = -3; offset <= 3; ++offset)
    {
      for (const auto & [i, j] : { std::array<int, 2>{ ci + offset, cj }, std::array<int, 2>{ ci, cj + offset } })
      {
        if (i >= 0 && i < width && j >= 0 && j < height)
        {
          std::copy(cross.begin(), cross.end(), pixel(i, j));
        }
      }
    }
  }
  detail::WritePNGStaged(image, path);
}

} // namespace foldfree
