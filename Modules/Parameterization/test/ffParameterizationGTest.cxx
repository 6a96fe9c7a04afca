// Constrained texture mapping (thesis Ch. 3): stretch against hand-computed values, the embedding's guarantees, the
// swap case of Fig. 3-3, and real CGAL meshes where a one-shot TPS folds and this project does not.
#include "ffConstrainedReparameterization.h"
#include "ffConstrainedTextureMap.h"
#include "ffLongestEdgeBisection.h"
#include "ffStretchMetrics.h"
#include "ffTextureFiles.h"

#include "ffInputErrorMessage.h"
#include "ffTestingHelpers.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace
{
using namespace foldfree;

// A (k+1) x (k+1) vertex grid over [0, 1]^2, two counter-clockwise triangles per cell; `lift` maps (u, v) to 3-D.
void
GridMesh(int k,
         const std::function<Eigen::RowVector3d(double, double)> & lift,
         PointMatrix<3> & vertices,
         TriangleMatrix & triangles,
         PointMatrix<2> * uv = nullptr)
{
  vertices.resize((k + 1) * (k + 1), 3);
  if (uv)
  {
    uv->resize((k + 1) * (k + 1), 2);
  }
  for (int j = 0; j <= k; ++j)
  {
    for (int i = 0; i <= k; ++i)
    {
      const double u = double(i) / k;
      const double v = double(j) / k;
      vertices.row(j * (k + 1) + i) = lift(u, v);
      if (uv)
      {
        uv->row(j * (k + 1) + i) << u, v;
      }
    }
  }
  triangles.resize(2 * k * k, 3);
  int t = 0;
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      const int a = j * (k + 1) + i;
      triangles.row(t++) << a, a + 1, a + k + 2;
      triangles.row(t++) << a, a + k + 2, a + k + 1;
    }
  }
}

TEST(StretchMetrics, AnAffineParameterizationHasTheSingularValuesOfItsMatrix)
{
  // q = M (u, v): S_s and S_t are M's columns, so per triangle a = |m1|^2, b = m1.m2, c = |m2|^2.
  Eigen::Matrix<double, 3, 2> M;
  M << 2.0, 0.5, 0.0, 1.0, 0.0, 1.0;
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  PointMatrix<2> uv;
  GridMesh(
    6,
    [&M](double u, double v) { return Eigen::RowVector3d((u * M.col(0) + v * M.col(1)).transpose()); },
    vertices,
    triangles,
    &uv);
  const StretchMetrics stretch = ComputeStretch(vertices, uv, triangles);
  const double a = 4.0, b = 1.0, c = 0.25 + 1.0 + 1.0;
  const double l2 = std::sqrt((a + c) / 2.0);                                              // sqrt(3.125)
  const double linf = std::sqrt((a + c + std::sqrt((a - c) * (a - c) + 4 * b * b)) / 2.0); // sigma_max(M)
  EXPECT_NEAR(stretch.RawL2, l2, 1e-12);
  EXPECT_NEAR(stretch.RawLInfinity, linf, 1e-12);
  using SVD = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>;
  EXPECT_NEAR(linf, SVD(M).singularValues()(0), 1e-12);
  // Normalized by sqrt(uv area / 3-D area) = 1 / sqrt(sigma_1 sigma_2).
  const double area3D = (M.col(0).cross(M.col(1))).norm();
  EXPECT_NEAR(stretch.L2, l2 / std::sqrt(area3D), 1e-12);
  EXPECT_NEAR(stretch.LInfinity, linf / std::sqrt(area3D), 1e-12);
  // An isometry up to scale: exactly 1.
  GridMesh(
    4, [](double u, double v) { return Eigen::RowVector3d(3 * u, 0.0, 3 * v); }, vertices, triangles, &uv);
  EXPECT_NEAR(ComputeStretch(vertices, uv, triangles).L2, 1.0, 1e-12);
  EXPECT_NEAR(ComputeStretch(vertices, uv, triangles).LInfinity, 1.0, 1e-12);
}

