#include "ffTetrahedralMeshIO.h"

#include "ffTetMeshTestHelpers.h"
#include "ffTetMeshTestSurfaces.h"
#include "ffTetrahedralize.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

// Two regions (a ball in a shell) with coordinates that are not short decimals, so that a text round trip would
// show.
TetrahedralMesh
TwoRegionMesh()
{
  TetrahedralMesh mesh = Tetrahedralize(
    { MakeSphere(20.0, Eigen::Vector3d::Zero(), 16, 8), MakeSphere(10.0, Eigen::Vector3d::Zero(), 12, 6) },
    {},
    "spheres");
  // A similarity, so that no tetrahedron changes orientation; 4/3 and pi have no short decimal form.
  mesh.Vertices = (mesh.Vertices * (4.0 / 3.0)).array() + 3.14159265358979;
  return mesh;
}

// Unit corner tetrahedron (0, 1, 2, 3) and its neighbour (1, 2, 3, 4) across face (1, 2, 3): volumes 1/6 and 2/6.
const char * const NodeText = "# five nodes, numbered from 1\n"
                              "5 3 0 0\n"
                              "1 0 0 0\n"
                              "2 1 0 0\n"
                              "3 0 1 0\n"
                              "4 0 0 1\n"
                              "5 1 1 1\n";

void
WriteText(const std::filesystem::path & path, const std::string & text)
{
  std::ofstream file(path);
  file << text;
}

std::string
VTUText(const std::string & points,
        int pointCount,
        const std::string & connectivity,
        const std::string & offsets,
        const std::string & types,
        int cellCount)
{
  return "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <UnstructuredGrid>\n"
         "    <Piece NumberOfPoints=\"" +
         std::to_string(pointCount) + "\" NumberOfCells=\"" + std::to_string(cellCount) +
         "\">\n"
         "      <Points>\n"
         "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" +
         points +
         "</DataArray>\n"
         "      </Points>\n"
         "      <Cells>\n"
         "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" +
         connectivity +
         "</DataArray>\n"
         "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" +
         offsets +
         "</DataArray>\n"
         "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" +
         types +
         "</DataArray>\n"
         "      </Cells>\n"
         "    </Piece>\n"
         "  </UnstructuredGrid>\n"
         "</VTKFile>\n";
}

// The unit cube's corners, corner (i, j, k) at index i + 2 j + 4 k, in VTK_HEXAHEDRON order.
const std::string CubePoints = "0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1";
const std::string HexahedronConnectivity = "0 1 3 2 4 5 7 6";

} // namespace

TEST(TetrahedralMeshIO, VTURoundTripIsBitwiseExact)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_RoundTrip");
  const TetrahedralMesh mesh = TwoRegionMesh();
  ASSERT_EQ(mesh.Regions.size(), mesh.Tetrahedra.rows());
  ASSERT_EQ(mesh.Regions.maxCoeff(), 2);
  NamedArray displacement{ "Displacement", Eigen::MatrixXd::Random(mesh.Vertices.rows(), 3) };
  NamedArray quality{ "Quality", Eigen::MatrixXd::Random(mesh.Tetrahedra.rows(), 1) };
  const std::string path = (directory / "mesh.vtu").string();
  WriteTetrahedralMesh(path, mesh, { displacement }, { quality });
  // Only the file itself: the temporary was renamed.
  EXPECT_EQ(FilesIn(directory).size(), 1u);

  const TetrahedralMesh read = ReadTetrahedralMesh(path);
  ASSERT_EQ(read.Vertices.rows(), mesh.Vertices.rows());
  ASSERT_EQ(read.Tetrahedra.rows(), mesh.Tetrahedra.rows());
  EXPECT_TRUE(read.Vertices == mesh.Vertices) << "coordinates must survive bitwise (binary Float64)";
  EXPECT_TRUE(read.Tetrahedra == mesh.Tetrahedra);
  ASSERT_EQ(read.Regions.size(), mesh.Regions.size());
  EXPECT_TRUE(read.Regions == mesh.Regions);

  // The arrays are declared in the XML header (the data itself is raw appended binary).
  const std::string text = ReadText(path);
  const std::string header = text.substr(0, text.find("<AppendedData"));
  for (const char * name : { "Name=\"Region\"", "Name=\"Displacement\"", "Name=\"Quality\"" })
  {
    EXPECT_TRUE(Contains(header, name)) << name;
  }
  EXPECT_TRUE(Contains(header, "type=\"UnstructuredGrid\""));
  EXPECT_TRUE(IsTetrahedralMeshFile(path));
}

