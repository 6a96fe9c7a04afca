#include "ffMeshQCReport.h"

#include "ffFaceValuePictures.h"
#include "ffInputError.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <system_error>

namespace foldfree
{

namespace
{

/** Renders through a temporary PNG file (the renderers write files, staged) and reads it back. */
template <typename TRender>
QCPicture
RenderToPicture(TRender && render)
{
  std::random_device device;
  const std::filesystem::path path =
    std::filesystem::temp_directory_path() / ("foldfree-report-" + std::to_string(device()) + ".png");
  render(path.string());
  QCPicture picture = ReadPNGFile(path.string());
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  return picture;
}

} // namespace

QCPicture
RenderSurfacesToPicture(const std::vector<RenderedSurface> & surfaces, const SurfaceRenderingOptions & options)
{
  return RenderToPicture([&](const std::string & path) { RenderSurfacesToPNG(surfaces, options, path); });
}

namespace
{

const char *
SideName(CameraPreset camera)
{
  return camera == CameraPreset::Anterior ? "from the front" : "from the left";
}

std::string
FormatPoint(const Eigen::MatrixXd & points, Eigen::Index row)
{
  if (row >= points.rows())
  {
    return "n/a";
  }
  std::string text = "(";
  for (Eigen::Index c = 0; c < points.cols(); ++c)
  {
    text += (c > 0 ? ", " : "") + FormatNumber(points(row, c), 6);
  }
  return text + ")";
}

} // namespace

void
AddFaceValueRenders(QCReport & report,
                    const std::vector<TriangleSurface> & surfaces,
                    const std::vector<Eigen::VectorXd> & faceValues,
                    const std::vector<std::string> & captions,
                    const QCColourBar & bar)
{
  std::string reason;
  if (!CanRenderOffscreen(reason))
  {
    report.AddParagraph("Renders left out: " + reason + ".");
    return;
  }
  std::vector<FaceValueSurface> rendered;
  for (std::size_t k = 0; k < surfaces.size(); ++k)
  {
    rendered.push_back({ surfaces[k], faceValues[k] });
  }
  std::string names;
  for (std::size_t k = 0; k < captions.size(); ++k)
  {
    names += (k == 0 ? "" : k + 1 == captions.size() ? " and " : ", ") + captions[k];
  }
  for (const CameraPreset camera : { CameraPreset::Anterior, CameraPreset::Left })
  {
    SurfaceRenderingOptions options;
    options.Camera = camera;
    options.Width = 900;
    options.Height = 420;
    options.ScalarMinimum = bar.Minimum;
    options.ScalarMaximum = bar.Maximum;
    options.ScalarTitle = bar.Title;
    options.HighlightBelow = bar.HighlightBelow;
    const QCPicture picture =
      RenderToPicture([&](const std::string & path) { RenderFaceValuesToPNG(rendered, options, path); });
    report.AddPicture(names + ", " + SideName(camera) + ", each triangle coloured by " + bar.Title, picture, nullptr);
  }
}

void
AddSurfaceRenders(QCReport & report,
                  const std::vector<RenderedSurface> & surfaces,
                  const std::string & caption,
                  const SurfaceRenderingOptions & options)
{
  std::string reason;
  if (!CanRenderOffscreen(reason))
  {
    report.AddParagraph("Renders left out: " + reason + ".");
    return;
  }
  for (const CameraPreset camera : { CameraPreset::Anterior, CameraPreset::Left })
  {
    SurfaceRenderingOptions view = options;
    view.Camera = camera;
    const QCPicture picture = RenderSurfacesToPicture(surfaces, view);
    report.AddPicture(caption + ", " + SideName(camera), picture, nullptr);
  }
}

void
AddValueHistogram(QCReport & report,
                  const Eigen::VectorXd & values,
                  const std::string & title,
                  const std::string & quantity,
                  double mark,
                  const std::string & markLabel)
{
  QCHistogram histogram =
    MakeHistogramHolding(std::vector<double>(values.data(), values.data() + values.size()),
                         80,
                         std::isfinite(mark) ? std::vector<double>{ mark } : std::vector<double>{});
  histogram.Title = title;
  histogram.Quantity = quantity;
  histogram.Mark = mark;
  histogram.MarkLabel = markLabel;
  report.AddHistogram(histogram);
}

Eigen::MatrixXd
RowsAt(const Eigen::MatrixXd & positions, const std::vector<int> & vertices)
{
  Eigen::MatrixXd rows(Eigen::Index(vertices.size()), positions.cols());
  for (std::size_t k = 0; k < vertices.size(); ++k)
  {
    rows.row(Eigen::Index(k)) = positions.row(vertices[k]);
  }
  return rows;
}

std::vector<std::string>
VertexNames(const std::vector<int> & vertices)
{
  std::vector<std::string> names;
  for (const int vertex : vertices)
  {
    names.push_back("vertex " + std::to_string(vertex));
  }
  return names;
}

void
AddConstraintTable(QCReport & report,
                   const std::vector<std::string> & names,
                   const Eigen::MatrixXd & sources,
                   const Eigen::MatrixXd & targets,
                   const Eigen::MatrixXd & reached,
                   const Eigen::VectorXd & residuals,
                   const std::string & unit)
{
  std::vector<std::vector<std::string>> rows;
  for (Eigen::Index l = 0; l < sources.rows(); ++l)
  {
    rows.push_back(
      { static_cast<std::size_t>(l) < names.size() ? names[static_cast<std::size_t>(l)] : std::to_string(l + 1),
        FormatPoint(sources, l),
        FormatPoint(targets, l),
        FormatPoint(reached, l),
        l < residuals.size() ? FormatExact(residuals[l]) : "n/a" });
  }
  const std::string in = unit.empty() ? "" : " (" + unit + ")";
  report.AddTable("landmarks", { "constraint", "from" + in, "target" + in, "reached" + in, "residual" + in }, rows);
}

} // namespace foldfree
