#include "ffSurfaceIO.h"
#include "ffInputError.h"
#include "ffSurfaceChecks.h"

#include "ffSurfaceTestCases.h"
#include "ffInputErrorExpectations.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace
{
using foldfree::NamedArray;
using foldfree::TriangleSurface;

using foldfree::testing::ExpectInputError;
using foldfree::testing::WriteFile;

std::string
ExpectReadError(const std::string & path, const std::vector<std::string> & expected = {})
{
  return ExpectInputError([&]() { foldfree::ReadSurface(path); }, path, expected);
}

using foldfree::testing::FilesIn;

/** A sphere whose coordinates are not representable in float, with point and cell arrays. */
TriangleSurface
TestSurface()
{
  TriangleSurface surface =
    foldfree::testing::Jittered(foldfree::testing::UVSphere(6, 9, 1.7, Eigen::Vector3d(10.1, -3.3, 0.7)), 0.05, 5);
  const Eigen::Index v = surface.Vertices.rows();
  const Eigen::Index t = surface.Triangles.rows();
  Eigen::MatrixXd distance(v, 1);
  Eigen::MatrixXd displacement(v, 3);
  for (Eigen::Index i = 0; i < v; ++i)
  {
    distance(i, 0) = (surface.Vertices.row(i) - Eigen::RowVector3d(10.1, -3.3, 0.7)).norm();
    displacement.row(i) << 0.1 * i, -1.0 / (i + 3.0), 1e-17 * i;
  }
  Eigen::MatrixXd quality(t, 1);
  Eigen::MatrixXd label(t, 1);
  for (Eigen::Index i = 0; i < t; ++i)
  {
    quality(i, 0) = 1.0 / (1.0 + i);
    label(i, 0) = static_cast<double>(i % 4);
  }
  surface.PointData = { NamedArray{ "Distance", distance }, NamedArray{ "Displacement", displacement } };
  surface.CellData = { NamedArray{ "Quality", quality }, NamedArray{ "Label", label } };
  return surface;
}

void
ExpectVerticesNear(const foldfree::PointMatrix<3> & actual, const foldfree::PointMatrix<3> & expected)
{
  ASSERT_EQ(actual.rows(), expected.rows());
  for (Eigen::Index v = 0; v < expected.rows(); ++v)
  {
    for (int d = 0; d < 3; ++d)
    {
      // float32 keeps 24 bits: 6e-8 relative.
      EXPECT_NEAR(actual(v, d), expected(v, d), 1e-6 * std::max(1.0, std::abs(expected(v, d)))) << v << "," << d;
    }
  }
}

const char * const TetrahedronSTL = R"(solid tetrahedron
 facet normal 0 0 -1
  outer loop
   vertex 0 0 0
   vertex 0 1 0
   vertex 1 0 0
  endloop
 endfacet
 facet normal 0 -1 0
  outer loop
   vertex 0 0 0
   vertex 1 0 0
   vertex 0 0 1
  endloop
 endfacet
 facet normal -1 0 0
  outer loop
   vertex 0 0 0
   vertex 0 0 1
   vertex 0 1 0
  endloop
 endfacet
 facet normal 0.577 0.577 0.577
  outer loop
   vertex 1 0 0
   vertex 0 1 0
   vertex 0 0 1
  endloop
 endfacet
endsolid tetrahedron
)";

std::string
TetrahedronPLY(const std::string & lastFace)
{
  return "ply\nformat ascii 1.0\ncomment written by hand\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n" +
         lastFace + "\n";
}

const char * const TetrahedronOBJ = R"(# a tetrahedron written by hand
o tetrahedron
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
)";

/** A VTK XML PolyData file with one triangle polygon, one strip of six points, a numeric point array, a numeric cell
 * array and a string cell array. */
std::string
StripVTP(const std::string & polys = "0 1 6", const std::string & polyOffsets = "3", const std::string & lines = "")
{
  return std::string(R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
  <PolyData>
    <Piece NumberOfPoints="7" NumberOfVerts="0" NumberOfLines=")") +
         (lines.empty() ? "0" : "1") + R"(" NumberOfStrips="1" NumberOfPolys="1">
      <PointData>
        <DataArray type="Float32" Name="Height" format="ascii">0 1 2 3 4 5 6</DataArray>
      </PointData>
      <CellData>
        <DataArray type="Float64" Name="CellValue" format="ascii">)" +
         (lines.empty() ? "10 20" : "5 10 20") + R"(</DataArray>
        <Array type="String" Name="Tag" format="ascii">)" +
         (lines.empty() ? "112 0 115 0" : "108 0 112 0 115 0") + R"(</Array>
      </CellData>
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">
          0 0 0  0 1 0  1 0 0  1 1 0  2 0 0  2 1 0  -1 0.5 0
        </DataArray>
      </Points>
)" +
         (lines.empty() ? std::string()
                        : R"(      <Lines>
        <DataArray type="Int64" Name="connectivity" format="ascii">)" +
                            lines + R"(</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">2</DataArray>
      </Lines>
)") + R"(      <Polys>
        <DataArray type="Int64" Name="connectivity" format="ascii">)" +
         polys + R"(</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">)" +
         polyOffsets + R"(</DataArray>
      </Polys>
      <Strips>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 4 5</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">6</DataArray>
      </Strips>
    </Piece>
  </PolyData>
