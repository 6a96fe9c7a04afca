// Discrete Hodge decomposition (thesis Eq. 5.6-5.8, Tong et al. 2003) on structured and jittered triangulations of
// the unit square: exact reproduction of discrete gradient and rotational fields, orthogonality of the parts,
// first-order convergence for an analytic field sampled at centroids, and the input checks.
#include "ffDiscreteHodgeDecomposition.h"

#include "ffInputErrorMessage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using namespace foldfree;
using Field = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

const double Pi = 3.14159265358979323846;

struct Mesh
{
  PointMatrix<2> Vertices;
  TriangleMatrix Triangles;
};

// A (k+1) x (k+1) vertex grid over [0, 1]^2, two counter-clockwise triangles per cell. With jitter > 0 every interior
// vertex moves by up to jitter * h (h = 1 / k) along each axis, from a fixed-seed mt19937 (whose output, unlike
// std::uniform_real_distribution's, the standard fixes); boundary vertices stay on the boundary. jitter <= 0.2 keeps
// every triangle counter-clockwise: a vertex moves by at most 0.2 sqrt(2) h, and the smallest height is h / sqrt(2).
Mesh
UnitSquareMesh(int k, double jitter = 0.0, unsigned seed = 5489u)
{
  Mesh mesh;
  mesh.Vertices.resize((k + 1) * (k + 1), 2);
  std::mt19937 random(seed);
  const auto uniform = [&random]() { return 2.0 * double(random()) / 4294967295.0 - 1.0; }; // [-1, 1]
  for (int j = 0; j <= k; ++j)
  {
    for (int i = 0; i <= k; ++i)
    {
      double x = double(i) / k;
      double y = double(j) / k;
      if (jitter > 0.0 && i > 0 && i < k && j > 0 && j < k)
      {
        x += jitter * uniform() / k;
        y += jitter * uniform() / k;
      }
      mesh.Vertices.row(j * (k + 1) + i) << x, y;
    }
  }
  mesh.Triangles.resize(2 * k * k, 3);
  int t = 0;
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      const int a = j * (k + 1) + i;
      mesh.Triangles.row(t++) << a, a + 1, a + k + 2;
      mesh.Triangles.row(t++) << a, a + k + 2, a + k + 1;
    }
  }
  return mesh;
}

// The meshes every exact-reproduction test runs on.
std::vector<std::pair<std::string, Mesh>>
TestMeshes()
{
  return { { "structured 16x16", UnitSquareMesh(16) }, { "jittered 16x16", UnitSquareMesh(16, 0.2) } };
}

Eigen::VectorXd
SampleAtVertices(const Mesh & mesh, const std::function<double(double, double)> & f)
{
  Eigen::VectorXd values(mesh.Vertices.rows());
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    values(v) = f(mesh.Vertices(v, 0), mesh.Vertices(v, 1));
  }
  return values;
}

Field
SampleAtCentroids(const Mesh & mesh, const std::function<Eigen::RowVector2d(double, double)> & field)
{
  Field values(mesh.Triangles.rows(), 2);
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    const Eigen::RowVector2d c = (mesh.Vertices.row(mesh.Triangles(t, 0)) + mesh.Vertices.row(mesh.Triangles(t, 1)) +
                                  mesh.Vertices.row(mesh.Triangles(t, 2))) /
                                 3.0;
    values.row(t) = field(c.x(), c.y());
  }
  return values;
}

// J (x, y) = (-y, x) applied to every row.
Field
RotateLeft(const Field & field)
{
  Field rotated(field.rows(), 2);
  rotated.col(0) = -field.col(1);
  rotated.col(1) = field.col(0);
  return rotated;
}

Eigen::VectorXd
Areas(const Mesh & mesh)
{
  Eigen::VectorXd areas(mesh.Triangles.rows());
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    const Eigen::RowVector2d e1 = mesh.Vertices.row(mesh.Triangles(t, 1)) - mesh.Vertices.row(mesh.Triangles(t, 0));
    const Eigen::RowVector2d e2 = mesh.Vertices.row(mesh.Triangles(t, 2)) - mesh.Vertices.row(mesh.Triangles(t, 0));
    areas(t) = 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
  }
  return areas;
}