TEST(DiskEmbedding, HolesAreFilledVirtuallyAndNothingFlips)
{
  // A curved 12 x 12 grid with a 2 x 2-cell hole cut out of its middle.
  PointMatrix<3> vertices;
  TriangleMatrix full;
  GridMesh(
    12,
    [](double u, double v) { return Eigen::RowVector3d(u, v, 0.3 * std::sin(3 * u) * std::cos(2 * v)); },
    vertices,
    full);
  std::vector<Eigen::RowVector3i> kept;
  for (Eigen::Index t = 0; t < full.rows(); ++t)
  {
    const int cell = int(t / 2);
    const int i = cell % 12, j = cell / 12;
    if (!(i >= 5 && i <= 6 && j >= 5 && j <= 6))
    {
      kept.push_back(full.row(t));
    }
  }
  TriangleMatrix triangles(Eigen::Index(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k)
  {
    triangles.row(Eigen::Index(k)) = kept[k];
  }
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Circle, "grid");
  ASSERT_EQ(embedding.Loops.size(), 2u);
  EXPECT_EQ(embedding.Loops[0].size(), 48u);
  EXPECT_EQ(embedding.Loops[1].size(), 8u);
  EXPECT_EQ(embedding.Vertices.rows(), vertices.rows() + 1);
  EXPECT_EQ(embedding.Triangles.rows(), triangles.rows() + 8);
  EXPECT_GT(DoubleSignedAreas(embedding.UV, embedding.Triangles).minCoeff(), 0.0);
  for (int v : embedding.Loops[0])
  {
    EXPECT_NEAR((embedding.UV.row(v) - Eigen::RowVector2d(0.5, 0.5)).norm(), 0.5, 1e-12);
  }
}

Eigen::Index
EulerCharacteristic(Eigen::Index vertexCount, const TriangleMatrix & triangles)
{
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(t, c), b = triangles(t, (c + 1) % 3);
      edges.insert({ std::min(a, b), std::max(a, b) });
    }
  }
  return vertexCount - Eigen::Index(edges.size()) + triangles.rows();
}

// The total 3-D area of a mesh: bisection keeps the surface, so it must not change.
double
SurfaceArea(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  double area = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::RowVector3d a = vertices.row(triangles(t, 0));
    area += 0.5 * (vertices.row(triangles(t, 1)) - a).cross(vertices.row(triangles(t, 2)) - a).norm();
  }
  return area;
}

double
LargestConstraintDistance(const ReparameterizationResult & result,
                          const std::vector<int> & constraints,
                          const PointMatrix<2> & targets)
{
  double largest = 0.0;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    largest = std::max(largest, (result.UV.row(constraints[k]) - targets.row(Eigen::Index(k))).norm());
  }
  return largest;
}