</VTKFile>
)";
}

void
ExpectTetrahedron(const TriangleSurface & surface)
{
  const foldfree::SurfaceCheckReport report = foldfree::CheckSurface(surface);
  EXPECT_EQ(report.Vertices, 4);
  EXPECT_EQ(report.Triangles, 4);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_NEAR(foldfree::SignedVolume(surface), 1.0 / 6.0, 1e-12);
}

} // namespace

TEST(SurfaceIO, OFFAndVTPRoundTripsAreExact)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_ExactRoundTrips");
  const TriangleSurface surface = TestSurface();
  for (const char * name : { "surface.off", "surface.vtp", "upper.OFF" })
  {
    const std::string path = (folder / name).string();
    foldfree::WriteSurface(path, surface);
    const TriangleSurface read = foldfree::ReadSurface(path);
    EXPECT_EQ(read.Vertices, surface.Vertices) << name;
    EXPECT_EQ(read.Triangles, surface.Triangles) << name;
  }
  const TriangleSurface vtp = foldfree::ReadSurface((folder / "surface.vtp").string());
  ASSERT_EQ(vtp.PointData.size(), 2u);
  ASSERT_EQ(vtp.CellData.size(), 2u);
  for (std::size_t a = 0; a < 2; ++a)
  {
    EXPECT_EQ(vtp.PointData[a].Name, surface.PointData[a].Name);
    EXPECT_EQ(vtp.PointData[a].Values, surface.PointData[a].Values);
    EXPECT_EQ(vtp.CellData[a].Name, surface.CellData[a].Name);
    EXPECT_EQ(vtp.CellData[a].Values, surface.CellData[a].Values);
  }
  // .off holds geometry only.
  EXPECT_TRUE(foldfree::ReadSurface((folder / "surface.off").string()).PointData.empty());
  // Nothing but the outputs: the temporary files were renamed, not copied.
  EXPECT_EQ(FilesIn(folder), (std::vector<std::string>{ "surface.off", "surface.vtp", "upper.OFF" }));
}

TEST(SurfaceIO, FloatFormatsRoundTripToSinglePrecision)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_FloatRoundTrips");
  const TriangleSurface surface = TestSurface();
  for (const char * name : { "surface.obj", "surface.ply" })
  {
    const std::string path = (folder / name).string();
    foldfree::WriteSurface(path, surface);
    const TriangleSurface read = foldfree::ReadSurface(path);
    SCOPED_TRACE(name);
    ExpectVerticesNear(read.Vertices, surface.Vertices);
    EXPECT_EQ(read.Triangles, surface.Triangles);
    EXPECT_TRUE(read.PointData.empty());
  }
  // STL stores three corners per facet; the reader merges them back, numbering the vertices in order of first use.
  const std::string path = (folder / "surface.stl").string();
  foldfree::WriteSurface(path, surface);
  const TriangleSurface read = foldfree::ReadSurface(path);
  std::vector<int> newIndex(static_cast<std::size_t>(surface.Vertices.rows()), -1);
  int next = 0;
  foldfree::CellMatrix<3> renumbered = surface.Triangles;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      int & index = newIndex[static_cast<std::size_t>(surface.Triangles(t, c))];
      if (index < 0)
      {
        index = next++;
      }
      renumbered(t, c) = index;
    }
  }
  foldfree::PointMatrix<3> expected(next, 3);
  for (std::size_t v = 0; v < newIndex.size(); ++v)
  {
    expected.row(newIndex[v]) = surface.Vertices.row(static_cast<Eigen::Index>(v));
  }
  ExpectVerticesNear(read.Vertices, expected);
  EXPECT_EQ(read.Triangles, renumbered);
  EXPECT_EQ(FilesIn(folder), (std::vector<std::string>{ "surface.obj", "surface.ply", "surface.stl" }));
}

