#include "ffMeshOverlayPNG.h"

// The rasteriser of ffMeshOverlayPNG.h: plain CPU drawing into an RGB buffer, encoded by vtkPNGWriter (no display).
#include "ffInputError.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

namespace foldfree
{

OverlayView
OverlayView::FitTextureCoordinates(const PointMatrix<2> & points, int size)
{
  Eigen::RowVector2d low(0.0, 0.0), high(1.0, 1.0);
  for (Eigen::Index v = 0; v < points.rows(); ++v)
  {
    low = low.cwiseMin(points.row(v));
    high = high.cwiseMax(points.row(v));
  }
  const double extent = (high - low).maxCoeff() * 1.05;
  OverlayView view;
  view.Width = size;
  view.Height = size;
  view.Origin = 0.5 * (low + high) - Eigen::RowVector2d::Constant(0.5 * extent);
  view.Scale = (size - 1) / extent;
  view.FlipY = true;
  return view;
}

std::vector<unsigned char>
RasterizeMeshOverlay(const std::string & finalPath,
                     const OverlayView & view,
                     const PointMatrix<2> & positions,
                     const CellMatrix<3> & triangles,
                     const OverlayContent & content)
{
  if (view.Width < 1 || view.Height < 1)
  {
    throw InputError(finalPath + ": the picture must have a positive size");
  }
  if (!content.Background.empty() && content.Background.size() != std::size_t(view.Width) * std::size_t(view.Height))
  {
    throw InputError(finalPath + ": the background does not have the picture's size");
  }
  std::vector<unsigned char> image(std::size_t(view.Width) * std::size_t(view.Height) * 3, 255);
  for (std::size_t p = 0; p < content.Background.size(); ++p)
  {
    std::fill_n(image.begin() + std::ptrdiff_t(3 * p), 3, content.Background[p]);
  }
  const auto pixel = [&view](const Eigen::RowVector2d & p)
  {
    const Eigen::Vector2d q = ((p - view.Origin) * view.Scale).transpose();
    return Eigen::Vector2d(q.x(), view.FlipY ? view.Height - 1 - q.y() : q.y());
  };
  const auto plot = [&](double x, double y, unsigned char r, unsigned char g, unsigned char b)
  {
    if (!(x >= 0 && y >= 0 && x <= view.Width - 1 && y <= view.Height - 1))
    {
      return;
    }
    const std::size_t at = 3 * (std::size_t(std::lround(y)) * std::size_t(view.Width) + std::size_t(std::lround(x)));
    image[at] = r;
    image[at + 1] = g;
    image[at + 2] = b;
  };
  const auto line =
    [&](const Eigen::RowVector2d & a, const Eigen::RowVector2d & b, unsigned char r, unsigned char g, unsigned char bl)
  {
    const Eigen::Vector2d p = pixel(a), q = pixel(b);
    if (!p.allFinite() || !q.allFinite())
    {
      return;
    }
    const int steps = std::max(1, int(std::ceil(std::min(1e5, (q - p).cwiseAbs().maxCoeff()))));
    for (int s = 0; s <= steps; ++s)
    {
      const Eigen::Vector2d x = p + (q - p) * (double(s) / steps);
      plot(x.x(), x.y(), r, g, bl);
    }
  };
  for (Eigen::Index c = 0; c < content.Frame.rows(); ++c)
  {
    line(content.Frame.row(c), content.Frame.row((c + 1) % content.Frame.rows()), 170, 200, 255);
  }
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::RowVector2d u = positions.row(triangles(t, 1)) - positions.row(triangles(t, 0));
    const Eigen::RowVector2d v = positions.row(triangles(t, 2)) - positions.row(triangles(t, 0));
    const bool flipped = !(u.x() * v.y() - u.y() * v.x() > 0.0);
    for (int c = 0; c < 3; ++c)
    {
      line(positions.row(triangles(t, c)),
           positions.row(triangles(t, (c + 1) % 3)),
           flipped ? 220 : 140,
           flipped ? 0 : 140,
           flipped ? 0 : 140);
    }
  }
  for (Eigen::Index k = 0; k < content.Targets.rows(); ++k)
  {
    const Eigen::Vector2d target = pixel(content.Targets.row(k));
    for (int a = 0; a < 64; ++a)
    {
      const double angle = 2.0 * M_PI * a / 64.0;
      plot(target.x() + 6.0 * std::cos(angle), target.y() + 6.0 * std::sin(angle), 220, 0, 0);
    }
  }
  for (Eigen::Index k = 0; k < content.ConstraintPositions.rows(); ++k)
  {
    const Eigen::Vector2d at = pixel(content.ConstraintPositions.row(k));
    for (int dy = -3; dy <= 3; ++dy)
    {
      for (int dx = -3; dx <= 3; ++dx)
      {
        if (dx * dx + dy * dy <= 9)
        {
          plot(at.x() + dx, at.y() + dy, 0, 60, 220);
        }
      }
    }
  }
  return image;
}

void
WriteMeshOverlayPNG(const std::string & stagedPath,
                    const std::string & finalPath,
                    const OverlayView & view,
                    const PointMatrix<2> & positions,
                    const CellMatrix<3> & triangles,
                    const OverlayContent & content)
{
  const std::vector<unsigned char> pixels = RasterizeMeshOverlay(finalPath, view, positions, triangles, content);
  std::error_code error;
  const auto space = std::filesystem::space(std::filesystem::absolute(stagedPath).parent_path(), error);
  constexpr double margin = 1 << 20;
  const double bytes = double(pixels.size());
  if (!error && double(space.available) < bytes + margin)
  {
    throw InputError("'" + finalPath + "': the disk is full (" + std::to_string(space.available) +
                     " bytes free where the picture may need " + std::to_string(std::uint64_t(bytes + margin)) + ")");
  }
  // vtkPNGWriter puts the image's row y = 0 at the bottom of the picture, so picture row j is row height - 1 - j.
  vtkNew<vtkImageData> image;
  image->SetDimensions(view.Width, view.Height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto * buffer = static_cast<unsigned char *>(image->GetScalarPointer());
  const std::size_t row = 3 * std::size_t(view.Width);
  for (int j = 0; j < view.Height; ++j)
  {
    std::copy_n(
      pixels.begin() + std::ptrdiff_t(row * std::size_t(j)), row, buffer + row * std::size_t(view.Height - 1 - j));
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray * encoded = writer->GetResult();
  if (encoded == nullptr || encoded->GetNumberOfValues() == 0)
  {
    throw InputError(finalPath + ": cannot write the picture (PNG encoding failed)");
  }
  {
    std::ofstream stream(stagedPath, std::ios::out | std::ios::trunc | std::ios::binary);
    if (stream)
    {
      stream.write(reinterpret_cast<const char *>(encoded->GetPointer(0)),
                   static_cast<std::streamsize>(encoded->GetNumberOfValues()));
      stream.flush();
    }
    if (!stream)
    {
      throw InputError(finalPath + ": cannot write the picture (the folder is not writable or the disk is full)");
    }
  }
  const auto written = std::filesystem::file_size(stagedPath, error);
  if (error || written == 0)
  {
    throw InputError("'" + finalPath + "': the image was not written" + (error ? ": " + error.message() : "") +
                     " (is the disk full?)");
  }
}

} // namespace foldfree
