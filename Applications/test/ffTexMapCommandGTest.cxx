// `foldfree texmap` in-process: CGAL's head.off (three boundary loops) end to end with every output read back and
// checked independently of the report, and the bad-input cases (non-manifold or closed mesh, constraint out of range,
// bad CSV, unreadable texture, existing outputs) exiting non-zero with a message and no output.
#include "ffCommand.h"
#include "ffTexMapCommand.h"

#include "ffCommandRun.h"
#include "ffPictureTesting.h"
#include "ffReportSchemaTesting.h"
#include "ffDiskEmbedding.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"
#include "ffTestingHelpers.h"

#include "itkImageFileReader.h"
#include "itkRGBPixel.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::CommandRun;
using RGBImage = foldfree::testing::RGBPicture;
using foldfree::testing::DistinctColours;

RGBImage::Pointer
ReadRGB(const fs::path & path)
{
  return foldfree::testing::ReadPicture<RGBImage>(path);
}

CommandRun
RunTexMap(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunTexMapCommand, args);
}

struct OBJ
{
  std::vector<Eigen::RowVector3d> V;
  std::vector<Eigen::RowVector2d> VT;
  std::vector<std::array<int, 3>> F;
  std::string MaterialLibrary;
};

// A plain reader of what WriteTexturedOBJ writes (v, vt, f a/a b/b c/c, mtllib), independent of it.
OBJ
ReadOBJ(const fs::path & path)
{
  OBJ obj;
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line))
  {
    std::istringstream fields(line);
    std::string kind;
    fields >> kind;
    if (kind == "v")
    {
      Eigen::RowVector3d p;
      fields >> p.x() >> p.y() >> p.z();
      obj.V.push_back(p);
    }
    else if (kind == "vt")
    {
      Eigen::RowVector2d t;
      fields >> t.x() >> t.y();
      obj.VT.push_back(t);
    }
    else if (kind == "f")
    {
      std::array<int, 3> face{};
      for (int c = 0; c < 3; ++c)
      {
        std::string corner;
        fields >> corner;
        const auto slash = corner.find('/');
        face[std::size_t(c)] = std::stoi(corner.substr(0, slash)) - 1;
        EXPECT_EQ(corner.substr(slash + 1), corner.substr(0, slash)) << "vt index equals v index";
      }
      obj.F.push_back(face);
    }
    else if (kind == "mtllib")
    {
      fields >> obj.MaterialLibrary;
    }
  }
  return obj;
}

// `count` constraints on head.off's interior vertices, 0.08 apart in the embedding texmap makes, moved up to `push`.
void
WriteConstraints(const fs::path & csv,
                 const foldfree::TriangleSurface & surface,
                 int count,
                 double push,
                 std::vector<int> & vertices,
                 std::vector<Eigen::RowVector2d> & targets)
{
  const foldfree::DiskEmbedding embedding =
    foldfree::EmbedDisk(surface.Vertices, surface.Triangles, foldfree::ConvexBoundary::Circle, "head.off");
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, int(surface.Vertices.rows()) - 1);
  std::ofstream file(csv);
  file << "vertex,u,v\n" << std::setprecision(17);
  while (int(vertices.size()) < count)
  {
    const int v = pick(random);
    const Eigen::RowVector2d p = embedding.UV.row(v);
    bool far = (p - Eigen::RowVector2d(0.5, 0.5)).norm() <= 0.4;
    for (int c : vertices)
    {
      far = far && (embedding.UV.row(c) - p).norm() > 0.08;
    }
    if (far)
    {
      const Eigen::RowVector2d target = p + push * Eigen::RowVector2d(unit(random), unit(random));
      vertices.push_back(v);
      targets.push_back(target);
      file << v << "," << target.x() << "," << target.y() << "\n";
    }
  }
}

