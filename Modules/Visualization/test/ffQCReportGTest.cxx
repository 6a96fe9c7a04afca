// The page builder's parts against independent results: escaping, exact number text, histogram counts, the PNG
// encoder against VTK's PNG reader (libpng), the page's structure, and the slices' geometry (a landmark's marker at the
// pixel its physical point falls on, the sides' patient directions).
#include "ffQCReport.h"
#include "ffVolumeQCReport.h"

#include "ffTestingHelpers.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <string>

namespace
{

TEST(QCReportText, EscapesTheFiveHTMLCharacters)
{
  EXPECT_EQ(foldfree::EscapeHTML("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(foldfree::EscapeHTML("plain"), "plain");
}

TEST(QCReportText, ExactNumbersReadBackToTheSameDouble)
{
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k)
  {
    const double value = mantissa(random) * std::pow(10.0, exponent(random));
    const std::string text = foldfree::FormatExact(value);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
  }
  EXPECT_EQ(foldfree::FormatExact(0.1), "0.1");
  EXPECT_EQ(foldfree::FormatExact(7.108895957933346e-15), "7.108895957933346e-15");
  EXPECT_EQ(foldfree::FormatNumber(-0.0), "0");
  EXPECT_EQ(foldfree::FormatNumber(std::nan("")), "n/a");
}

TEST(QCReportHistogram, CountsEveryFiniteValueOnceInItsBin)
{
  std::vector<double> values;
  for (int k = 0; k < 100; ++k)
  {
    values.push_back(k + 0.5);
  }
  values.push_back(-1.0);
  values.push_back(250.0);
  values.push_back(std::nan(""));
  values.push_back(INFINITY);
  const foldfree::QCHistogram histogram = foldfree::MakeHistogram(values, 10, 0.0, 100.0);
  ASSERT_EQ(histogram.Counts.size(), 10u);
  ASSERT_EQ(histogram.Edges.size(), 11u);
  for (std::size_t bin = 0; bin < 10; ++bin)
  {
    EXPECT_EQ(histogram.Counts[bin], 10u) << bin;
    EXPECT_DOUBLE_EQ(histogram.Edges[bin], 10.0 * bin);
  }
  EXPECT_EQ(histogram.Below, 1u);
  EXPECT_EQ(histogram.Above, 1u);
  // The maximum itself falls in the last bin.
  EXPECT_EQ(foldfree::MakeHistogram({ 0.0, 1.0 }, 4, 0.0, 1.0).Counts.back(), 1u);
}

TEST(QCReportPNG, EncodesRowsFromTheTopAsLibpngReadsThem)
{
  // 3 x 2 RGB, every pixel distinct; row 0 is the top of the picture.
  std::vector<unsigned char> pixels;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      pixels.insert(pixels.end(), { static_cast<unsigned char>(40 * i), static_cast<unsigned char>(100 * j), 7 });
    }
  }
  const foldfree::QCPicture picture = foldfree::EncodePNG(pixels, 3, 2, 3);
  EXPECT_EQ(picture.Width, 3);
  EXPECT_EQ(picture.Height, 2);
  const std::string path = (foldfree::testing::TestOutputDirectory("QCReportPNG") / "picture.png").string();
  std::ofstream(path, std::ios::binary) << picture.PNG;
  EXPECT_EQ(foldfree::ReadPNGFile(path).Width, 3);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData * image = reader->GetOutput();
  ASSERT_EQ(image->GetDimensions()[0], 3);
  ASSERT_EQ(image->GetDimensions()[1], 2);
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      // VTK's row y = 0 is the bottom of the picture.
      const auto * p = static_cast<unsigned char *>(image->GetScalarPointer(i, 1 - j, 0));
      EXPECT_EQ(p[0], 40 * i);
      EXPECT_EQ(p[1], 100 * j);
      EXPECT_EQ(p[2], 7);
    }
  }
  EXPECT_THROW(foldfree::EncodePNG(pixels, 4, 2, 3), std::exception);
}