// What every result must satisfy whether it converged or not: no triangle with non-positive uv area, the reported
// residual and flip count measured from the output itself, the input vertices first and unchanged in 3-D, and the
// surface unchanged (Steiner vertices lie on edges of the input mesh).
void
ExpectValidResult(const ReparameterizationResult & result,
                  const PointMatrix<3> & vertices,
                  const TriangleMatrix & triangles,
                  const std::vector<int> & constraints,
                  const PointMatrix<2> & targets)
{
  EXPECT_EQ(result.FlippedTriangles, 0);
  EXPECT_GT(DoubleSignedAreas(result.UV, result.Triangles).minCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(result.Residual, LargestConstraintDistance(result, constraints, targets));
  ASSERT_EQ(result.Vertices.rows(), vertices.rows() + result.AddedVertices);
  EXPECT_EQ(result.Vertices.topRows(vertices.rows()), vertices);
  // Same topology: the Euler characteristic and the boundary loops.
  EXPECT_EQ(EulerCharacteristic(result.Vertices.rows(), result.Triangles),
            EulerCharacteristic(vertices.rows(), triangles));
  EXPECT_EQ(BoundaryLoops(result.Triangles, result.Vertices.rows(), "result").size(),
            BoundaryLoops(triangles, vertices.rows(), "input").size());
  EXPECT_NEAR(SurfaceArea(result.Vertices, result.Triangles),
              SurfaceArea(vertices, triangles),
              1e-12 * SurfaceArea(vertices, triangles));
}

TEST(ConstrainedReparameterization, SwapOfFig3_3ConvergesWithSubdivisionAndRotation)
{
  // Fig. 3-3: two constraints exchange places while two others hold; the boundary is free.
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  GridMesh(
    20, [](double u, double v) { return Eigen::RowVector3d(u, v, 0.0); }, vertices, triangles);
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Square, "square");
  const auto vertex = [](int i, int j) { return j * 21 + i; };
  // The held points stay off the swapped pair's bisector: with all four on one line the RBF fit is singular, and a
  // pair turning about its midpoint must pass through that line.
  const std::vector<int> constraints{ vertex(7, 10), vertex(13, 10), vertex(6, 5), vertex(8, 16) };
  PointMatrix<2> targets(4, 2);
  targets << embedding.UV.row(vertex(13, 10)), embedding.UV.row(vertex(7, 10)), embedding.UV.row(vertex(6, 5)),
    embedding.UV.row(vertex(8, 16));
  const auto oneShot = OneShotRBFReparameterization(embedding, constraints, targets);
  EXPECT_GT(oneShot.FlippedTriangles, 0) << "a one-shot TPS folds the swap";
  const ReparameterizationResult result = ReparameterizeWithConstraints(embedding, constraints, targets);
  std::cout << "swap: " << result.Iterations.size() << " iterations, " << result.AddedVertices << " added vertices in "
            << result.SubdivisionRounds << " rounds, rerouted pairs " << result.ReroutedPairs << ", residual "
            << result.Residual << ", one-shot flips " << oneShot.FlippedTriangles << "\n";
  EXPECT_TRUE(result.Converged) << result.StopReason;
  EXPECT_LT(result.Residual, 1e-4);
  EXPECT_GT(result.ReroutedPairs, 0u) << "the crossing pair is rerouted (Sec. 3.4.4)";
  EXPECT_GT(result.AddedVertices, 0) << "the swap needs Steiner vertices (Sec. 3.3)";
  ExpectValidResult(result, vertices, triangles, constraints, targets);

  // Without subdivision the triangle check holds the step (Fig. 3-3b): no flip, but the targets are not reached.
  ReparameterizationOptions plain;
  plain.Subdivide = false;
  const ReparameterizationResult stalled = ReparameterizeWithConstraints(embedding, constraints, targets, plain);
  EXPECT_FALSE(stalled.Converged);
  EXPECT_GT(stalled.Residual, 0.01);
  EXPECT_EQ(stalled.AddedVertices, 0);
  ExpectValidResult(stalled, vertices, triangles, constraints, targets);
}

} // namespace

namespace
{
// The library form of `foldfree texmap`: the method alone by default, the baselines only when asked for.
TEST(ConstrainedTextureMap, ComputesTheMapAndTheBaselinesOnlyWhenAsked)
{
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  GridMesh(
    24,
    [](double u, double v) { return Eigen::RowVector3d(u, v, 0.2 * std::sin(4 * u) * std::sin(3 * v)); },
    vertices,
    triangles);
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Circle, "grid");
  std::mt19937 random(7);
  std::uniform_int_distribution<int> cell(4, 20);
  std::uniform_real_distribution<double> push(-0.1, 0.1);
  std::vector<int> constraints;
  PointMatrix<2> targets(12, 2);
  while (constraints.size() < 12)
  {
    const int v = cell(random) * 25 + cell(random);
    if (std::find(constraints.begin(), constraints.end(), v) == constraints.end())
    {
      targets.row(Eigen::Index(constraints.size())) =
        embedding.UV.row(v) + Eigen::RowVector2d(push(random), push(random));
      constraints.push_back(v);
    }
  }
  TextureMapSettings settings;
  const TextureMapResult plain = ComputeConstrainedTextureMap(vertices, triangles, constraints, targets, settings);
  EXPECT_TRUE(plain.Solve.Converged) << plain.Solve.StopReason;
  EXPECT_EQ(plain.Solve.Unit, "uv");
  ASSERT_EQ(plain.Constraints.Residuals.size(), constraints.size());
  EXPECT_LT(*std::max_element(plain.Constraints.Residuals.begin(), plain.Constraints.Residuals.end()), 1e-4);
  EXPECT_EQ(plain.Quality.Folded, 0u);
  EXPECT_EQ(plain.Quality.Elements, std::size_t(plain.Map.Triangles.rows()));
  EXPECT_GT(plain.Quality.MinimumDeterminant, 0.0);
  EXPECT_LE(plain.Quality.MinimumDeterminant, 1.0);
  EXPECT_GE(plain.Quality.MaximumDeterminant, 1.0);
  EXPECT_FALSE(plain.OneShot) << "the production path runs no baseline";
  EXPECT_FALSE(plain.ToJSON().contains("baselines"));
  EXPECT_EQ(plain.ToJSON()["boundary_loops"], 1);

