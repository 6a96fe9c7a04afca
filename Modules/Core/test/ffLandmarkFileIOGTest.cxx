#include "ffLandmarkFileIO.h"
#include "ffInputError.h"

#include "ffInputErrorExpectations.h"
#include "ffInputErrorMessage.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

namespace
{
using foldfree::CoordinateSystem;
using foldfree::ImageGeometry;
using foldfree::LandmarkSet;

using foldfree::testing::ExpectInputError;
using foldfree::testing::WriteFile;

std::string
ExpectReadError(const std::string & path, const std::vector<std::string> & expected = {})
{
  return ExpectInputError([&]() { foldfree::ReadLandmarkSet(path); }, path, expected);
}

Eigen::MatrixXd
Rows(std::initializer_list<std::initializer_list<double>> rows)
{
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::Index r = 0;
  for (const auto & row : rows)
  {
    Eigen::Index c = 0;
    for (double value : row)
    {
      matrix(r, c++) = value;
    }
    ++r;
  }
  return matrix;
}

void
ExpectPointsNear(const Eigen::MatrixXd & actual, const Eigen::MatrixXd & expected, double tolerance)
{
  ASSERT_EQ(actual.rows(), expected.rows());
  ASSERT_EQ(actual.cols(), expected.cols());
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tolerance) << "actual\n" << actual << "\nexpected\n" << expected;
}

/** Points with digits that a 6-digit default stream would lose, and labels that need CSV quoting. */
LandmarkSet
AwkwardSet()
{
  LandmarkSet set;
  set.Points = Rows({ { 0.1 + 0.2, -12.345678901234567, 1.0 / 3.0 },
                      { -1e-7, 98765.43210987654, -0.0 },
                      { 2.0 / 7.0, 1e5 + 1.0 / 9.0, -3.141592653589793 } });
  set.Labels = { "F-1", "left, anterior", "say \"hi\"" };
  return set;
}

/** The orientation of the elastix test grid: x and y flipped (an LPS image stored RAS-wise), anisotropic. */
ImageGeometry
FlippedGeometry()
{
  ImageGeometry geometry;
  geometry.Origin = Eigen::Vector3d(10.0, -20.0, 5.0);
  geometry.Spacing = Eigen::Vector3d(0.9, 1.1, 1.3);
  geometry.Direction = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  return geometry;
}

constexpr const char * RasFcsvBody =
  "vtkMRMLMarkupsFiducialNode_0,10.5,-20.25,30,0,0,0,1,1,1,0,F-1,,vtkMRMLScalarVolumeNode1\n"
  "vtkMRMLMarkupsFiducialNode_1,-1,2,-3.75,0,0,0,1,1,1,0,\"tip, left\",a note,\n"
  "vtkMRMLMarkupsFiducialNode_2,0,0,0,0,0,0,1,1,1,0,F-3,,\n";

// x and y negated by hand from RasFcsvBody; z unchanged.
const Eigen::MatrixXd RasFcsvBodyInLps = Rows({ { -10.5, 20.25, 30 }, { 1, -2, -3.75 }, { -0, -0, 0 } });
const Eigen::MatrixXd RasFcsvBodyAsWritten = Rows({ { 10.5, -20.25, 30 }, { -1, 2, -3.75 }, { 0, 0, 0 } });
} // namespace

TEST(LandmarkFileIOFcsv, ReadsRASAsLPSWithLabels)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOFcsv.RAS");
  for (const char * system : { "0", "RAS" })
  {
    const std::string path =
      WriteFile(directory / (std::string("ras-") + system + ".fcsv"),
                std::string("# Markups fiducial file version = 4.11\n# CoordinateSystem = ") + system +
                  "\n# columns = "
                  "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n" +
                  RasFcsvBody);
    const LandmarkSet set = foldfree::ReadLandmarkSet(path);
    ExpectPointsNear(set.Points, RasFcsvBodyInLps, 0.0);
    EXPECT_EQ(set.Labels, (std::vector<std::string>{ "F-1", "tip, left", "F-3" }));
  }
}

TEST(LandmarkFileIOFcsv, ReadsLPSUnchanged)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOFcsv.LPS");
  for (const char * system : { "1", "LPS", "lps" })
  {
    const std::string path = WriteFile(directory / (std::string("lps-") + system + ".FCSV"),
                                       std::string("# Markups fiducial file version = 5.0\n# CoordinateSystem = ") +
                                         system + "\n" + RasFcsvBody);
    ExpectPointsNear(foldfree::ReadLandmarkSet(path).Points, RasFcsvBodyAsWritten, 0.0);
  }
}

TEST(LandmarkFileIOFcsv, LegacyHeaderWithoutCoordinateSystemIsRAS)
{
  // Slicer 4.4-4.10 wrote only the version and columns lines, and meant RAS.
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOFcsv.Legacy");
  const std::string path =
    WriteFile(directory / "legacy.fcsv",
              std::string("# Markups fiducial file version = 4.4\n"
                          "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\r\n") +
                RasFcsvBody);
  ExpectPointsNear(foldfree::ReadLandmarkSet(path).Points, RasFcsvBodyInLps, 0.0);
}

