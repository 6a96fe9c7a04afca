#include "ffCompositeMapJSON.h"
#include "ffInputError.h"

#include "ffTestingHelpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace
{
using foldfree::CompositeMap;
using foldfree::InputError;
using foldfree::KernelType;
using foldfree::PointMatrix;
using foldfree::RadialKernel;
using foldfree::RBFInterpolant;
using foldfree::SquareMatrixType;
using foldfree::VectorType;
using OrderedJson = nlohmann::ordered_json;

std::uint64_t
Bits(double value)
{
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// Bit for bit: EXPECT_EQ on doubles would take -0.0 for 0.0.
template <typename TMatrix>
void
ExpectSameBits(const TMatrix & expected, const TMatrix & actual, const std::string & what)
{
  ASSERT_EQ(expected.rows(), actual.rows()) << what;
  ASSERT_EQ(expected.cols(), actual.cols()) << what;
  for (Eigen::Index i = 0; i < expected.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < expected.cols(); ++j)
    {
      EXPECT_EQ(Bits(expected(i, j)), Bits(actual(i, j)))
        << what << "(" << i << ", " << j << "): " << expected(i, j) << " vs " << actual(i, j);
    }
  }
}

template <unsigned int VDimension>
PointMatrix<VDimension>
RandomPoints(std::mt19937 & random, Eigen::Index count, double low, double high)
{
  std::uniform_real_distribution<double> coordinate(low, high);
  PointMatrix<VDimension> points(count, static_cast<Eigen::Index>(VDimension));
  for (Eigen::Index i = 0; i < count; ++i)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      points(i, d) = coordinate(random);
    }
  }
  return points;
}

// Step k's kernel: `type` with a parameter that differs per step, so parameters are checked step by step.
RadialKernel
StepKernel(KernelType type, int step)
{
  RadialKernel kernel;
  kernel.Type = type;
  if (type == KernelType::Gaussian)
  {
    kernel.Parameter = 30.0 + 7.3 * step;
  }
  else if (type == KernelType::Wendland)
  {
    kernel.Parameter = 80.0 + 11.1 * step;
  }
  return kernel;
}

// Three steps, each an RBF fitted to random displacements at 8 random points of [0, 100]^n (the fitted
// coefficients have full 17-digit mantissas, unlike hand-typed ones), with step lengths that are not short
// decimals.
template <unsigned int VDimension>
CompositeMap<VDimension>
ThreeStepMap(const std::vector<KernelType> & types, unsigned int seed)
{
  std::mt19937 random(seed);
  CompositeMap<VDimension> map;
  const double stepLengths[] = { 1.0 / 3.0, 0.7, 1.0 };
  for (int k = 0; k < 3; ++k)
  {
    const PointMatrix<VDimension> centres = RandomPoints<VDimension>(random, 8, 0.0, 100.0);
    const PointMatrix<VDimension> displacements = RandomPoints<VDimension>(random, 8, -6.0, 6.0);
    RBFInterpolant<VDimension> interpolant;
    interpolant.Fit(centres, displacements, StepKernel(types[k % types.size()], k));
    map.AppendStep(interpolant, stepLengths[k]);
  }
  return map;
}

template <unsigned int VDimension>
void
ExpectSameMap(const CompositeMap<VDimension> & expected, const CompositeMap<VDimension> & actual)
{
  ASSERT_EQ(expected.GetNumberOfSteps(), actual.GetNumberOfSteps());
  for (std::size_t k = 0; k < expected.GetNumberOfSteps(); ++k)
  {
    const auto & e = expected.GetStep(k);
    const auto & a = actual.GetStep(k);
    const std::string step = "step " + std::to_string(k) + " ";
    EXPECT_EQ(Bits(e.StepLength), Bits(a.StepLength)) << step;
    EXPECT_EQ(e.Interpolant.GetKernel().Type, a.Interpolant.GetKernel().Type) << step;
    EXPECT_EQ(Bits(e.Interpolant.GetKernel().Parameter), Bits(a.Interpolant.GetKernel().Parameter)) << step;
    ExpectSameBits(e.Interpolant.GetCentres(), a.Interpolant.GetCentres(), step + "centres");
    ExpectSameBits(e.Interpolant.GetWeights(), a.Interpolant.GetWeights(), step + "weights");
    ExpectSameBits(e.Interpolant.GetAffineMatrix(), a.Interpolant.GetAffineMatrix(), step + "affine");
    ExpectSameBits(e.Interpolant.GetTranslation(), a.Interpolant.GetTranslation(), step + "translation");
  }
}