class TexMapCommand : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Folder = foldfree::testing::TestOutputDirectory(std::string("TexMapCommand.") +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    m_Mesh = foldfree::testing::ExtractCGALMesh("head.off", "TexMapCommand.head");
    if (m_Mesh.empty())
    {
      GTEST_SKIP() << "Debian package libcgal-demo is not installed";
    }
    m_Surface = foldfree::ReadSurface(m_Mesh);
  }

  fs::path m_Folder;
  std::string m_Mesh;
  foldfree::TriangleSurface m_Surface;
};

TEST_F(TexMapCommand, HeadWithThreeBoundaryLoopsEndToEnd)
{
  std::vector<int> vertices;
  std::vector<Eigen::RowVector2d> targets;
  WriteConstraints(m_Folder / "c.csv", m_Surface, 30, 0.06, vertices, targets);
  const std::string texture = foldfree::testing::PackageFile("insighttoolkit5-examples", "BrainProtonDensitySlice.png");
  ASSERT_FALSE(texture.empty()) << "Debian package insighttoolkit5-examples";
  std::string reason;
  const bool render = foldfree::CanRenderOffscreen(reason);
  std::vector<std::string> args{ "--mesh",
                                 m_Mesh,
                                 "--constraints",
                                 (m_Folder / "c.csv").string(),
                                 "--output",
                                 (m_Folder / "head.obj").string(),
                                 "--texture",
                                 texture,
                                 "--png",
                                 (m_Folder / "uv.png").string(),
                                 "--report",
                                 (m_Folder / "report.json").string(),
                                 "--compare-baselines",
                                 "--quiet" };
  if (render)
  {
    args.insert(args.end(), { "--render", (m_Folder / "render.png").string() });
  }
  const CommandRun run = RunTexMap(args);
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  EXPECT_NE(run.Out.find("converged after"), std::string::npos) << run.Out;

  std::ifstream reportFile(m_Folder / "report.json");
  const nlohmann::json report = nlohmann::json::parse(reportFile);
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "report.json").string());
  for (const char * key :
       { "solve", "constraints", "quality", "stretch_l2", "stretch_linf", "added_vertices", "baselines", "seconds" })
  {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  EXPECT_EQ(report["boundary_loops"], 3);
  EXPECT_EQ(report["quality"]["folded"], 0);
  EXPECT_EQ(report["quality"]["element"], "triangle");
  EXPECT_GT(report["quality"]["min_det_j"].get<double>(), 0.0);
  EXPECT_EQ(report["solve"]["unit"], "uv");
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  EXPECT_EQ(report["constraints"]["count"].get<std::size_t>(), vertices.size());
  EXPECT_GT(report["baselines"]["one_shot_rbf"]["flipped_triangles"].get<int>(), 0) << "the baseline folds";
  EXPECT_GE(report["stretch_l2"].get<double>(), 1.0);

  // The OBJ, read independently: input vertices first and unchanged, one vt per v, no flipped triangle, every
  // constraint on its target.
  const OBJ obj = ReadOBJ(m_Folder / "head.obj");
  const Eigen::Index added = report["added_vertices"].get<Eigen::Index>();
  ASSERT_EQ(Eigen::Index(obj.V.size()), m_Surface.Vertices.rows() + added);
  ASSERT_EQ(obj.VT.size(), obj.V.size());
  for (Eigen::Index v = 0; v < m_Surface.Vertices.rows(); ++v)
  {
    ASSERT_EQ(obj.V[std::size_t(v)], m_Surface.Vertices.row(v)) << "vertex " << v;
  }
  EXPECT_GE(Eigen::Index(obj.F.size()), m_Surface.Triangles.rows() + added);
  int flipped = 0;
  for (const auto & f : obj.F)
  {
    const Eigen::RowVector2d a = obj.VT[std::size_t(f[0])], b = obj.VT[std::size_t(f[1])],
                             c = obj.VT[std::size_t(f[2])];
    flipped += !((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()) > 0.0);
  }
  EXPECT_EQ(flipped, 0);
  double residual = 0.0;
  for (std::size_t k = 0; k < vertices.size(); ++k)
  {
    residual = std::max(residual, (obj.VT[std::size_t(vertices[k])] - targets[k]).norm());
  }
  EXPECT_LT(residual, 1e-4);
  EXPECT_NEAR(report["constraints"]["max_residual"].get<double>(), residual, 1e-12);
  EXPECT_EQ(report["quality"]["elements"].get<std::size_t>(), obj.F.size());

  // The material refers to the texture from the .mtl's folder.
  EXPECT_EQ(obj.MaterialLibrary, "head.mtl");
  std::ifstream mtl(m_Folder / "head.mtl");
  std::string text((std::istreambuf_iterator<char>(mtl)), std::istreambuf_iterator<char>());
  const auto mapKd = text.find("map_Kd ");
  ASSERT_NE(mapKd, std::string::npos) << text;
  const std::string referenced = text.substr(mapKd + 7, text.find('\n', mapKd) - mapKd - 7);
  EXPECT_TRUE(fs::equivalent(m_Folder / referenced, texture)) << referenced;

  const RGBImage::Pointer picture = ReadRGB(m_Folder / "uv.png");
  EXPECT_EQ(picture->GetLargestPossibleRegion().GetSize()[0], 1024u);
  EXPECT_GT(DistinctColours(picture), 3u) << "triangles, constraints and targets are drawn";
  if (render)
  {
    const RGBImage::Pointer rendered = ReadRGB(m_Folder / "render.png");
    EXPECT_EQ(rendered->GetLargestPossibleRegion().GetSize()[0], 800u);
    EXPECT_GT(DistinctColours(rendered), 50u) << "the textured head is shaded and textured, not blank";
  }
  else
  {
    std::cout << "no --render check: " << reason << "\n";
  }
  // Nothing but the outputs: no staged leftovers.
  for (const auto & entry : fs::directory_iterator(m_Folder))
  {
    EXPECT_EQ(entry.path().filename().string().rfind(".foldfree-partial", 0), std::string::npos) << entry.path();
  }
}