TEST(TetrahedralMeshIO, WritesOneRegionWhenTheMeshHasNoRegionArray)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_OneRegion");
  TetrahedralMesh mesh = TwoRegionMesh();
  mesh.Regions.resize(0);
  const std::string path = (directory / "mesh.vtu").string();
  WriteTetrahedralMesh(path, mesh);
  const TetrahedralMesh read = ReadTetrahedralMesh(path);
  ASSERT_EQ(read.Regions.size(), mesh.Tetrahedra.rows());
  EXPECT_TRUE((read.Regions.array() == 1).all());
}

TEST(TetrahedralMeshIO, ReadsTetGenNodeEleNumberedFromOne)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_NodeEle");
  WriteText(directory / "pair.node", NodeText);
  WriteText(directory / "pair.ele",
            "# two tetrahedra with one attribute (the region)\n"
            "2 4 1\n"
            "1 1 2 3 4 7\n"
            "2 2 3 4 5 9\n");
  for (const char * file : { "pair.node", "pair.ele" })
  {
    const TetrahedralMesh mesh = ReadTetrahedralMesh((directory / file).string());
    ASSERT_EQ(mesh.Vertices.rows(), 5) << file;
    ASSERT_EQ(mesh.Tetrahedra.rows(), 2) << file;
    EXPECT_TRUE(mesh.Vertices.row(4) == Eigen::RowVector3d(1, 1, 1)) << file;
    EXPECT_TRUE(mesh.Vertices.row(1) == Eigen::RowVector3d(1, 0, 0)) << file;
    EXPECT_TRUE(mesh.Tetrahedra.row(0) == Eigen::RowVector4i(0, 1, 2, 3)) << file << ": " << mesh.Tetrahedra;
    EXPECT_TRUE(mesh.Tetrahedra.row(1) == Eigen::RowVector4i(1, 2, 3, 4)) << file << ": " << mesh.Tetrahedra;
    ASSERT_EQ(mesh.Regions.size(), 2) << file;
    EXPECT_EQ(mesh.Regions(0), 7);
    EXPECT_EQ(mesh.Regions(1), 9);
    const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
    EXPECT_DOUBLE_EQ(volumes(0), 1.0 / 6.0);
    EXPECT_DOUBLE_EQ(volumes(1), 2.0 / 6.0);
  }
}

// Files from other systems: a UTF-8 byte order mark, lines ended by CR alone or CR LF.
TEST(TetrahedralMeshIO, ReadsTetGenNodeEleWithAByteOrderMarkAndCRLineEnds)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_LineEnds");
  for (const std::string end : { "\r", "\r\n" })
  {
    const auto exported = [&end](const std::string & text)
    {
      std::string converted = "\xEF\xBB\xBF";
      for (const char c : text)
      {
        converted += c == '\n' ? end : std::string(1, c);
      }
      return converted;
    };
    WriteText(directory / "pair.node", exported(NodeText));
    WriteText(directory / "pair.ele", exported("2 4 0\n1 1 2 3 4\n2 2 3 4 5\n"));
    const TetrahedralMesh mesh = ReadTetrahedralMesh((directory / "pair.node").string());
    ASSERT_EQ(mesh.Vertices.rows(), 5);
    ASSERT_EQ(mesh.Tetrahedra.rows(), 2);
    EXPECT_TRUE(mesh.Vertices.row(4) == Eigen::RowVector3d(1, 1, 1));
    EXPECT_TRUE(mesh.Tetrahedra.row(1) == Eigen::RowVector4i(1, 2, 3, 4));
  }
}