// The map read back evaluates exactly like the original: images and Jacobians at 100 random points around
// the centres, compared with EXPECT_EQ (any lost digit in a coefficient would show in the last bits).
template <unsigned int VDimension>
void
ExpectSameEvaluation(const CompositeMap<VDimension> & expected, const CompositeMap<VDimension> & actual)
{
  std::mt19937 random(99);
  const PointMatrix<VDimension> points = RandomPoints<VDimension>(random, 100, -20.0, 120.0);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
  {
    const VectorType<VDimension> x = points.row(i).transpose();
    SquareMatrixType<VDimension> expectedJacobian;
    SquareMatrixType<VDimension> actualJacobian;
    const VectorType<VDimension> expectedImage = expected.TransformPoint(x, expectedJacobian);
    const VectorType<VDimension> actualImage = actual.TransformPoint(x, actualJacobian);
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      EXPECT_EQ(expectedImage[d], actualImage[d]) << "point " << i << " coordinate " << d;
      EXPECT_EQ(expected.TransformPoint(x)[d], actual.TransformPoint(x)[d]) << "point " << i;
      for (unsigned int l = 0; l < VDimension; ++l)
      {
        EXPECT_EQ(expectedJacobian(d, l), actualJacobian(d, l)) << "point " << i;
      }
    }
  }
}

const std::vector<std::vector<KernelType>> &
KernelSequences()
{
  static const std::vector<std::vector<KernelType>> sequences = {
    { KernelType::ThinPlateSpline },
    { KernelType::Biharmonic },
    { KernelType::Gaussian },
    { KernelType::Wendland },
    { KernelType::Gaussian, KernelType::Wendland, KernelType::ThinPlateSpline },
  };
  return sequences;
}

template <unsigned int VDimension>
void
ExpectRoundTripIsBitExact()
{
  const auto directory =
    foldfree::testing::TestOutputDirectory("CompositeMapJSON_RoundTrip" + std::to_string(VDimension));
  unsigned int seed = 10 * VDimension;
  for (const auto & types : KernelSequences())
  {
    const CompositeMap<VDimension> map = ThreeStepMap<VDimension>(types, ++seed);
    const std::string path = (directory / ("T" + std::to_string(seed) + ".json")).string();
    const std::string metadata = R"({"kernel": ")" + map.GetStep(0).Interpolant.GetKernel().Describe() +
                                 R"(", "fixedLandmarks": "f.fcsv", "residual": 1.25e-07, "nested": {"a": [1, 2]}})";
    foldfree::WriteCompositeMap(path, map, "1.2.3-test", metadata);

    foldfree::CompositeMapFileInfo info;
    const CompositeMap<VDimension> read = foldfree::ReadCompositeMap<VDimension>(path, &info);
    SCOPED_TRACE(map.GetStep(0).Interpolant.GetKernel().Describe());
    ExpectSameMap(map, read);
    ExpectSameEvaluation(map, read);
    EXPECT_EQ(info.Dimension, VDimension);
    EXPECT_EQ(info.WriterVersion, "1.2.3-test");
    EXPECT_EQ(nlohmann::json::parse(info.MetadataJSON), nlohmann::json::parse(metadata));

    const foldfree::CompositeMapFileInfo onlyInfo = foldfree::ReadCompositeMapInfo(path);
    EXPECT_EQ(onlyInfo.Dimension, VDimension);
    EXPECT_EQ(onlyInfo.WriterVersion, info.WriterVersion);
    EXPECT_EQ(onlyInfo.MetadataJSON, info.MetadataJSON);
  }
}

TEST(CompositeMapJSON, RoundTripIsBitExact2D)
{
  ExpectRoundTripIsBitExact<2>();
}

TEST(CompositeMapJSON, RoundTripIsBitExact3D)
{
  ExpectRoundTripIsBitExact<3>();
}

// Doubles whose shortest decimal form is long or unusual: subnormals, the extremes, -0, values just off 1.
TEST(CompositeMapJSON, ExtremeDoublesRoundTripBitExact)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_ExtremeDoubles");
  const double values[] = { 0.1,
                            1.0 / 3.0,
                            -0.0,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min() * 12345,
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            std::nextafter(1.0, 2.0),
                            std::nextafter(100.0, 0.0),
                            123456789.12345679,
                            9007199254740993.0, // 2^53 + 1 rounds to 2^53: written as a double, not an integer
                            1e22,
                            -4.9406564584124654e-300,
                            std::acos(-1.0) };
  const Eigen::Index count = static_cast<Eigen::Index>(std::size(values));
  PointMatrix<3> centres(count, 3);
  PointMatrix<3> weights(count, 3);
  for (Eigen::Index i = 0; i < count; ++i)
  {
    centres.row(i) << values[i], values[(i + 1) % count], static_cast<double>(i);
    weights.row(i) << values[(i + 2) % count], values[(i + 3) % count], -values[i];
  }
  SquareMatrixType<3> affine;
  affine << values[0], values[1], values[2], values[3], values[4], values[5], values[6], values[7], values[8];
  const VectorType<3> translation(values[9], values[10], values[11]);
  RadialKernel kernel;
  kernel.Type = KernelType::Gaussian;
  kernel.Parameter = std::nextafter(7.0, 0.0);
  RBFInterpolant<3> interpolant;
  interpolant.SetCoefficients(kernel, centres, weights, affine, translation);
  CompositeMap<3> map;
  map.AppendStep(interpolant, std::numeric_limits<double>::denorm_min()); // the smallest step length in (0, 1]
  map.AppendStep(interpolant, std::nextafter(1.0, 0.0));
  map.AppendStep(interpolant, 1.0);

  const std::string path = (directory / "extreme.json").string();
  foldfree::WriteCompositeMap(path, map, "x");
  ExpectSameMap(map, foldfree::ReadCompositeMap<3>(path));
}