TEST_F(TexMapCommand, ExistingOutputsAreNotOverwrittenWithoutForce)
{
  std::vector<int> vertices;
  std::vector<Eigen::RowVector2d> targets;
  WriteConstraints(m_Folder / "c.csv", m_Surface, 4, 0.02, vertices, targets);
  const fs::path output = m_Folder / "out.obj";
  {
    std::ofstream(output) << "mine\n";
  }
  const std::vector<std::string> args{ "--mesh",   m_Mesh,          "--constraints", (m_Folder / "c.csv").string(),
                                       "--output", output.string(), "--quiet" };
  CommandRun run = RunTexMap(args);
  EXPECT_NE(run.Code, 0);
  EXPECT_NE(run.Err.find("--output"), std::string::npos) << run.Err;
  std::ifstream kept(output);
  std::string content;
  std::getline(kept, content);
  EXPECT_EQ(content, "mine");
  std::vector<std::string> forced = args;
  forced.insert(forced.end(), { "--force", "--report", (m_Folder / "plain.json").string() });
  run = RunTexMap(forced);
  EXPECT_EQ(run.Code, 0) << run.Err;
  // Without --compare-baselines the production path computes the method only.
  EXPECT_EQ(run.Out.find("baselines"), std::string::npos) << run.Out;
  std::ifstream plainFile(m_Folder / "plain.json");
  const nlohmann::json plain = nlohmann::json::parse(plainFile);
  EXPECT_FALSE(plain.contains("baselines")) << plain.dump();
  EXPECT_EQ(plain["constraints"]["count"], 4);
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "plain.json").string());
  EXPECT_GE(ReadOBJ(output).V.size(), std::size_t(m_Surface.Vertices.rows())) << "overwritten with --force";
}

