#include "ffVolumeQCReport.h"

#include "ffInputError.h"
#include "ffMeshQCReport.h"
#include "ffSurfaceRendering.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>
#include <system_error>

namespace foldfree
{

namespace
{

/** A slice's display frame in LPS, as in WriteSlicePNG (3D Slicer's radiological convention): the normal axis, the
 * axes running right and down in the picture, the slice's position on its normal and the picture's extent. */
struct SliceFrame
{
  int Normal{ 2 };
  Eigen::Vector3d Right{ Eigen::Vector3d::UnitX() };
  Eigen::Vector3d Down{ Eigen::Vector3d::UnitY() };
  double Position{ 0.0 };
  double U0{ 0.0 };
  double V0{ 0.0 };
  double Zoom{ 1.0 };
  int Width{ 1 };
  int Height{ 1 };

  Eigen::Vector3d
  Point(int i, int j) const
  {
    Eigen::Vector3d point = Right * (U0 + (i + 0.5) / Zoom) + Down * (V0 + (j + 0.5) / Zoom);
    point[Normal] = Position;
    return point;
  }

  Eigen::Vector2d
  Pixel(const Eigen::Vector3d & point) const
  {
    return { (point.dot(Right) - U0) * Zoom, (point.dot(Down) - V0) * Zoom };
  }
};

const char * const OrientationNames[3] = { "axial", "coronal", "sagittal" };

SliceFrame
FrameOf(int orientation)
{
  SliceFrame frame;
  if (orientation == 0) // axial, seen from the feet: patient left (+x) on the right, anterior (-y) up
  {
    frame.Normal = 2;
    frame.Right = Eigen::Vector3d::UnitX();
    frame.Down = Eigen::Vector3d::UnitY();
  }
  else if (orientation == 1) // coronal, seen from the front: patient left on the right, superior up
  {
    frame.Normal = 1;
    frame.Right = Eigen::Vector3d::UnitX();
    frame.Down = -Eigen::Vector3d::UnitZ();
  }
  else // sagittal, seen from the patient's left: anterior on the left, superior up
  {
    frame.Normal = 0;
    frame.Right = Eigen::Vector3d::UnitY();
    frame.Down = -Eigen::Vector3d::UnitZ();
  }
  return frame;
}

/** The patient direction a display axis points to: LPS +x is the patient's left, +y posterior, +z superior. */
std::string
DirectionLetter(const Eigen::Vector3d & axis)
{
  Eigen::Index k = 0;
  axis.cwiseAbs().maxCoeff(&k);
  const char * letters[3][2] = { { "L", "R" }, { "P", "A" }, { "S", "I" } };
  return letters[k][axis[k] > 0 ? 0 : 1];
}

std::array<std::string, 4>
SidesOf(const SliceFrame & frame)
{
  return { DirectionLetter(-frame.Right),
           DirectionLetter(frame.Right),
           DirectionLetter(-frame.Down),
           DirectionLetter(frame.Down) };
}

/** The physical box of a volume's voxels (centres +- half a voxel). */
void
BoundsOf(const ScalarVolume & volume, Eigen::Vector3d & lower, Eigen::Vector3d & upper)
{
  const Eigen::Matrix3d indexToPhysical = volume.Direction * volume.Spacing.asDiagonal();
  lower.setConstant(INFINITY);
  upper.setConstant(-INFINITY);
  for (int corner = 0; corner < 8; ++corner)
  {
    Eigen::Vector3d index;
    for (int d = 0; d < 3; ++d)
    {
      index[d] = ((corner >> d) & 1) ? volume.Size[d] - 0.5 : -0.5;
    }
    const Eigen::Vector3d point = volume.Origin + indexToPhysical * index;
    lower = lower.cwiseMin(point);
    upper = upper.cwiseMax(point);
  }
}

/** The thickness of one slice along the frame's normal: the largest extent of a voxel edge along it. */
double
ThicknessOf(const ScalarVolume & volume, int normal)
{
  return (volume.Direction * volume.Spacing.asDiagonal()).row(normal).cwiseAbs().maxCoeff();
}

PointMatrix<3>
FramePoints(const SliceFrame & frame)
{
  PointMatrix<3> points(static_cast<Eigen::Index>(frame.Width) * frame.Height, 3);
  for (int j = 0; j < frame.Height; ++j)
  {
    for (int i = 0; i < frame.Width; ++i)
    {
      points.row(static_cast<Eigen::Index>(j) * frame.Width + i) = frame.Point(i, j).transpose();
    }
  }
  return points;
}

/** One grey window for the before and the after slices, so that flicker compares like with like: the 1st and 99.5th
 * percentiles of about 200,000 voxels of `volume`. */
std::pair<double, double>
GreyWindow(const ScalarVolume & volume)
{
  const std::size_t stride = std::max<std::size_t>(1, volume.Values.size() / 200000);
  std::vector<double> sample;
  for (std::size_t k = 0; k < volume.Values.size(); k += stride)
  {
    if (std::isfinite(volume.Values[k]))
    {
      sample.push_back(volume.Values[k]);
    }
  }
  if (sample.empty())
  {
    return { 0.0, 1.0 };
  }
  auto percentile = [&](double fraction)
  {
    const std::size_t k = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(sample.size() - 1)));
    std::nth_element(sample.begin(), sample.begin() + static_cast<std::ptrdiff_t>(k), sample.end());
    return sample[k];
  };
  const double low = percentile(0.01);
  double high = percentile(0.995);
  if (!(high > low))
  {
    high = low + 1.0;
  }
  return { low, high };
}