  settings.CompareBaselines = true;
  const TextureMapResult compared = ComputeConstrainedTextureMap(vertices, triangles, constraints, targets, settings);
  ASSERT_TRUE(compared.OneShot && compared.Harmonic);
  EXPECT_GT(compared.OneShot->FlippedTriangles, 0) << "the baseline folds here";
  EXPECT_GT(compared.ToJSON()["baselines"]["one_shot_rbf"]["flipped_triangles"].get<int>(), 0);
  EXPECT_EQ(compared.Map.UV, plain.Map.UV) << "the baselines do not change the map";

  settings.MeshContext = "--mesh 'grid.off'";
  EXPECT_THROW(ComputeConstrainedTextureMap(vertices, triangles, { 0, 0 }, PointMatrix<2>::Zero(2, 2), settings),
               std::exception);
}

TEST(ConstrainedReparameterization, ScatteredConstraintsThatFoldAOneShotTPS)
{
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  GridMesh(
    24,
    [](double u, double v) { return Eigen::RowVector3d(u, v, 0.2 * std::sin(4 * u) * std::sin(3 * v)); },
    vertices,
    triangles);
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Circle, "grid");
  std::mt19937 random(7);
  std::uniform_int_distribution<int> cell(4, 20);
  std::uniform_real_distribution<double> push(-0.1, 0.1);
  std::vector<int> constraints;
  PointMatrix<2> targets(12, 2);
  while (constraints.size() < 12)
  {
    const int v = cell(random) * 25 + cell(random);
    if (std::find(constraints.begin(), constraints.end(), v) == constraints.end())
    {
      targets.row(Eigen::Index(constraints.size())) =
        embedding.UV.row(v) + Eigen::RowVector2d(push(random), push(random));
      constraints.push_back(v);
    }
  }
  const auto oneShot = OneShotRBFReparameterization(embedding, constraints, targets);
  const auto harmonic = ConstrainedHarmonicMap(embedding, constraints, targets);
  EXPECT_GT(oneShot.FlippedTriangles, 0) << "the baseline should fold here";
  EXPECT_LT(oneShot.Residual, 1e-9) << "a one-shot RBF interpolates";
  EXPECT_LT(harmonic.Residual, 1e-12) << "the harmonic map holds the constraints";
  const auto result = ReparameterizeWithConstraints(embedding, constraints, targets);
  std::cout << "scattered: one-shot TPS flips " << oneShot.FlippedTriangles << ", constrained harmonic flips "
            << harmonic.FlippedTriangles << "; ours " << result.Iterations.size() << " iterations, flips "
            << result.FlippedTriangles << ", residual " << result.Residual << ", stretch L2 "
            << ComputeStretch(result.Vertices, result.UV, result.Triangles).L2 << "\n";
  EXPECT_TRUE(result.Converged) << result.StopReason;
  EXPECT_LT(result.Residual, 1e-4);
  EXPECT_EQ(result.FlippedTriangles, 0);
  EXPECT_GT(DoubleSignedAreas(result.UV, result.Triangles).minCoeff(), 0.0);
  // The boundary is free: it moved off the circle it was embedded on.
  double offCircle = 0.0;
  for (int v : embedding.Loops.front())
  {
    offCircle = std::max(offCircle, std::abs((result.UV.row(v) - Eigen::RowVector2d(0.5, 0.5)).norm() - 0.5));
  }
  EXPECT_GT(offCircle, 1e-3);
}
} // namespace

