#include "ffQCReport.h"

#include "ffInputError.h"

#include <vtkBase64Utilities.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

namespace foldfree
{

namespace
{

std::string
Base64(const std::string & bytes)
{
  // vtkBase64Utilities::Encode writes 4 characters for every 3 bytes and pads the last group.
  std::string encoded(4 * ((bytes.size() + 2) / 3) + 4, '\0');
  const unsigned long length = vtkBase64Utilities::Encode(reinterpret_cast<const unsigned char *>(bytes.data()),
                                                          static_cast<unsigned long>(bytes.size()),
                                                          reinterpret_cast<unsigned char *>(encoded.data()),
                                                          /*mark_end=*/0);
  encoded.resize(length);
  return encoded;
}

std::string
DataURI(const QCPicture & picture)
{
  return "data:image/png;base64," + Base64(picture.PNG);
}

/** The same cool-warm anchors as the slice overlays (ffSliceImage.cxx), as CSS colours. */
constexpr const char * CoolColour = "rgb(59,76,192)";
constexpr const char * MiddleColour = "rgb(221,221,221)";
constexpr const char * WarmColour = "rgb(180,4,38)";

std::string
ColourBarSVG(const QCColourBar & bar)
{
  std::ostringstream svg;
  const double width = 360.0;
  svg << "<svg class=\"colourbar\" role=\"img\" aria-label=\"colour bar of " << EscapeHTML(bar.Title)
      << "\" width=\"600\" height=\"46\" viewBox=\"0 0 600 46\" xmlns=\"http://www.w3.org/2000/svg\">"
      << "<defs><linearGradient id=\"coolwarm\"><stop offset=\"0\" stop-color=\"" << CoolColour
      << "\"/><stop offset=\"0.5\" stop-color=\"" << MiddleColour << "\"/><stop offset=\"1\" stop-color=\""
      << WarmColour << "\"/></linearGradient></defs>"
      << "<text x=\"0\" y=\"14\" class=\"bar-title\">" << EscapeHTML(bar.Title) << "</text>"
      << "<rect x=\"60\" y=\"4\" width=\"" << width << "\" height=\"14\" fill=\"url(#coolwarm)\" stroke=\"#444\"/>";
  for (int tick = 0; tick <= 4; ++tick)
  {
    const double value = bar.Minimum + (bar.Maximum - bar.Minimum) * tick / 4.0;
    const double x = 60.0 + width * tick / 4.0;
    svg << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"18\" y2=\"23\" stroke=\"#444\"/><text x=\"" << x
        << "\" y=\"36\" text-anchor=\"middle\">" << FormatNumber(value, 3) << "</text>";
  }
  svg
    << "<rect x=\"436\" y=\"4\" width=\"14\" height=\"14\" fill=\"#ff00ff\" stroke=\"#444\"/><text x=\"454\" y=\"16\">"
    << "&#8804; " << FormatNumber(bar.HighlightBelow, 3) << " (folded)</text></svg>";
  return svg.str();
}

std::string
MarkerSVG(const QCMarker & marker)
{
  std::ostringstream svg;
  const std::string dash = marker.OffPlane ? " stroke-dasharray=\"3 2\"" : "";
  svg << "<g class=\"marker " << marker.Kind << "\" data-label=\"" << EscapeHTML(marker.Label) << "\"><title>"
      << EscapeHTML(marker.Label + (marker.Tooltip.empty() ? "" : ": " + marker.Tooltip)) << "</title>";
  const double x = marker.X;
  const double y = marker.Y;
  if (marker.Kind == "was")
  {
    svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"7\" fill=\"none\" stroke=\"#000\" stroke-width=\"4\"/>"
        << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"7\" fill=\"none\" stroke=\"#ff9900\" stroke-width=\"2\""
        << dash << "/>";
  }
  else if (marker.Kind == "worst")
  {
    svg << "<rect x=\"" << x - 8 << "\" y=\"" << y - 8
        << "\" width=\"16\" height=\"16\" fill=\"none\" stroke=\"#000\" stroke-width=\"4\"/><rect x=\"" << x - 8
        << "\" y=\"" << y - 8 << "\" width=\"16\" height=\"16\" fill=\"none\" stroke=\"#ffff00\" stroke-width=\"2\""
        << dash << "/>";
  }
  else
  {
    const std::string path = "M" + std::to_string(x - 7) + " " + std::to_string(y) + "H" + std::to_string(x + 7) + "M" +
                             std::to_string(x) + " " + std::to_string(y - 7) + "V" + std::to_string(y + 7);
    svg << "<path d=\"" << path << "\" stroke=\"#000\" stroke-width=\"4\"/><path d=\"" << path
        << "\" stroke=\"#00ff00\" stroke-width=\"2\"" << dash << "/>";
  }
  if (!marker.Label.empty())
  {
    svg << "<text x=\"" << x + 9 << "\" y=\"" << y - 9 << "\" class=\"marker-label\">" << EscapeHTML(marker.Label)
        << "</text>";
  }
  svg << "</g>";
  return svg.str();
}

std::string
PanelHTML(const char * role, const QCView & view, const QCPicture & picture, bool withOverlay)
{
  std::ostringstream html;
  html << "<div class=\"panel " << role << "\" style=\"width:" << picture.Width << "px;height:" << picture.Height
       << "px\"><img class=\"picture\" alt=\"" << EscapeHTML(view.Title + " " + role) << "\" width=\"" << picture.Width
       << "\" height=\"" << picture.Height << "\" src=\"" << DataURI(picture) << "\">";
  if (withOverlay && !view.Overlay.Empty())
  {
    html << "<img class=\"overlay\" alt=\"" << EscapeHTML(view.Title + " overlay") << "\" width=\"" << picture.Width
         << "\" height=\"" << picture.Height << "\" src=\"" << DataURI(view.Overlay) << "\">";
  }
  html << "<svg class=\"marks\" viewBox=\"0 0 " << picture.Width << " " << picture.Height
       << "\" xmlns=\"http://www.w3.org/2000/svg\">";
  for (const QCMarker & marker : view.Markers)
  {
    if ((marker.Kind == "was") == (std::string(role) == "before") || marker.Kind == "worst")
    {
      html << MarkerSVG(marker);
    }
  }
  html << "</svg>";
  const char * sides[4] = { "left", "right", "top", "bottom" };
  for (int side = 0; side < 4; ++side)
  {
    if (!view.Sides[side].empty())
    {
      html << "<span class=\"side " << sides[side] << "\">" << EscapeHTML(view.Sides[side]) << "</span>";
    }
  }
  html << "<span class=\"role\">" << role << "</span></div>";
  return html.str();
}

constexpr const char * StyleSheet = R"css(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;margin:1.2em 2em;color:#222;background:#fff}
#verdict{font-size:1.25em;font-weight:600;padding:.5em .8em;border-radius:4px;margin:0 0 .8em 0}
#verdict.good{background:#e3f4e1;color:#14591b;border:1px solid #8fc98a}
#verdict.bad{background:#fbe3e1;color:#8a1410;border:1px solid #e19a94}
h1{font-size:1.4em;margin:.2em 0 .6em 0} h2{font-size:1.15em;margin:1.6em 0 .4em 0;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.4em 0} th,td{padding:.2em .7em;border-bottom:1px solid #e4e4e4;text-align:left;vertical-align:top}
td.number{font-variant-numeric:tabular-nums;text-align:right} th{font-weight:600}
#summary tbody{display:grid;grid-template-columns:repeat(auto-fill,minmax(34em,1fr));column-gap:2em}
#summary tr{display:flex} #summary th{flex:0 0 22em} #summary td{flex:1}
.controls{margin:.4em 0;padding:.3em .6em;background:#f4f4f4;border-radius:4px;display:inline-block}
.controls label{margin-right:1.2em}
#summary{width:100%}
figure{margin:.6em 0 1.2em 0} figcaption{font-size:.92em;color:#444;margin-top:.3em}
.views{display:flex;flex-wrap:wrap;gap:14px;align-items:flex-start}
.view{display:inline-block} .view-title{font-size:.85em;color:#555;margin-bottom:2px}
.pair{display:flex;gap:4px}
.panel{position:relative;display:inline-block;background:#000;flex:none}
.panel img{position:absolute;left:0;top:0;image-rendering:pixelated}
.panel svg.marks{position:absolute;left:0;top:0;width:100%;height:100%;overflow:hidden}
.panel .side{position:absolute;color:#fff;font-weight:700;font-size:13px;text-shadow:0 0 2px #000,0 0 3px #000}
.side.left{left:3px;top:50%;transform:translateY(-50%)} .side.right{right:3px;top:50%;transform:translateY(-50%)}
.side.top{top:2px;left:50%;transform:translateX(-50%)} .side.bottom{bottom:2px;left:50%;transform:translateX(-50%)}
.panel .role{position:absolute;left:3px;top:2px;color:#ddd;font-size:11px;text-shadow:0 0 2px #000}
.marker-label{fill:#fff;font-size:11px;paint-order:stroke;stroke:#000;stroke-width:3px}
svg text{font-size:12px;fill:#222}
body.no-overlay img.overlay{display:none}
body.flicker .pair{display:grid} body.flicker .pair>.panel{grid-area:1/1}
body.flicker.phase .pair>.panel.after{visibility:hidden}
.legend span{margin-right:1.4em}
footer{margin-top:2em;font-size:.85em;color:#555}
)css";

constexpr const char * Script = R"js(
(function(){
  var timer=null;
  var flicker=document.getElementById('flicker'), overlay=document.getElementById('overlay');
  if(flicker){flicker.addEventListener('change',function(){
    document.body.classList.toggle('flicker',flicker.checked);
    if(timer){clearInterval(timer);timer=null;document.body.classList.remove('phase');}
    if(flicker.checked){timer=setInterval(function(){document.body.classList.toggle('phase');},800);}
  });}
  if(overlay){overlay.addEventListener('change',function(){
    document.body.classList.toggle('no-overlay',!overlay.checked);});}
})();
)js";

} // namespace

QCPicture
EncodePNG(const std::vector<unsigned char> & pixels, int width, int height, int components)
{
  if (width <= 0 || height <= 0 || components < 1 || components > 4 ||
      pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * components)
  {
    throw InputError("report picture: " + std::to_string(pixels.size()) + " bytes do not make a " +
                     std::to_string(width) + " x " + std::to_string(height) + " picture of " +
                     std::to_string(components) + " components");
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, components);
  auto * target = static_cast<unsigned char *>(image->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(width) * components;
  // vtkPNGWriter puts the image's row y = 0 at the bottom of the picture.
  for (int j = 0; j < height; ++j)
  {
    std::memcpy(target + static_cast<std::size_t>(height - 1 - j) * row, pixels.data() + j * row, row);
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray * bytes = writer->GetResult();
  if (bytes == nullptr || bytes->GetNumberOfValues() == 0)
  {
    throw InputError("report picture: PNG encoding failed");
  }
  QCPicture picture;
  picture.PNG.assign(reinterpret_cast<const char *>(bytes->GetPointer(0)),
                     static_cast<std::size_t>(bytes->GetNumberOfValues()));
  picture.Width = width;
  picture.Height = height;
  return picture;
}

QCPicture
ReadPNGFile(const std::string & path)
{
  std::ifstream stream(path, std::ios::binary);
  QCPicture picture;
  picture.PNG.assign(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
  // Signature (8 bytes), IHDR length and type (8), then width and height, big-endian.
  if (picture.PNG.size() < 24 || picture.PNG.compare(1, 3, "PNG") != 0 || picture.PNG.compare(12, 4, "IHDR") != 0)
  {
    throw InputError(path + ": not a PNG picture");
  }
  auto bigEndian = [&](std::size_t offset)
  {
    const auto * b = reinterpret_cast<const unsigned char *>(picture.PNG.data() + offset);
    return (int(b[0]) << 24) | (int(b[1]) << 16) | (int(b[2]) << 8) | int(b[3]);
  };
  picture.Width = bigEndian(16);
  picture.Height = bigEndian(20);
  return picture;
}

QCHistogram
MakeHistogram(const std::vector<double> & values, int bins, double minimum, double maximum)
{
  if (!(minimum < maximum))
  {
    return MakeHistogramHolding(values, bins, {});
  }
  QCHistogram histogram;
  bins = std::max(bins, 1);
  histogram.Edges.resize(static_cast<std::size_t>(bins) + 1);
  for (int k = 0; k <= bins; ++k)
  {
    histogram.Edges[static_cast<std::size_t>(k)] = minimum + (maximum - minimum) * k / bins;
  }
  histogram.Counts.assign(static_cast<std::size_t>(bins), 0);
  const double scale = bins / (maximum - minimum);
  for (const double value : values)
  {
    if (!std::isfinite(value))
    {
      continue;
    }
    if (value < minimum)
    {
      ++histogram.Below;
    }
    else if (value > maximum)
    {
      ++histogram.Above;
    }
    else
    {
      const int bin = std::min(bins - 1, static_cast<int>((value - minimum) * scale));
      ++histogram.Counts[static_cast<std::size_t>(bin)];
    }
  }
  return histogram;
}

QCHistogram
MakeHistogramHolding(const std::vector<double> & values, int bins, const std::vector<double> & alsoShown)
{
  double minimum = INFINITY;
  double maximum = -INFINITY;
  for (const std::vector<double> * list : { &values, &alsoShown })
  {
    for (const double value : *list)
    {
      if (std::isfinite(value))
      {
        minimum = std::min(minimum, value);
        maximum = std::max(maximum, value);
      }
    }
  }
  if (!(minimum <= maximum))
  {
    minimum = 0.0;
    maximum = 1.0;
  }
  if (!(minimum < maximum))
  {
    maximum = minimum + 1.0;
  }
  return MakeHistogram(values, bins, minimum, maximum);
}

std::string
EscapeHTML(const std::string & text)
{
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text)
  {
    switch (c)
    {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&#39;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

std::string
FormatNumber(double value, int digits)
{
  if (std::isnan(value))
  {
    return "n/a";
  }
  if (std::isinf(value))
  {
    return value > 0 ? "inf" : "-inf";
  }
  if (value == 0.0)
  {
    value = 0.0; // "-0" reads as a sign that means nothing
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", std::clamp(digits, 1, 17), value);
  return buffer;
}

std::string
FormatExact(double value)
{
  if (!std::isfinite(value))
  {
    return FormatNumber(value);
  }
  char buffer[64];
  for (int digits = 1; digits <= 17; ++digits)
  {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value)
    {
      break;
    }
  }
  return buffer;
}

QCReport::QCReport(std::string command, std::string title) : m_Command(std::move(command)), m_Title(std::move(title))
{
}

void
QCReport::SetVerdict(bool good, const std::string & line)
{
  m_Good = good;
  m_Verdict = line;
}

void
QCReport::AddSummary(const std::string & key,
                     const std::string & label,
                     const std::string & shown,
                     const std::string & exact)
{
  const bool provenance = key.rfind("/inputs", 0) == 0 || key == "/version";
  (provenance ? m_Provenance : m_Summary).push_back({ key, label, shown, exact });
}

void
QCReport::BeginSection(const std::string & heading, const std::string & note)
{
  if (m_InSection)
  {
    m_Body += "</section>\n";
  }
  m_Body += "<section><h2>" + EscapeHTML(heading) + "</h2>\n";
  if (!note.empty())
  {
    m_Body += "<p>" + EscapeHTML(note) + "</p>\n";
  }
  m_InSection = true;
}

void
QCReport::AddViews(const std::string & caption, const std::vector<QCView> & views, const QCColourBar * bar)
{
  std::ostringstream html;
  html << "<figure><div class=\"views\">";
  for (const QCView & view : views)
  {
    html << "<div class=\"view\"><div class=\"view-title\">" << EscapeHTML(view.Title) << "</div><div class=\"pair\">";
    if (!view.Before.Empty())
    {
      html << PanelHTML("before", view, view.Before, false);
    }
    html << PanelHTML("after", view, view.After, true) << "</div></div>";
    m_HasFlicker = m_HasFlicker || !view.Before.Empty();
    m_HasMarkers = m_HasMarkers || !view.Markers.empty();
    m_HasOverlay = m_HasOverlay || !view.Overlay.Empty();
  }
  html << "</div><figcaption>" << EscapeHTML(caption) << "</figcaption>";
  if (bar != nullptr)
  {
    html << ColourBarSVG(*bar);
  }
  html << "</figure>\n";
  m_Body += html.str();
}

void
QCReport::AddPicture(const std::string & caption, const QCPicture & picture, const QCColourBar * bar)
{
  std::ostringstream html;
  html << "<figure><img class=\"rendering\" alt=\"" << EscapeHTML(caption) << "\" width=\"" << picture.Width
       << "\" height=\"" << picture.Height << "\" src=\"" << DataURI(picture) << "\"><figcaption>"
       << EscapeHTML(caption) << "</figcaption>";
  if (bar != nullptr)
  {
    html << ColourBarSVG(*bar);
  }
  html << "</figure>\n";
  m_Body += html.str();
}

void
QCReport::AddHistogram(const QCHistogram & histogram)
{
  const double width = 640.0;
  const double height = 180.0;
  const double left = 60.0;
  const double top = 10.0;
  std::size_t largest = 1;
  for (const std::size_t count : histogram.Counts)
  {
    largest = std::max(largest, count);
  }
  // Counts on a log scale: a map's tails (the few voxels near folding) are what the histogram is read for.
  const double scale = height / std::log10(1.0 + static_cast<double>(largest));
  const double low = histogram.Edges.empty() ? 0.0 : histogram.Edges.front();
  const double high = histogram.Edges.empty() ? 1.0 : histogram.Edges.back();
  auto xOf = [&](double value) { return left + width * (value - low) / (high - low); };
  std::ostringstream svg;
  svg << "<figure><svg class=\"histogram\" role=\"img\" aria-label=\"" << EscapeHTML(histogram.Title)
      << "\" width=\"720\" height=\"240\" viewBox=\"0 0 720 240\" xmlns=\"http://www.w3.org/2000/svg\">"
      << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << width << "\" height=\"" << height
      << "\" fill=\"#fafafa\" stroke=\"#bbb\"/>";
  for (std::size_t k = 0; k < histogram.Counts.size(); ++k)
  {
    const std::size_t count = histogram.Counts[k];
    if (count == 0)
    {
      continue;
    }
    const double x0 = xOf(histogram.Edges[k]);
    const double x1 = xOf(histogram.Edges[k + 1]);
    const double h = scale * std::log10(1.0 + static_cast<double>(count));
    svg << "<rect class=\"bin\" data-count=\"" << count << "\" x=\"" << x0 << "\" y=\"" << top + height - h
        << "\" width=\"" << std::max(0.5, x1 - x0 - 0.3) << "\" height=\"" << h << "\" fill=\"#4a6fb5\"><title>["
        << FormatNumber(histogram.Edges[k]) << ", " << FormatNumber(histogram.Edges[k + 1]) << "): " << count
        << "</title></rect>";
  }
  if (std::isfinite(histogram.Mark) && histogram.Mark >= low && histogram.Mark <= high)
  {
    const double x = xOf(histogram.Mark);
    svg << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << top << "\" y2=\"" << top + height
        << "\" stroke=\"#d00\" stroke-dasharray=\"4 3\"/><text x=\"" << x + 4 << "\" y=\"" << top + 14
        << "\" fill=\"#d00\">" << EscapeHTML(histogram.MarkLabel) << "</text>";
  }
  for (int tick = 0; tick <= 4; ++tick)
  {
    const double value = low + (high - low) * tick / 4.0;
    svg << "<text x=\"" << xOf(value) << "\" y=\"" << top + height + 16 << "\" text-anchor=\"middle\">"
        << FormatNumber(value, 3) << "</text>";
  }
  svg << "<text x=\"" << left + width / 2 << "\" y=\"" << top + height + 34 << "\" text-anchor=\"middle\">"
      << EscapeHTML(histogram.Quantity) << "</text><text x=\"14\" y=\"" << top + height / 2
      << "\" transform=\"rotate(-90 14 " << top + height / 2 << ")\" text-anchor=\"middle\">count (log scale)</text>"
      << "<text x=\"" << left << "\" y=\"" << top - 1 << "\" font-size=\"10\">max " << largest << "</text></svg>";
  svg << "<figcaption>" << EscapeHTML(histogram.Title);
  if (histogram.Below + histogram.Above > 0)
  {
    svg << " (" << histogram.Below << " below and " << histogram.Above << " above the range shown)";
  }
  svg << "</figcaption></figure>\n";
  m_Body += svg.str();
}

void
QCReport::AddTable(const std::string & id,
                   const std::vector<std::string> & header,
                   const std::vector<std::vector<std::string>> & rows)
{
  std::ostringstream html;
  html << "<table id=\"" << EscapeHTML(id) << "\"><thead><tr>";
  for (const std::string & cell : header)
  {
    html << "<th>" << EscapeHTML(cell) << "</th>";
  }
  html << "</tr></thead><tbody>";
  for (const auto & row : rows)
  {
    html << "<tr>";
    for (const std::string & cell : row)
    {
      const bool number = !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-');
      html << (number ? "<td class=\"number\">" : "<td>") << EscapeHTML(cell) << "</td>";
    }
    html << "</tr>";
  }
  html << "</tbody></table>\n";
  m_Body += html.str();
}

void
QCReport::AddParagraph(const std::string & text)
{
  m_Body += "<p>" + EscapeHTML(text) + "</p>\n";
}

std::string
QCReport::HTML() const
{
  std::ostringstream html;
  // No external resource of any kind (fonts, scripts, style sheets, pictures): the page must open from a cluster's
  // file system with no network; the Content-Security-Policy makes a browser refuse anything else.
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
          "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">"
       << "<meta name=\"generator\" content=\"foldfree " << EscapeHTML(m_Command) << "\">"
       << "<title>" << EscapeHTML(m_Title) << "</title><style>" << StyleSheet << "</style></head>\n<body>\n"
       << "<p id=\"verdict\" class=\"" << (m_Good ? "good" : "bad") << "\">" << EscapeHTML(m_Verdict) << "</p>\n"
       << "<h1>" << EscapeHTML(m_Title) << "</h1>\n<section><h2>Summary</h2><table id=\"summary\"><tbody>";
  for (const auto & [key, label, shown, exact] : m_Summary)
  {
    html << "<tr data-key=\"" << EscapeHTML(key) << "\"><th>" << EscapeHTML(label) << "</th><td data-value=\""
         << EscapeHTML(exact) << "\">" << EscapeHTML(shown) << "</td></tr>";
  }
  html << "</tbody></table></section>\n";
  if (m_HasFlicker || m_HasOverlay)
  {
    html << "<div class=\"controls\">"
         << (m_HasFlicker ? "<label><input type=\"checkbox\" id=\"flicker\"> flicker before/after</label>" : "")
         << (m_HasOverlay ? "<label><input type=\"checkbox\" id=\"overlay\" checked> colour overlay</label>" : "")
         << "</div>";
  }
  if (m_HasMarkers)
  {
    html << "<p class=\"legend\">"
         << (m_HasFlicker ? "<span><b style=\"color:#ff9900\">&#9675;</b> where a landmark was (before)</span>"
                            "<span><b style=\"color:#00c000\">+</b> where it landed (after)</span>"
                          : "")
         << "<span><b style=\"color:#c0c000\">&#9633;</b> smallest det J</span>"
         << (m_HasFlicker ? "<span>dashed: off the slice's plane</span>" : "") << "</p>\n";
  }
  html << m_Body << (m_InSection ? "</section>\n" : "") << "<footer><table id=\"provenance\"><tbody>";
  for (const auto & [key, label, shown, exact] : m_Provenance)
  {
    html << "<tr data-key=\"" << EscapeHTML(key) << "\"><th>" << EscapeHTML(label) << "</th><td data-value=\""
         << EscapeHTML(exact) << "\">" << EscapeHTML(shown) << "</td></tr>";
  }
  html << "</tbody></table><p>Written by foldfree " << EscapeHTML(m_Command)
       << " --qc-report; the figures above come from the run's JSON report (data-key names the field).</p></footer>\n";
  if (m_HasFlicker || m_HasOverlay)
  {
    html << "<script>" << Script << "</script>\n";
  }
  html << "</body></html>\n";
  return html.str();
}

} // namespace foldfree
