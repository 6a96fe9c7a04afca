#include "ffSpectralEmbedding.h"

#include "ffInputError.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace foldfree
{

namespace
{

using SparseMatrix = Eigen::SparseMatrix<double>;

/** Spectra's shift-and-invert operator y = (L - sigma D)^{-1} v, optionally deflated.
 *
 * Spectra ships SymShiftInvert for this, but it factorizes with SparseLU because it must accept any symmetric pair;
 * here sigma < 0 and D > 0 make L - sigma D = L + |sigma| D strictly diagonally dominant, hence symmetric positive
 * definite, so a sparse Cholesky (half the work of LU, no pivoting, cannot fail for valid input) is the right
 * factorization. It is computed once and shared by every Lanczos run.
 *
 * The deflation: SymGEigsShiftInvertOp applies this to v = D x, so subtracting X N X^T v turns the Lanczos operator
 * T = (L - sigma D)^{-1} D into T - X N X^T D, which maps the already found D-orthonormal eigenvectors X (with
 * shift-inverted eigenvalues N = diag(nu)) to zero and leaves the rest of the spectrum of T unchanged. */
class DeflatedShiftInverse
{
public:
  using Scalar = double;

  DeflatedShiftInverse(const SparseMatrix & laplacian, const SparseMatrix & degrees)
    : m_Laplacian(laplacian), m_Degrees(degrees)
  {
  }

  Eigen::Index
  rows() const
  {
    return m_Laplacian.rows();
  }
  Eigen::Index
  cols() const
  {
    return m_Laplacian.cols();
  }

  /** Spectra calls this from the solver's constructor; the factorization is reused when sigma is unchanged. */
  void
  set_shift(double sigma)
  {
    if (m_Factorized && sigma == m_Sigma)
    {
      return;
    }
    const SparseMatrix shifted = m_Laplacian - sigma * m_Degrees;
    m_Cholesky.compute(shifted);
    if (m_Cholesky.info() != Eigen::Success)
    {
      throw std::runtime_error("SmallestGeneralizedEigenpairs: Cholesky factorization of L - sigma D failed");
    }
    m_Sigma = sigma;
    m_Factorized = true;
  }

  void
  SetDeflation(const Eigen::MatrixXd & vectors, const Eigen::VectorXd & nu)
  {
    m_Vectors = vectors;
    m_Nu = nu;
  }

  void
  perform_op(const double * in, double * out) const
  {
    const Eigen::Map<const Eigen::VectorXd> v(in, rows());
    Eigen::Map<Eigen::VectorXd> y(out, rows());
    y = m_Cholesky.solve(v);
    if (m_Vectors.cols() > 0)
    {
      y.noalias() -= m_Vectors * m_Nu.cwiseProduct(m_Vectors.transpose() * v);
    }
  }

private:
  const SparseMatrix & m_Laplacian;
  const SparseMatrix & m_Degrees;
  Eigen::SimplicialLLT<SparseMatrix> m_Cholesky;
  double m_Sigma{ 0.0 };
  bool m_Factorized{ false };
  Eigen::MatrixXd m_Vectors;
  Eigen::VectorXd m_Nu;
};

/** Eigenpairs found by one Lanczos run, eigenvalues of the original problem. */
struct LanczosResult
{
  Eigen::VectorXd Lambda;
  Eigen::MatrixXd X;
};

LanczosResult
RunLanczos(DeflatedShiftInverse & op,
           Spectra::SparseSymMatProd<double> & degreeProduct,
           Eigen::Index n,
           Eigen::Index nev,
           double sigma)
{
  // ncv >= 2 nev + 1 as Spectra advises, and at least 20 so that small requests still restart well.
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * nev + 1, 20));
  Spectra::SymGEigsShiftSolver<DeflatedShiftInverse, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert>
    solver(op, degreeProduct, nev, ncv, sigma);
  solver.init();
  // LargestMagn of nu = 1 / (lambda - sigma) is the smallest lambda, since every lambda >= 0 > sigma.
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
  // An empty result means "not converged": fatal for the first run, "nothing more found" for a deflated one.
  LanczosResult result;
  if (solver.info() != Spectra::CompInfo::Successful)
  {
    return result;
  }
  result.Lambda = solver.eigenvalues();
  result.X = solver.eigenvectors();
  return result;
}