TEST(LandmarkFileIOFcsv, ColumnsHeaderLocatesFields)
{
  // Slicer 3 fiducial lists put the label first; no CoordinateSystem line means RAS.
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOFcsv.Columns");
  const std::string path = WriteFile(directory / "slicer3.fcsv",
                                     "# Fiducial List file slicer3.fcsv\n# numPoints = 2\n"
                                     "# columns = label,x,y,z,sel,vis\n"
                                     "apex,1.5,2.5,3.5,1,1\n"
                                     "base, -4 , 5e1 ,+6,1,1\n");
  const LandmarkSet set = foldfree::ReadLandmarkSet(path);
  ExpectPointsNear(set.Points, Rows({ { -1.5, -2.5, 3.5 }, { 4, -50, 6 } }), 0.0);
  EXPECT_EQ(set.Labels, (std::vector<std::string>{ "apex", "base" }));
}

TEST(LandmarkFileIOMarkupsJson, ReadsRASAndLPSToLPS)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOMarkupsJson.Read");
  const auto markups = [](const std::string & systemField)
  {
    return "{\"@schema\": \"https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/"
           "Resources/Schema/markups-schema-v1.0.3.json#\",\n"
           " \"markups\": [{\"type\": \"Fiducial\", " +
           systemField +
           " \"coordinateUnits\": \"mm\",\n"
           "  \"controlPoints\": [\n"
           "   {\"id\": \"1\", \"label\": \"nasion\", \"position\": [12.5, -3, 40.25], \"positionStatus\": "
           "\"defined\"},\n"
           "   {\"id\": \"2\", \"label\": \"inion\", \"position\": [-7, 88, -1e-3]}]}]}\n";
  };
  const std::vector<std::string> labels{ "nasion", "inion" };
  // RAS (stated, and the schema's default when absent): x and y negated by hand.
  const Eigen::MatrixXd fromRas = Rows({ { -12.5, 3, 40.25 }, { 7, -88, -1e-3 } });
  for (const auto & [name, field] : { std::pair<std::string, std::string>{ "ras", "\"coordinateSystem\": \"RAS\"," },
                                      std::pair<std::string, std::string>{ "default", "" } })
  {
    const LandmarkSet set = foldfree::ReadLandmarkSet(WriteFile(directory / (name + ".mrk.json"), markups(field)));
    ExpectPointsNear(set.Points, fromRas, 0.0);
    EXPECT_EQ(set.Labels, labels);
  }
  const LandmarkSet lps =
    foldfree::ReadLandmarkSet(WriteFile(directory / "lps.MRK.JSON", markups("\"coordinateSystem\": \"LPS\",")));
  ExpectPointsNear(lps.Points, Rows({ { 12.5, -3, 40.25 }, { -7, 88, -1e-3 } }), 0.0);
  EXPECT_EQ(lps.Labels, labels);
}

TEST(LandmarkFileIOPts, ReadsPointsAndIndices)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOPts.Read");
  const LandmarkSet points =
    foldfree::ReadLandmarkSet(WriteFile(directory / "points.pts", "point\n2\n1.5 -2 3\n  4\t5 6  \n\n"));
  ExpectPointsNear(points.Points, Rows({ { 1.5, -2, 3 }, { 4, 5, 6 } }), 0.0);
  EXPECT_EQ(points.Labels.size(), 2u);

  // Two values per line are a 2-D point: z = 0.
  const LandmarkSet flat = foldfree::ReadLandmarkSet(WriteFile(directory / "flat.pts", "point\n2\n1 2\n3 4\n"));
  ExpectPointsNear(flat.Points, Rows({ { 1, 2, 0 }, { 3, 4, 0 } }), 0.0);

  // Index (1, 2, 3) on FlippedGeometry: (10 - 1 * 0.9, -20 - 2 * 1.1, 5 + 3 * 1.3) = (9.1, -22.2, 8.9).
  const ImageGeometry geometry = FlippedGeometry();
  const LandmarkSet indices =
    foldfree::ReadLandmarkSet(WriteFile(directory / "index.pts", "index\n2\n1 2 3\n0 0 0\n"), &geometry);
  ExpectPointsNear(indices.Points, Rows({ { 9.1, -22.2, 8.9 }, { 10, -20, 5 } }), 1e-12);

  // A rotated grid tells Direction * diag(Spacing) from diag(Spacing) * Direction: index axis i points along +y
  // (LPS), axis j along -x. Index (1, 1, 1) scaled by spacing (2, 3, 4) is (2, 3, 4) along (i, j, k), which is
  // (-3, 2, 4) in LPS; plus origin (1, 1, 1): (-2, 3, 5). (The other order would give (-1, 4, 5).)
  ImageGeometry rotated;
  rotated.Origin = Eigen::Vector3d(1, 1, 1);
  rotated.Spacing = Eigen::Vector3d(2, 3, 4);
  rotated.Direction << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const LandmarkSet rotatedIndex =
    foldfree::ReadLandmarkSet(WriteFile(directory / "rotated.pts", "index\n1\n1 1 1\n"), &rotated);
  ExpectPointsNear(rotatedIndex.Points, Rows({ { -2, 3, 5 } }), 1e-12);
}

