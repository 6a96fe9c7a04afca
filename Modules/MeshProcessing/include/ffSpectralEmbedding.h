#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <utility>
#include <vector>

namespace foldfree
{

/** The t-D spectral embedding of a weighted graph (thesis Sec. 6.3): the `t` smallest generalized eigenpairs of
 * L x = lambda D x with L = D - W. Row i of `Eigenvectors` is the embedding of node i (a facet of the mesh in the
 * normalized-cut partition). */
struct SpectralEmbedding
{
  /** The t smallest generalized eigenvalues, ascending; all lie in [0, 2] and the first is 0. */
  Eigen::VectorXd Eigenvalues;
  /** n x t, column k belongs to Eigenvalues(k); D-orthonormal: X^T D X = I. The sign of each column is arbitrary,
   * and inside a repeated eigenvalue any D-orthonormal basis of its eigenspace may be returned. */
  Eigen::MatrixXd Eigenvectors;
};

/** The `count` smallest generalized eigenpairs of L x = lambda D x (the normalized-cut relaxation, Shi and Malik 2000;
 * thesis Sec. 6.3, partition step (2)), where W = `weights`, D = diag(row sums of W) and L = D - W (Eq. 6.2).
 *
 * Solved sparsely with Spectra's Lanczos in shift-and-invert mode on the generalized problem (not a dense solver, the
 * dual graph of a mesh has tens of thousands of nodes): the shift sigma is slightly negative because L is singular,
 * so L - sigma D is symmetric positive definite and is factorized once by sparse Cholesky. Missed copies of repeated
 * eigenvalues (a symmetric mesh, several connected components) are recovered by deflation, so the returned pairs are
 * the `count` smallest with multiplicity.
 *
 * `weights` must be square, symmetric (to 1e-12 relative to its largest entry), non-negative and finite, with a zero
 * diagonal and no isolated node (every row sum positive, so D is positive definite); `count` must be in [1, n - 1].
 * Otherwise throws InputError. Throws std::runtime_error if the eigensolver does not converge. */
SpectralEmbedding
SmallestGeneralizedEigenpairs(const Eigen::SparseMatrix<double> & weights, int count);

/** The Gaussian affinity of Eq. 6.1, w_ij = exp(-(a_i - a_j)^2 / sigma^2), on each undirected edge (i, j) of
 * `edges` (both w_ij and w_ji are set; a repeated edge is set once, not summed), zero elsewhere: an n x n symmetric
 * weight matrix for SmallestGeneralizedEigenpairs. In the thesis a_i is the volume ratio det(A_i) of facet i and the
 * edges join adjacent facets (the dual graph). Throws InputError for an index outside [0, n), a self-loop, a
 * non-finite attribute, `attribute.size() != n`, or sigma not finite and positive. */
Eigen::SparseMatrix<double>
GaussianAffinity(const std::vector<std::pair<int, int>> & edges,
                 const Eigen::VectorXd & attribute,
                 int n,
                 double sigma);

/** The kernel width of Eq. 6.1, "the standard deviation of pairwise distance between facets": the population
 * standard deviation of |a_i - a_j| over the given (adjacent) edges. Only adjacent pairs are used, because those
 * are the distances Eq. 6.1 evaluates, and the absolute value because dist(f_i, f_j) = det(A_i) - det(A_j) is
 * antisymmetric, so the signed distances of an undirected edge set have no meaningful mean. Returns 0 for a
 * constant attribute; the caller must then choose another width (GaussianAffinity rejects sigma = 0). Throws
 * InputError for no edges or an index outside [0, attribute.size()). */
double
PairwiseDistanceDeviation(const Eigen::VectorXd & attribute, const std::vector<std::pair<int, int>> & edges);

} // namespace foldfree