TEST(CompositeMapJSON, EmptyMapAndAffineOnlyStepRoundTrip)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_EmptyMap");
  const std::string emptyPath = (directory / "identity.json").string();
  foldfree::WriteCompositeMap(emptyPath, CompositeMap<2>(), "x");
  EXPECT_EQ(foldfree::ReadCompositeMap<2>(emptyPath).GetNumberOfSteps(), 0u);
  EXPECT_EQ(nlohmann::json::parse(foldfree::testing::ReadText(emptyPath)).at("steps"), nlohmann::json::array());

  SquareMatrixType<2> affine;
  affine << 0.1, -0.2, 0.05, 0.3;
  RBFInterpolant<2> interpolant;
  interpolant.SetCoefficients(RadialKernel{}, PointMatrix<2>(0, 2), PointMatrix<2>(0, 2), affine, { 1.5, -2.5 });
  CompositeMap<2> map;
  map.AppendStep(interpolant, 0.5);
  const std::string path = (directory / "affine.json").string();
  foldfree::WriteCompositeMap(path, map, "x");
  const CompositeMap<2> read = foldfree::ReadCompositeMap<2>(path);
  ExpectSameMap(map, read);
  // x + 0.5 (A x + b) at x = (2, 4): (2 + 0.5 (0.2 - 0.8 + 1.5), 4 + 0.5 (0.1 + 1.2 - 2.5)) = (2.45, 3.4).
  const VectorType<2> image = read.TransformPoint(VectorType<2>(2.0, 4.0));
  EXPECT_NEAR(image[0], 2.45, 1e-12);
  EXPECT_NEAR(image[1], 3.4, 1e-12);
}

// The file read with a JSON library of its own, against the documented layout.
TEST(CompositeMapJSON, WrittenFileHasTheDocumentedLayout)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_Layout");
  const CompositeMap<3> map =
    ThreeStepMap<3>({ KernelType::Wendland, KernelType::Gaussian, KernelType::Biharmonic }, 5);
  const std::string path = (directory / "T.json").string();
  foldfree::WriteCompositeMap(path, map, "9.8.7", R"({"movingLandmarks": "m.mrk.json"})");

  const std::string text = foldfree::testing::ReadText(path);
  EXPECT_EQ(text.rfind("{\n  \"format\": \"foldfree-composite-map\",\n", 0), 0u) << "\"format\" comes first";
  EXPECT_EQ(text.back(), '\n');
  const nlohmann::json file = nlohmann::json::parse(text);
  EXPECT_EQ(file.at("format"), "foldfree-composite-map");
  ASSERT_TRUE(file.at("formatVersion").is_number_integer());
  EXPECT_EQ(file.at("formatVersion"), 1);
  EXPECT_EQ(file.at("dimension"), 3);
  EXPECT_EQ(file.at("coordinateSystem"), "LPS");
  EXPECT_EQ(file.at("units"), "mm");
  EXPECT_TRUE(file.at("description").is_string());
  EXPECT_EQ(file.at("writer"), nlohmann::json({ { "name", "foldfree" }, { "version", "9.8.7" } }));
  EXPECT_EQ(file.at("metadata"), nlohmann::json({ { "movingLandmarks", "m.mrk.json" } }));
  ASSERT_EQ(file.at("steps").size(), 3u);

  const nlohmann::json & step0 = file.at("steps").at(0);
  const RBFInterpolant<3> & interpolant = map.GetStep(0).Interpolant;
  EXPECT_EQ(step0.at("stepLength").get<double>(), 1.0 / 3.0);
  EXPECT_EQ(step0.at("kernel"), nlohmann::json({ { "type", "wendland" }, { "support", 80.0 } }));
  ASSERT_EQ(step0.at("centres").size(), 8u);
  ASSERT_EQ(step0.at("weights").size(), 8u);
  for (Eigen::Index j = 0; j < 8; ++j)
  {
    ASSERT_EQ(step0.at("centres").at(static_cast<std::size_t>(j)).size(), 3u);
    for (unsigned int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(step0.at("centres").at(static_cast<std::size_t>(j)).at(d).get<double>(),
                interpolant.GetCentres()(j, d));
      EXPECT_EQ(step0.at("weights").at(static_cast<std::size_t>(j)).at(d).get<double>(),
                interpolant.GetWeights()(j, d));
    }
  }
  // affineMatrix is given row by row: affineMatrix[i][l] = A(i, l).
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int l = 0; l < 3; ++l)
    {
      EXPECT_EQ(step0.at("affineMatrix").at(i).at(l).get<double>(), interpolant.GetAffineMatrix()(i, l));
    }
    EXPECT_EQ(step0.at("translation").at(i).get<double>(), interpolant.GetTranslation()[i]);
  }
  EXPECT_EQ(file.at("steps").at(1).at("kernel"),
            nlohmann::json({ { "type", "gaussian" }, { "sigma", StepKernel(KernelType::Gaussian, 1).Parameter } }));
  EXPECT_EQ(file.at("steps").at(2).at("kernel"), nlohmann::json({ { "type", "biharmonic" } }));
}