TEST(SurfaceIO, ReadsHandWrittenFiles)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_HandWritten");
  {
    SCOPED_TRACE("ASCII STL");
    ExpectTetrahedron(foldfree::ReadSurface(WriteFile(folder / "tetrahedron.stl", TetrahedronSTL)));
  }
  {
    SCOPED_TRACE("ASCII PLY");
    const TriangleSurface ply = foldfree::ReadSurface(WriteFile(folder / "tetrahedron.ply", TetrahedronPLY("3 1 2 3")));
    ExpectTetrahedron(ply);
    EXPECT_EQ(ply.Triangles.row(1), Eigen::RowVector3i(0, 1, 3));
  }
  {
    SCOPED_TRACE("OBJ");
    const TriangleSurface obj = foldfree::ReadSurface(WriteFile(folder / "tetrahedron.obj", TetrahedronOBJ));
    ExpectTetrahedron(obj);
    EXPECT_EQ(obj.Triangles.row(0), Eigen::RowVector3i(0, 2, 1));
  }
  {
    SCOPED_TRACE("OFF with comments, counts on the header line and face colours");
    const TriangleSurface off = foldfree::ReadSurface(WriteFile(folder / "tetrahedron.off",
                                                                "OFF 4 4 6 # counts here\n"
                                                                "# a comment line\n\n"
                                                                "0 0 0\n1 0 0\n0 1 0\n  0 0 1  # last vertex\n"
                                                                "3 0 2 1 255 0 0\n3 0 1 3 0.5 0.5 0.5 1\n"
                                                                "3 0 3 2\n3 1 2 3 7\n"));
    ExpectTetrahedron(off);
  }
  {
    SCOPED_TRACE("COFF with vertex colours");
    const TriangleSurface coff = foldfree::ReadSurface(WriteFile(folder / "colour.off",
                                                                 "COFF\n4 4 0\n"
                                                                 "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                                                 "0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n"
                                                                 "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"));
    ExpectTetrahedron(coff);
  }
  {
    SCOPED_TRACE("VTP with a strip and a string array");
    const TriangleSurface vtp = foldfree::ReadSurface(WriteFile(folder / "strip.vtp", StripVTP()));
    // The polygon first, then the strip's triangles with every second one reversed.
    foldfree::CellMatrix<3> expected(5, 3);
    expected << 0, 1, 6, 0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5;
    EXPECT_EQ(vtp.Triangles, expected);
    EXPECT_EQ(vtp.Vertices.row(6), Eigen::RowVector3d(-1.0, 0.5, 0.0));
    ASSERT_EQ(vtp.PointData.size(), 1u);
    EXPECT_EQ(vtp.PointData[0].Name, "Height");
    EXPECT_EQ(vtp.PointData[0].Values(6, 0), 6.0);
    // The string array is skipped; the numeric one repeats the strip's value for each of its triangles.
    ASSERT_EQ(vtp.CellData.size(), 1u);
    EXPECT_EQ(vtp.CellData[0].Name, "CellValue");
    EXPECT_EQ(vtp.CellData[0].Values, (Eigen::MatrixXd(5, 1) << 10, 20, 20, 20, 20).finished());
    // A strip keeps one orientation: the flat strip's triangles all face the same way.
    for (Eigen::Index t = 1; t < 5; ++t)
    {
      const auto corners = vtp.Triangles.row(t);
      const Eigen::Vector3d a = vtp.Vertices.row(corners(0));
      const Eigen::Vector3d b = vtp.Vertices.row(corners(1));
      const Eigen::Vector3d c = vtp.Vertices.row(corners(2));
      EXPECT_LT((b - a).cross(c - a).z(), 0.0) << t;
    }
  }
}

TEST(SurfaceIO, RefusesMissingFilesAndUnknownExtensions)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_Missing");
  ExpectReadError((folder / "absent.vtp").string(), { "does not exist" });
  ExpectReadError(WriteFile(folder / "surface.xyz", "OFF\n"), { "'.xyz'", ".off", ".stl", ".ply", ".obj", ".vtp" });
  ExpectReadError(WriteFile(folder / "noextension", "OFF\n"), { "no file extension", ".vtp" });
  std::filesystem::create_directory(folder / "folder.off");
  ExpectReadError((folder / "folder.off").string(), { "not a regular file" });
}

