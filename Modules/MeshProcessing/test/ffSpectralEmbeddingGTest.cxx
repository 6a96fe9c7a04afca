// The spectral step of the normalized-cut partition (thesis Sec. 6.3): generalized eigenpairs of L x = lambda D x
// against closed-form spectra (path, cycle) and an independent dense solver (grid), plus Eq. 6.1 by hand.
#include "ffSpectralEmbedding.h"

#include "ffInputErrorMessage.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace
{
using namespace foldfree;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;

using Edges = std::vector<std::pair<int, int>>;

const double Pi = std::acos(-1.0);

Eigen::SparseMatrix<double>
UnitWeights(const Edges & edges, int n)
{
  return GaussianAffinity(edges, Eigen::VectorXd::Zero(n), n, 1.0);
}

Edges
PathEdges(int n)
{
  Edges edges;
  for (int i = 0; i + 1 < n; ++i)
  {
    edges.emplace_back(i, i + 1);
  }
  return edges;
}

Edges
CycleEdges(int n)
{
  Edges edges = PathEdges(n);
  edges.emplace_back(n - 1, 0);
  return edges;
}

// k x m vertices, 4-neighbour.
Edges
GridEdges(int k, int m)
{
  Edges edges;
  for (int r = 0; r < k; ++r)
  {
    for (int c = 0; c < m; ++c)
    {
      const int i = r * m + c;
      if (c + 1 < m)
      {
        edges.emplace_back(i, i + 1);
      }
      if (r + 1 < k)
      {
        edges.emplace_back(i, i + m);
      }
    }
  }
  return edges;
}

Eigen::VectorXd
Degrees(const Eigen::SparseMatrix<double> & w)
{
  return w * Eigen::VectorXd::Ones(w.rows());
}

// The reference: all generalized eigenvalues of (D - W, D), ascending, from Eigen's dense solver.
Eigen::VectorXd
DenseGeneralizedEigenvalues(const Eigen::SparseMatrix<double> & w)
{
  const Eigen::MatrixXd dense = Eigen::MatrixXd(w);
  const Eigen::MatrixXd d = Degrees(w).asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(d - dense, d);
  return solver.eigenvalues();
}

// X^T D X = I, ||L x - lambda D x|| / ||D x|| small, ascending eigenvalues.
void
ExpectValidEigenpairs(const Eigen::SparseMatrix<double> & w, const SpectralEmbedding & e, int count, double tol)
{
  const Eigen::Index n = w.rows();
  ASSERT_EQ(e.Eigenvalues.size(), count);
  ASSERT_EQ(e.Eigenvectors.rows(), n);
  ASSERT_EQ(e.Eigenvectors.cols(), count);
  const Eigen::VectorXd d = Degrees(w);
  const Eigen::MatrixXd dx = d.asDiagonal() * e.Eigenvectors;
  const Eigen::MatrixXd gram = e.Eigenvectors.transpose() * dx;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(count, count)).cwiseAbs().maxCoeff(), tol);
  const Eigen::MatrixXd lx = dx - w * e.Eigenvectors;
  for (int k = 0; k < count; ++k)
  {
    const double residual = (lx.col(k) - e.Eigenvalues(k) * dx.col(k)).norm() / dx.col(k).norm();
    EXPECT_LT(residual, tol) << "eigenpair " << k;
    if (k > 0)
    {
      EXPECT_LE(e.Eigenvalues(k - 1), e.Eigenvalues(k) + 1e-12) << "eigenvalue " << k << " out of order";
    }
  }
}