QCPicture
GreyPicture(const ScalarVolume & volume,
            const PointMatrix<3> & points,
            const SliceFrame & frame,
            std::pair<double, double> window)
{
  const Eigen::VectorXd values = SampleVolume(volume, points, std::numeric_limits<double>::quiet_NaN());
  std::vector<unsigned char> grey(static_cast<std::size_t>(values.size()));
  for (Eigen::Index k = 0; k < values.size(); ++k)
  {
    const double t = std::isnan(values[k]) ? 0.0 : (values[k] - window.first) / (window.second - window.first);
    grey[static_cast<std::size_t>(k)] = static_cast<unsigned char>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
  }
  return EncodePNG(grey, frame.Width, frame.Height, 1);
}

/** det J in Moreland's cool-warm map (the slices' and the colour bar's), translucent, folds opaque magenta, nothing
 * outside the volume. */
QCPicture
OverlayPicture(const ScalarVolume & jacobian,
               const PointMatrix<3> & points,
               const SliceFrame & frame,
               const QCColourBar & bar,
               unsigned char opacity)
{
  const Eigen::VectorXd values = SampleVolume(jacobian, points, std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector3d cool(59.0, 76.0, 192.0);
  const Eigen::Vector3d middle(221.0, 221.0, 221.0);
  const Eigen::Vector3d warm(180.0, 4.0, 38.0);
  std::vector<unsigned char> rgba(static_cast<std::size_t>(values.size()) * 4, 0);
  for (Eigen::Index k = 0; k < values.size(); ++k)
  {
    unsigned char * out = rgba.data() + 4 * k;
    if (std::isnan(values[k]))
    {
      continue;
    }
    Eigen::Vector3d colour(255.0, 0.0, 255.0);
    unsigned char alpha = 255;
    if (values[k] > bar.HighlightBelow)
    {
      const double t = std::clamp((values[k] - bar.Minimum) / (bar.Maximum - bar.Minimum), 0.0, 1.0);
      colour = t < 0.5 ? cool + (middle - cool) * (2.0 * t) : middle + (warm - middle) * (2.0 * t - 1.0);
      alpha = opacity;
    }
    for (int c = 0; c < 3; ++c)
    {
      out[c] = static_cast<unsigned char>(std::lround(colour[c]));
    }
    out[3] = alpha;
  }
  return EncodePNG(rgba, frame.Width, frame.Height, 4);
}

/** Marks for the landmarks near a frame's plane: where each was (before) and where it landed (after); points within
 * one slice thickness are solid, up to 10 mm off the plane dashed, farther ones left out. */
void
AddLandmarkMarks(QCView & view, const SliceFrame & frame, const VolumeQCLandmarks & landmarks, double thickness)
{
  auto add = [&](const PointMatrix<3> & points, const char * kind)
  {
    for (Eigen::Index l = 0; l < points.rows(); ++l)
    {
      const Eigen::Vector3d point = points.row(l).transpose();
      const double off = point[frame.Normal] - frame.Position;
      const Eigen::Vector2d pixel = frame.Pixel(point);
      if (!point.allFinite() || std::abs(off) > 10.0 || pixel.x() < 0 || pixel.y() < 0 || pixel.x() > frame.Width ||
          pixel.y() > frame.Height)
      {
        continue;
      }
      QCMarker marker;
      marker.X = pixel.x();
      marker.Y = pixel.y();
      marker.Kind = kind;
      marker.Label = static_cast<std::size_t>(l) < landmarks.Labels.size()
                       ? landmarks.Labels[static_cast<std::size_t>(l)]
                       : std::to_string(l + 1);
      marker.OffPlane = std::abs(off) > thickness;
      marker.Tooltip = std::string(kind) + " (" + FormatNumber(point.x(), 5) + ", " + FormatNumber(point.y(), 5) +
                       ", " + FormatNumber(point.z(), 5) + ") LPS mm" +
                       (marker.OffPlane ? ", " + FormatNumber(off, 3) + " mm off this slice" : "");
      view.Markers.push_back(marker);
    }
  };
  add(landmarks.Moving, "was");
  add(landmarks.Fixed, "landed");
}

QCView
MakeView(const SliceFrame & frame,
         const std::string & title,
         const ScalarVolume * before,
         const ScalarVolume * after,
         const ScalarVolume & jacobian,
         std::pair<double, double> window,
         const QCColourBar & bar)
{
  const PointMatrix<3> points = FramePoints(frame);
  QCView view;
  view.Title = title;
  if (before != nullptr)
  {
    view.Before = GreyPicture(*before, points, frame, window);
  }
  if (after != nullptr)
  {
    view.After = GreyPicture(*after, points, frame, window);
    view.Overlay = OverlayPicture(jacobian, points, frame, bar, 120);
  }
  else
  {
    // det J alone: the colour map drawn opaque on black.
    view.After = OverlayPicture(jacobian, points, frame, bar, 255);
  }
  view.Sides = SidesOf(frame);
  return view;
}

} // namespace