// A hand-written file: integers where doubles are expected, no optional member.
TEST(CompositeMapJSON, ReadsMinimalHandWrittenFile)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_Minimal");
  const std::string path = (directory / "hand.json").string();
  std::ofstream(path) << R"({"format": "foldfree-composite-map", "formatVersion": 1, "dimension": 2,
    "coordinateSystem": "LPS", "units": "mm",
    "steps": [{"stepLength": 1, "kernel": {"type": "tps"}, "centres": [[0, 0], [10, 0], [0, 10]],
               "weights": [[1, 0], [-2, 0], [1, 0]], "affineMatrix": [[0, 0], [0, 0]], "translation": [3, -4]}]})";
  foldfree::CompositeMapFileInfo info;
  const CompositeMap<2> map = foldfree::ReadCompositeMap<2>(path, &info);
  EXPECT_EQ(info.Dimension, 2u);
  EXPECT_EQ(info.WriterVersion, "");
  EXPECT_EQ(info.MetadataJSON, "{}");
  ASSERT_EQ(map.GetNumberOfSteps(), 1u);
  EXPECT_EQ(map.GetStep(0).StepLength, 1.0);
  EXPECT_EQ(map.GetStep(0).Interpolant.GetKernel().Type, KernelType::ThinPlateSpline);
  // At the origin phi(r) = r^2 log r is 0 for the centre (0, 0) and 100 log 10 for the two others, so
  // u(0) = (1 * 0 - 2 * phi10 + 1 * phi10 + 3, -4) and, with step length 1, T(0) = u(0).
  const double phi10 = 100.0 * std::log(10.0);
  const VectorType<2> image = map.TransformPoint(VectorType<2>(0.0, 0.0));
  EXPECT_NEAR(image[0], 1.0 * 0.0 - 2.0 * phi10 + 1.0 * phi10 + 3.0, 1e-9);
  EXPECT_NEAR(image[1], -4.0, 1e-12);
}

TEST(CompositeMapJSON, InfoTellsTheDimensionAndReadRefusesTheOther)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_Dimension");
  const std::string path = (directory / "T2.json").string();
  foldfree::WriteCompositeMap(path, ThreeStepMap<2>({ KernelType::Biharmonic }, 3), "x", R"({"a": 1})");
  const foldfree::CompositeMapFileInfo info = foldfree::ReadCompositeMapInfo(path);
  EXPECT_EQ(info.Dimension, 2u);
  EXPECT_EQ(info.MetadataJSON, R"({"a":1})");
  try
  {
    foldfree::ReadCompositeMap<3>(path);
    ADD_FAILURE() << "a 2-D file was read as 3-D";
  }
  catch (const InputError & error)
  {
    EXPECT_EQ(std::string(error.what()), path + ": dimension: the file holds a 2-D map, expected a 3-D one");
  }
}

// ---- Bad input: every case throws InputError whose message begins with "<path>: <field>: ". ----

struct BadCase
{
  std::string Name;
  std::function<std::string(OrderedJson)> Make; // the file's text from a valid document
  std::string Field;                            // "" when the message names no field
  std::string Contains;
  // Which readers see the case: ReadCompositeMapInfo reads the steps in the file's own dimension, so a dimension
  // mismatch shows up differently there.
  enum class ReaderSet
  {
    Both,
    ReadOnly,
    InfoOnly
  };
  ReaderSet Readers{ ReaderSet::Both };
};

std::string
Dump(const OrderedJson & document)
{
  return document.dump(2);
}

// Text-level edits nlohmann cannot produce: a marker number in the document replaced by `replacement`.
std::function<std::string(OrderedJson)>
ReplaceMarker(std::function<void(OrderedJson &)> place, std::string replacement)
{
  return [place, replacement](OrderedJson document)
  {
    place(document);
    std::string text = Dump(document);
    const std::size_t at = text.find("424242.5");
    text.replace(at, 8, replacement);
    return text;
  };
}

std::function<std::string(OrderedJson)>
Edit(std::function<void(OrderedJson &)> edit)
{
  return [edit](OrderedJson document)
  {
    edit(document);
    return Dump(document);
  };
}