TEST(SpectralEmbedding, PathMatchesClosedFormAndDenseSolver)
{
  const int n = 20;
  const int count = 5;
  const Eigen::SparseMatrix<double> w = UnitWeights(PathEdges(n), n);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  for (int k = 0; k < count; ++k)
  {
    // Normalized Laplacian of P_n: lambda_k = 1 - cos(pi k / (n - 1)).
    const double expected = 1.0 - std::cos(Pi * k / (n - 1));
    EXPECT_NEAR(e.Eigenvalues(k), expected, 1e-8) << "k = " << k;
    EXPECT_NEAR(dense(k), expected, 1e-8) << "dense reference, k = " << k;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
}

TEST(SpectralEmbedding, CycleFindsRepeatedEigenvalues)
{
  const int n = 30;
  const int count = 5;
  const Eigen::SparseMatrix<double> w = UnitWeights(CycleEdges(n), n);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  // lambda = 1 - cos(2 pi k / n): 0 once, then each k twice (cos and sin modes).
  const double expected[count] = {
    0.0, 1.0 - std::cos(2 * Pi / n), 1.0 - std::cos(2 * Pi / n), 1.0 - std::cos(4 * Pi / n), 1.0 - std::cos(4 * Pi / n)
  };
  for (int k = 0; k < count; ++k)
  {
    EXPECT_NEAR(e.Eigenvalues(k), expected[k], 1e-8) << "k = " << k;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
}

TEST(SpectralEmbedding, SmallGridMatchesDenseSolver)
{
  const int k = 6;
  const int m = 5;
  const int count = 8;
  const Eigen::SparseMatrix<double> w = UnitWeights(GridEdges(k, m), k * m);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  for (int i = 0; i < count; ++i)
  {
    EXPECT_NEAR(e.Eigenvalues(i), dense(i), 1e-8) << "i = " << i;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
}

TEST(SpectralEmbedding, SquareGridFindsRepeatedEigenvalues)
{
  // A square grid's symmetry makes lambda_1 = lambda_2 (the x and y modes).
  const int k = 7;
  const int count = 6;
  const Eigen::SparseMatrix<double> w = UnitWeights(GridEdges(k, k), k * k);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  ASSERT_NEAR(dense(1), dense(2), 1e-10);
  for (int i = 0; i < count; ++i)
  {
    EXPECT_NEAR(e.Eigenvalues(i), dense(i), 1e-8) << "i = " << i;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
}

TEST(SpectralEmbedding, LargeGridIsAccurate)
{
  // 3000 vertices: out of reach of the dense solver in a unit test, so check the defining properties instead.
  const int k = 60;
  const int m = 50;
  const int count = 6;
  const Eigen::SparseMatrix<double> w = UnitWeights(GridEdges(k, m), k * m);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  ExpectValidEigenpairs(w, e, count, 1e-8);
  EXPECT_NEAR(e.Eigenvalues(0), 0.0, 1e-10);
  // Connected: one zero eigenvalue only.
  EXPECT_GT(e.Eigenvalues(1), 1e-6);
}

TEST(SpectralEmbedding, WeightedGraphMatchesDenseSolver)
{
  // Non-uniform Eq. 6.1 weights on a grid with a two-valued attribute: the case the partition meets.
  const int k = 8;
  const int m = 6;
  const int n = k * m;
  Eigen::VectorXd attribute(n);
  for (int i = 0; i < n; ++i)
  {
    attribute(i) = (i % m < m / 2 ? 1.0 : 1.6) + 0.01 * std::sin(0.7 * i);
  }
  const Edges edges = GridEdges(k, m);
  const Eigen::SparseMatrix<double> w =
    GaussianAffinity(edges, attribute, n, PairwiseDistanceDeviation(attribute, edges));
  const int count = 4;
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  for (int i = 0; i < count; ++i)
  {
    EXPECT_NEAR(e.Eigenvalues(i), dense(i), 1e-8) << "i = " << i;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
  // The Fiedler vector separates the two attribute halves by sign.
  const Eigen::VectorXd fiedler = e.Eigenvectors.col(1);
  for (int i = 0; i < n; ++i)
  {
    const bool left = i % m < m / 2;
    EXPECT_EQ(fiedler(i) * fiedler(0) > 0.0, left) << "node " << i;
  }
}

TEST(SpectralEmbedding, ZeroEigenvalueHasConstantEigenvector)
{
  const int n = 20;
  const Eigen::SparseMatrix<double> w = UnitWeights(PathEdges(n), n);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, 3);
  EXPECT_NEAR(e.Eigenvalues(0), 0.0, 1e-10);
  const Eigen::VectorXd x = e.Eigenvectors.col(0);
  // D-normalized constant: x_i = +-1 / sqrt(sum d) = +-1 / sqrt(2 (n - 1)).
  const double magnitude = 1.0 / std::sqrt(2.0 * (n - 1));
  for (int i = 0; i < n; ++i)
  {
    EXPECT_NEAR(std::abs(x(i)), magnitude, 1e-8);
    EXPECT_NEAR(x(i), x(0), 1e-8);
  }
}

TEST(SpectralEmbedding, TwoComponentsGiveTwoPiecewiseConstantNullVectors)
{
  // A 12-path and a 9-cycle, disjoint.
  Edges edges = PathEdges(12);
  for (const auto & [i, j] : CycleEdges(9))
  {
    edges.emplace_back(12 + i, 12 + j);
  }
  const int n = 21;
  const Eigen::SparseMatrix<double> w = UnitWeights(edges, n);
  const int count = 4;
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  EXPECT_NEAR(e.Eigenvalues(0), 0.0, 1e-10);
  EXPECT_NEAR(e.Eigenvalues(1), 0.0, 1e-10);
  EXPECT_GT(e.Eigenvalues(2), 1e-3);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  for (int i = 0; i < count; ++i)
  {
    EXPECT_NEAR(e.Eigenvalues(i), dense(i), 1e-8) << "i = " << i;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
  // Each null vector is constant on each component (any basis of the 2-D null space is allowed).
  for (int k = 0; k < 2; ++k)
  {
    const Eigen::VectorXd x = e.Eigenvectors.col(k);
    for (int i = 1; i < 12; ++i)
    {
      EXPECT_NEAR(x(i), x(0), 1e-8) << "vector " << k << ", node " << i;
    }
    for (int i = 13; i < n; ++i)
    {
      EXPECT_NEAR(x(i), x(12), 1e-8) << "vector " << k << ", node " << i;
    }
  }
  // Together they span both indicator vectors: the 2 x 2 matrix of component values is non-singular.
  Eigen::Matrix2d values;
  values << e.Eigenvectors(0, 0), e.Eigenvectors(0, 1), e.Eigenvectors(12, 0), e.Eigenvectors(12, 1);
  EXPECT_GT(std::abs(values.determinant()), 1e-3);
}

TEST(SpectralEmbedding, ManyIdenticalComponentsGiveAllNullVectors)
{
  // Six identical 10-cycles: lambda = 0 six times and 1 - cos(2 pi / 10) twelve times, exact multiplicities that a
  // single-vector Lanczos run sees only one copy of in exact arithmetic.
  const int components = 6;
  const int size = 10;
  Edges edges;
  for (int c = 0; c < components; ++c)
  {
    for (const auto & [i, j] : CycleEdges(size))
    {
      edges.emplace_back(c * size + i, c * size + j);
    }
  }
  const int n = components * size;
  const Eigen::SparseMatrix<double> w = UnitWeights(edges, n);
  const int count = 10;
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, count);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  for (int i = 0; i < count; ++i)
  {
    EXPECT_NEAR(e.Eigenvalues(i), dense(i), 1e-8) << "i = " << i;
  }
  ExpectValidEigenpairs(w, e, count, 1e-8);
}

TEST(SpectralEmbedding, ScaleOfWeightsDoesNotMatter)
{
  const int n = 20;
  const Eigen::SparseMatrix<double> w = UnitWeights(PathEdges(n), n);
  const Eigen::SparseMatrix<double> scaled = 1e-5 * w;
  const SpectralEmbedding a = SmallestGeneralizedEigenpairs(w, 4);
  const SpectralEmbedding b = SmallestGeneralizedEigenpairs(scaled, 4);
  EXPECT_LT((a.Eigenvalues - b.Eigenvalues).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SpectralEmbedding, RejectsBadInput)
{
  const int n = 6;
  const Eigen::SparseMatrix<double> w = UnitWeights(PathEdges(n), n);

  Eigen::SparseMatrix<double> asymmetric = w;
  asymmetric.coeffRef(0, 1) = 0.5;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(asymmetric, 2); }), "symmetric"));

  Eigen::SparseMatrix<double> negative = w;
  negative.coeffRef(2, 3) = -1.0;
  negative.coeffRef(3, 2) = -1.0;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(negative, 2); }), "negative"));

  // Node 6 has no edge.
  const Eigen::SparseMatrix<double> isolated = UnitWeights(PathEdges(n), n + 1);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(isolated, 2); }), "node 6"));

  Eigen::SparseMatrix<double> diagonal = w;
  diagonal.coeffRef(1, 1) = 1.0;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(diagonal, 2); }), "self-loops"));

  const Eigen::SparseMatrix<double> rectangular(n, n + 1);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(rectangular, 2); }), "square"));

  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(w, 0); }), "count"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(w, n); }), "count"));
  // The boundary values are accepted.
  EXPECT_EQ(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(w, 1); }), "");
  EXPECT_EQ(InputErrorMessage([&] { SmallestGeneralizedEigenpairs(w, n - 1); }), "");
}