namespace
{
// The .off of CGAL's data: header, vertices, triangles (read here without VTK, which this module does not use).
void
ReadOFF(const std::string & path, PointMatrix<3> & vertices, TriangleMatrix & triangles)
{
  std::ifstream file(path);
  std::string magic;
  int vertexCount = 0, faceCount = 0, edgeCount = 0;
  file >> magic >> vertexCount >> faceCount >> edgeCount;
  ASSERT_EQ(magic, "OFF");
  vertices.resize(vertexCount, 3);
  for (int v = 0; v < vertexCount; ++v)
  {
    file >> vertices(v, 0) >> vertices(v, 1) >> vertices(v, 2);
  }
  triangles.resize(faceCount, 3);
  for (int f = 0; f < faceCount; ++f)
  {
    int corners = 0;
    file >> corners >> triangles(f, 0) >> triangles(f, 1) >> triangles(f, 2);
    ASSERT_EQ(corners, 3);
  }
  ASSERT_TRUE(file) << path;
}

// Real CGAL meshes (Debian libcgal-demo): 30 constraints on interior vertices at least 0.08 apart in uv, each moved by
// up to 0.1 from where the embedding put it, so neighbouring constraints cross paths. A one-shot TPS folds triangles
// on every mesh; ours ends exactly on the targets without one.
class CGALTextureMapping : public ::testing::TestWithParam<const char *>
{
};

TEST_P(CGALTextureMapping, ThirtyConstraintsThatFoldAOneShotTPS)
{
  const std::string name = GetParam();
  const std::string path = foldfree::testing::ExtractCGALMesh(name, "CGALTextureMapping." + name);
  if (path.empty())
  {
    GTEST_SKIP() << "Debian package libcgal-demo is not installed";
  }
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  ReadOFF(path, vertices, triangles);
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Circle, name);
  EXPECT_GT(DoubleSignedAreas(embedding.UV, embedding.Triangles).minCoeff(), 0.0);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, int(vertices.rows()) - 1);
  std::vector<int> constraints;
  PointMatrix<2> targets(30, 2);
  while (constraints.size() < 30)
  {
    const int v = pick(random);
    const Eigen::RowVector2d p = embedding.UV.row(v);
    bool far = (p - Eigen::RowVector2d(0.5, 0.5)).norm() <= 0.4;
    for (int c : constraints)
    {
      far = far && (embedding.UV.row(c) - p).norm() > 0.08;
    }
    if (far)
    {
      targets.row(Eigen::Index(constraints.size())) = p + 0.1 * Eigen::RowVector2d(unit(random), unit(random));
      constraints.push_back(v);
    }
  }
  const auto oneShot = OneShotRBFReparameterization(embedding, constraints, targets);
  const auto harmonic = ConstrainedHarmonicMap(embedding, constraints, targets);
  const auto start = std::chrono::steady_clock::now();
  const auto result = ReparameterizeWithConstraints(embedding, constraints, targets);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StretchMetrics stretch = ComputeStretch(result.Vertices, result.UV, result.Triangles);
  std::cout << name << ": " << vertices.rows() << " vertices, " << embedding.Loops.size()
            << " boundary loops; one-shot TPS flips " << oneShot.FlippedTriangles << ", constrained harmonic flips "
            << harmonic.FlippedTriangles << "; ours " << result.Iterations.size() << " iterations, "
            << result.AddedVertices << " added vertices in " << result.SubdivisionRounds << " rounds, residual "
            << result.Residual << ", flips " << result.FlippedTriangles << ", stretch L2 " << stretch.L2 << " Linf "
            << stretch.LInfinity << ", " << seconds << " s\n";
  EXPECT_GT(oneShot.FlippedTriangles, 0);
  EXPECT_TRUE(result.Converged) << result.StopReason;
  EXPECT_LT(result.Residual, 1e-4);
  ExpectValidResult(result, vertices, triangles, constraints, targets);
  EXPECT_TRUE(std::isfinite(stretch.L2));
  EXPECT_GE(stretch.L2, 1.0) << "normalized L2 stretch is at least 1 (Sander et al.)";
}

INSTANTIATE_TEST_SUITE_P(Meshes,
                         CGALTextureMapping,
                         ::testing::Values("head.off", "lion-head.off", "mannequin-devil.off"));