TEST(SurfaceIO, RefusesMalformedOFF)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_MalformedOFF");
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  ExpectReadError(WriteFile(folder / "number.off", "OFF\n4 4 0\n0 0 0\n1 0 x\n0 1 0\n0 0 1\n3 0 1 2\n"),
                  { "line 4", "'x'", "not a number" });
  ExpectReadError(WriteFile(folder / "quad.off", "OFF\n4 2 0\n" + vertices + "3 0 2 1\n4 0 1 2 3\n"),
                  { "line 8", "face 1", "4 corners", "only triangles" });
  ExpectReadError(WriteFile(folder / "range.off", "OFF\n4 1 0\n" + vertices + "3 0 1 4\n"),
                  { "line 7", "face 0 corner 2", "vertex 4", "outside 0..3" });
  ExpectReadError(WriteFile(folder / "nan.off", "OFF\n4 1 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n3 0 1 2\n"),
                  { "line 4", "vertex 1", "non-finite" });
  ExpectReadError(WriteFile(folder / "short.off", "OFF\n4 2 0\n" + vertices + "3 0 1 2\n"),
                  { "ends after 1 of 2 faces" });
  ExpectReadError(WriteFile(folder / "vertex.off", "OFF\n4 1 0\n0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"),
                  { "line 3", "vertex 0", "expected 'x y z'" });
  ExpectReadError(WriteFile(folder / "header.off", "PLY\n4 1 0\n"), { "line 1", "does not begin with 'OFF'" });
  ExpectReadError(WriteFile(folder / "four.off", "4OFF\n4 1 0\n"), { "line 1", "4OFF", "not supported" });
  ExpectReadError(WriteFile(folder / "binary.off", "OFF BINARY\n"), { "binary OFF" });
  ExpectReadError(WriteFile(folder / "counts.off", "OFF\n4\n"), { "line 2", "counts" });
  ExpectReadError(WriteFile(folder / "nofaces.off", "OFF\n4 0 0\n" + vertices), { "no faces" });
  ExpectReadError(WriteFile(folder / "empty.off", ""), { "empty" });
}

TEST(SurfaceIO, RefusesWhatIsNotATriangleSurface)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_NotTriangles");
  ExpectReadError(WriteFile(folder / "quad.ply", TetrahedronPLY("4 1 2 3 0")), { "face 4 has 4 corners", "line 18" });
  ExpectReadError(WriteFile(folder / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"),
                  { "polygon 0", "4 corners" });
  ExpectReadError(WriteFile(folder / "line.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nl 1 3\n"), { "1 line cell" });
  ExpectReadError(WriteFile(folder / "quad.vtp", StripVTP("0 1 3 2", "4")), { "polygon 0", "4 corners" });
  ExpectReadError(WriteFile(folder / "line.vtp", StripVTP("0 1 6", "3", "0 6")), { "1 line cell" });
  ExpectReadError(WriteFile(folder / "range.vtp", StripVTP("0 1 9", "3")), { "polygon 0", "point 9", "7 points" });
  ExpectReadError(WriteFile(folder / "points.obj", "v 0 0 0\nv 1 0 0\n"), { "no triangles" });
}