TEST(SpectralEmbedding, LargestAllowedCountMatchesDenseSolver)
{
  // count = n - 1 leaves no room for the deflated search; the pairs must still be right.
  const int n = 7;
  const Eigen::SparseMatrix<double> w = UnitWeights(PathEdges(n), n);
  const SpectralEmbedding e = SmallestGeneralizedEigenpairs(w, n - 1);
  const Eigen::VectorXd dense = DenseGeneralizedEigenvalues(w);
  for (int i = 0; i < n - 1; ++i)
  {
    EXPECT_NEAR(e.Eigenvalues(i), dense(i), 1e-8) << "i = " << i;
  }
  ExpectValidEigenpairs(w, e, n - 1, 1e-8);
}

TEST(GaussianAffinity, MatchesEquation61ByHand)
{
  // Attributes 1, 1.5, 3 on the path 0 - 1 - 2 plus the chord (0, 2), sigma = 2.
  const Edges edges = { { 0, 1 }, { 1, 2 }, { 2, 0 } };
  Eigen::VectorXd a(4);
  a << 1.0, 1.5, 3.0, 7.0;
  const Eigen::SparseMatrix<double> w = GaussianAffinity(edges, a, 4, 2.0);
  ASSERT_EQ(w.rows(), 4);
  ASSERT_EQ(w.cols(), 4);
  // exp(-0.25 / 4), exp(-2.25 / 4), exp(-4 / 4).
  EXPECT_NEAR(w.coeff(0, 1), std::exp(-0.0625), 1e-15);
  EXPECT_NEAR(w.coeff(1, 0), std::exp(-0.0625), 1e-15);
  EXPECT_NEAR(w.coeff(1, 2), std::exp(-0.5625), 1e-15);
  EXPECT_NEAR(w.coeff(2, 1), std::exp(-0.5625), 1e-15);
  EXPECT_NEAR(w.coeff(0, 2), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(w.coeff(2, 0), std::exp(-1.0), 1e-15);
  for (int i = 0; i < 4; ++i)
  {
    EXPECT_EQ(w.coeff(i, i), 0.0);
    EXPECT_EQ(w.coeff(i, 3), 0.0);
    EXPECT_EQ(w.coeff(3, i), 0.0);
  }
  EXPECT_EQ(w.nonZeros(), 6);
}

TEST(GaussianAffinity, DuplicateEdgeIsNotSummed)
{
  const Edges edges = { { 0, 1 }, { 1, 0 }, { 0, 1 } };
  const Eigen::VectorXd a = Eigen::Vector2d(0.0, 1.0);
  const Eigen::SparseMatrix<double> w = GaussianAffinity(edges, a, 2, 1.0);
  EXPECT_NEAR(w.coeff(0, 1), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(w.coeff(1, 0), std::exp(-1.0), 1e-15);
}

TEST(GaussianAffinity, RejectsBadInput)
{
  const Eigen::VectorXd a = Eigen::Vector3d(0.0, 1.0, 2.0);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { GaussianAffinity({ { 0, 3 } }, a, 3, 1.0); }), "(0, 3)"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { GaussianAffinity({ { 1, 1 } }, a, 3, 1.0); }), "self-loop"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { GaussianAffinity({ { 0, 1 } }, a, 3, 0.0); }), "sigma"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { GaussianAffinity({ { 0, 1 } }, a, 4, 1.0); }), "attribute"));
}