// Hard randomized cases on a curved 16 x 16 grid: 4-10 constraints, each pushed up to 0.2 (clamped to the unit
// square), with crossings and crowding the seeds do not control. Whatever happens, nothing flips; most converge.
TEST(ConstrainedReparameterization, RandomConstraintsNeverFlipATriangle)
{
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  GridMesh(
    16,
    [](double u, double v) { return Eigen::RowVector3d(u, v, 0.1 * std::sin(5 * u + 2 * v)); },
    vertices,
    triangles);
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Square, "grid");
  for (const double push : { 0.1, 0.2 })
  {
    int converged = 0, folded = 0;
    for (int seed = 0; seed < 30; ++seed)
    {
      std::mt19937 random{ unsigned(seed) };
      std::uniform_int_distribution<int> count(4, 10);
      std::uniform_int_distribution<int> cell(3, 13);
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      const int n = count(random);
      std::vector<int> constraints;
      PointMatrix<2> targets(n, 2);
      while (int(constraints.size()) < n)
      {
        const int v = cell(random) * 17 + cell(random);
        if (std::find(constraints.begin(), constraints.end(), v) == constraints.end())
        {
          const Eigen::RowVector2d target = embedding.UV.row(v) + push * Eigen::RowVector2d(unit(random), unit(random));
          targets.row(Eigen::Index(constraints.size())) = target.cwiseMax(0.05).cwiseMin(0.95);
          constraints.push_back(v);
        }
      }
      folded += OneShotRBFReparameterization(embedding, constraints, targets).FlippedTriangles > 0;
      const auto result = ReparameterizeWithConstraints(embedding, constraints, targets);
      SCOPED_TRACE("push " + std::to_string(push) + ", seed " + std::to_string(seed));
      ExpectValidResult(result, vertices, triangles, constraints, targets);
      if (result.Converged)
      {
        ++converged;
        EXPECT_LT(result.Residual, 1e-4);
      }
    }
    std::cout << "push " << push << ": one-shot TPS folds " << folded << " of 30, ours converges on " << converged
              << " with no flip in any\n";
    EXPECT_GE(folded, push < 0.15 ? 10 : 20) << "the cases are hard for the baseline";
    if (push < 0.15)
    {
      EXPECT_EQ(converged, 30);
    }
  }
}