// Each bad input: a non-zero exit, a message naming the file (and field), and no output file at all.
TEST_F(TexMapCommand, BadInputExitsNonZeroWithAMessageAndNoOutput)
{
  std::vector<int> vertices;
  std::vector<Eigen::RowVector2d> targets;
  WriteConstraints(m_Folder / "good.csv", m_Surface, 4, 0.02, vertices, targets);
  const auto write = [&](const std::string & name, const std::string & text)
  {
    std::ofstream(m_Folder / name) << text;
    return (m_Folder / name).string();
  };
  // Three triangles on one edge; a closed tetrahedron.
  const std::string fin =
    write("fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n3 0 1 2\n3 1 0 3\n3 1 0 4\n");
  const std::string closed =
    write("closed.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const std::string outOfRange =
    write("range.csv", "vertex,u,v\n3,0.5,0.5\n" + std::to_string(m_Surface.Vertices.rows()) + ",0.4,0.4\n");
  const std::string badHeader = write("header.csv", "index,u,v\n3,0.5,0.5\n");
  const std::string outside = write("outside.csv", "vertex,u,v\n3,1.5,0.5\n");
  const std::string notAnImage = write("texture.png", "not a png\n");
  const std::string good = (m_Folder / "good.csv").string();
  struct Case
  {
    std::string Name;
    std::vector<std::string> Args;
    std::vector<std::string> Expected;
  };
  const std::vector<Case> cases{
    { "non-manifold mesh", { "--mesh", fin, "--constraints", good }, { "fin.off", "non-manifold" } },
    { "closed mesh", { "--mesh", closed, "--constraints", good }, { "closed.off", "no boundary" } },
    { "missing mesh", { "--mesh", (m_Folder / "none.off").string(), "--constraints", good }, { "none.off" } },
    { "index out of range",
      { "--mesh", m_Mesh, "--constraints", outOfRange },
      { "range.csv", "constraint 2", "out of range" } },
    { "bad header", { "--mesh", m_Mesh, "--constraints", badHeader }, { "header.csv", "line 1", "'vertex'" } },
    { "target outside", { "--mesh", m_Mesh, "--constraints", outside }, { "outside.csv", "line 2", "'u'" } },
    { "unreadable texture", { "--mesh", m_Mesh, "--constraints", good, "--texture", notAnImage }, { "texture.png" } },
    { "picture not png",
      { "--mesh", m_Mesh, "--constraints", good, "--png", (m_Folder / "uv.jpg").string() },
      { "--png", "uv.jpg" } },
    { "zero view", { "--mesh", m_Mesh, "--constraints", good, "--view", "0,0,0" }, { "--view" } },
    { "output not obj",
      { "--mesh", m_Mesh, "--constraints", good, "--output", (m_Folder / "out.ply").string() },
      { "--output", ".obj" } },
  };
  for (const Case & c : cases)
  {
    std::vector<std::string> args = c.Args;
    if (std::find(args.begin(), args.end(), "--output") == args.end())
    {
      args.insert(args.end(), { "--output", (m_Folder / "out.obj").string() });
    }
    args.insert(args.end(), { "--report", (m_Folder / "report.json").string(), "--quiet" });
    const CommandRun run = RunTexMap(args);
    EXPECT_NE(run.Code, 0) << c.Name;
    for (const std::string & expected : c.Expected)
    {
      EXPECT_NE(run.Err.find(expected), std::string::npos) << c.Name << ": '" << expected << "' not in: " << run.Err;
    }
    for (const char * output : { "out.obj", "out.mtl", "out.ply", "report.json", "uv.jpg" })
    {
      EXPECT_FALSE(fs::exists(m_Folder / output)) << c.Name << " left " << output;
    }
  }
}

TEST(TexMapCommandHelp, ExplainsEveryOption)
{
  const CommandRun run = RunTexMap({ "--help" });
  EXPECT_EQ(run.Code, 0);
  for (const char * option : { "--mesh",
                               "--constraints",
                               "--output",
                               "--texture",
                               "--png",
                               "--render",
                               "--view",
                               "--report",
                               "--boundary",
                               "--kernel",
                               "--tolerance",
                               "--max-iterations",
                               "--no-subdivision",
                               "--compare-baselines",
                               "--force",
                               "--quiet",
                               "vertex,u,v" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option;
  }
}
} // namespace