// The area-weighted L2 inner product sum_T |T| a_T . b_T of two piecewise-constant fields, and its norm.
double
InnerProduct(const Eigen::VectorXd & areas, const Field & a, const Field & b)
{
  return (areas.array() * (a.array() * b.array()).rowwise().sum()).sum();
}

double
L2Norm(const Eigen::VectorXd & areas, const Field & a)
{
  return std::sqrt(InnerProduct(areas, a, a));
}

double
MaxAbs(const Eigen::MatrixXd & a)
{
  return a.size() == 0 ? 0.0 : a.cwiseAbs().maxCoeff();
}

// The boundary vertices of the unit square meshes (on x or y = 0 or 1).
std::vector<bool>
OnSquareBoundary(const Mesh & mesh)
{
  std::vector<bool> boundary(std::size_t(mesh.Vertices.rows()));
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    const double x = mesh.Vertices(v, 0), y = mesh.Vertices(v, 1);
    boundary[std::size_t(v)] = x == 0.0 || x == 1.0 || y == 0.0 || y == 1.0;
  }
  return boundary;
}

// f0 = sin(2x) cos(y), a potential with no particular boundary values.
double
F0(double x, double y)
{
  return std::sin(2.0 * x) * std::cos(y);
}
Eigen::RowVector2d
GradF0(double x, double y)
{
  return { 2.0 * std::cos(2.0 * x) * std::cos(y), -std::sin(2.0 * x) * std::sin(y) };
}

// psi0 = sin(pi x) sin(pi y), zero on the boundary of the unit square.
double
Psi0(double x, double y)
{
  return std::sin(Pi * x) * std::sin(Pi * y);
}
Eigen::RowVector2d
RotatedGradPsi0(double x, double y) // J grad psi0
{
  return { -Pi * std::sin(Pi * x) * std::cos(Pi * y), Pi * std::cos(Pi * x) * std::sin(Pi * y) };
}

Eigen::VectorXd
MinusMean(const Eigen::VectorXd & values)
{
  return values.array() - values.mean();
}

TEST(PiecewiseLinearGradient, IsExactForALinearFunction)
{
  for (const auto & [name, mesh] : TestMeshes())
  {
    SCOPED_TRACE(name);
    const Eigen::VectorXd values = SampleAtVertices(mesh, [](double x, double y) { return 3.0 - 2.0 * x + 0.5 * y; });
    const Field gradient = PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, values);
    ASSERT_EQ(gradient.rows(), mesh.Triangles.rows());
    EXPECT_LT(MaxAbs((gradient.col(0).array() + 2.0).matrix()), 1e-12);
    EXPECT_LT(MaxAbs((gradient.col(1).array() - 0.5).matrix()), 1e-12);
  }
}

TEST(PiecewiseLinearGradient, IsTheDifferenceQuotientOnAUnitRightTriangle)
{
  // On (0, 0), (1, 0), (0, 1) the linear interpolant of (a, b, c) is a + (b - a) x + (c - a) y; the vertex order
  // must not matter, as long as the triangle is counter-clockwise.
  PointMatrix<2> vertices(3, 2);
  vertices << 0.0, 0.0, 1.0, 0.0, 0.0, 1.0;
  const Eigen::Vector3d values(1.5, -0.5, 4.0);
  for (const Eigen::RowVector3i & corners :
       { Eigen::RowVector3i(0, 1, 2), Eigen::RowVector3i(1, 2, 0), Eigen::RowVector3i(2, 0, 1) })
  {
    TriangleMatrix triangles(1, 3);
    triangles.row(0) = corners;
    const Field gradient = PiecewiseLinearGradient(vertices, triangles, values);
    EXPECT_NEAR(gradient(0, 0), -2.0, 1e-15);
    EXPECT_NEAR(gradient(0, 1), 2.5, 1e-15);
  }
}