// Rivara's bisection, measured: the refined mesh stays conforming and counter-clockwise, keeps its area, and no angle
// falls below half the initial smallest angle, however often one corner is refined.
TEST(LongestEdgeBisection, ConformingShapeRegularAndAreaPreserving)
{
  PointMatrix<3> vertices3;
  TriangleMatrix triangles;
  PointMatrix<2> reference;
  GridMesh(
    4, [](double u, double v) { return Eigen::RowVector3d(u, v, 0.0); }, vertices3, triangles, &reference);
  const auto smallestAngle = [&reference](const std::vector<LongestEdgeBisection::Triangle> & mesh)
  {
    double smallest = M_PI;
    for (const auto & t : mesh)
    {
      for (int c = 0; c < 3; ++c)
      {
        const Eigen::RowVector2d e1 = reference.row(t[(c + 1) % 3]) - reference.row(t[c]);
        const Eigen::RowVector2d e2 = reference.row(t[(c + 2) % 3]) - reference.row(t[c]);
        smallest = std::min(smallest, std::acos(e1.dot(e2) / (e1.norm() * e2.norm())));
      }
    }
    return smallest;
  };
  LongestEdgeBisection bisection(triangles,
                                 reference,
                                 [&reference](int a, int b)
                                 {
                                   const Eigen::Index v = reference.rows();
                                   reference.conservativeResize(v + 1, 2);
                                   reference.row(v) = 0.5 * (reference.row(a) + reference.row(b));
                                   return int(v);
                                 });
  const double initial = smallestAngle(bisection.GetTriangles());
  EXPECT_NEAR(initial, M_PI / 4, 1e-12);
  std::mt19937 random(3);
  for (int round = 0; round < 400; ++round)
  {
    // The triangle nearest a point that creeps to the corner (0, 0), so the refinement goes deep there.
    const Eigen::RowVector2d point = std::pow(0.985, round) * Eigen::RowVector2d(0.7, 0.4);
    Eigen::Index nearest = 0;
    double distance = INFINITY;
    const auto & mesh = bisection.GetTriangles();
    for (std::size_t t = 0; t < mesh.size(); ++t)
    {
      const Eigen::RowVector2d centroid =
        (reference.row(mesh[t][0]) + reference.row(mesh[t][1]) + reference.row(mesh[t][2])) / 3.0;
      if ((centroid - point).norm() < distance)
      {
        distance = (centroid - point).norm();
        nearest = Eigen::Index(t);
      }
    }
    const auto before = mesh[std::size_t(nearest)];
    EXPECT_GE(bisection.Refine(nearest), 1);
    EXPECT_NE(bisection.GetTriangles()[std::size_t(nearest)], before) << "the triangle asked for is split";
  }
  const TriangleMatrix refined = bisection.GetTriangleMatrix();
  EXPECT_GT(refined.rows(), 400);
  const Eigen::VectorXd areas = DoubleSignedAreas(reference, refined);
  EXPECT_GT(areas.minCoeff(), 0.0);
  EXPECT_NEAR(0.5 * areas.sum(), 1.0, 1e-12);
  EXPECT_LT(0.5 * areas.minCoeff(), 1e-4) << "deep refinement at the corner";
  EXPECT_GE(smallestAngle(bisection.GetTriangles()), 0.5 * initial - 1e-12);
  // Conforming: every edge has one or two triangles, opposite in direction, and the boundary is the square's.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < refined.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      ++directed[{ refined(t, c), refined(t, (c + 1) % 3) }];
    }
  }
  double boundaryLength = 0.0;
  for (const auto & [edge, count] : directed)
  {
    EXPECT_EQ(count, 1);
    if (!directed.count({ edge.second, edge.first }))
    {
      boundaryLength += (reference.row(edge.first) - reference.row(edge.second)).norm();
    }
  }
  EXPECT_NEAR(boundaryLength, 4.0, 1e-12) << "no hanging vertex: the boundary is closed and on the square";
  EXPECT_EQ(EulerCharacteristic(reference.rows(), refined), 1);
}

// One or two constraints, or three on one line, leave the RBF's affine part undetermined: three outer-boundary vertices
// are held, and the constraints are still met exactly without a flip.
TEST(ConstrainedReparameterization, FewOrCollinearConstraintsAnchorTheBoundary)
{
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  GridMesh(
    12, [](double u, double v) { return Eigen::RowVector3d(u, v, 0.2 * u * v); }, vertices, triangles);
  const DiskEmbedding embedding = EmbedDisk(vertices, triangles, ConvexBoundary::Circle, "grid");
  const auto vertex = [](int i, int j) { return j * 13 + i; };
  struct Case
  {
    std::vector<int> Constraints;
    std::vector<Eigen::RowVector2d> Targets;
    Eigen::Index Anchors;
  };
  const std::vector<Case> cases{
    { { vertex(6, 6) }, { { 0.62, 0.55 } }, 3 },
    { { vertex(4, 6), vertex(8, 6) }, { { 0.4, 0.6 }, { 0.62, 0.4 } }, 3 },
    { { vertex(3, 6), vertex(6, 6), vertex(9, 6) }, { { 0.3, 0.5 }, { 0.5, 0.58 }, { 0.7, 0.5 } }, 3 },
    { { vertex(3, 6), vertex(6, 9), vertex(9, 6) }, { { 0.3, 0.5 }, { 0.5, 0.7 }, { 0.7, 0.52 } }, 0 },
  };
  for (const Case & c : cases)
  {
    PointMatrix<2> targets(Eigen::Index(c.Targets.size()), 2);
    for (std::size_t k = 0; k < c.Targets.size(); ++k)
    {
      targets.row(Eigen::Index(k)) = c.Targets[k];
    }
    const auto result = ReparameterizeWithConstraints(embedding, c.Constraints, targets);
    SCOPED_TRACE(std::to_string(c.Constraints.size()) + " constraints");
    EXPECT_TRUE(result.Converged) << result.StopReason;
    EXPECT_LT(result.Residual, 1e-4);
    EXPECT_EQ(result.AnchoredBoundaryVertices, c.Anchors);
    ExpectValidResult(result, vertices, triangles, c.Constraints, targets);
    if (c.Anchors > 0)
    {
      // Three boundary vertices did not move; the others did (the boundary is otherwise free).
      int still = 0;
      for (int v : embedding.Loops.front())
      {
        still += (result.UV.row(v) - embedding.UV.row(v)).norm() < 1e-9;
      }
      EXPECT_EQ(still, 3);
    }
    EXPECT_LT(OneShotRBFReparameterization(embedding, c.Constraints, targets).Residual, 1e-9);
  }
}