TEST(PairwiseDistanceDeviation, MatchesHandComputation)
{
  // |a_i - a_j| over the edges: 0.5, 1.5, 2 (the (2, 0) edge taken as |1 - 3|); mean 4 / 3,
  // variance ((0.5 - 4/3)^2 + (1.5 - 4/3)^2 + (2 - 4/3)^2) / 3 = (25 + 1 + 16) / 108 = 7 / 18.
  const Edges edges = { { 0, 1 }, { 1, 2 }, { 2, 0 } };
  Eigen::VectorXd a(3);
  a << 1.0, 1.5, 3.0;
  EXPECT_NEAR(PairwiseDistanceDeviation(a, edges), std::sqrt(7.0 / 18.0), 1e-15);
  // The direction of an edge does not matter (absolute distances).
  const Edges reversed = { { 1, 0 }, { 2, 1 }, { 0, 2 } };
  EXPECT_NEAR(PairwiseDistanceDeviation(a, reversed), std::sqrt(7.0 / 18.0), 1e-15);
  // Equal distances have no spread.
  EXPECT_EQ(PairwiseDistanceDeviation(Eigen::Vector3d(0.0, 1.0, 2.0), { { 0, 1 }, { 1, 2 } }), 0.0);
}

TEST(PairwiseDistanceDeviation, RejectsBadInput)
{
  const Eigen::VectorXd a = Eigen::Vector3d(0.0, 1.0, 2.0);
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PairwiseDistanceDeviation(a, {}); }), "no edges"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { PairwiseDistanceDeviation(a, { { -1, 2 } }); }), "(-1, 2)"));
}

} // namespace