TEST(DiscreteHodgeDecomposition, ADiscreteGradientFieldIsAllGradient)
{
  for (const auto & [name, mesh] : TestMeshes())
  {
    SCOPED_TRACE(name);
    const Eigen::VectorXd f0 = SampleAtVertices(mesh, F0);
    const Field field = PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, f0);
    const HodgeDecomposition parts = DecomposeVectorField(mesh.Vertices, mesh.Triangles, field);
    ASSERT_EQ(parts.Potential.size(), mesh.Vertices.rows());
    ASSERT_EQ(parts.StreamFunction.size(), mesh.Vertices.rows());
    ASSERT_EQ(parts.Gradient.rows(), field.rows());
    EXPECT_LT(MaxAbs(parts.Gradient - field), 1e-10);
    EXPECT_LT(MaxAbs(parts.Rotational), 1e-10);
    EXPECT_LT(MaxAbs(parts.Harmonic), 1e-10);
    EXPECT_LT(MaxAbs(parts.Potential - MinusMean(f0)), 1e-10);
    EXPECT_LT(MaxAbs(parts.StreamFunction), 1e-10);
    EXPECT_NEAR(parts.Potential.mean(), 0.0, 1e-12);
  }
}

TEST(DiscreteHodgeDecomposition, ADiscreteRotationalFieldIsAllRotational)
{
  for (const auto & [name, mesh] : TestMeshes())
  {
    SCOPED_TRACE(name);
    const Eigen::VectorXd psi0 = SampleAtVertices(mesh, Psi0);
    const Field field = RotateLeft(PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, psi0));
    const HodgeDecomposition parts = DecomposeVectorField(mesh.Vertices, mesh.Triangles, field);
    EXPECT_LT(MaxAbs(parts.Gradient), 1e-10);
    EXPECT_LT(MaxAbs(parts.Rotational - field), 1e-10);
    EXPECT_LT(MaxAbs(parts.Harmonic), 1e-10);
    EXPECT_LT(MaxAbs(parts.StreamFunction - psi0), 1e-10);
    EXPECT_LT(MaxAbs(parts.Potential), 1e-10);
  }
}

TEST(DiscreteHodgeDecomposition, TheSumOfADiscreteGradientAndRotationalFieldSplitsIntoBoth)
{
  for (const auto & [name, mesh] : TestMeshes())
  {
    SCOPED_TRACE(name);
    const Eigen::VectorXd f0 = SampleAtVertices(mesh, F0);
    const Eigen::VectorXd psi0 = SampleAtVertices(mesh, Psi0);
    const Field gradient = PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, f0);
    const Field rotational = RotateLeft(PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, psi0));
    const HodgeDecomposition parts = DecomposeVectorField(mesh.Vertices, mesh.Triangles, gradient + rotational);
    EXPECT_LT(MaxAbs(parts.Gradient - gradient), 1e-10);
    EXPECT_LT(MaxAbs(parts.Rotational - rotational), 1e-10);
    EXPECT_LT(MaxAbs(parts.Harmonic), 1e-10);
    EXPECT_LT(MaxAbs(parts.Potential - MinusMean(f0)), 1e-10);
    EXPECT_LT(MaxAbs(parts.StreamFunction - psi0), 1e-10);
  }
}