TEST(LandmarkFileIOCsv, ReadsColumnsInAnyOrder)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOCsv.Read");
  const std::string path = WriteFile(directory / "points.txt",
                                     "\xEF\xBB\xBF# written by a spreadsheet\n"
                                     "Label,Z,X,Y\n"
                                     "a,3,1,2\n"
                                     "\n"
                                     "\"b,c\",-6,-4,-5\n");
  const LandmarkSet set = foldfree::ReadLandmarkSet(path);
  ExpectPointsNear(set.Points, Rows({ { 1, 2, 3 }, { -4, -5, -6 } }), 0.0);
  EXPECT_EQ(set.Labels, (std::vector<std::string>{ "a", "b,c" }));
}

// Spreadsheet exports: a UTF-8 byte order mark, and lines ended by CR alone or CR LF, in every text format.
TEST(LandmarkFileIOCsv, EveryTextFormatReadsAByteOrderMarkAndCROnlyLines)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOCsv.LineEnds");
  const std::vector<std::pair<std::string, std::string>> files = {
    { "points.csv", "x,y,z\n1,2,3\n-4,-5,-6.5\n" },
    { "points.txt", "label,x,y,z\na,1,2,3\nb,-4,-5,-6.5\n" },
    { "points.pts", "point\n2\n1 2 3\n-4 -5 -6.5\n" },
    { "points.fcsv",
      "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
      "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
      "1,1,2,3,0,0,0,1,1,1,0,a,,\n2,-4,-5,-6.5,0,0,0,1,1,1,0,b,,\n" },
  };
  for (const auto & [name, text] : files)
  {
    for (const std::string end : { "\r", "\r\n" })
    {
      std::string exported = "\xEF\xBB\xBF";
      for (const char c : text)
      {
        exported += c == '\n' ? end : std::string(1, c);
      }
      const LandmarkSet set = foldfree::ReadLandmarkSet(WriteFile(directory / name, exported));
      ExpectPointsNear(set.Points, Rows({ { 1, 2, 3 }, { -4, -5, -6.5 } }), 0.0);
    }
  }
}

TEST(LandmarkFileIORoundTrip, EveryFormatReproducesPointsAndLabels)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIORoundTrip.Formats");
  const LandmarkSet set = AwkwardSet();
  struct Case
  {
    std::string Name;
    CoordinateSystem System;
    bool HasLabels;
  };
  for (const Case & test : { Case{ "ras.fcsv", CoordinateSystem::RAS, true },
                             Case{ "lps.fcsv", CoordinateSystem::LPS, true },
                             Case{ "ras.mrk.json", CoordinateSystem::RAS, true },
                             Case{ "lps.mrk.json", CoordinateSystem::LPS, true },
                             Case{ "points.csv", CoordinateSystem::LPS, true },
                             Case{ "points.pts", CoordinateSystem::LPS, false } })
  {
    SCOPED_TRACE(test.Name);
    const std::string path = (directory / test.Name).string();
    foldfree::WriteLandmarkSet(path, set, test.System);
    const LandmarkSet read = foldfree::ReadLandmarkSet(path);
    ExpectPointsNear(read.Points, set.Points, 1e-12);
    EXPECT_EQ(read.Labels, test.HasLabels ? set.Labels : std::vector<std::string>(3, ""));
  }
}

TEST(LandmarkFileIORoundTrip, PtsIndexThroughFlippedAnisotropicGeometry)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIORoundTrip.Index");
  const ImageGeometry geometry = FlippedGeometry();
  const std::string path = (directory / "index.pts").string();
  LandmarkSet set;
  set.Points = Rows({ { 9.1, -22.2, 8.9 }, { -3.25, 7.5, 100.125 } });
  foldfree::WriteLandmarkSet(path, set, CoordinateSystem::LPS, true, &geometry);

  // Independently: the first point is index (1, 2, 3) (see ReadsPointsAndIndices).
  std::istringstream text(foldfree::testing::ReadText(path));
  std::string kind;
  int count = 0;
  Eigen::Vector3d index;
  text >> kind >> count >> index[0] >> index[1] >> index[2];
  EXPECT_EQ(kind, "index");
  EXPECT_EQ(count, 2);
  EXPECT_LE((index - Eigen::Vector3d(1, 2, 3)).cwiseAbs().maxCoeff(), 1e-12) << index.transpose();

  ExpectPointsNear(foldfree::ReadLandmarkSet(path, &geometry).Points, set.Points, 1e-12);
}

TEST(LandmarkFileIORoundTrip, RASFcsvTextHoldsNegatedXY)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIORoundTrip.RASText");
  const LandmarkSet set = AwkwardSet();
  const std::string path = (directory / "ras.fcsv").string();
  foldfree::WriteLandmarkSet(path, set, CoordinateSystem::RAS);

  std::istringstream text(foldfree::testing::ReadText(path));
  std::string line;
  bool saysRas = false;
  Eigen::Index row = 0;
  while (std::getline(text, line))
  {
    if (line == "# CoordinateSystem = RAS")
    {
      saysRas = true;
    }
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream fields(line);
    std::string id, x, y, z;
    std::getline(fields, id, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    std::getline(fields, z, ',');
    ASSERT_LT(row, set.Points.rows());
    EXPECT_EQ(std::stod(x), -set.Points(row, 0)) << line;
    EXPECT_EQ(std::stod(y), -set.Points(row, 1)) << line;
    EXPECT_EQ(std::stod(z), set.Points(row, 2)) << line;
    ++row;
  }
  EXPECT_TRUE(saysRas);
  EXPECT_EQ(row, set.Points.rows());

  foldfree::WriteLandmarkSet((directory / "ras.mrk.json").string(), set, CoordinateSystem::RAS);
  EXPECT_NE(foldfree::testing::ReadText(directory / "ras.mrk.json").find("\"coordinateSystem\": \"RAS\""),
            std::string::npos);
}