void
AddLandmarkSlices(QCReport & report,
                  const ScalarVolume * before,
                  const ScalarVolume & after,
                  const ScalarVolume & jacobian,
                  const VolumeQCLandmarks & landmarks,
                  const VolumeQCOptions & options)
{
  ValidateScalarVolume(after, "report: the warped image");
  ValidateScalarVolume(jacobian, "report: det J");
  const Eigen::Index count = landmarks.Fixed.rows();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), Eigen::Index{ 0 });
  auto moved = [&](Eigen::Index l)
  { return landmarks.Moving.rows() == count ? (landmarks.Moving.row(l) - landmarks.Fixed.row(l)).norm() : 0.0; };
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return moved(a) > moved(b); });
  const int shown = std::min<int>(static_cast<int>(count), std::max(options.MaximumLandmarkViews, 0));
  report.BeginSection("Slices through each landmark",
                      "Centred on where each landmark landed (its fixed position), " +
                        FormatNumber(options.WindowMillimetres, 3) +
                        " mm across: the moving image before the map, the warped image after it, det J of the map in "
                        "colour over the after slice. " +
                        (shown < count ? "The " + std::to_string(shown) + " landmarks moved farthest of " +
                                           std::to_string(count) + "; the table lists all."
                                       : std::string("Every landmark.")));
  const auto window = GreyWindow(after);
  const int side = std::max(1, static_cast<int>(std::lround(options.WindowMillimetres * options.WindowZoom)));
  for (int k = 0; k < shown; ++k)
  {
    const Eigen::Index l = order[static_cast<std::size_t>(k)];
    const Eigen::Vector3d centre = landmarks.Fixed.row(l).transpose();
    std::vector<QCView> views;
    for (int orientation = 0; orientation < 3; ++orientation)
    {
      SliceFrame frame = FrameOf(orientation);
      frame.Position = centre[frame.Normal];
      frame.Zoom = options.WindowZoom;
      frame.Width = frame.Height = side;
      frame.U0 = centre.dot(frame.Right) - 0.5 * side / frame.Zoom;
      frame.V0 = centre.dot(frame.Down) - 0.5 * side / frame.Zoom;
      QCView view = MakeView(frame, OrientationNames[orientation], before, &after, jacobian, window, options.Bar);
      AddLandmarkMarks(view, frame, landmarks, ThicknessOf(after, frame.Normal));
      views.push_back(std::move(view));
    }
    const std::string name = static_cast<std::size_t>(l) < landmarks.Labels.size()
                               ? landmarks.Labels[static_cast<std::size_t>(l)]
                               : "landmark " + std::to_string(l + 1);
    std::string caption = name + ": fixed (" + FormatNumber(centre.x(), 5) + ", " + FormatNumber(centre.y(), 5) + ", " +
                          FormatNumber(centre.z(), 5) + ") LPS mm, moved " + FormatNumber(moved(l), 3) + " mm";
    if (landmarks.Residuals.size() == count)
    {
      caption += ", residual " + FormatNumber(landmarks.Residuals[l], 3) + " mm";
    }
    report.AddViews(caption, views, k + 1 == shown ? &options.Bar : nullptr);
  }
}