std::vector<BadCase>
BadCases()
{
  const auto marker = [](OrderedJson & d) { d["steps"][1]["centres"][2][1] = 424242.5; };
  return {
    { "EmptyFile", [](OrderedJson) { return std::string(); }, "", "not valid JSON: parse error at line 1" },
    { "Truncated", [](OrderedJson d) { return Dump(d).substr(0, 300); }, "", "not valid JSON: parse error at line" },
    { "SyntaxErrorInStep", ReplaceMarker(marker, "- 3"), "steps[1].centres[2][1]", "not valid JSON: parse error" },
    { "NumberOverflow", ReplaceMarker(marker, "1e999"), "steps[1].centres[2][1]", "number overflow parsing '1e999'" },
    { "NegativeOverflow", ReplaceMarker(marker, "-1e400"), "steps[1].centres[2][1]", "number overflow" },
    { "NaNLiteral", ReplaceMarker(marker, "NaN"), "steps[1].centres[2][1]", "not valid JSON" },
    { "DuplicateMember",
      [](OrderedJson d)
      {
        std::string text = Dump(d);
        text.insert(text.find("\"units\""), "\"units\": \"mm\",\n  ");
        return text;
      },
      "units",
      "duplicate member" },
    { "DuplicateStepMember",
      [](OrderedJson d)
      {
        std::string text = Dump(d);
        text.insert(text.find("\"stepLength\""), "\"stepLength\": 0.5, ");
        return text;
      },
      "steps[0].stepLength",
      "duplicate member" },
    { "TopLevelArray",
      [](OrderedJson) { return std::string("[]"); },
      "",
      "expected a JSON object at the top level, got an empty array" },
    { "FormatMissing", Edit([](OrderedJson & d) { d.erase("format"); }), "format", "required member is missing" },
    { "FormatWrong",
      Edit([](OrderedJson & d) { d["format"] = "foldfree-landmarks"; }),
      "format",
      "expected \"foldfree-composite-map\"" },
    { "FormatVersionNewer",
      Edit([](OrderedJson & d) { d["formatVersion"] = 2; }),
      "formatVersion",
      "unsupported version 2 (newer than this build): this build reads formatVersion 1" },
    { "FormatVersionNewerChecksNothingElse",
      Edit(
        [](OrderedJson & d)
        {
          d["formatVersion"] = 7;
          d.erase("steps");
          d["frames"] = 1;
        }),
      "formatVersion",
      "this build reads formatVersion 1" },
    { "FormatVersionZero", Edit([](OrderedJson & d) { d["formatVersion"] = 0; }), "formatVersion", "unsupported" },
    { "FormatVersionNegative", Edit([](OrderedJson & d) { d["formatVersion"] = -1; }), "formatVersion", "-1" },
    { "FormatVersionString",
      Edit([](OrderedJson & d) { d["formatVersion"] = "1"; }),
      "formatVersion",
      "expected an integer, got the string \"1\"" },
    { "FormatVersionFloat",
      Edit([](OrderedJson & d) { d["formatVersion"] = 1.5; }),
      "formatVersion",
      "expected an integer" },
    { "FormatVersionMissing",
      Edit([](OrderedJson & d) { d.erase("formatVersion"); }),
      "formatVersion",
      "required member is missing" },
    { "DimensionFour", Edit([](OrderedJson & d) { d["dimension"] = 4; }), "dimension", "expected 2 or 3, got 4" },
    { "DimensionMissing", Edit([](OrderedJson & d) { d.erase("dimension"); }), "dimension", "missing" },
    { "DimensionMismatch",
      Edit([](OrderedJson & d) { d["dimension"] = 2; }),
      "dimension",
      "the file holds a 2-D map, expected a 3-D one",
      BadCase::ReaderSet::ReadOnly },
    { "DimensionMismatchSeenByInfo",
      Edit([](OrderedJson & d) { d["dimension"] = 2; }),
      "steps[0].centres[0]",
      "expected 2 numbers, got an array of 3",
      BadCase::ReaderSet::InfoOnly },
    { "CoordinateSystemRAS",
      Edit([](OrderedJson & d) { d["coordinateSystem"] = "RAS"; }),
      "coordinateSystem",
      "expected \"LPS\"" },
    { "UnitsMetres", Edit([](OrderedJson & d) { d["units"] = "m"; }), "units", "expected \"mm\"" },
    { "UnitsMissing", Edit([](OrderedJson & d) { d.erase("units"); }), "units", "missing" },
    { "UnknownTopLevelMember",
      Edit([](OrderedJson & d) { d["transform"] = 1; }),
      "transform",
      "unknown member of the transform file" },
    { "DescriptionNotString", Edit([](OrderedJson & d) { d["description"] = 5; }), "description", "expected a string" },
    { "WriterNotObject", Edit([](OrderedJson & d) { d["writer"] = 5; }), "writer", "expected an object, got 5" },
    { "WriterVersionNumber",
      Edit([](OrderedJson & d) { d["writer"]["version"] = 3; }),
      "writer.version",
      "expected a string" },
    { "WriterUnknownMember",
      Edit([](OrderedJson & d) { d["writer"]["date"] = "today"; }),
      "writer.date",
      "unknown member of the writer object" },
    { "MetadataArray",
      Edit([](OrderedJson & d) { d["metadata"] = OrderedJson::array(); }),
      "metadata",
      "expected an object, got an empty array" },
    { "StepsMissing", Edit([](OrderedJson & d) { d.erase("steps"); }), "steps", "required member is missing" },
    { "StepsObject", Edit([](OrderedJson & d) { d["steps"] = OrderedJson::object(); }), "steps", "expected an array" },
    { "StepNotObject", Edit([](OrderedJson & d) { d["steps"][1] = 3; }), "steps[1]", "expected an object, got 3" },
    { "StepUnknownMember",
      Edit([](OrderedJson & d) { d["steps"][2]["jacobian"] = 1; }),
      "steps[2].jacobian",
      "unknown member of a step" },
    { "StepLengthMissing",
      Edit([](OrderedJson & d) { d["steps"][1].erase("stepLength"); }),
      "steps[1].stepLength",
      "required member is missing" },
    { "StepLengthZero",
      Edit([](OrderedJson & d) { d["steps"][1]["stepLength"] = 0.0; }),
      "steps[1].stepLength",
      "expected a number in (0, 1], got 0.0" },
    { "StepLengthNegative",
      Edit([](OrderedJson & d) { d["steps"][1]["stepLength"] = -0.5; }),
      "steps[1].stepLength",
      "(0, 1]" },
    { "StepLengthJustAboveOne",
      Edit([](OrderedJson & d) { d["steps"][1]["stepLength"] = std::nextafter(1.0, 2.0); }),
      "steps[1].stepLength",
      "(0, 1]" },
    { "StepLengthString",
      Edit([](OrderedJson & d) { d["steps"][1]["stepLength"] = "0.5"; }),
      "steps[1].stepLength",
      "expected a number, got the string \"0.5\"" },
    { "KernelMissing",
      Edit([](OrderedJson & d) { d["steps"][0].erase("kernel"); }),
      "steps[0].kernel",
      "required member is missing" },
    { "KernelString",
      Edit([](OrderedJson & d) { d["steps"][0]["kernel"] = "gaussian"; }),
      "steps[0].kernel",
      "expected an object" },
    { "KernelTypeUnknown",
      Edit([](OrderedJson & d) { d["steps"][2]["kernel"]["type"] = "cubic"; }),
      "steps[2].kernel.type",
      "unknown kernel 'cubic'" },
    { "KernelTypeAlias",
      Edit([](OrderedJson & d) { d["steps"][2]["kernel"]["type"] = "thin-plate-spline"; }),
      "steps[2].kernel.type",
      "spelled \"tps\"" },
    { "KernelTypeMissing",
      Edit([](OrderedJson & d) { d["steps"][2]["kernel"].erase("type"); }),
      "steps[2].kernel.type",
      "missing" },
    { "GaussianSigmaMissing",
      Edit([](OrderedJson & d) { d["steps"][0]["kernel"].erase("sigma"); }),
      "steps[0].kernel.sigma",
      "required member is missing" },
    { "GaussianSigmaNegative",
      Edit([](OrderedJson & d) { d["steps"][0]["kernel"]["sigma"] = -1.0; }),
      "steps[0].kernel.sigma",
      "sigma must be a finite positive length" },
    { "GaussianWithSupport",
      Edit(
        [](OrderedJson & d)
        {
          d["steps"][0]["kernel"].erase("sigma");
          d["steps"][0]["kernel"]["support"] = 3.0;
        }),
      "steps[0].kernel.support",
      "unknown member of a gaussian kernel" },
    { "WendlandSupportZero",
      Edit([](OrderedJson & d) { d["steps"][1]["kernel"]["support"] = 0; }),
      "steps[1].kernel.support",
      "support must be a finite positive length" },
    { "WendlandSupportNull",
      Edit([](OrderedJson & d) { d["steps"][1]["kernel"]["support"] = nullptr; }),
      "steps[1].kernel.support",
      "expected a number, got null" },
    { "TpsWithSigma",
      Edit([](OrderedJson & d) { d["steps"][2]["kernel"]["sigma"] = 3.0; }),
      "steps[2].kernel.sigma",
      "unknown member of a tps kernel" },
    { "CentresNotArray",
      Edit([](OrderedJson & d) { d["steps"][1]["centres"] = 1; }),
      "steps[1].centres",
      "expected an array of rows of 3 numbers" },
    { "CentreRowShort",
      Edit([](OrderedJson & d) { d["steps"][1]["centres"][2].erase(0); }),
      "steps[1].centres[2]",
      "expected 3 numbers, got an array of 2" },
    { "WeightRowShort",
      Edit([](OrderedJson & d) { d["steps"][1]["weights"][2].erase(0); }),
      "steps[1].weights[2]",
      "expected 3 numbers, got an array of 2" },
    { "WeightString",
      Edit([](OrderedJson & d) { d["steps"][1]["weights"][2][1] = "x"; }),
      "steps[1].weights[2][1]",
      "expected a number" },
    { "WeightRowMissing",
      Edit([](OrderedJson & d) { d["steps"][1]["weights"].erase(4); }),
      "steps[1].weights",
      "7 rows for 8 centres" },
    { "WeightsMissing",
      Edit([](OrderedJson & d) { d["steps"][1].erase("weights"); }),
      "steps[1].weights",
      "required member is missing" },
    { "AffineTwoRows",
      Edit([](OrderedJson & d) { d["steps"][0]["affineMatrix"].erase(2); }),
      "steps[0].affineMatrix",
      "expected 3 rows of 3 numbers, got an array of 2" },
    { "AffineRowLong",
      Edit([](OrderedJson & d) { d["steps"][0]["affineMatrix"][1].push_back(0.0); }),
      "steps[0].affineMatrix[1]",
      "expected 3 numbers, got an array of 4" },
    { "AffineBoolean",
      Edit([](OrderedJson & d) { d["steps"][0]["affineMatrix"][2][2] = true; }),
      "steps[0].affineMatrix[2][2]",
      "expected a number, got true" },
    { "TranslationShort",
      Edit([](OrderedJson & d) { d["steps"][2]["translation"].erase(1); }),
      "steps[2].translation",
      "expected 3 numbers" },
    { "TranslationMissing",
      Edit([](OrderedJson & d) { d["steps"][2].erase("translation"); }),
      "steps[2].translation",
      "missing" },
  };
}