TEST(DiscreteHodgeDecomposition, ThePartsAreOrthogonalAndTheHarmonicPartHasNoDivergenceOrCurl)
{
  // A random field is far from both discrete subspaces (the remainder has dimension #T - 1 on a disk with P1
  // potentials), yet the decomposition is an orthogonal projection: <grad f, J grad psi> = 0 holds exactly for
  // any P1 f and any P1 psi vanishing on the boundary, and h satisfies both sets of normal equations.
  for (const auto & [name, mesh] : TestMeshes())
  {
    SCOPED_TRACE(name);
    std::mt19937 random(12345u);
    Field field(mesh.Triangles.rows(), 2);
    for (Eigen::Index t = 0; t < field.rows(); ++t)
    {
      field(t, 0) = 2.0 * double(random()) / 4294967295.0 - 1.0;
      field(t, 1) = 2.0 * double(random()) / 4294967295.0 - 1.0;
    }
    const HodgeDecomposition parts = DecomposeVectorField(mesh.Vertices, mesh.Triangles, field);
    const Eigen::VectorXd areas = Areas(mesh);
    const double g = L2Norm(areas, parts.Gradient);
    const double r = L2Norm(areas, parts.Rotational);
    const double h = L2Norm(areas, parts.Harmonic);
    ASSERT_GT(g, 0.1 * L2Norm(areas, field));
    ASSERT_GT(r, 0.1 * L2Norm(areas, field));
    ASSERT_GT(h, 0.1 * L2Norm(areas, field));
    EXPECT_LT(std::abs(InnerProduct(areas, parts.Gradient, parts.Rotational)), 1e-10 * g * r);
    EXPECT_LT(std::abs(InnerProduct(areas, parts.Gradient, parts.Harmonic)), 1e-10 * g * h);
    EXPECT_LT(std::abs(InnerProduct(areas, parts.Rotational, parts.Harmonic)), 1e-10 * r * h);
    // Pythagoras, which the three inner products imply.
    EXPECT_NEAR(g * g + r * r + h * h, InnerProduct(areas, field, field), 1e-10 * InnerProduct(areas, field, field));

    // The discrete divergence of h (sum_T |T| grad phi_i . h_T, Eq. 5.7 with a dot) vanishes at every vertex and its
    // discrete curl (Eq. 5.7) at every interior vertex: the normal equations of f and of psi (Eq. 5.8).
    const std::vector<bool> boundary = OnSquareBoundary(mesh);
    Eigen::VectorXd divergence = Eigen::VectorXd::Zero(mesh.Vertices.rows());
    Eigen::VectorXd curl = Eigen::VectorXd::Zero(mesh.Vertices.rows());
    for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
    {
      Eigen::VectorXd hat = Eigen::VectorXd::Zero(mesh.Vertices.rows());
      hat(v) = 1.0;
      const Field hatGradient = PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, hat);
      divergence(v) = InnerProduct(areas, hatGradient, parts.Harmonic);
      curl(v) = boundary[std::size_t(v)] ? 0.0 : InnerProduct(areas, RotateLeft(hatGradient), parts.Harmonic);
    }
    EXPECT_LT(MaxAbs(divergence), 1e-12);
    EXPECT_LT(MaxAbs(curl), 1e-12);

    // The normalisations: psi = 0 on the boundary (exactly: those vertices are not unknowns), f has vertex mean 0.
    for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
    {
      if (boundary[std::size_t(v)])
      {
        EXPECT_EQ(parts.StreamFunction(v), 0.0) << "boundary vertex " << v;
      }
    }
    EXPECT_NEAR(parts.Potential.mean(), 0.0, 1e-12);
  }
}

