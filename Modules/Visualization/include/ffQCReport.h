#pragma once
// A self-contained HTML quality-control page (`--qc-report`): every picture inlined as a PNG data URI, the colour bar
// and the histograms as inline SVG, no network, no JavaScript needed to read it (a few lines switch the flicker and
// overlay toggles). fMRIPrep's and MRIQC's per-subject reports are the model: the verdict first, then the figures a
// user checks, then the pictures.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace foldfree
{

/** A PNG picture for the report: its encoded bytes and its size in pixels. */
struct QCPicture
{
  std::string PNG;
  int Width{ 0 };
  int Height{ 0 };

  bool
  Empty() const
  {
    return PNG.empty();
  }
};

/** Encodes `pixels` (width * height * components bytes, row by row from the top; 1 grey, 3 RGB or 4 RGBA
 * components) as PNG in memory. Throws InputError for a size that does not match. */
QCPicture
EncodePNG(const std::vector<unsigned char> & pixels, int width, int height, int components);

/** Reads a PNG file written by one of this module's picture functions. Throws InputError naming `path`. */
QCPicture
ReadPNGFile(const std::string & path);

/** A landmark drawn over a picture (an SVG mark, so it stays saturated and sharp at any zoom). */
struct QCMarker
{
  /** Pixel coordinates in the picture, from its top-left corner. */
  double X{ 0.0 };
  double Y{ 0.0 };
  std::string Label;
  /** "was" (where a landmark was before the map: ring), "landed" (where it is after: cross), "worst" (a square). */
  std::string Kind{ "landed" };
  /** Drawn dashed: the point lies off the picture's plane (by the distance in the tooltip). */
  bool OffPlane{ false };
  std::string Tooltip;
};

/** One panel: a picture before and after the map (flicker or side by side), an optional colour overlay on the after
 * picture, marks, and the patient directions at its four sides (L/R, A/P, S/I). */
struct QCView
{
  std::string Title;
  QCPicture Before;
  QCPicture After;
  QCPicture Overlay;
  std::vector<QCMarker> Markers;
  /** Labels at the left, right, top and bottom edge. */
  std::array<std::string, 4> Sides;
};

/** A colour bar for an overlay: Moreland's cool-warm map from Minimum (blue) to Maximum (red), values at or below
 * HighlightBelow in magenta (folds). */
struct QCColourBar
{
  std::string Title{ "det J" };
  double Minimum{ 0.0 };
  double Maximum{ 2.0 };
  double HighlightBelow{ 0.0 };
};

/** Counts of values in equal bins over [Edges.front(), Edges.back()), with what fell outside. */
struct QCHistogram
{
  std::string Title;
  std::string Quantity;
  std::vector<double> Edges;
  std::vector<std::size_t> Counts;
  std::size_t Below{ 0 };
  std::size_t Above{ 0 };
  /** A vertical line (e.g. det J = 0, where folding starts); NaN for none. */
  double Mark{ std::numeric_limits<double>::quiet_NaN() };
  std::string MarkLabel;
};

/** Bins `values` (non-finite ones are left out) in `bins` equal bins over [minimum, maximum]; when minimum >= maximum,
 * over the range of the values. */
QCHistogram
MakeHistogram(const std::vector<double> & values, int bins, double minimum, double maximum);

/** MakeHistogram over the range of the finite values widened to hold every value of `alsoShown` (e.g. det J = 0 and
 * 1, so that where folding starts is on the axis); [0, 1] when there is nothing, one unit wide when it is one value. */
QCHistogram
MakeHistogramHolding(const std::vector<double> & values, int bins, const std::vector<double> & alsoShown);

/** Escapes &, <, >, " and ' for HTML text and attribute values. */
std::string
EscapeHTML(const std::string & text);

/** \class QCReport
 * \brief Builds the page section by section; HTML() returns it whole.
 *
 * The first line of the page's body is the verdict (id "verdict", class "good" or "bad"): a run that did not converge
 * or that folds says so there. Summary rows carry their figure in full precision in `data-value` and the report field
 * it comes from in `data-key` (a JSON pointer into the command's --report), so a reader, or a test, can check one
 * against the other.
 * \ingroup FoldFreeVisualization
 */
class QCReport
{
public:
  /** `command` names the subcommand ("warp", "tetwarp", ...), `title` heads the page. */
  QCReport(std::string command, std::string title);

  void
  SetVerdict(bool good, const std::string & line);

  /** A summary row: `key` (a JSON pointer such as /constraints/max_residual), a label, the text shown and the exact
   * value. Rows whose key starts with `/inputs` or names the version go to the footer's table instead. */
  void
  AddSummary(const std::string & key, const std::string & label, const std::string & shown, const std::string & exact);

  /** Starts a section with a heading and an optional explanatory paragraph. */
  void
  BeginSection(const std::string & heading, const std::string & note = "");

  /** A row of panels with a caption; `bar` (may be null) draws the overlay's colour bar under it. */
  void
  AddViews(const std::string & caption, const std::vector<QCView> & views, const QCColourBar * bar);

  /** One picture with a caption (e.g. a rendered mesh); `bar` as for AddViews. */
  void
  AddPicture(const std::string & caption, const QCPicture & picture, const QCColourBar * bar);

  void
  AddHistogram(const QCHistogram & histogram);

  /** A table with an id (e.g. "landmarks"); cells are text (escaped here). */
  void
  AddTable(const std::string & id,
           const std::vector<std::string> & header,
           const std::vector<std::vector<std::string>> & rows);

  void
  AddParagraph(const std::string & text);

  /** The whole page. */
  std::string
  HTML() const;

private:
  std::string m_Command;
  std::string m_Title;
  bool m_Good{ true };
  std::string m_Verdict;
  std::vector<std::array<std::string, 4>> m_Summary;
  std::vector<std::array<std::string, 4>> m_Provenance;
  std::string m_Body;
  bool m_HasFlicker{ false };
  bool m_HasOverlay{ false };
  bool m_HasMarkers{ false };
  bool m_InSection{ false };
};

/** Formats a number for the page: `digits` significant digits, no trailing zeros ("7.11e-15", "0.359", "291546"). */
std::string
FormatNumber(double value, int digits = 4);

/** The exact form: shortest text that reads back to the same double. */
std::string
FormatExact(double value);

} // namespace foldfree