TEST(LandmarkFileIOPairs, ReadsPairTable)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOPairs.Table");
  const std::string path = WriteFile(directory / "pairs.csv",
                                     "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z,label\n"
                                     "1,2,3,4,5,6,a\n"
                                     "-1,-2,-3,-4,-5,-6,b\n");
  const foldfree::LandmarkPairs pairs = foldfree::ReadLandmarkPairs(path);
  ExpectPointsNear(pairs.Fixed, Rows({ { 1, 2, 3 }, { -1, -2, -3 } }), 0.0);
  ExpectPointsNear(pairs.Moving, Rows({ { 4, 5, 6 }, { -4, -5, -6 } }), 0.0);
  EXPECT_EQ(pairs.Labels, (std::vector<std::string>{ "a", "b" }));

  const std::string bad =
    WriteFile(directory / "bad.csv", "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n1,2,3,4,x,6\n");
  const std::string message =
    ExpectInputError([&]() { foldfree::ReadLandmarkPairs(bad); }, bad, { "line 2", "moving_y" });
  EXPECT_EQ(message.find(bad, 1), std::string::npos) << "the path is named twice: " << message;
}

TEST(LandmarkFileIOPairs, TwoFilesInMixedFormats)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOPairs.Mixed");
  // Fixed in Slicer RAS, moving in elastix LPS: the pair (i) is fixed row i with moving row i.
  const std::string fixedPath = WriteFile(directory / "fixed.fcsv",
                                          "# CoordinateSystem = RAS\n"
                                          "1,10,20,30,0,0,0,1,1,1,0,A,,\n"
                                          "2,-5,6,7,0,0,0,1,1,1,0,B,,\n");
  const std::string movingPath = WriteFile(directory / "moving.pts", "point\n2\n-11 -21 31\n4 -5 8\n");
  const foldfree::LandmarkPairs pairs = foldfree::ReadLandmarkPairs(fixedPath, movingPath);
  ExpectPointsNear(pairs.Fixed, Rows({ { -10, -20, 30 }, { 5, -6, 7 } }), 0.0);
  ExpectPointsNear(pairs.Moving, Rows({ { -11, -21, 31 }, { 4, -5, 8 } }), 0.0);
  EXPECT_EQ(pairs.Labels, (std::vector<std::string>{ "A", "B" }));
}

TEST(LandmarkFileIOPairs, SameLabelsInAnotherOrderPairByLabel)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOPairs.Labels");
  const std::string fixedPath = WriteFile(directory / "fixed.csv", "x,y,z,label\n1,0,0,A\n0,1,0,B\n0,0,1,C\n");
  const std::string movingPath = WriteFile(directory / "moving.mrk.json",
                                           "{\"markups\": [{\"coordinateSystem\": \"LPS\", \"controlPoints\": ["
                                           "{\"label\": \"C\", \"position\": [0, 0, 3]},"
                                           "{\"label\": \"A\", \"position\": [3, 0, 0]},"
                                           "{\"label\": \"B\", \"position\": [0, 3, 0]}]}]}");
  const foldfree::LandmarkPairs pairs = foldfree::ReadLandmarkPairs(fixedPath, movingPath);
  ExpectPointsNear(pairs.Moving, Rows({ { 3, 0, 0 }, { 0, 3, 0 }, { 0, 0, 3 } }), 0.0);
  EXPECT_EQ(pairs.Labels, (std::vector<std::string>{ "A", "B", "C" }));

  // Different names (Slicer's F-1.. and M-1..) pair by order.
  const std::string otherPath = WriteFile(directory / "other.csv", "x,y,z,label\n7,0,0,M-1\n0,7,0,M-2\n0,0,7,M-3\n");
  ExpectPointsNear(
    foldfree::ReadLandmarkPairs(fixedPath, otherPath).Moving, Rows({ { 7, 0, 0 }, { 0, 7, 0 }, { 0, 0, 7 } }), 0.0);
  // A missing label anywhere means order.
  const std::string partlyPath = WriteFile(directory / "partly.csv", "x,y,z,label\n0,0,9,C\n9,0,0,\n0,9,0,B\n");
  ExpectPointsNear(
    foldfree::ReadLandmarkPairs(fixedPath, partlyPath).Moving, Rows({ { 0, 0, 9 }, { 9, 0, 0 }, { 0, 9, 0 } }), 0.0);
}