Eigen::Vector3d
AddSmallestJacobianSlices(QCReport & report,
                          const ScalarVolume * before,
                          const ScalarVolume * after,
                          const ScalarVolume & jacobian,
                          const VolumeQCLandmarks & landmarks,
                          const VolumeQCOptions & options)
{
  ValidateScalarVolume(jacobian, "report: det J");
  std::size_t worst = 0;
  float smallest = INFINITY;
  for (std::size_t k = 0; k < jacobian.Values.size(); ++k)
  {
    if (jacobian.Values[k] < smallest)
    {
      smallest = jacobian.Values[k];
      worst = k;
    }
  }
  const std::size_t nx = static_cast<std::size_t>(jacobian.Size[0]);
  const std::size_t nxy = nx * static_cast<std::size_t>(jacobian.Size[1]);
  const Eigen::Vector3d index(
    double(worst % nx), double((worst / nx) % static_cast<std::size_t>(jacobian.Size[1])), double(worst / nxy));
  const Eigen::Vector3d point = jacobian.Origin + jacobian.Direction * jacobian.Spacing.asDiagonal() * index;
  const double value = jacobian.Values[worst];
  report.BeginSection("Slices through the smallest det J",
                      "det J = " + FormatNumber(value, 4) + " at voxel (" + FormatNumber(index.x(), 6) + ", " +
                        FormatNumber(index.y(), 6) + ", " + FormatNumber(index.z(), 6) + "), point (" +
                        FormatNumber(point.x(), 5) + ", " + FormatNumber(point.y(), 5) + ", " +
                        FormatNumber(point.z(), 5) + ") LPS mm (yellow square); the whole field of view.");
  const ScalarVolume & grid = after != nullptr ? *after : jacobian;
  const auto window = after != nullptr ? GreyWindow(*after) : std::pair<double, double>{ 0.0, 1.0 };
  Eigen::Vector3d lower;
  Eigen::Vector3d upper;
  BoundsOf(grid, lower, upper);
  std::vector<QCView> views;
  for (int orientation = 0; orientation < 3; ++orientation)
  {
    SliceFrame frame = FrameOf(orientation);
    frame.Position = point[frame.Normal];
    frame.Zoom = options.FieldZoom;
    const double u0 = std::min(lower.dot(frame.Right), upper.dot(frame.Right));
    const double u1 = std::max(lower.dot(frame.Right), upper.dot(frame.Right));
    const double v0 = std::min(lower.dot(frame.Down), upper.dot(frame.Down));
    const double v1 = std::max(lower.dot(frame.Down), upper.dot(frame.Down));
    frame.U0 = u0;
    frame.V0 = v0;
    frame.Width = std::clamp(static_cast<int>(std::ceil((u1 - u0) * frame.Zoom - 1e-9)), 1, 4096);
    frame.Height = std::clamp(static_cast<int>(std::ceil((v1 - v0) * frame.Zoom - 1e-9)), 1, 4096);
    QCView view = MakeView(frame, OrientationNames[orientation], before, after, jacobian, window, options.Bar);
    if (after != nullptr)
    {
      AddLandmarkMarks(view, frame, landmarks, ThicknessOf(grid, frame.Normal));
    }
    QCMarker mark;
    const Eigen::Vector2d pixel = frame.Pixel(point);
    mark.X = pixel.x();
    mark.Y = pixel.y();
    mark.Kind = "worst";
    mark.Label = "det J " + FormatNumber(value, 3);
    view.Markers.push_back(mark);
    views.push_back(std::move(view));
  }
  report.AddViews("Through the voxel of smallest det J", views, &options.Bar);
  return point;
}

