#include "ffLandmarkPairTable.h"
#include "ffCSVFields.h"
#include "ffInputError.h"

#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace
{
std::string
WriteFile(const std::filesystem::path & path, const std::string & text)
{
  std::ofstream(path) << text;
  return path.string();
}

std::string
ReadError(const std::string & path)
{
  try
  {
    foldfree::ReadLandmarkPairTable(path);
  }
  catch (const foldfree::InputError & error)
  {
    return error.what();
  }
  ADD_FAILURE() << "expected InputError for " << path;
  return {};
}
} // namespace

TEST(LandmarkPairTable, ReadsColumnsInAnyOrderWithLabelsAndComments)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkPairTable.Read");
  const std::string path = WriteFile(directory / "pairs.csv",
                                     "# made by hand\n"
                                     "label,moving_x,moving_y,moving_z,fixed_x,fixed_y,fixed_z\n"
                                     "nose, 1.5, 2, 3, -1, -2, -3.25\n"
                                     "\n"
                                     "\"chin\",4,5,6,7,8,9\n");
  const auto table = foldfree::ReadLandmarkPairTable(path);
  ASSERT_EQ(table.Dimension, 3u);
  ASSERT_EQ(table.Fixed.rows(), 2);
  EXPECT_EQ(table.Labels, (std::vector<std::string>{ "nose", "chin" }));
  EXPECT_EQ(table.Fixed.row(0), Eigen::RowVector3d(-1, -2, -3.25));
  EXPECT_EQ(table.Moving.row(0), Eigen::RowVector3d(1.5, 2, 3));
  EXPECT_EQ(table.Fixed.row(1), Eigen::RowVector3d(7, 8, 9));
  EXPECT_EQ(table.Moving.row(1), Eigen::RowVector3d(4, 5, 6));
}

TEST(LandmarkPairTable, RoundTripsExactly)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkPairTable.RoundTrip");
  foldfree::LandmarkPairTable table;
  table.Dimension = 2;
  table.Fixed.resize(3, 2);
  table.Moving.resize(3, 2);
  table.Fixed << 0.1, 1.0 / 3.0, -7e-12, 4, 5, 6;
  table.Moving << 1e300, -2, 3, 4.000000000000001, 0, -0.0;
  table.Labels = { "a", "", "c" };
  const std::string path = (directory / "pairs.csv").string();
  foldfree::WriteLandmarkPairTable(path, table);
  const auto read = foldfree::ReadLandmarkPairTable(path);
  EXPECT_EQ(read.Dimension, 2u);
  EXPECT_EQ(read.Fixed, table.Fixed);
  EXPECT_EQ(read.Moving, table.Moving);
  EXPECT_EQ(read.Labels, table.Labels);
  // No temporary file is left beside the output.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(directory), std::filesystem::directory_iterator()), 1);
}

TEST(LandmarkPairTable, NamesFileLineAndColumnOfBadInput)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkPairTable.Errors");
  std::string message = ReadError((directory / "absent.csv").string());
  EXPECT_NE(message.find("absent.csv"), std::string::npos) << message;

  const std::string missing =
    WriteFile(directory / "missing.csv", "fixed_x,fixed_y,fixed_z,moving_x,moving_y\n1,2,3,4,5\n");
  message = ReadError(missing);
  EXPECT_NE(message.find("missing.csv' line 1: missing column 'moving_z'"), std::string::npos) << message;

  const std::string notNumber =
    WriteFile(directory / "nan.csv", "fixed_x,fixed_y,moving_x,moving_y\n1,2,3,4\n1,abc,3,4\n");
  message = ReadError(notNumber);
  EXPECT_NE(message.find("line 3: column 'fixed_y': 'abc' is not a finite number"), std::string::npos) << message;

  const std::string nan = WriteFile(directory / "nan2.csv", "fixed_x,fixed_y,moving_x,moving_y\nnan,2,3,4\n");
  message = ReadError(nan);
  EXPECT_NE(message.find("'nan' is not a finite number"), std::string::npos) << message;

  const std::string ragged = WriteFile(directory / "ragged.csv", "fixed_x,fixed_y,moving_x,moving_y\n1,2,3\n");
  message = ReadError(ragged);
  EXPECT_NE(message.find("line 2: 3 fields, but the header has 4"), std::string::npos) << message;

  const std::string empty = WriteFile(directory / "empty.csv", "fixed_x,fixed_y,moving_x,moving_y\n");
  message = ReadError(empty);
  EXPECT_NE(message.find("no landmark rows"), std::string::npos) << message;
}

TEST(LandmarkPairTable, WritingToAMissingFolderFailsWithoutPartialOutput)
{
  foldfree::LandmarkPairTable table;
  table.Dimension = 2;
  table.Fixed = Eigen::MatrixXd::Zero(1, 2);
  table.Moving = Eigen::MatrixXd::Zero(1, 2);
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkPairTable.Unwritable");
  const std::string path = (directory / "no-such-folder" / "pairs.csv").string();
  EXPECT_THROW(foldfree::WriteLandmarkPairTable(path, table), foldfree::InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(TableText, DropsTheByteOrderMarkAndEndsLinesAtCRLFAndLoneCR)
{
  EXPECT_EQ(foldfree::NormalizeTableText("\xEF\xBB\xBFx,y\r\n1,2\r3,4\n\r\n5,6\r"), "x,y\n1,2\n3,4\n\n5,6\n");
  EXPECT_EQ(foldfree::NormalizeTableText("\xEF\xBB"), "\xEF\xBB"); // half a mark is data
  EXPECT_EQ(foldfree::NormalizeTableText(""), "");
  const auto directory = foldfree::testing::TestOutputDirectory("TableText.Files");
  std::string text = "unchanged";
  EXPECT_EQ(foldfree::ReadTableFile((directory / "absent.csv").string(), text), "no such file");
  EXPECT_EQ(foldfree::ReadTableFile(directory.string(), text), "is a folder, not a file");
  EXPECT_EQ(text, "unchanged");
  EXPECT_EQ(foldfree::ReadTableFile(WriteFile(directory / "empty.csv", ""), text), "");
  EXPECT_EQ(text, "");
  EXPECT_EQ(foldfree::ReadTableFile(WriteFile(directory / "nul.csv",
                                              std::string("x,y\r\0"
                                                          "1,2\n",
                                                          9)),
                                    text),
            "line 2 holds a NUL byte: not a text table");
}

TEST(LandmarkPairTable, ReadsSpreadsheetExportsWithAByteOrderMarkAndCROnlyLines)
{
  const auto directory = foldfree::testing::TestOutputDirectory("LandmarkPairTable.BOM");
  for (const std::string end : { "\r", "\r\n" })
  {
    const std::string path = WriteFile(directory / "pairs.csv",
                                       "\xEF\xBB\xBF"
                                       "fixed_x,fixed_y,moving_x,moving_y" +
                                         end + "1,2,3,4" + end + "5,6,7,8.5" + end);
    const auto table = foldfree::ReadLandmarkPairTable(path);
    ASSERT_EQ(table.Fixed.rows(), 2) << "line end " << (end.size() == 1 ? "CR" : "CRLF");
    EXPECT_EQ(table.Dimension, 2u);
    EXPECT_EQ(table.Moving.row(1), Eigen::RowVector2d(7, 8.5));
  }
  EXPECT_NE(ReadError(directory.string()).find("is a folder"), std::string::npos);
}