// One renamed label used to pair every point by order silently (a different warp): labels that pair in part are an
// error naming the odd ones, unless pairing by order is asked for.
TEST(LandmarkFileIOPairs, LabelsThatMatchInPartAreRefusedNamingThem)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOPairs.PartialLabels");
  const std::string fixedPath =
    WriteFile(directory / "fixed.csv", "x,y,z,label\n1,0,0,nasion\n0,1,0,inion\n0,0,1,vertex\n");
  const std::string movingPath =
    WriteFile(directory / "moving.csv", "x,y,z,label\n0,0,3,vertex\n3,0,0,Nasion\n0,3,0,inion\n");
  const std::string message =
    foldfree::testing::InputErrorMessage([&] { foldfree::ReadLandmarkPairs(fixedPath, movingPath); });
  for (const std::string & expected : { fixedPath,
                                        movingPath,
                                        std::string("'nasion' only in"),
                                        std::string("'Nasion' only in"),
                                        std::string("--pair-by-order") })
  {
    EXPECT_NE(message.find(expected), std::string::npos) << "expected '" << expected << "' in " << message;
  }
  const foldfree::LandmarkPairs byOrder =
    foldfree::ReadLandmarkPairs(fixedPath, movingPath, nullptr, foldfree::LandmarkPairing::ByOrder);
  ExpectPointsNear(byOrder.Moving, Rows({ { 0, 0, 3 }, { 3, 0, 0 }, { 0, 3, 0 } }), 0.0);
  // Asked for by order, the same labels in another order pair by order too.
  const std::string shuffledPath =
    WriteFile(directory / "shuffled.csv", "x,y,z,label\n0,0,3,vertex\n3,0,0,nasion\n0,3,0,inion\n");
  ExpectPointsNear(
    foldfree::ReadLandmarkPairs(fixedPath, shuffledPath).Moving, Rows({ { 3, 0, 0 }, { 0, 3, 0 }, { 0, 0, 3 } }), 0.0);
  ExpectPointsNear(
    foldfree::ReadLandmarkPairs(fixedPath, shuffledPath, nullptr, foldfree::LandmarkPairing::ByOrder).Moving,
    Rows({ { 0, 0, 3 }, { 3, 0, 0 }, { 0, 3, 0 } }),
    0.0);
}

TEST(LandmarkFileIOPairs, CountMismatchNamesBothFilesAndCounts)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOPairs.Count");
  const std::string fixedPath = WriteFile(directory / "fixed.csv", "x,y,z\n1,2,3\n4,5,6\n7,8,9\n");
  const std::string movingPath = WriteFile(directory / "moving.pts", "point\n2\n1 2 3\n4 5 6\n");
  ExpectInputError(
    [&]() { foldfree::ReadLandmarkPairs(fixedPath, movingPath); }, fixedPath, { movingPath, "3 fixed", "2 moving" });
}

TEST(LandmarkFileIOBadInput, MissingUnreadableAndUnknownFiles)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.Files");
  for (const char * name : { "missing.fcsv", "missing.mrk.json", "missing.csv", "missing.pts" })
  {
    ExpectReadError((directory / name).string(), { "does not exist" });
  }
  std::filesystem::create_directories(directory / "folder.csv");
  ExpectReadError((directory / "folder.csv").string(), { "folder" });
  const std::string unknown = WriteFile(directory / "points.vtk", "x,y,z\n1,2,3\n");
  ExpectReadError(unknown, { "unknown", ".fcsv", ".mrk.json", ".csv", ".txt", ".pts" });
  ExpectReadError(WriteFile(directory / "plain.json", "{}"), { ".mrk.json" });
}

TEST(LandmarkFileIOBadInput, MalformedAndNonFiniteNumbersNameLineAndField)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.Numbers");
  ExpectReadError(
    WriteFile(directory / "letters.fcsv", "# CoordinateSystem = RAS\n1,1,2,3,0,0,0,1,1,1,0,a,,\n2,4,5x,6\n"),
    { "line 3", "column 3 (y)", "'5x'" });
  ExpectReadError(WriteFile(directory / "nan.csv", "x,y,z\n1,2,3\n4,nan,6\n"), { "line 3", "(y)", "finite" });
  ExpectReadError(WriteFile(directory / "inf.pts", "point\n2\n1 2 3\n4 5 -inf\n"), { "line 4", "(z)", "finite" });
  ExpectReadError(WriteFile(directory / "overflow.csv", "x,y,z\n1e400,2,3\n"), { "line 2", "(x)", "finite" });
  ExpectReadError(WriteFile(directory / "empty-field.fcsv", "1,,2,3\n"), { "line 1", "(x)" });
  ExpectReadError(WriteFile(directory / "short.fcsv", "1,2,3\n"), { "line 1", "3 fields" });
  ExpectReadError(WriteFile(directory / "quote.fcsv", "1,2,3,4,0,0,0,1,1,1,0,\"open,,\n"), { "line 1", "quote" });
  ExpectReadError(WriteFile(directory / "fields.csv", "x,y,z,label\n1,2,3\n"), { "line 2", "3 fields" });
  ExpectReadError(WriteFile(directory / "json-syntax.mrk.json", "{\"markups\": [\n{\"controlPoints\": [1 2]}]}"),
                  { "not valid JSON", "line 2" });
  ExpectReadError(WriteFile(directory / "json-string.mrk.json",
                            "{\"markups\": [{\"controlPoints\": [{\"position\": [1, \"2\", 3]}]}]}"),
                  { "controlPoints[0].position[1]" });
  ExpectReadError(WriteFile(directory / "json-overflow.mrk.json",
                            "{\"markups\": [{\"controlPoints\": [{\"position\": [1, 2, 1e400]}]}]}"),
                  { "1e400" });
}