std::string
ErrorOf(const std::function<void()> & read)
{
  try
  {
    read();
  }
  catch (const InputError & error)
  {
    return error.what();
  }
  return "(no InputError)";
}

TEST(CompositeMapJSONBadInput, EveryCaseNamesThePathAndTheField)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_BadInput");
  const std::string validPath = (directory / "valid.json").string();
  foldfree::WriteCompositeMap(
    validPath, ThreeStepMap<3>({ KernelType::Gaussian, KernelType::Wendland, KernelType::ThinPlateSpline }, 7), "x");
  const OrderedJson valid = OrderedJson::parse(foldfree::testing::ReadText(validPath));
  ASSERT_NO_THROW(foldfree::ReadCompositeMap<3>(validPath));

  for (const BadCase & bad : BadCases())
  {
    SCOPED_TRACE(bad.Name);
    const std::string path = (directory / (bad.Name + ".json")).string();
    std::ofstream(path, std::ios::binary) << bad.Make(valid);
    const std::string prefix = path + ": " + (bad.Field.empty() ? "" : bad.Field + ": ");
    std::vector<std::pair<const char *, std::function<void()>>> readers;
    if (bad.Readers != BadCase::ReaderSet::InfoOnly)
    {
      readers.emplace_back("ReadCompositeMap<3>", [&] { foldfree::ReadCompositeMap<3>(path); });
    }
    if (bad.Readers != BadCase::ReaderSet::ReadOnly)
    {
      readers.emplace_back("ReadCompositeMapInfo", [&] { foldfree::ReadCompositeMapInfo(path); });
    }
    for (const auto & [reader, read] : readers)
    {
      const std::string error = ErrorOf(read);
      EXPECT_EQ(error.rfind(prefix, 0), 0u) << reader << ": " << error;
      EXPECT_NE(error.find(bad.Contains, prefix.size()), std::string::npos) << reader << ": " << error;
    }
  }
}