// v = grad f0 + J grad psi0 at centroids on the k = 8, 16, 32 meshes with the given jitter (jittered meshes are not
// nested, each draws its own jitter, so their ratios are less regular; measured they are 1.97 to 2.07).
void
ExpectFirstOrderConvergence(double jitter)
{
  // v = grad f0 + J grad psi0 sampled at centroids is in neither discrete subspace; the continuous decomposition is
  // exactly (grad f0, J grad psi0, 0), as grad f0 is L2-orthogonal to J grad psi0 when psi0 = 0 on the boundary.
  // Every part's error, in the area-weighted L2 norm against the centroid values, is O(h); the potentials' vertex
  // errors are O(h) or better.
  std::printf("  jitter %.2f\n", jitter);
  const std::vector<int> sizes = { 8, 16, 32 };
  std::vector<double> gradientError, rotationalError, harmonicError, potentialError, streamError, orthogonality;
  std::vector<double> interpolationErrorF, interpolationErrorPsi;
  for (const int k : sizes)
  {
    const Mesh mesh = UnitSquareMesh(k, jitter);
    const Field gradient = SampleAtCentroids(mesh, GradF0);
    const Field rotational = SampleAtCentroids(mesh, RotatedGradPsi0);
    const HodgeDecomposition parts = DecomposeVectorField(mesh.Vertices, mesh.Triangles, gradient + rotational);
    const Eigen::VectorXd areas = Areas(mesh);
    gradientError.push_back(L2Norm(areas, parts.Gradient - gradient));
    rotationalError.push_back(L2Norm(areas, parts.Rotational - rotational));
    harmonicError.push_back(L2Norm(areas, parts.Harmonic));
    const Eigen::VectorXd f0 = SampleAtVertices(mesh, F0);
    const Eigen::VectorXd psi0 = SampleAtVertices(mesh, Psi0);
    potentialError.push_back(MaxAbs(parts.Potential - MinusMean(f0)));
    streamError.push_back(MaxAbs(parts.StreamFunction - psi0));
    // The same errors for the interpolants I f0 and I psi0, which the projection cannot do much worse than.
    interpolationErrorF.push_back(L2Norm(areas, PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, f0) - gradient));
    interpolationErrorPsi.push_back(
      L2Norm(areas, RotateLeft(PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, psi0)) - rotational));
    orthogonality.push_back(std::abs(InnerProduct(areas, parts.Gradient, parts.Rotational)) /
                            (L2Norm(areas, parts.Gradient) * L2Norm(areas, parts.Rotational)));
  }
  const auto check = [&sizes](const char * name, const std::vector<double> & error)
  {
    for (std::size_t i = 0; i < error.size(); ++i)
    {
      std::printf("  %-16s k = %2d: error %.3e", name, sizes[i], error[i]);
      if (i > 0)
      {
        std::printf(", ratio %.2f (order %.2f)", error[i - 1] / error[i], std::log2(error[i - 1] / error[i]));
        EXPECT_GE(error[i - 1] / error[i], 1.7) << name << " from k = " << sizes[i - 1] << " to " << sizes[i];
      }
      std::printf("\n");
      EXPECT_GT(error[i], 0.0) << name; // the field is not discrete: an exact zero would mean a broken test
    }
  };
  check("Gradient", gradientError);
  check("Rotational", rotationalError);
  check("Harmonic", harmonicError);
  check("Potential", potentialError);
  check("StreamFunction", streamError);
  // The constants, so that a decomposition with the right rate but a poor approximation fails too. With P, Q the
  // orthogonal projections onto the discrete gradients and rotated gradients (orthogonal to each other), e_f =
  // |grad I f0 - grad f0| and e_psi = |J grad I psi0 - J grad psi0|: P kills J grad I psi0 and keeps grad I f0, so
  // |P v - grad f0| <= |P (v - grad I f0 - J grad I psi0)| + e_f <= 2 e_f + e_psi; likewise for Q; and
  // h = (I - P - Q) (v - grad I f0 - J grad I psi0), so |h| <= e_f + e_psi.
  for (std::size_t i = 0; i < sizes.size(); ++i)
  {
    const double eF = interpolationErrorF[i], ePsi = interpolationErrorPsi[i];
    EXPECT_LE(gradientError[i], (2.0 * eF + ePsi) * (1.0 + 1e-9)) << "k = " << sizes[i];
    EXPECT_LE(rotationalError[i], (eF + 2.0 * ePsi) * (1.0 + 1e-9)) << "k = " << sizes[i];
    EXPECT_LE(harmonicError[i], (eF + ePsi) * (1.0 + 1e-9)) << "k = " << sizes[i];
    // Sharper, not a theorem: each part is the best approximation of its own exact part up to the leakage of the
    // other part's sampling error, which is small here (measured: the part errors are just below e_f and e_psi).
    EXPECT_LE(gradientError[i], 1.1 * eF) << "k = " << sizes[i];
    EXPECT_LE(rotationalError[i], 1.1 * ePsi) << "k = " << sizes[i];
    std::printf("  k = %2d: interpolant errors e_f %.3e, e_psi %.3e\n", sizes[i], eF, ePsi);
  }
  for (const double o : orthogonality)
  {
    EXPECT_LT(o, 1e-10);
  }
}

TEST(DiscreteHodgeDecomposition, AnAnalyticFieldAtCentroidsConvergesAtFirstOrder)
{
  ExpectFirstOrderConvergence(0.0);
}

TEST(DiscreteHodgeDecomposition, AnAnalyticFieldAtCentroidsConvergesAtFirstOrderOnJitteredMeshes)
{
  ExpectFirstOrderConvergence(0.2);
}