TEST(LandmarkFileIOBadInput, NoPoints)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.Empty");
  ExpectReadError(
    WriteFile(directory / "header.fcsv", "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"),
    { "no landmark points" });
  ExpectReadError(WriteFile(directory / "empty.csv", ""), { "no landmark points" });
  ExpectReadError(WriteFile(directory / "header.csv", "x,y,z\n"), { "no landmark points" });
  ExpectReadError(WriteFile(directory / "empty.pts", "\n"), { "no landmark points" });
  ExpectReadError(WriteFile(directory / "zero.pts", "point\n0\n"), { "line 2", "no landmark points" });
  ExpectReadError(WriteFile(directory / "none.mrk.json", "{\"markups\": []}"), { "no landmark points" });
  ExpectReadError(WriteFile(directory / "nocp.mrk.json", "{\"markups\": [{\"controlPoints\": []}]}"),
                  { "no landmark points" });
}

TEST(LandmarkFileIOBadInput, PtsCountKindAndGeometry)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.Pts");
  ExpectReadError(WriteFile(directory / "fewer.pts", "point\n3\n1 2 3\n4 5 6\n"),
                  { "line 2", "declares 3", "holds 2" });
  ExpectReadError(WriteFile(directory / "more.pts", "point\n1\n1 2 3\n4 5 6\n"), { "line 2", "declares 1", "holds 2" });
  ExpectReadError(WriteFile(directory / "count.pts", "point\ntwo\n1 2 3\n4 5 6\n"), { "line 2", "'two'" });
  ExpectReadError(WriteFile(directory / "nokind.pts", "2\n1 2 3\n4 5 6\n"), { "line 1", "'point' or 'index'" });
  ExpectReadError(WriteFile(directory / "four.pts", "point\n1\n1 2 3 4\n"), { "line 3", "4 values" });
  ExpectReadError(WriteFile(directory / "mixed.pts", "point\n2\n1 2 3\n4 5\n"), { "line 4", "2 values" });
  // Indices without the image they index.
  ExpectReadError(WriteFile(directory / "index.pts", "index\n1\n1 2 3\n"), { "geometry" });
  ImageGeometry flat = FlippedGeometry();
  flat.Spacing[2] = 0.0;
  const std::string indexPath = (directory / "index.pts").string();
  ExpectInputError([&]() { foldfree::ReadLandmarkSet(indexPath, &flat); }, indexPath, { "spacing" });
}

TEST(LandmarkFileIOBadInput, IJKAndUnknownCoordinateSystems)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.System");
  for (const char * system : { "2", "IJK" })
  {
    ExpectReadError(WriteFile(directory / (std::string("ijk-") + system + ".fcsv"),
                              std::string("# Markups fiducial file version = 4.11\n# CoordinateSystem = ") + system +
                                "\n1,1,2,3,0,0,0,1,1,1,0,a,,\n"),
                    { "line 2", "IJK" });
  }
  ExpectReadError(WriteFile(directory / "weird.fcsv", "# CoordinateSystem = XYZ\n1,1,2,3\n"), { "line 1", "'XYZ'" });
  ExpectReadError(WriteFile(directory / "ijk.mrk.json",
                            "{\"markups\": [{\"coordinateSystem\": \"IJK\", \"controlPoints\": [{\"position\": [1, "
                            "2, 3]}]}]}"),
                  { "coordinateSystem", "IJK" });
  ExpectReadError(WriteFile(directory / "um.mrk.json",
                            "{\"markups\": [{\"coordinateUnits\": \"um\", \"controlPoints\": [{\"position\": [1, "
                            "2, 3]}]}]}"),
                  { "coordinateUnits", "mm" });
  ExpectReadError(WriteFile(directory / "undefined.mrk.json",
                            "{\"markups\": [{\"controlPoints\": [{\"position\": [1, 2, 3]}, "
                            "{\"position\": [0, 0, 0], \"positionStatus\": \"undefined\"}]}]}"),
                  { "controlPoints[1]", "undefined" });
}

TEST(LandmarkFileIOBadInput, CsvHeader)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.CsvHeader");
  ExpectReadError(WriteFile(directory / "noxy.csv", "a,b,c\n1,2,3\n"), { "line 1", "x and y" });
  ExpectReadError(WriteFile(directory / "twice.csv", "x,y,x\n1,2,3\n"), { "line 1", "twice" });
  ExpectReadError(
    WriteFile(directory / "pairs.csv", "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n1,2,3,4,5,6\n"),
    { "a landmark pair table", "--landmarks" });
  ExpectReadError(WriteFile(directory / "columns.fcsv", "# columns = id,x,y,label\n1,2,3,a\n"), { "line 1", "'z'" });
}