TEST(CompositeMapJSONBadInput, MissingFileAndFolder)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_Missing");
  const std::string missing = (directory / "none.json").string();
  EXPECT_EQ(ErrorOf([&] { foldfree::ReadCompositeMap<2>(missing); }),
            missing + ": cannot open the transform file (no such file)");
  EXPECT_EQ(ErrorOf([&] { foldfree::ReadCompositeMapInfo(directory.string()); }),
            directory.string() + ": is a folder, not a transform file");
}

// ---- Writing ----

// Nothing but `expected` in the folder: no temporary file left behind.
void
ExpectFolderHolds(const std::filesystem::path & directory, const std::vector<std::string> & expected)
{
  std::vector<std::string> names;
  for (const auto & entry : std::filesystem::directory_iterator(directory))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, expected);
}

TEST(CompositeMapJSONWrite, RefusesMetadataThatIsNotAnObject)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_BadMetadata");
  const std::string path = (directory / "T.json").string();
  const CompositeMap<2> map = ThreeStepMap<2>({ KernelType::ThinPlateSpline }, 1);
  const std::pair<std::string, std::string> cases[] = {
    { "[1, 2]", "metadata: expected the text of a JSON object, got an array of 2" },
    { "\"text\"", "metadata: expected the text of a JSON object, got the string \"text\"" },
    { "", "metadata: not valid JSON: parse error at line 1" },
    { "{\"a\": }", "metadata.a: not valid JSON: parse error at line 1, column 7" },
    { "{} {}", "metadata: not valid JSON: parse error" },
    { "{\"a\": 1, \"a\": 2}", "metadata.a: duplicate member" },
  };
  for (const auto & [metadata, expected] : cases)
  {
    const std::string error = ErrorOf([&] { foldfree::WriteCompositeMap(path, map, "x", metadata); });
    EXPECT_EQ(error.rfind(path + ": " + expected, 0), 0u) << metadata << " -> " << error;
  }
  ExpectFolderHolds(directory, {});
}