void
AddJacobianHistogram(QCReport & report, const ScalarVolume & jacobian, const std::string & title)
{
  // The range always holds 0 and 1, so that where folding starts and where the map preserves volume are on the axis.
  QCHistogram histogram =
    MakeHistogramHolding(std::vector<double>(jacobian.Values.begin(), jacobian.Values.end()), 100, { 0.0, 1.0 });
  histogram.Title = title;
  histogram.Quantity = "det J";
  histogram.Mark = 0.0;
  histogram.MarkLabel = "det J = 0";
  report.AddHistogram(histogram);
}

void
AddLandmarkTable(QCReport & report, const VolumeQCLandmarks & landmarks)
{
  auto point = [](const PointMatrix<3> & points, Eigen::Index l)
  {
    if (l >= points.rows())
    {
      return std::string("n/a");
    }
    return "(" + FormatNumber(points(l, 0), 6) + ", " + FormatNumber(points(l, 1), 6) + ", " +
           FormatNumber(points(l, 2), 6) + ")";
  };
  std::vector<std::vector<std::string>> rows;
  for (Eigen::Index l = 0; l < landmarks.Fixed.rows(); ++l)
  {
    rows.push_back({ static_cast<std::size_t>(l) < landmarks.Labels.size()
                       ? landmarks.Labels[static_cast<std::size_t>(l)]
                       : std::to_string(l + 1),
                     point(landmarks.Fixed, l),
                     point(landmarks.Moving, l),
                     point(landmarks.Reached, l),
                     l < landmarks.Residuals.size() ? FormatExact(landmarks.Residuals[l]) : "n/a" });
  }
  report.AddTable("landmarks",
                  { "landmark", "fixed (LPS mm)", "moving (LPS mm)", "reached T(fixed) (LPS mm)", "residual (mm)" },
                  rows);
}