TEST(LandmarkFileIOBadInput, FailedWritesLeaveNoFile)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOBadInput.Write");
  const LandmarkSet set = AwkwardSet();
  const std::filesystem::path absent = directory / "absent";
  for (const char * name : { "out.fcsv", "out.mrk.json", "out.csv", "out.pts" })
  {
    const std::string path = (absent / name).string();
    ExpectInputError([&]() { foldfree::WriteLandmarkSet(path, set); }, path);
  }
  EXPECT_FALSE(std::filesystem::exists(absent));

  LandmarkSet withNaN = set;
  withNaN.Points(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string nanPath = (directory / "nan.fcsv").string();
  ExpectInputError([&]() { foldfree::WriteLandmarkSet(nanPath, withNaN); }, nanPath, { "point 1", "z" });

  const ImageGeometry geometry = FlippedGeometry();
  const std::vector<std::pair<std::string, std::function<void(const std::string &)>>> refused{
    { "ras.csv", [&](const std::string & path) { foldfree::WriteLandmarkSet(path, set, CoordinateSystem::RAS); } },
    { "ras.pts", [&](const std::string & path) { foldfree::WriteLandmarkSet(path, set, CoordinateSystem::RAS); } },
    { "index.fcsv",
      [&](const std::string & path)
      { foldfree::WriteLandmarkSet(path, set, CoordinateSystem::LPS, true, &geometry); } },
    { "index.pts",
      [&](const std::string & path) { foldfree::WriteLandmarkSet(path, set, CoordinateSystem::LPS, true); } },
    { "labels.csv",
      [&](const std::string & path)
      {
        LandmarkSet twoLabels = set;
        twoLabels.Labels.pop_back();
        foldfree::WriteLandmarkSet(path, twoLabels);
      } },
    { "break.fcsv",
      [&](const std::string & path)
      {
        LandmarkSet broken = set;
        broken.Labels[0] = "two\nlines";
        foldfree::WriteLandmarkSet(path, broken);
      } },
    { "empty.mrk.json", [&](const std::string & path) { foldfree::WriteLandmarkSet(path, LandmarkSet{}); } },
    { "unknown.xyz", [&](const std::string & path) { foldfree::WriteLandmarkSet(path, set); } },
  };
  for (const auto & entry : refused)
  {
    const std::string path = (directory / entry.first).string();
    ExpectInputError([&]() { entry.second(path); }, path);
  }
  EXPECT_TRUE(std::filesystem::is_empty(directory)) << "a refused write created a file";
}

namespace
{
/** Two points as transformix writes them (elastix TransformBase::TransformPointsSomePoints: tab-separated fields, a
 * space after every number, OutputIndexMoving only when a moving image was given). */
constexpr const char * TransformixOutput =
  "Point\t0\t; InputIndex = [ 1 2 3 ]\t; InputPoint = [ 1.5 -2.25 3 ]\t; OutputIndexFixed = [ 2 2 4 ]\t; "
  "OutputPoint = [ 2 -1.75 4.125 ]\t; Deformation = [ 0.5 0.5 1.125 ]\t; OutputIndexMoving = [ 2 2 4 ]\n"
  "Point\t1\t; InputIndex = [ 0 0 0 ]\t; InputPoint = [ -10 20.5 0.001 ]\t; OutputIndexFixed = [ 0 0 0 ]\t; "
  "OutputPoint = [ -9.5 21 1.001 ]\t; Deformation = [ 0.5 0.5 1 ]\n";
} // namespace

TEST(LandmarkFileIOTransformix, ReadsInputPointsByDefaultAndOutputPointsWhenAsked)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOTransformix.Reads");
  const std::string path = WriteFile(directory / "outputpoints.txt", TransformixOutput);
  const LandmarkSet input = foldfree::ReadLandmarkSet(path);
  ExpectPointsNear(input.Points, Rows({ { 1.5, -2.25, 3 }, { -10, 20.5, 0.001 } }), 0.0);
  EXPECT_EQ(input.Labels, std::vector<std::string>(2));
  EXPECT_EQ(input.Times.size(), 0);
  const LandmarkSet output = foldfree::ReadLandmarkSet(path, nullptr, foldfree::TransformixPoint::Output);
  ExpectPointsNear(output.Points, Rows({ { 2, -1.75, 4.125 }, { -9.5, 21, 1.001 } }), 0.0);
  // The file's own Deformation column is OutputPoint - InputPoint: the two reads are the two ends of it.
  ExpectPointsNear(output.Points - input.Points, Rows({ { 0.5, 0.5, 1.125 }, { 0.5, 0.5, 1 } }), 1e-12);

  // 2-D transformix output: z = 0.
  const std::string planar = WriteFile(
    directory / "planar.txt",
    "Point\t0\t; InputIndex = [ 1 1 ]\t; InputPoint = [ 1.000000 2.000000 ]\t; OutputIndexFixed = [ 26 51 ]\t; "
    "OutputPoint = [ 25.712395 51.221179 ]\t; Deformation = [ 24.712395 49.221179 ]\n");
  ExpectPointsNear(foldfree::ReadLandmarkSet(planar).Points, Rows({ { 1, 2, 0 } }), 0.0);
}