TEST(TetrahedralMeshIO, ReadsTetGenNodeEleWithoutAttributesAsOneRegion)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_NodeEleNoRegion");
  WriteText(directory / "pair.node", NodeText);
  WriteText(directory / "pair.ele", "2 4 0\n1 1 2 3 4\n2 2 3 4 5\n");
  // tetgenio's loaders announced every file on standard output; a command's output must not get that.
  ::testing::internal::CaptureStdout();
  const TetrahedralMesh mesh = ReadTetrahedralMesh((directory / "pair.node").string());
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(mesh.Regions.size(), 0);
  EXPECT_EQ(RegionOf(mesh, 1), 1);
}

TEST(TetrahedralMeshIO, RefusesAHexahedronNamingTheCell)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_Hexahedron");
  const std::string path = (directory / "hexahedron.vtu").string();
  WriteText(path, VTUText(CubePoints, 8, HexahedronConnectivity, "8", "12", 1));
  const std::string message = InputErrorMessage([&] { ReadTetrahedralMesh(path); });
  EXPECT_TRUE(Contains(message, path)) << message;
  EXPECT_TRUE(Contains(message, "cell 0")) << message;
  EXPECT_TRUE(Contains(message, "not a tetrahedron")) << message;
  EXPECT_TRUE(Contains(message, "12")) << message;

  // A tetrahedron first, then the hexahedron: the message names cell 1.
  const std::string mixed = (directory / "mixed.vtu").string();
  WriteText(mixed, VTUText(CubePoints, 8, "0 1 2 4 " + HexahedronConnectivity, "4 12", "10 12", 2));
  const std::string second = InputErrorMessage([&] { ReadTetrahedralMesh(mixed); });
  EXPECT_TRUE(Contains(second, "cell 1")) << second;
  EXPECT_TRUE(Contains(second, "not a tetrahedron")) << second;
}

TEST(TetrahedralMeshIO, ReadsAHandWrittenASCIITetrahedron)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_ASCII");
  const std::string path = (directory / "tetrahedron.vtu").string();
  WriteText(path, VTUText(CubePoints, 8, "0 1 2 4", "4", "10", 1));
  const TetrahedralMesh mesh = ReadTetrahedralMesh(path);
  ASSERT_EQ(mesh.Tetrahedra.rows(), 1);
  EXPECT_DOUBLE_EQ(SignedVolumes(mesh.Vertices, mesh.Tetrahedra)(0), 1.0 / 6.0);
}

TEST(TetrahedralMeshIO, MissingEleIsNamed)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_MissingEle");
  WriteText(directory / "lonely.node", NodeText);
  const std::string message = InputErrorMessage([&] { ReadTetrahedralMesh((directory / "lonely.node").string()); });
  EXPECT_TRUE(Contains(message, (directory / "lonely.ele").string())) << message;
}