// vtkOBJReader read "abc" and "nan" as 0 and skipped faces out of range: every value and index is checked first.
TEST(SurfaceIO, RefusesOBJValuesThatAreNotNumbersNamingTheLine)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_OBJValues");
  const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  ExpectReadError(WriteFile(folder / "text.obj", "v 0 0 0\nv abc 0 1\nv 0 1 0\nf 1 2 3\n"),
                  { "line 2", "'abc'", "not a finite number" });
  ExpectReadError(WriteFile(folder / "nan.obj", "v 0 0 0\nv nan 0 1\nv 0 1 0\nf 1 2 3\n"), { "line 2", "'nan'" });
  ExpectReadError(WriteFile(folder / "inf.obj", three + "v 1e999 0 0\nf 1 2 3\n"), { "line 4", "'1e999'" });
  ExpectReadError(WriteFile(folder / "short.obj", "v 0 0\n" + three + "f 2 3 4\n"), { "line 1", "3 numbers" });
  ExpectReadError(WriteFile(folder / "range.obj", three + "f 1 2 4\n"), { "line 4", "face index 4", "no vertex" });
  ExpectReadError(WriteFile(folder / "zero.obj", three + "f 0 1 2\n"), { "line 4", "face index 0" });
  ExpectReadError(WriteFile(folder / "word.obj", three + "f 1 two 3\n"), { "line 4", "'two'" });
  ExpectReadError(WriteFile(folder / "texture.obj", three + "vt 0 x\nf 1 2 3\n"), { "line 4", "'x'" });
  // vtkOBJReader crashed on these: a texture coordinate or normal that does not exist.
  ExpectReadError(WriteFile(folder / "novt.obj", three + "f 1/1 2/1 3/1\n"), { "line 4", "no texture coordinate" });
  ExpectReadError(WriteFile(folder / "novn.obj", three + "vn 0 0 1\nf 1//1 2//2 3//1\n"), { "line 5", "no normal" });
  // The fuzzer's crash (ffFuzzSurfaceFile): a slash with nothing after it, and corners of one face in different forms.
  const std::string vt = three + "vt 0 0\n";
  ExpectReadError(WriteFile(folder / "trailing.obj", three + "f 1/ 2 3\n"), { "line 4", "'1/'", "not an integer" });
  ExpectReadError(WriteFile(folder / "trailing2.obj", vt + "f 1/ 2/ 3/\n"), { "line 5", "'1/'" });
  ExpectReadError(WriteFile(folder / "trailing3.obj", vt + "f 1/1/ 2/1/ 3/1/\n"), { "line 5", "'1/1/'" });
  ExpectReadError(WriteFile(folder / "double.obj", vt + "f 1// 2// 3//\n"), { "line 5", "'1//'" });
  ExpectReadError(WriteFile(folder / "four.obj", vt + "vn 0 0 1\nf 1/1/1/1 2/1/1 3/1/1\n"), { "line 6", "'1/1/1/1'" });
  ExpectReadError(WriteFile(folder / "mixed.obj", vt + "f 1 2/1 3\n"), { "line 5", "'2/1'", "mixes forms" });
  ExpectReadError(WriteFile(folder / "mixed2.obj", vt + "vn 0 0 1\nf 1/1 2//1 3/1\n"), { "line 6", "'2//1'" });
  ExpectReadError(WriteFile(folder / "two.obj", three + "f 1 2\n"), { "line 4", "at least 3 vertices", "found 2" });
  ExpectReadError(WriteFile(folder / "line1.obj", three + "f 1 2 3\nl 1\n"), { "line 5", "at least 2" });
  ExpectReadError(WriteFile(folder / "continued.obj", three + "f 1 2 \\\n3\n"), { "line 4", "continued" });
  // Slash forms that name what exists are fine, and so are negative indices (counting back from the last vertex).
  const TriangleSurface slashes =
    foldfree::ReadSurface(WriteFile(folder / "slashes.obj", vt + "vn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n"));
  EXPECT_EQ(slashes.Triangles.rows(), 1);
  const TriangleSurface normals =
    foldfree::ReadSurface(WriteFile(folder / "normals.obj", vt + "vn 0 0 1\nf 1//1 2//1 3//1\n"));
  EXPECT_EQ(normals.Triangles.rows(), 1);
  const TriangleSurface relative =
    foldfree::ReadSurface(WriteFile(folder / "relative.obj", three + "v 0 0 1\nf -4 -3 -2\nf -4 -2 -1\n"));
  ASSERT_EQ(relative.Triangles.rows(), 2);
  ASSERT_EQ(relative.Vertices.rows(), 4);
  // Whatever order the reader keeps, the faces name vertices {0,1,2} and {0,2,3}: check by the coordinates they hold.
  std::set<std::set<int>> faces;
  for (Eigen::Index f = 0; f < relative.Triangles.rows(); ++f)
  {
    std::set<int> corners;
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::RowVector3d p = relative.Vertices.row(relative.Triangles(f, c));
      corners.insert(int(p.x() + 2 * p.y() + 4 * p.z())); // (0,0,0)→0, (1,0,0)→1, (0,1,0)→2, (0,0,1)→4
    }
    faces.insert(corners);
  }
  EXPECT_EQ(faces, (std::set<std::set<int>>{ { 0, 1, 2 }, { 0, 2, 4 } }));
  // Texture coordinates, normals, groups and materials do not reach VTK: nothing of them changes the surface.
  const TriangleSurface plain = foldfree::ReadSurface(WriteFile(folder / "plain.obj", three + "f 1 2 3\n"));
  const TriangleSurface decorated = foldfree::ReadSurface(
    WriteFile(folder / "decorated.obj", "mtllib x.mtl\no thing\ng part\nusemtl red\ns 1\n" + vt + "f 1/1 2/1 3/1\n"));
  EXPECT_EQ(plain.Vertices, decorated.Vertices);
  EXPECT_EQ(plain.Triangles, decorated.Triangles);
}

/** The tetrahedron of TetrahedronPLY as binary PLY, built byte by byte: float x y z, then uchar count and int indices.
 */
std::string
BinaryTetrahedronPLY(bool bigEndian)
{
  std::string bytes = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const auto append = [&bytes, bigEndian](const void * value, std::size_t size)
  {
    std::string raw(static_cast<const char *>(value), size);
    if (bigEndian)
    {
      std::reverse(raw.begin(), raw.end());
    }
    bytes += raw;
  };
  const float corners[4][3] = { { 0.f, 0.f, 0.f }, { 1.5f, 0.f, 0.f }, { 0.f, -2.25f, 0.f }, { 0.f, 0.f, 3.f } };
  for (const auto & corner : corners)
  {
    for (const float c : corner)
    {
      append(&c, 4);
    }
  }
  const std::int32_t faces[4][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 0, 3, 2 }, { 1, 2, 3 } };
  for (const auto & face : faces)
  {
    bytes += '\3';
    for (const std::int32_t index : face)
    {
      append(&index, 4);
    }
  }
  return bytes;
}