TEST(CompositeMapJSONWrite, UnwritablePathThrowsAndLeavesNoFile)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_Unwritable");
  const std::string path = (directory / "no-such-folder" / "T.json").string();
  const std::string error =
    ErrorOf([&] { foldfree::WriteCompositeMap(path, ThreeStepMap<3>({ KernelType::Biharmonic }, 2), "x"); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(path));
  ExpectFolderHolds(directory, {});
}

// A map the reader would refuse is refused before the file is touched: an existing file stays as it was.
TEST(CompositeMapJSONWrite, UnreadableMapLeavesTheExistingFile)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_KeepExisting");
  const std::string path = (directory / "T.json").string();
  const CompositeMap<3> good = ThreeStepMap<3>({ KernelType::Wendland }, 4);
  foldfree::WriteCompositeMap(path, good, "x");
  const std::string before = foldfree::testing::ReadText(path);

  const RBFInterpolant<3> & fitted = good.GetStep(1).Interpolant;
  PointMatrix<3> weights = fitted.GetWeights();
  weights(5, 2) = std::numeric_limits<double>::quiet_NaN();
  RBFInterpolant<3> withNaN;
  withNaN.SetCoefficients(
    fitted.GetKernel(), fitted.GetCentres(), weights, fitted.GetAffineMatrix(), fitted.GetTranslation());
  CompositeMap<3> nanMap;
  nanMap.AppendStep(good.GetStep(0).Interpolant, 0.5);
  nanMap.AppendStep(withNaN, 0.5);
  EXPECT_EQ(ErrorOf([&] { foldfree::WriteCompositeMap(path, nanMap, "x"); }),
            path + ": steps[1].weights[5]: not a finite number; the transform file would not be readable");

  RBFInterpolant<3> infiniteTranslation;
  infiniteTranslation.SetCoefficients(fitted.GetKernel(),
                                      fitted.GetCentres(),
                                      fitted.GetWeights(),
                                      fitted.GetAffineMatrix(),
                                      VectorType<3>(0.0, std::numeric_limits<double>::infinity(), 0.0));
  CompositeMap<3> infiniteMap;
  infiniteMap.AppendStep(infiniteTranslation, 1.0);
  EXPECT_EQ(
    ErrorOf([&] { foldfree::WriteCompositeMap(path, infiniteMap, "x"); }).rfind(path + ": steps[0].translation: ", 0),
    0u);

  for (const double stepLength : { 0.0, -1.0, 1.5, std::numeric_limits<double>::quiet_NaN() })
  {
    CompositeMap<3> badStep;
    badStep.AppendStep(fitted, stepLength);
    const std::string error = ErrorOf([&] { foldfree::WriteCompositeMap(path, badStep, "x"); });
    EXPECT_EQ(error.rfind(path + ": steps[0].stepLength: ", 0), 0u) << error;
  }

  const std::string badUtf8 = "1.0\xff";
  EXPECT_EQ(ErrorOf([&] { foldfree::WriteCompositeMap(path, good, badUtf8); }).rfind(path + ": writer.version: ", 0),
            0u);

  EXPECT_EQ(foldfree::testing::ReadText(path), before);
  ExpectFolderHolds(directory, { "T.json" });
}

TEST(CompositeMapJSONWrite, ReplacesAnExistingFile)
{
  const auto directory = foldfree::testing::TestOutputDirectory("CompositeMapJSON_Replace");
  const std::string path = (directory / "T.json").string();
  foldfree::WriteCompositeMap(path, ThreeStepMap<2>({ KernelType::Gaussian }, 8), "old");
  const CompositeMap<2> second = ThreeStepMap<2>({ KernelType::Wendland }, 9);
  foldfree::WriteCompositeMap(path, second, "new");
  foldfree::CompositeMapFileInfo info;
  ExpectSameMap(second, foldfree::ReadCompositeMap<2>(path, &info));
  EXPECT_EQ(info.WriterVersion, "new");
  ExpectFolderHolds(directory, { "T.json" });
}

} // namespace