// Every malformed .node/.ele is refused with the file, line and field, before anything is allocated: TetGen's own
// loaders aborted the process on these (a thrown int, or SIGSEGV).
TEST(TetrahedralMeshIO, RefusesMalformedNodeEleNamingTheLine)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_MalformedNodeEle");
  struct Malformed
  {
    const char * Name;
    std::string Node;
    std::string Ele;
    const char * File;
    std::vector<std::string> Expected;
  };
  const std::string node = NodeText;
  const std::vector<Malformed> cases = {
    { "index", node, "2 4 0\n1 1 2 3 4\n2 2 3 4 6\n", ".ele", { "line 3 field 5", "node index 6", "points 1 to 5" } },
    { "negative", node, "1 4 0\n1 -1 2 3 4\n", ".ele", { "line 2 field 2", "node index -1" } },
    { "huge", node, "2000000000 4 0\n1 1 2 3 4\n", ".ele", { "line 1 field 1", "2000000000", "1 data lines" } },
    { "overflow", node, "99999999999999999999999 4 0\n", ".ele", { "line 1 field 1", "not an integer" } },
    { "truncated", "5 3 0 0\n1 0 0 0\n2 1 0 0\n", "1 4 0\n1 1 2 3 4\n", ".node", { "line 1", "truncated" } },
    { "short", node, "1 4 0\n1 1 2 3\n", ".ele", { "line 2", "node index is missing" } },
    { "text", "2 3 0 0\n1 0 0 abc\n2 1 0 0\n", "1 4 0\n1 1 2 1 2\n", ".node", { "line 2 field 4", "'abc'" } },
    { "nan", "2 3 0 0\n1 0 nan 0\n2 1 0 0\n", "1 4 0\n1 1 2 1 2\n", ".node", { "line 2 field 3", "finite" } },
    { "order", "2 3 0 0\n1 0 0 0\n3 1 0 0\n", "1 4 0\n1 1 2 1 2\n", ".node", { "line 3 field 1", "expected 2" } },
    { "dimension", "2 2 0 0\n1 0 0\n2 1 0\n", "1 4 0\n1 1 2 1 2\n", ".node", { "dimension 2" } },
    { "empty", "# nothing\n", "1 4 0\n1 1 2 3 4\n", ".node", { "no header line" } },
    { "quadratic", node, "1 10 0\n1 1 2 3 4 5 1 2 3 4 5\n", ".ele", { "10 nodes" } },
    { "attributes", node, "1 4 2000000000\n1 1 2 3 4\n", ".ele", { "number of attributes 2000000000" } },
    { "region", node, "1 4 1\n1 1 2 3 4\n", ".ele", { "line 2", "region attribute is missing" } },
  };
  for (const Malformed & bad : cases)
  {
    const std::string base = (directory / bad.Name).string();
    WriteText(base + ".node", bad.Node);
    WriteText(base + ".ele", bad.Ele);
    const std::string message = InputErrorMessage([&] { ReadTetrahedralMesh(base + ".node"); });
    EXPECT_TRUE(Contains(message, base + bad.File)) << bad.Name << ": " << message;
    for (const std::string & expected : bad.Expected)
    {
      EXPECT_TRUE(Contains(message, expected)) << bad.Name << ": " << message;
    }
  }
}

TEST(TetrahedralMeshIO, MissingFileIsNamed)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_MissingFile");
  const std::string path = (directory / "absent.vtu").string();
  const std::string message = InputErrorMessage([&] { ReadTetrahedralMesh(path); });
  EXPECT_TRUE(Contains(message, path)) << message;
  // Not a VTK file at all.
  const std::string garbage = (directory / "garbage.vtu").string();
  WriteText(garbage, "this is not XML\n");
  const std::string second = InputErrorMessage([&] { ReadTetrahedralMesh(garbage); });
  EXPECT_TRUE(Contains(second, garbage)) << second;
}

TEST(TetrahedralMeshIO, NegativelyOrientedMeshIsReoriented)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_Negative");
  // Both tetrahedra of NodeText with their last two corners swapped: all volumes negative.
  WriteText(directory / "negative.node", NodeText);
  WriteText(directory / "negative.ele", "2 4 0\n1 1 2 4 3\n2 2 3 5 4\n");
  const TetrahedralMesh mesh = ReadTetrahedralMesh((directory / "negative.ele").string());
  const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
  EXPECT_DOUBLE_EQ(volumes(0), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(volumes(1), 2.0 / 6.0);

  // The same through a .vtu written with the opposite convention.
  TetrahedralMesh reversed = TwoRegionMesh();
  const double total = SignedVolumes(reversed.Vertices, reversed.Tetrahedra).sum();
  reversed.Tetrahedra.col(0).swap(reversed.Tetrahedra.col(1));
  const std::string path = (directory / "reversed.vtu").string();
  WriteTetrahedralMesh(path, reversed);
  const TetrahedralMesh read = ReadTetrahedralMesh(path);
  const Eigen::VectorXd readVolumes = SignedVolumes(read.Vertices, read.Tetrahedra);
  EXPECT_GT(readVolumes.minCoeff(), 0.0);
  EXPECT_NEAR(readVolumes.sum(), total, 1e-12 * total);
  EXPECT_TRUE(read.Regions == reversed.Regions);

  Eigen::Index reoriented = -1;
  ValidateTetrahedralMesh(reversed, "reversed", &reoriented);
  EXPECT_EQ(reoriented, reversed.Tetrahedra.rows());
  EXPECT_GT(SignedVolumes(reversed.Vertices, reversed.Tetrahedra).minCoeff(), 0.0);
}