// vtkPLYReader dereferenced a null pointer on the first two (found by Testing/Fuzz/ffFuzzSurfaceFile), and
// vtkSTLReader asked for 16 GB on the last ASCII one: FoldFree reads PLY itself and checks STL first.
TEST(SurfaceIO, RefusesMalformedPLYAndSTLThatCrashedVTK)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_PLYAndSTL");
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n";
  ExpectReadError(WriteFile(folder / "nul.ply", header + std::string("p\0\0\0roperty float z\n", 20)),
                  { "line 6", "control character" });
  const std::string tetrahedron = TetrahedronPLY("3 1 2 3");
  std::string shortLine = tetrahedron;
  shortLine.replace(shortLine.find("\n1 0 0\n"), 7, "\n1 0\n");
  ExpectReadError(WriteFile(folder / "short.ply", shortLine), { "line 12", "vertex 2 holds 2 values, fewer" });
  ExpectReadError(WriteFile(folder / "long.ply", TetrahedronPLY("3 1 2 3 9")), { "line 18", "face 4 holds 5 values" });
  ExpectReadError(WriteFile(folder / "range.ply", TetrahedronPLY("3 1 2 7")), { "face 4", "vertex 7", "0..3" });
  ExpectReadError(WriteFile(folder / "word.ply", TetrahedronPLY("3 1 2 x")), { "line 18", "'x' is not a number" });
  ExpectReadError(WriteFile(folder / "fraction.ply", TetrahedronPLY("3 1 2 2.5")), { "face 4", "not an integer" });
  // A corner count no integer holds (found by ffFuzzSurfaceFile under UBSan: the message converted it to int).
  ExpectReadError(
    WriteFile(folder / "count.ply", TetrahedronPLY("34444444444444444444444444444444444444444444444 1 2 3")),
    { "face 4", "lists 3.44444444444444e+46 entries" });
  ExpectReadError(WriteFile(folder / "index.ply", TetrahedronPLY("3 1 2 1e300")),
                  { "face 4", "refers to vertex 1e+300" });
  std::string nan = tetrahedron;
  nan.replace(nan.find("\n0 1 0\n"), 7, "\n0 nan 0\n");
  ExpectReadError(WriteFile(folder / "nan.ply", nan), { "line 13", "vertex 3", "not a finite number" });
  std::string huge = tetrahedron;
  huge.replace(huge.find("element vertex 4"), 16, "element vertex 40000000");
  ExpectReadError(WriteFile(folder / "huge.ply", huge), { "declares at least", "truncated" });
  ExpectReadError(WriteFile(folder / "keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 4\n"),
                  { "line 3", "'elemnt' is not a PLY header keyword" });
  ExpectReadError(WriteFile(folder / "property.ply", "ply\nformat ascii 1.0\nproperty float x\n"),
                  { "line 3", "before any element" });
  ExpectReadError(WriteFile(folder / "type.ply", header + "property complex z\n"), { "line 6", "PLY types" });
  ExpectReadError(WriteFile(folder / "noz.ply", header + "end_header\n0 0\n"), { "lacks one of the properties" });
  ExpectReadError(WriteFile(folder / "noend.ply", header), { "no end_header" });

  // Binary PLY in both byte orders reads back the values written, exactly.
  for (const bool bigEndian : { false, true })
  {
    std::string binary = BinaryTetrahedronPLY(bigEndian);
    const TriangleSurface read = foldfree::ReadSurface(WriteFile(folder / "binary.ply", binary));
    ASSERT_EQ(read.Vertices.rows(), 4);
    ASSERT_EQ(read.Triangles.rows(), 4);
    EXPECT_EQ(read.Vertices(1, 0), 1.5);
    EXPECT_EQ(read.Vertices(2, 1), -2.25);
    EXPECT_EQ(read.Vertices(3, 2), 3.0);
    EXPECT_EQ(read.Triangles.row(3), Eigen::RowVector3i(1, 2, 3));
    binary.resize(binary.size() - 3);
    ExpectReadError(WriteFile(folder / "cut.ply", binary), { "truncated" });
  }

  // STL: an ASCII file with damaged lines (whose bytes 80-83 read as a triangle count of 0x30303030), a binary file
  // whose count is larger than its triangles, and a binary file whose header begins with "solid" (it is read).
  const std::string facet =
    "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  ExpectReadError(
    WriteFile(folder / "damaged.stl", "solid t\n" + facet + "facet normal 0 0 1\nouter loop\nvertex 0 ( 0\n"),
    { "line 11", "vertex needs 3 finite numbers" });
  ExpectReadError(WriteFile(folder / "noend.stl", "solid t\n" + facet), { "ends before its 'endsolid'" });
  ExpectReadError(WriteFile(folder / "text.stl", "solid t\n" + facet + "\xaf\xaf\xaf\n"), { "line 9", "expected" });
  std::string binary(84, '\0');
  binary[80] = 2; // two triangles declared, one present
  binary += std::string(50, '\0');
  ExpectReadError(WriteFile(folder / "short.stl", binary), { "declares 2 triangles", "truncated" });
  std::string solid = "solid binary" + std::string(72, ' ');
  solid[80] = 1;
  solid[81] = solid[82] = solid[83] = 0;
  const float triangle[12] = { 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  solid += std::string(reinterpret_cast<const char *>(triangle), sizeof(triangle)) + std::string(2, '\0');
  EXPECT_EQ(foldfree::ReadSurface(WriteFile(folder / "solid.stl", solid)).Triangles.rows(), 1);
  // The fuzzers' finding (CI, 2026-12-22): NUL bytes on the 'solid' line and no facet passed the grammar, and
  // vtkSTLReader, failing its ASCII parse, read the file as binary and asked for 11 GB.
  std::string nul = "solid t#" + std::string(76, '_') + "T" + std::string(7, '\0') + " 0NSt6locale5endfacet\n";
  nul += "endsolid t\n";
  ExpectReadError(WriteFile(folder / "nul.stl", nul), { "line 1", "NUL byte" });
  ExpectReadError(WriteFile(folder / "empty.stl", "solid t\nendsolid t\n"), { "holds no facet" });
  // The next finding (2026-12-22): form feeds between "facet" and "normal" passed the grammar, VTK's ASCII parser
  // failed on them and read the file as binary, asking for 16 GB. VTK now reads the canonical copy of what the grammar
  // read: white space of any kind, two solids and colour lines give the same surface as the plain file.
  std::string odd = TetrahedronSTL;
  const std::size_t split = odd.find(" facet normal -1");
  ASSERT_NE(split, std::string::npos) << "the tetrahedron's third facet";
  odd.insert(split, "endsolid one\nsolid two\ncolor 1 0 0\n");
  for (const auto & [from, to] : std::vector<std::pair<std::string, std::string>>{
         { "facet normal", "facet\f\f\f\fnormal" }, { "outer loop", "outer\t\vloop" }, { "endloop\n", "endloop\r\n" } })
  {
    for (std::size_t at = odd.find(from); at != std::string::npos; at = odd.find(from, at + to.size()))
    {
      odd.replace(at, from.size(), to);
    }
  }
  const TriangleSurface plain = foldfree::ReadSurface(WriteFile(folder / "plain.stl", TetrahedronSTL));
  const TriangleSurface spaced = foldfree::ReadSurface(WriteFile(folder / "spaced.stl", odd));
  EXPECT_EQ(plain.Vertices, spaced.Vertices);
  EXPECT_EQ(plain.Triangles, spaced.Triangles);
  ExpectTetrahedron(spaced);
}