// Bad input is refused with a message that says what is wrong, before any work.
TEST(TextureMappingInput, NonManifoldClosedOrDisconnectedMeshesAndBadConstraintsAreRefused)
{
  const auto message = [](const std::function<void()> & call) { return foldfree::testing::InputErrorMessage(call); };
  PointMatrix<3> vertices(5, 3);
  vertices << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1;
  TriangleMatrix fin(3, 3); // three triangles on the edge 0-1
  fin << 0, 1, 2, 1, 0, 3, 1, 0, 4;
  EXPECT_NE(message([&] { EmbedDisk(vertices, fin, ConvexBoundary::Circle, "fin.off"); }).find("non-manifold"),
            std::string::npos);
  EXPECT_EQ(message([&] { EmbedDisk(vertices, fin, ConvexBoundary::Circle, "fin.off"); }).rfind("fin.off", 0), 0u);

  PointMatrix<3> tetrahedron(4, 3);
  tetrahedron << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TriangleMatrix closed(4, 3);
  closed << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  EXPECT_NE(message([&] { EmbedDisk(tetrahedron, closed, ConvexBoundary::Circle, "closed"); }).find("no boundary"),
            std::string::npos);

  PointMatrix<3> two(6, 3);
  two << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0;
  TriangleMatrix apart(2, 3);
  apart << 0, 1, 2, 3, 4, 5;
  EXPECT_NE(message([&] { EmbedDisk(two, apart, ConvexBoundary::Circle, "two"); }).find("connected component"),
            std::string::npos);

  PointMatrix<3> grid;
  TriangleMatrix triangles;
  GridMesh(
    4, [](double u, double v) { return Eigen::RowVector3d(u, v, 0.0); }, grid, triangles);
  const DiskEmbedding embedding = EmbedDisk(grid, triangles, ConvexBoundary::Square, "grid");
  PointMatrix<2> targets(2, 2);
  targets << 0.4, 0.4, 0.6, 0.6;
  EXPECT_NE(message(
              [&] {
                ReparameterizeWithConstraints(embedding, { 6, 25 }, targets);
              })
              .find("constraint 2: vertex 25 is out of range (the mesh has 25 vertices"),
            std::string::npos);
  EXPECT_NE(message(
              [&] {
                ReparameterizeWithConstraints(embedding, { 6, 6 }, targets);
              })
              .find("constrained twice"),
            std::string::npos);
  targets(1, 0) = std::nan("");
  EXPECT_NE(message(
              [&] {
                ReparameterizeWithConstraints(embedding, { 6, 7 }, targets);
              })
              .find("not a finite"),
            std::string::npos);
}
} // namespace

// The constraints CSV of `texmap`, as spreadsheets export it: a byte order mark, lines ended by CR alone.
TEST(TextureConstraintFile, ReadsAByteOrderMarkAndCROnlyLines)
{
  const auto folder = foldfree::testing::TestOutputDirectory("TextureConstraintFile.LineEnds");
  const std::string path = (folder / "c.csv").string();
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBFvertex,u,v\r0,0.25,0.5\r\r7,1,0\r";
  const foldfree::TextureConstraints constraints = foldfree::ReadTextureConstraints(path);
  ASSERT_EQ(constraints.Vertices.size(), 2u);
  EXPECT_EQ(constraints.Vertices[1], 7);
  EXPECT_EQ(constraints.Targets(1, 0), 1.0);
  EXPECT_EQ(constraints.Targets(0, 1), 0.5);
}