TEST(DiscreteHodgeDecomposition, DoesNotDependOnTheVertexOrderOrTheCornerOrder)
{
  // Renumbering the vertices and rotating each triangle's corners must give the same fields (the mean of f and
  // the choice of pinned vertex are not order-dependent in the result).
  const Mesh mesh = UnitSquareMesh(8, 0.2);
  Mesh renumbered;
  const Eigen::Index n = mesh.Vertices.rows();
  std::vector<int> newIndex(static_cast<std::size_t>(n));
  for (Eigen::Index v = 0; v < n; ++v)
  {
    newIndex[std::size_t(v)] = int((v * 7 + 3) % n); // 7 and 81 are coprime: a permutation
  }
  renumbered.Vertices.resize(n, 2);
  for (Eigen::Index v = 0; v < n; ++v)
  {
    renumbered.Vertices.row(newIndex[std::size_t(v)]) = mesh.Vertices.row(v);
  }
  renumbered.Triangles.resize(mesh.Triangles.rows(), 3);
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      renumbered.Triangles(t, c) = newIndex[std::size_t(mesh.Triangles(t, int((c + t) % 3)))];
    }
  }
  const Field field = SampleAtCentroids(mesh, [](double x, double y) { return Eigen::RowVector2d(x * y, 1.0 - x); });
  const HodgeDecomposition a = DecomposeVectorField(mesh.Vertices, mesh.Triangles, field);
  const HodgeDecomposition b = DecomposeVectorField(renumbered.Vertices, renumbered.Triangles, field);
  EXPECT_LT(MaxAbs(a.Gradient - b.Gradient), 1e-12);
  EXPECT_LT(MaxAbs(a.Rotational - b.Rotational), 1e-12);
  EXPECT_LT(MaxAbs(a.Harmonic - b.Harmonic), 1e-12);
  for (Eigen::Index v = 0; v < n; ++v)
  {
    EXPECT_NEAR(a.Potential(v), b.Potential(newIndex[std::size_t(v)]), 1e-12);
    EXPECT_NEAR(a.StreamFunction(v), b.StreamFunction(newIndex[std::size_t(v)]), 1e-12);
  }
}

TEST(DiscreteHodgeDecomposition, HandlesSeveralComponentsAndUnusedVertices)
{
  // Two unit squares, [0, 1]^2 and [2, 3] x [0, 1], and one vertex no triangle uses. f is determined per component
  // up to a constant (each gets vertex mean 0), psi0 vanishes on both boundaries, the unused vertex gets 0.
  const Mesh a = UnitSquareMesh(6, 0.2, 1u);
  const Mesh b = UnitSquareMesh(5, 0.2, 2u);
  const Eigen::Index na = a.Vertices.rows(), nb = b.Vertices.rows();
  Mesh mesh;
  mesh.Vertices.resize(na + nb + 1, 2);
  mesh.Vertices.topRows(na) = a.Vertices;
  mesh.Vertices.middleRows(na, nb) = b.Vertices.rowwise() + Eigen::RowVector2d(2.0, 0.0);
  mesh.Vertices.row(na + nb) << 1.5, 0.5;
  mesh.Triangles.resize(a.Triangles.rows() + b.Triangles.rows(), 3);
  mesh.Triangles.topRows(a.Triangles.rows()) = a.Triangles;
  mesh.Triangles.bottomRows(b.Triangles.rows()) = b.Triangles.array() + int(na);

  const Eigen::VectorXd f0 = SampleAtVertices(mesh, F0);
  const Eigen::VectorXd psi0 = SampleAtVertices(mesh, Psi0);
  const Field gradient = PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, f0);
  const Field rotational = RotateLeft(PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, psi0));
  const HodgeDecomposition parts = DecomposeVectorField(mesh.Vertices, mesh.Triangles, gradient + rotational);
  EXPECT_LT(MaxAbs(parts.Gradient - gradient), 1e-10);
  EXPECT_LT(MaxAbs(parts.Rotational - rotational), 1e-10);
  EXPECT_LT(MaxAbs(parts.Harmonic), 1e-10);
  EXPECT_LT(MaxAbs(parts.Potential.head(na) - MinusMean(f0.head(na))), 1e-10);
  EXPECT_LT(MaxAbs(parts.Potential.segment(na, nb) - MinusMean(f0.segment(na, nb))), 1e-10);
  EXPECT_LT(MaxAbs(parts.StreamFunction.head(na + nb) - psi0.head(na + nb)), 1e-10);
  EXPECT_EQ(parts.Potential(na + nb), 0.0);
  EXPECT_EQ(parts.StreamFunction(na + nb), 0.0);
}