// The fuzzer's finding (2026-12-22): NumberOfComponents="-3" aborted the process inside vtkXMLPolyDataReader, and
// counts are allocated before the data is read: every NumberOf... in the tags is checked first.
TEST(SurfaceIO, RefusesVTPCountsThatCrashedVTK)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_VTPCounts");
  const std::string good = StripVTP();
  const auto with = [&](const std::string & from, const std::string & to)
  {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
  };
  EXPECT_EQ(foldfree::ReadSurface(WriteFile(folder / "good.vtp", good)).Triangles.rows(), 5);
  ExpectReadError(WriteFile(folder / "negative.vtp", with("NumberOfComponents=\"3\"", "NumberOfComponents=\"-3\"")),
                  { "<DataArray>", "NumberOfComponents=\"-3\"", "1 to 1024" });
  ExpectReadError(WriteFile(folder / "zero.vtp", with("NumberOfComponents=\"3\"", "NumberOfComponents=\"0\"")),
                  { "NumberOfComponents=\"0\"" });
  ExpectReadError(WriteFile(folder / "huge.vtp", with("NumberOfPoints=\"7\"", "NumberOfPoints=\"900000000000\"")),
                  { "<Piece>", "NumberOfPoints", "more than a file of" });
  ExpectReadError(WriteFile(folder / "minus.vtp", with("NumberOfPolys=\"1\"", "NumberOfPolys='-1'")),
                  { "NumberOfPolys=\"-1\"", "negative" });
  ExpectReadError(WriteFile(folder / "word.vtp", with("NumberOfStrips=\"1\"", "NumberOfStrips=\"one\"")),
                  { "NumberOfStrips", "not an integer" });
}

// Files from other systems: vtkOBJReader dropped the first vertex after a byte order mark, and OFF refused it.
TEST(SurfaceIO, ReadsOFFAndOBJWithAByteOrderMarkAndCRLineEnds)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_LineEnds");
  const std::vector<std::pair<std::string, std::string>> files = {
    { "t.off", "OFF\n4 4 0\n0.5 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n" },
    { "t.obj", "v 0.5 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n" },
    { "t.ply", TetrahedronPLY("3 1 2 3") },
  };
  for (const auto & [name, text] : files)
  {
    for (const std::string end : { "\r", "\r\n" })
    {
      std::string exported = name == "t.ply" ? "" : "\xEF\xBB\xBF";
      for (const char c : text)
      {
        exported += c == '\n' ? end : std::string(1, c);
      }
      const TriangleSurface surface = foldfree::ReadSurface(WriteFile(folder / name, exported));
      ASSERT_EQ(surface.Vertices.rows(), 4) << name;
      ASSERT_EQ(surface.Triangles.rows(), 4) << name;
      if (name != "t.ply")
      {
        EXPECT_EQ(surface.Vertices(0, 0), 0.5) << name;
      }
    }
  }
  EXPECT_EQ(FilesIn(folder), (std::vector<std::string>{ "t.obj", "t.off", "t.ply" })); // no copy left behind
}