TEST(QCReportPage, PutsTheVerdictFirstAndNamesEveryFieldItShows)
{
  foldfree::QCReport page("warp", "a <title>");
  page.SetVerdict(false, "NOT CONVERGED: 3 > 1");
  page.AddSummary("/constraints/max_residual", "Largest residual", "3 mm", "3.0000000000000004");
  page.AddSummary("/inputs/moving", "Moving", "a&b.nii", "a&b.nii");
  page.BeginSection("Histogram");
  page.AddHistogram(foldfree::MakeHistogram({ 0.5, 1.0, 1.5 }, 4, 0.0, 2.0));
  const std::string html = page.HTML();
  const std::size_t body = html.find("<body>");
  ASSERT_NE(body, std::string::npos);
  EXPECT_EQ(html.find("<p id=\"verdict\" class=\"bad\">NOT CONVERGED: 3 &gt; 1</p>", body), body + 7);
  EXPECT_NE(html.find("<tr data-key=\"/constraints/max_residual\"><th>Largest residual</th><td "
                      "data-value=\"3.0000000000000004\">3 mm</td></tr>"),
            std::string::npos);
  // Provenance goes to the footer, escaped.
  EXPECT_GT(html.find("data-value=\"a&amp;b.nii\""), html.find("<footer>"));
  EXPECT_NE(html.find("<title>a &lt;title&gt;</title>"), std::string::npos);
  // Nothing is fetched: every URL in the page is an XML namespace.
  const std::regex url("https?://[^\"' ]*");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url); it != std::sregex_iterator(); ++it)
  {
    EXPECT_EQ(it->str(), "http://www.w3.org/2000/svg");
  }
  EXPECT_NE(html.find("Content-Security-Policy"), std::string::npos);
}

TEST(QCReportSlices, MarkEachLandmarkAtThePixelOfItsPointWithThePatientDirectionsAtTheSides)
{
  // A 40^3 volume, 1 mm, with an oblique-free but flipped direction (x runs to the patient's right), so that the
  // display frame must come from physical space, not from the index order.
  foldfree::ScalarVolume volume;
  volume.Size = { { 40, 40, 40 } };
  volume.Direction = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  volume.Origin = Eigen::Vector3d(20.0, -20.0, -20.0);
  volume.Values.resize(40 * 40 * 40);
  for (std::size_t k = 0; k < volume.Values.size(); ++k)
  {
    volume.Values[k] = static_cast<float>(k % 40);
  }
  foldfree::ScalarVolume jacobian = volume;
  std::fill(jacobian.Values.begin(), jacobian.Values.end(), 1.0f);
  jacobian.Values[20 + 40 * (20 + 40 * 20)] = 0.25f;
  foldfree::VolumeQCLandmarks landmarks;
  landmarks.Fixed.resize(1, 3);
  landmarks.Fixed << 3.0, -2.0, 1.0;
  landmarks.Moving.resize(1, 3);
  landmarks.Moving << 5.0, -2.0, 1.0;
  landmarks.Labels = { "A1" };
  foldfree::QCReport page("warp", "slices");
  foldfree::VolumeQCOptions options;
  options.WindowMillimetres = 20.0;
  options.WindowZoom = 2.0;
  foldfree::AddLandmarkSlices(page, &volume, volume, jacobian, landmarks, options);
  const std::string html = page.HTML();
  // Axial, 40 px around the fixed point: it lands at the centre, (20, 20); the moving point 2 mm towards the patient's
  // left (+x in LPS), which the radiological display puts 4 px to the right: (24, 20).
  EXPECT_NE(html.find("<g class=\"marker landed\" data-label=\"A1\">"), std::string::npos);
  const std::regex marks(
    "<g class=\"marker (was|landed)\" data-label=\"A1\"><title>[^<]*</title>(<circle cx=\"([0-9.]+)"
    "\" cy=\"([0-9.]+)\"|<path d=\"M([0-9.]+) ([0-9.]+)H)");
  std::vector<std::array<double, 2>> found;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), marks); it != std::sregex_iterator(); ++it)
  {
    const bool ring = (*it)[1] == "was";
    const double x = std::stod((*it)[ring ? 3 : 5]) + (ring ? 0.0 : 7.0);
    const double y = std::stod((*it)[ring ? 4 : 6]);
    found.push_back({ x, y });
  }
  ASSERT_EQ(found.size(), 6u) << "was and landed in each of 3 orientations";
  EXPECT_NEAR(found[0][0], 24.0, 1e-9); // axial, was
  EXPECT_NEAR(found[0][1], 20.0, 1e-9);
  EXPECT_NEAR(found[1][0], 20.0, 1e-9); // axial, landed
  EXPECT_NEAR(found[1][1], 20.0, 1e-9);
  // Axial sides: R on the left, L on the right, A on top, P at the bottom; sagittal: A left, P right, S top.
  EXPECT_NE(html.find("<span class=\"side left\">R</span><span class=\"side right\">L</span><span class=\"side "
                      "top\">A</span><span class=\"side bottom\">P</span>"),
            std::string::npos);
  EXPECT_NE(html.find("<span class=\"side left\">A</span><span class=\"side right\">P</span><span class=\"side "
                      "top\">S</span><span class=\"side bottom\">I</span>"),
            std::string::npos);

  foldfree::QCReport worst("jacobian", "worst");
  const Eigen::Vector3d point =
    foldfree::AddSmallestJacobianSlices(worst, nullptr, nullptr, jacobian, foldfree::VolumeQCLandmarks{}, options);
  EXPECT_NEAR((point - Eigen::Vector3d(0.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
}

} // namespace