TEST(TetrahedralMeshIO, MixedOrientationIsRefused)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_Mixed");
  WriteText(directory / "mixed.node", NodeText);
  WriteText(directory / "mixed.ele", "2 4 0\n1 1 2 3 4\n2 2 3 5 4\n");
  const std::string path = (directory / "mixed.node").string();
  const std::string message = InputErrorMessage([&] { ReadTetrahedralMesh(path); });
  EXPECT_TRUE(Contains(message, "both orientations")) << message;
  EXPECT_TRUE(Contains(message, "mixed")) << message;
}

TEST(TetrahedralMeshIO, WriteToAMissingFolderLeavesNoFile)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_MissingFolder");
  const std::filesystem::path path = directory / "absent" / "mesh.vtu";
  const std::string message = InputErrorMessage([&] { WriteTetrahedralMesh(path.string(), TwoRegionMesh()); });
  EXPECT_TRUE(Contains(message, path.string())) << message;
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(directory / "absent"));
  EXPECT_EQ(FilesIn(directory).size(), 0u);
}

TEST(TetrahedralMeshIO, WrongExtensionIsRefused)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_Extension");
  const std::filesystem::path path = directory / "mesh.vtk";
  const std::string message = InputErrorMessage([&] { WriteTetrahedralMesh(path.string(), TwoRegionMesh()); });
  EXPECT_TRUE(Contains(message, path.string())) << message;
  EXPECT_EQ(FilesIn(directory).size(), 0u);

  WriteText(directory / "mesh.obj", "v 0 0 0\n");
  const std::string read = InputErrorMessage([&] { ReadTetrahedralMesh((directory / "mesh.obj").string()); });
  EXPECT_TRUE(Contains(read, "mesh.obj")) << read;
  EXPECT_FALSE(IsTetrahedralMeshFile("mesh.obj"));
  EXPECT_FALSE(IsTetrahedralMeshFile("mesh.vtk"));
  EXPECT_TRUE(IsTetrahedralMeshFile("MESH.VTU"));
  EXPECT_TRUE(IsTetrahedralMeshFile("mesh.node"));
  EXPECT_TRUE(IsTetrahedralMeshFile("mesh.ele"));
}

TEST(TetrahedralMeshIO, ArraysOfTheWrongLengthOrNaNAreRefused)
{
  const auto directory = TestOutputDirectory("TetrahedralMeshIO_Arrays");
  const TetrahedralMesh mesh = TwoRegionMesh();
  const std::string path = (directory / "mesh.vtu").string();
  NamedArray shortArray{ "Short", Eigen::MatrixXd::Zero(mesh.Vertices.rows() - 1, 1) };
  EXPECT_TRUE(Contains(InputErrorMessage([&] { WriteTetrahedralMesh(path, mesh, { shortArray }); }), "Short"));
  NamedArray badCells{ "Cells", Eigen::MatrixXd::Zero(mesh.Tetrahedra.rows(), 1) };
  badCells.Values(3, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { WriteTetrahedralMesh(path, mesh, {}, { badCells }); }), "Cells"));
  TetrahedralMesh broken = mesh;
  broken.Vertices(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(WriteTetrahedralMesh(path, broken), InputError);
  broken = mesh;
  broken.Tetrahedra(0, 0) = static_cast<int>(mesh.Vertices.rows());
  EXPECT_THROW(WriteTetrahedralMesh(path, broken), InputError);
  EXPECT_EQ(FilesIn(directory).size(), 0u);
}