std::vector<RenderedSurface>
DeformationSurfaces(const ScalarVolume & jacobian, double contrast, std::vector<std::string> * missing)
{
  ValidateScalarVolume(jacobian, "det J");
  // Every second voxel: the surfaces are for looking at, and flying edges on the full grid would cost more than the
  // rest of the page.
  ScalarVolume coarse;
  for (int d = 0; d < 3; ++d)
  {
    coarse.Size[d] = std::max(1, (jacobian.Size[d] + 1) / 2);
  }
  coarse.Origin = jacobian.Origin;
  coarse.Spacing = jacobian.Spacing * 2.0;
  coarse.Direction = jacobian.Direction;
  coarse.Values.resize(static_cast<std::size_t>(coarse.Size[0]) * coarse.Size[1] * coarse.Size[2]);
  ScalarVolume negated = coarse;
  const std::size_t nx = static_cast<std::size_t>(jacobian.Size[0]);
  const std::size_t nxy = nx * static_cast<std::size_t>(jacobian.Size[1]);
  std::size_t k = 0;
  for (int z = 0; z < coarse.Size[2]; ++z)
  {
    for (int y = 0; y < coarse.Size[1]; ++y)
    {
      for (int x = 0; x < coarse.Size[0]; ++x, ++k)
      {
        const float value = jacobian.Values[2 * static_cast<std::size_t>(z) * nxy +
                                            2 * static_cast<std::size_t>(y) * nx + 2 * static_cast<std::size_t>(x)];
        coarse.Values[k] = value;
        negated.Values[k] = -value;
      }
    }
  }
  std::vector<RenderedSurface> surfaces;
  const std::pair<const ScalarVolume *, double> levels[2] = { { &coarse, 1.0 + contrast },
                                                              { &negated, -(1.0 - contrast) } };
  for (int s = 0; s < 2; ++s)
  {
    try
    {
      RenderedSurface surface;
      surface.Surface = ExtractIsosurface(*levels[s].first, levels[s].second);
      surface.Colour = s == 0 ? Eigen::Vector3d(0.80, 0.15, 0.15) : Eigen::Vector3d(0.20, 0.35, 0.85);
      surface.Opacity = 0.85;
      surfaces.push_back(std::move(surface));
    }
    catch (const InputError &)
    {
      if (missing != nullptr)
      {
        missing->push_back(std::string("det J never ") + (s == 0 ? "reaches " : "falls to ") +
                           FormatNumber(s == 0 ? 1.0 + contrast : 1.0 - contrast, 3) + ": no " +
                           (s == 0 ? "expansion" : "compression") + " surface.");
      }
    }
  }
  return surfaces;
}

void
AddDeformationSurfaces(QCReport & report, const ScalarVolume & jacobian, const VolumeQCOptions & options)
{
  const double contrast = options.SurfaceContrast;
  report.BeginSection("Where the map expands and compresses",
                      "Isosurfaces det J = " + FormatNumber(1.0 + contrast, 3) + " (red: volume grows inside) and " +
                        FormatNumber(1.0 - contrast, 3) + " (blue: volume shrinks inside), seen from the left and " +
                        "from above.");
  std::string reason;
  if (!CanRenderOffscreen(reason))
  {
    report.AddParagraph("Not rendered here: " + reason + ".");
    return;
  }
  std::vector<std::string> missing;
  const std::vector<RenderedSurface> surfaces = DeformationSurfaces(jacobian, contrast, &missing);
  for (const std::string & sentence : missing)
  {
    report.AddParagraph(sentence);
  }
  if (surfaces.empty())
  {
    return;
  }
  for (const CameraPreset camera : { CameraPreset::Left, CameraPreset::Superior })
  {
    SurfaceRenderingOptions rendering;
    rendering.Camera = camera;
    rendering.Width = 480;
    rendering.Height = 400;
    const QCPicture picture = RenderSurfacesToPicture(surfaces, rendering);
    report.AddPicture(std::string(camera == CameraPreset::Left ? "seen from the patient's left" : "seen from above") +
                        " (" + DirectionLetter(ScreenRightDirection(camera)) + " to the right)",
                      picture,
                      nullptr);
  }
}

} // namespace foldfree
