#include "ffMeshOverlayPNG.h"

#include "ffDiskEmbedding.h"
#include "ffImageIO.h"
#include "ffInputError.h"

#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkRGBPixel.h"

#include <algorithm>
#include <cmath>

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

void
WriteMeshOverlayPNG(const std::string & stagedPath,
                    const std::string & finalPath,
                    const OverlayView & view,
                    const PointMatrix<2> & positions,
                    const TriangleMatrix & triangles,
                    const OverlayContent & content)
{
  using RGBImage = itk::Image<itk::RGBPixel<unsigned char>, 2>;
  if (view.Width < 1 || view.Height < 1)
  {
    throw InputError(finalPath + ": the picture must have a positive size");
  }
  if (!content.Background.empty() && content.Background.size() != std::size_t(view.Width) * std::size_t(view.Height))
  {
    throw InputError(finalPath + ": the background does not have the picture's size");
  }
  auto image = RGBImage::New();
  RGBImage::SizeType size;
  size[0] = itk::SizeValueType(view.Width);
  size[1] = itk::SizeValueType(view.Height);
  image->SetRegions(size);
  image->Allocate();
  itk::RGBPixel<unsigned char> white;
  white.Fill(255);
  image->FillBuffer(white);
  if (!content.Background.empty())
  {
    auto * buffer = image->GetBufferPointer();
    for (std::size_t p = 0; p < content.Background.size(); ++p)
    {
      buffer[p].Fill(content.Background[p]);
    }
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
    RGBImage::IndexType index;
    index[0] = itk::IndexValueType(std::lround(x));
    index[1] = itk::IndexValueType(std::lround(y));
    itk::RGBPixel<unsigned char> colour;
    colour[0] = r, colour[1] = g, colour[2] = b;
    image->SetPixel(index, colour);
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
  const Eigen::VectorXd areas = DoubleSignedAreas(positions, triangles);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const bool flipped = !(areas(t) > 0.0);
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
  CheckFreeSpace(stagedPath, finalPath, double(image->GetBufferedRegion().GetNumberOfPixels()) * 3.0);
  auto writer = itk::ImageFileWriter<RGBImage>::New();
  writer->SetInput(image);
  writer->SetFileName(stagedPath);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw InputError(finalPath + ": cannot write the picture (" + std::string(error.GetDescription()) + ")");
  }
  VerifyWrittenImage(stagedPath, finalPath);
}

} // namespace foldfree