void
ValidateWeights(const SparseMatrix & weights, int count)
{
  const std::string context = "SmallestGeneralizedEigenpairs: ";
  if (weights.rows() != weights.cols())
  {
    throw InputError(context + "the weight matrix must be square, it is " + std::to_string(weights.rows()) + " x " +
                     std::to_string(weights.cols()));
  }
  const Eigen::Index n = weights.rows();
  if (count < 1 || count > n - 1)
  {
    throw InputError(context + "count must be in [1, n - 1] = [1, " + std::to_string(n - 1) + "], it is " +
                     std::to_string(count));
  }
  double largest = 0.0;
  for (Eigen::Index k = 0; k < weights.outerSize(); ++k)
  {
    for (SparseMatrix::InnerIterator it(weights, k); it; ++it)
    {
      const std::string where = "(" + std::to_string(it.row()) + ", " + std::to_string(it.col()) + ")";
      if (!std::isfinite(it.value()))
      {
        throw InputError(context + "weight " + where + " is not finite");
      }
      if (it.value() < 0.0)
      {
        throw InputError(context + "weight " + where + " is negative (" + std::to_string(it.value()) +
                         "); the normalized cut needs non-negative affinities");
      }
      if (it.row() == it.col() && it.value() != 0.0)
      {
        throw InputError(context + "weight " + where + " is on the diagonal; the graph must have no self-loops");
      }
      largest = std::max(largest, it.value());
    }
  }
  const SparseMatrix transposed = weights.transpose();
  const SparseMatrix asymmetry = weights - transposed;
  for (Eigen::Index k = 0; k < asymmetry.outerSize(); ++k)
  {
    for (SparseMatrix::InnerIterator it(asymmetry, k); it; ++it)
    {
      if (std::abs(it.value()) > 1e-12 * largest)
      {
        throw InputError(context + "the weight matrix is not symmetric: w(" + std::to_string(it.row()) + ", " +
                         std::to_string(it.col()) + ") - w(" + std::to_string(it.col()) + ", " +
                         std::to_string(it.row()) + ") = " + std::to_string(it.value()));
      }
    }
  }
  const Eigen::VectorXd degrees = weights * Eigen::VectorXd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!(degrees(i) > 0.0))
    {
      throw InputError(context + "node " + std::to_string(i) +
                       " is isolated (zero degree), so D is singular and L x = lambda D x is not defined");
    }
  }
}

} // namespace

SpectralEmbedding
SmallestGeneralizedEigenpairs(const Eigen::SparseMatrix<double> & weights, int count)
{
  ValidateWeights(weights, count);
  const Eigen::Index n = weights.rows();

  // Symmetrize exactly, so that rounding-level asymmetry accepted above cannot leak into the Lanczos recurrence.
  const SparseMatrix transposed = weights.transpose();
  const SparseMatrix w = 0.5 * (weights + transposed);
  const Eigen::VectorXd d = w * Eigen::VectorXd::Ones(n);

  // D = diag(d_i), d_i = sum_j w_ij; L = D - W (Eq. 6.2).
  SparseMatrix degreeMatrix(n, n);
  degreeMatrix.reserve(Eigen::VectorXi::Constant(n, 1));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    degreeMatrix.insert(i, i) = d(i);
  }
  degreeMatrix.makeCompressed();
  SparseMatrix laplacian = degreeMatrix - w;
  laplacian.makeCompressed();

  // Why the generalized problem and not D^{-1/2} L D^{-1/2} y = lambda y: Spectra solves it directly with
  // D-inner products, the eigenvectors come out D-orthonormal as the normalized cut wants them, and no D^{-1/2}
  // scaling amplifies the rounding of low-degree nodes.
  //
  // The shift: the generalized eigenvalues of (L, D) lie in [0, 2] whatever the scale of the weights (W -> cW leaves
  // them unchanged), so an absolute shift is already scale-free. L is singular (lambda_0 = 0), so sigma must be
  // below 0; -1e-6 keeps L - sigma D well enough conditioned for Cholesky while nu = 1 / (lambda - sigma) still
  // separates the smallest eigenvalues strongly.
  const double sigma = -1e-6;
  DeflatedShiftInverse op(laplacian, degreeMatrix);
  op.set_shift(sigma);
  Spectra::SparseSymMatProd<double> degreeProduct(degreeMatrix);

  LanczosResult found = RunLanczos(op, degreeProduct, n, count, sigma);
  if (found.Lambda.size() != count)
  {
    throw std::runtime_error("SmallestGeneralizedEigenpairs: the Lanczos iteration did not converge");
  }

  // Rayleigh-Ritz on the span of the kept vectors: restores exact D-orthonormality (which deflation relies on) and
  // returns ascending eigenvalues.
  const auto rayleighRitz = [&](const Eigen::MatrixXd & basis)
  {
    const Eigen::MatrixXd lProjected = basis.transpose() * (laplacian * basis);
    const Eigen::MatrixXd dProjected = basis.transpose() * (degreeMatrix * basis);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> small(0.5 * (lProjected + lProjected.transpose()),
                                                                    0.5 * (dProjected + dProjected.transpose()));
    if (small.info() != Eigen::Success)
    {
      throw std::runtime_error("SmallestGeneralizedEigenpairs: the Rayleigh-Ritz projection failed");
    }
    LanczosResult result;
    result.Lambda = small.eigenvalues();
    result.X = basis * small.eigenvectors();
    return result;
  };
  found = rayleighRitz(found.X);

  // A single-vector Krylov method sees only the projection of its start vector onto a repeated eigenvalue's
  // eigenspace, so copies (several connected components, a symmetric mesh) can be missed. Deflate what was found and
  // search again; anything below the largest kept eigenvalue was missed. Repeats until nothing new turns up.
  const double tolerance = 1e-9;
  // The deflated operator has rank n - count, so at most n - count - 1 further pairs can be asked for.
  const Eigen::Index extraCount = std::min<Eigen::Index>(count, n - 1 - count);
  for (int round = 0; round < count && extraCount > 0; ++round)
  {
    const Eigen::VectorXd nu = (found.Lambda.array() - sigma).inverse().matrix();
    op.SetDeflation(found.X, nu);
    const LanczosResult extra = RunLanczos(op, degreeProduct, n, extraCount, sigma);
    op.SetDeflation(Eigen::MatrixXd(), Eigen::VectorXd());

    std::vector<Eigen::Index> missed;
    for (Eigen::Index k = 0; k < extra.Lambda.size(); ++k)
    {
      // Deflated directions show up with nu ~ 0, i.e. a huge |lambda|; real ones lie in [0, 2].
      const double lambda = extra.Lambda(k);
      if (lambda > -tolerance && lambda < found.Lambda(count - 1) - tolerance)
      {
        missed.push_back(k);
      }
    }
    if (missed.empty())
    {
      break;
    }
    Eigen::MatrixXd merged(n, count + Eigen::Index(missed.size()));
    merged.leftCols(count) = found.X;
    for (std::size_t k = 0; k < missed.size(); ++k)
    {
      merged.col(count + Eigen::Index(k)) = extra.X.col(missed[k]);
    }
    const LanczosResult all = rayleighRitz(merged);
    found.Lambda = all.Lambda.head(count);
    found.X = all.X.leftCols(count);
  }

  SpectralEmbedding embedding;
  embedding.Eigenvalues = found.Lambda;
  embedding.Eigenvectors = found.X;
  return embedding;
}