TEST(SurfaceIO, ReportsVTKErrorsWithoutPrinting)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_VTKErrors");
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  ExpectReadError(WriteFile(folder / "garbage.vtp", "hello"), { "XML" });
  ExpectReadError(WriteFile(folder / "garbage.stl", "hello"), { "solid" });
  ExpectReadError(WriteFile(folder / "garbage.ply", "hello"), { "not a PLY file" });
  ExpectReadError(WriteFile(folder / "truncated.stl", std::string(84, '\0') + "xx"), {});
  // Errors of the objects vtkXMLPolyDataReader makes inside itself (found by ffFuzzSurfaceFile) went to the terminal
  // with their addresses, and the file was read.
  std::string unknownType = StripVTP();
  unknownType.replace(unknownType.find("Float32"), 7, "Float20");
  const std::string message = ExpectReadError(WriteFile(folder / "type.vtp", unknownType), { "Float20" });
  EXPECT_EQ(message.find("0x"), std::string::npos) << message;
  const std::string printed = ::testing::internal::GetCapturedStdout() + ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "");
}

TEST(SurfaceIO, FailedWriteLeavesNoFile)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_FailedWrites");
  const TriangleSurface cube = foldfree::testing::Cube();
  const std::string missingFolder = (folder / "missing" / "cube.vtp").string();
  ExpectInputError([&]() { foldfree::WriteSurface(missingFolder, cube); }, missingFolder, { "does not exist" });
  EXPECT_FALSE(std::filesystem::exists(folder / "missing"));

  for (const char * name : { "nan.stl", "nan.vtp", "nan.off" })
  {
    TriangleSurface nan = cube;
    nan.Vertices(5, 1) = std::nan("");
    const std::string path = (folder / name).string();
    ExpectInputError([&]() { foldfree::WriteSurface(path, nan); }, path, { "vertex 5", "non-finite" });
  }
  TriangleSurface outOfRange = cube;
  outOfRange.Triangles(11, 2) = 8;
  const std::string rangePath = (folder / "range.ply").string();
  ExpectInputError(
    [&]() { foldfree::WriteSurface(rangePath, outOfRange); }, rangePath, { "triangle 11 corner 2", "vertex 8" });
  TriangleSurface badArray = cube;
  badArray.PointData.push_back(NamedArray{ "Short", Eigen::MatrixXd::Zero(7, 1) });
  const std::string arrayPath = (folder / "array.vtp").string();
  ExpectInputError([&]() { foldfree::WriteSurface(arrayPath, badArray); }, arrayPath, { "'Short'", "7 rows" });
  TriangleSurface twice = cube;
  twice.CellData = { NamedArray{ "A", Eigen::MatrixXd::Zero(12, 1) }, NamedArray{ "A", Eigen::MatrixXd::Ones(12, 1) } };
  ExpectInputError([&]() { foldfree::WriteSurface(arrayPath, twice); }, arrayPath, { "two cell arrays", "'A'" });
  const std::string unknown = (folder / "cube.xyz").string();
  ExpectInputError([&]() { foldfree::WriteSurface(unknown, cube); }, unknown, { "'.xyz'", ".vtp" });
  // A folder where the file should go: written, then the rename fails, and the temporary file goes.
  std::filesystem::create_directory(folder / "taken.vtp");
  const std::string taken = (folder / "taken.vtp").string();
  ExpectInputError([&]() { foldfree::WriteSurface(taken, cube); }, taken, {});
  EXPECT_TRUE(std::filesystem::is_empty(folder / "taken.vtp"));
  EXPECT_EQ(FilesIn(folder), std::vector<std::string>{ "taken.vtp" });
}

TEST(SurfaceIO, WriteReplacesAnExistingFile)
{
  const auto folder = foldfree::testing::TestOutputDirectory("SurfaceIO_Replace");
  const std::string path = (folder / "surface.vtp").string();
  foldfree::WriteSurface(path, foldfree::testing::Cube());
  const TriangleSurface sphere = foldfree::testing::UVSphere(5, 7);
  foldfree::WriteSurface(path, sphere);
  EXPECT_EQ(foldfree::ReadSurface(path).Vertices, sphere.Vertices);
  EXPECT_EQ(FilesIn(folder), std::vector<std::string>{ "surface.vtp" });
}