TEST(LandmarkFileIOTransformix, DamagedLinesNameTheFileLineAndField)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOTransformix.Damaged");
  const std::string good = "Point\t0\t; InputPoint = [ 1 2 3 ]\t; OutputPoint = [ 1 2 3 ]\n";
  ExpectReadError(WriteFile(directory / "letters.txt", good + "Point\t1\t; InputPoint = [ 1 2x 3 ]\n"),
                  { "line 2", "InputPoint value 2 (y)", "'2x'" });
  ExpectReadError(WriteFile(directory / "nan.txt", good + "Point\t1\t; InputPoint = [ 1 nan 3 ]\n"),
                  { "line 2", "finite" });
  ExpectReadError(WriteFile(directory / "missing.txt", good + "Point\t1\t; OutputPoint = [ 1 2 3 ]\n"),
                  { "line 2", "no 'InputPoint" });
  ExpectReadError(WriteFile(directory / "count.txt", good + "Point\t1\t; InputPoint = [ 1 2 3 4 ]\n"),
                  { "line 2", "4 values" });
  ExpectReadError(WriteFile(directory / "mixed.txt", good + "Point\t1\t; InputPoint = [ 1 2 ]\n"),
                  { "line 2", "first point has 3" });
  ExpectReadError(WriteFile(directory / "bracket.txt", good + "Point\t1\t; InputPoint = 1 2 3\n"),
                  { "line 2", "bracketed" });
  ExpectReadError(WriteFile(directory / "order.txt", good + "Point\t7\t; InputPoint = [ 1 2 3 ]\n"),
                  { "line 2", "'Point 7'", "point 1 was expected" });
  ExpectReadError(WriteFile(directory / "other.txt", good + "x,y,z\n"), { "line 2", "'Point <number>'" });
  ExpectInputError(
    [&]()
    {
      foldfree::ReadLandmarkSet(WriteFile(directory / "no-output.txt", "Point\t0\t; InputPoint = [ 1 2 3 ]\n"),
                                nullptr,
                                foldfree::TransformixPoint::Output);
    },
    (directory / "no-output.txt").string(),
    { "line 1", "no 'OutputPoint" });
}

TEST(LandmarkFileIOAnts, ReadsTheTColumnAndWritesAntsLayoutBack)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOAnts.RoundTrip");
  // antsApplyTransformsToPoints' CSV: x,y,z,t first, further numeric columns passed through (here label).
  const std::string in = WriteFile(directory / "ants.csv", "x,y,z,t,label\n1.5,-2,3,0,1\n-4,5.25,-6,2.5,2\n");
  const LandmarkSet set = foldfree::ReadLandmarkSet(in);
  ExpectPointsNear(set.Points, Rows({ { 1.5, -2, 3 }, { -4, 5.25, -6 } }), 0.0);
  ASSERT_EQ(set.Times.size(), 2);
  EXPECT_EQ(set.Times[0], 0.0);
  EXPECT_EQ(set.Times[1], 2.5);
  EXPECT_EQ(set.Labels, (std::vector<std::string>{ "1", "2" }));

  const std::string out = (directory / "out.csv").string();
  foldfree::WriteLandmarkSet(out, set);
  EXPECT_EQ(foldfree::testing::ReadText(out), "x,y,z,t,label\n1.5,-2,3,0,1\n-4,5.25,-6,2.5,2\n");
  const LandmarkSet back = foldfree::ReadLandmarkSet(out);
  ExpectPointsNear(back.Points, set.Points, 0.0);
  EXPECT_EQ(back.Times, set.Times);

  // Text labels cannot go into ANTs' numeric columns: x,y,z,t only.
  LandmarkSet named = set;
  named.Labels = { "F-1", "F-2" };
  EXPECT_FALSE(foldfree::LabelsAreNumbers(named.Labels));
  EXPECT_TRUE(foldfree::LabelsAreNumbers(set.Labels));
  foldfree::WriteLandmarkSet(out, named);
  EXPECT_EQ(foldfree::testing::ReadText(out), "x,y,z,t\n1.5,-2,3,0\n-4,5.25,-6,2.5\n");

  // Without t values the layout is FoldFree's own.
  named.Times.resize(0);
  foldfree::WriteLandmarkSet(out, named);
  EXPECT_EQ(foldfree::testing::ReadText(out).rfind("x,y,z,label\n", 0), 0u);
}

TEST(LandmarkFileIOAnts, BadTValuesAreRefused)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkFileIOAnts.Bad");
  ExpectReadError(WriteFile(directory / "t.csv", "x,y,z,t\n1,2,3,0\n1,2,3,later\n"),
                  { "line 3", "column 4 (t)", "'later'" });
  LandmarkSet set;
  set.Points = Rows({ { 1, 2, 3 } });
  set.Times = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::quiet_NaN());
  const std::string nan = (directory / "nan.csv").string();
  ExpectInputError([&]() { foldfree::WriteLandmarkSet(nan, set); }, nan, { "t value", "finite" });
  set.Times = Eigen::VectorXd::Zero(2);
  ExpectInputError([&]() { foldfree::WriteLandmarkSet(nan, set); }, nan, { "1 points with 2 t values" });
  set.Times = Eigen::VectorXd::Zero(1);
  const std::string fcsv = (directory / "t.fcsv").string();
  ExpectInputError([&]() { foldfree::WriteLandmarkSet(fcsv, set); }, fcsv, { "t column" });
  EXPECT_FALSE(std::filesystem::exists(nan));
  EXPECT_FALSE(std::filesystem::exists(fcsv));
}