Eigen::SparseMatrix<double>
GaussianAffinity(const std::vector<std::pair<int, int>> & edges, const Eigen::VectorXd & attribute, int n, double sigma)
{
  const std::string context = "GaussianAffinity: ";
  if (n < 0 || attribute.size() != n)
  {
    throw InputError(context + "the attribute has " + std::to_string(attribute.size()) + " values for " +
                     std::to_string(n) + " nodes");
  }
  if (!std::isfinite(sigma) || !(sigma > 0.0))
  {
    throw InputError(context + "the kernel width sigma must be finite and positive, it is " + std::to_string(sigma));
  }
  if (!attribute.allFinite())
  {
    throw InputError(context + "the attribute has a non-finite value");
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(2 * edges.size());
  for (const auto & [i, j] : edges)
  {
    if (i < 0 || i >= n || j < 0 || j >= n)
    {
      throw InputError(context + "edge (" + std::to_string(i) + ", " + std::to_string(j) + ") is outside [0, " +
                       std::to_string(n) + ")");
    }
    if (i == j)
    {
      throw InputError(context + "edge (" + std::to_string(i) + ", " + std::to_string(j) + ") is a self-loop");
    }
    // w_ij = exp(-dist(f_i, f_j)^2 / sigma^2) (Eq. 6.1).
    const double distance = attribute(i) - attribute(j);
    const double weight = std::exp(-(distance * distance) / (sigma * sigma));
    entries.emplace_back(i, j, weight);
    entries.emplace_back(j, i, weight);
  }
  Eigen::SparseMatrix<double> affinity(n, n);
  // A duplicated edge (listed twice, or as (i, j) and (j, i)) keeps one weight instead of summing two.
  affinity.setFromTriplets(entries.begin(), entries.end(), [](double a, double) { return a; });
  return affinity;
}

double
PairwiseDistanceDeviation(const Eigen::VectorXd & attribute, const std::vector<std::pair<int, int>> & edges)
{
  const std::string context = "PairwiseDistanceDeviation: ";
  if (edges.empty())
  {
    throw InputError(context + "no edges");
  }
  Eigen::VectorXd distances(Eigen::Index(edges.size()));
  for (std::size_t e = 0; e < edges.size(); ++e)
  {
    const auto [i, j] = edges[e];
    if (i < 0 || i >= attribute.size() || j < 0 || j >= attribute.size())
    {
      throw InputError(context + "edge (" + std::to_string(i) + ", " + std::to_string(j) + ") is outside [0, " +
                       std::to_string(attribute.size()) + ")");
    }
    distances(Eigen::Index(e)) = std::abs(attribute(i) - attribute(j));
  }
  // Population (1 / m) deviation: the edges are the whole dual graph, not a sample of it.
  const double mean = distances.mean();
  return std::sqrt((distances.array() - mean).square().mean());
}

} // namespace foldfree