TEST(DiscreteHodgeDecomposition, BadInputThrowsInputError)
{
  using foldfree::testing::Contains;
  using foldfree::testing::InputErrorMessage;
  const Mesh mesh = UnitSquareMesh(4);
  const Field field = Field::Ones(mesh.Triangles.rows(), 2);
  ASSERT_NO_THROW(DecomposeVectorField(mesh.Vertices, mesh.Triangles, field));

  // Wrong field size.
  const Field shortField = Field::Ones(mesh.Triangles.rows() - 1, 2);
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { DecomposeVectorField(mesh.Vertices, mesh.Triangles, shortField); }), "vectors"));

  // A NaN or an infinity in the field.
  Field bad = field;
  bad(5, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { DecomposeVectorField(mesh.Vertices, mesh.Triangles, bad); }), "triangle 5"));
  bad = field;
  bad(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(DecomposeVectorField(mesh.Vertices, mesh.Triangles, bad), InputError);

  // A NaN vertex.
  Mesh nanMesh = mesh;
  nanMesh.Vertices(6, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { DecomposeVectorField(nanMesh.Vertices, nanMesh.Triangles, field); }), "vertex 6"));

  // A degenerate triangle: an interior vertex moved onto the line through two of its neighbours. Vertex 6 is (1/4,
  // 1/4); triangle 0 is (0, 1, 6) = ((0, 0), (1/4, 0), (1/4, 1/4)); putting vertex 6 at (1/2, 0) makes it collinear.
  Mesh degenerate = mesh;
  degenerate.Vertices.row(6) << 0.5, 0.0;
  const std::string degenerateMessage =
    InputErrorMessage([&] { DecomposeVectorField(degenerate.Vertices, degenerate.Triangles, field); });
  EXPECT_TRUE(Contains(degenerateMessage, "degenerate")) << degenerateMessage;
  // A repeated corner is degenerate too.
  degenerate = mesh;
  degenerate.Triangles(3, 2) = degenerate.Triangles(3, 0);
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { DecomposeVectorField(degenerate.Vertices, degenerate.Triangles, field); }),
             "triangle 3 is degenerate"));

  // A sliver whose area is positive but at rounding-noise level relative to its longest edge counts as degenerate
  // too: its hat gradients (~ 1 / height) would swamp everything else.
  {
    PointMatrix<2> sliver(3, 2);
    sliver << 0.0, 0.0, 1.0, 0.0, 0.5, 1e-17;
    TriangleMatrix one(1, 3);
    one << 0, 1, 2;
    EXPECT_TRUE(Contains(InputErrorMessage([&] { DecomposeVectorField(sliver, one, Field::Ones(1, 2)); }),
                         "triangle 0 is degenerate"));
    sliver(2, 1) = 1e-3; // thin but fine
    EXPECT_NO_THROW(DecomposeVectorField(sliver, one, Field::Ones(1, 2)));
  }

  // A clockwise triangle.
  Mesh flipped = mesh;
  std::swap(flipped.Triangles(2, 0), flipped.Triangles(2, 1));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { DecomposeVectorField(flipped.Vertices, flipped.Triangles, field); }),
                       "triangle 2 is clockwise"));

  // An index out of range, and a negative one.
  Mesh outOfRange = mesh;
  outOfRange.Triangles(1, 1) = int(mesh.Vertices.rows());
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { DecomposeVectorField(outOfRange.Vertices, outOfRange.Triangles, field); }),
             "out of range"));
  outOfRange.Triangles(1, 1) = -1;
  EXPECT_THROW(DecomposeVectorField(outOfRange.Vertices, outOfRange.Triangles, field), InputError);

  // A component without a boundary edge (the same triangle twice: every edge used twice) leaves psi undetermined.
  TriangleMatrix doubled(2, 3);
  doubled << 0, 1, 6, 0, 1, 6;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { DecomposeVectorField(mesh.Vertices, doubled, Field::Ones(2, 2)); }),
                       "no boundary edge"));

  // No triangles.
  EXPECT_THROW(DecomposeVectorField(mesh.Vertices, TriangleMatrix(0, 3), Field(0, 2)), InputError);

  // PiecewiseLinearGradient: wrong number of values, a NaN value, a degenerate triangle.
  EXPECT_THROW(PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, Eigen::VectorXd::Zero(3)), InputError);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(mesh.Vertices.rows());
  values(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PiecewiseLinearGradient(mesh.Vertices, mesh.Triangles, values), InputError);
  values(2) = 0.0;
  EXPECT_THROW(PiecewiseLinearGradient(flipped.Vertices, flipped.Triangles, values), InputError);
}

} // namespace
