#include "ffDiscreteHodgeDecomposition.h"

#include "ffInputError.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

namespace foldfree
{

namespace
{

using FieldMatrix = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/** Per triangle: its area |T| and the gradients of its three hat functions (row c: grad phi of corner c), which are
 * constant on the triangle. */
struct LinearElements
{
  Eigen::VectorXd Areas;
  std::vector<Eigen::Matrix<double, 3, 2>> HatGradients;
};

/** J (x, y) = (-y, x), the rotation by +90 degrees. */
inline Eigen::RowVector2d
RotateLeft(const Eigen::RowVector2d & v)
{
  return Eigen::RowVector2d(-v.y(), v.x());
}

/** Checks the mesh (finite coordinates, indices in range, counter-clockwise non-degenerate triangles) and computes
 * the linear elements. Throws InputError beginning with `context`. */
LinearElements
ComputeLinearElements(const PointMatrix<2> & vertices, const TriangleMatrix & triangles, const std::string & context)
{
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
  {
    if (!vertices.row(v).allFinite())
    {
      throw InputError(context + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  LinearElements elements;
  elements.Areas.resize(triangles.rows());
  elements.HatGradients.resize(std::size_t(triangles.rows()));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(t, c) < 0 || triangles(t, c) >= vertices.rows())
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has vertex index " +
                         std::to_string(triangles(t, c)) + ", out of range [0, " + std::to_string(vertices.rows()) +
                         ")");
      }
    }
    const Eigen::RowVector2d p[3] = { vertices.row(triangles(t, 0)),
                                      vertices.row(triangles(t, 1)),
                                      vertices.row(triangles(t, 2)) };
    const Eigen::RowVector2d e1 = p[1] - p[0];
    const Eigen::RowVector2d e2 = p[2] - p[0];
    const double doubleArea = e1.x() * e2.y() - e1.y() * e2.x();
    // Relative to the longest edge, so that the test does not depend on the mesh's scale: below this the area is
    // rounding noise of collinear points and the hat gradients (~ 1 / height) are meaningless.
    const double longest2 = std::max({ e1.squaredNorm(), e2.squaredNorm(), (p[2] - p[1]).squaredNorm() });
    if (!(doubleArea > 8.0 * std::numeric_limits<double>::epsilon() * longest2))
    {
      throw InputError(context + ": triangle " + std::to_string(t) +
                       (doubleArea < 0.0 ? " is clockwise (negative area); triangles must be counter-clockwise"
                                         : " is degenerate (zero area)"));
    }
    elements.Areas(t) = 0.5 * doubleArea;
    // grad phi_c is the opposite edge, walked counter-clockwise, turned left (towards corner c), over twice the area:
    // it is orthogonal to that edge and rises by 1 from it to corner c.
    for (int c = 0; c < 3; ++c)
    {
      elements.HatGradients[std::size_t(t)].row(c) = RotateLeft(p[(c + 2) % 3] - p[(c + 1) % 3]) / doubleArea;
    }
  }
  return elements;
}

/** The P1 stiffness matrix K_ij = sum_T |T| grad phi_i . grad phi_j (the cotangent Laplacian of the planar mesh),
 * #V by #V, symmetric positive semi-definite. */
Eigen::SparseMatrix<double>
StiffnessMatrix(const LinearElements & elements, const TriangleMatrix & triangles, Eigen::Index vertexCount)
{
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(triangles.rows()) * 9);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Matrix<double, 3, 2> & g = elements.HatGradients[std::size_t(t)];
    const Eigen::Matrix3d local = elements.Areas(t) * g * g.transpose();
    for (int a = 0; a < 3; ++a)
    {
      for (int b = 0; b < 3; ++b)
      {
        entries.emplace_back(triangles(t, a), triangles(t, b), local(a, b));
      }
    }
  }
  Eigen::SparseMatrix<double> stiffness(vertexCount, vertexCount);
  stiffness.setFromTriplets(entries.begin(), entries.end());
  return stiffness;
}

/** b_i = sum_T |T| grad phi_i . w_T: the load vector of the field w, i.e. its discrete divergence (with the sign of
 * -div, as the stiffness matrix is -Laplacian). */
Eigen::VectorXd
LoadVector(const LinearElements & elements,
           const TriangleMatrix & triangles,
           const FieldMatrix & w,
           Eigen::Index vertexCount)
{
  Eigen::VectorXd load = Eigen::VectorXd::Zero(vertexCount);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d local = elements.Areas(t) * (elements.HatGradients[std::size_t(t)] * w.row(t).transpose());
    for (int c = 0; c < 3; ++c)
    {
      load(triangles(t, c)) += local(c);
    }
  }
  return load;
}

/** Solves K x = b for the vertices with unknown[v] >= 0 (their row in the reduced system), the others held at 0, by
 * a CHOLMOD supernodal Cholesky factorization of the reduced (symmetric positive definite) matrix. Holding a vertex
 * at 0 needs no right-hand side correction. */
Eigen::VectorXd
SolveReduced(const Eigen::SparseMatrix<double> & stiffness,
             const Eigen::VectorXd & load,
             const std::vector<Eigen::Index> & unknown,
             Eigen::Index unknowns,
             const std::string & context)
{
  Eigen::VectorXd x = Eigen::VectorXd::Zero(stiffness.rows());
  if (unknowns == 0)
  {
    return x;
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(stiffness.nonZeros()));
  Eigen::VectorXd rhs(unknowns);
  for (Eigen::Index column = 0; column < stiffness.outerSize(); ++column)
  {
    const Eigen::Index c = unknown[std::size_t(column)];
    if (c < 0)
    {
      continue;
    }
    rhs(c) = load(column);
    for (Eigen::SparseMatrix<double>::InnerIterator it(stiffness, column); it; ++it)
    {
      const Eigen::Index r = unknown[std::size_t(it.row())];
      if (r >= 0)
      {
        entries.emplace_back(r, c, it.value());
      }
    }
  }
  Eigen::SparseMatrix<double> system(unknowns, unknowns);
  system.setFromTriplets(entries.begin(), entries.end());
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver;
  solver.compute(system);
  if (solver.info() != Eigen::Success)
  {
    throw InputError(context + ": the stiffness matrix could not be factorized (CHOLMOD)");
  }
  const Eigen::VectorXd solution = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !solution.allFinite())
  {
    throw InputError(context + ": the stiffness system could not be solved (CHOLMOD)");
  }
  for (std::size_t v = 0; v < unknown.size(); ++v)
  {
    if (unknown[v] >= 0)
    {
      x(Eigen::Index(v)) = solution(unknown[v]);
    }
  }
  return x;
}

/** Union-find root with path halving. */
Eigen::Index
Root(std::vector<Eigen::Index> & parent, Eigen::Index v)
{
  while (parent[std::size_t(v)] != v)
  {
    parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
    v = parent[std::size_t(v)];
  }
  return v;
}

/** The gradient of `values` on every triangle: sum_c values(corner c) grad phi_c. */
FieldMatrix
ElementGradients(const LinearElements & elements, const TriangleMatrix & triangles, const Eigen::VectorXd & values)
{
  FieldMatrix gradients(triangles.rows(), 2);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d local(values(triangles(t, 0)), values(triangles(t, 1)), values(triangles(t, 2)));
    gradients.row(t) = local.transpose() * elements.HatGradients[std::size_t(t)];
  }
  return gradients;
}

} // namespace

// Thesis Eq. 5.6-5.8 (Tong et al. 2003): v = grad f + J grad psi + h for a piecewise-constant field on a planar mesh.
HodgeDecomposition
DecomposeVectorField(const PointMatrix<2> & vertices,
                     const TriangleMatrix & triangles,
                     const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> & field)
{
  const std::string context = "DecomposeVectorField";
  if (field.rows() != triangles.rows())
  {
    throw InputError(context + ": the field has " + std::to_string(field.rows()) + " vectors, the mesh " +
                     std::to_string(triangles.rows()) + " triangles (one vector per triangle is needed)");
  }
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": the mesh has no triangles");
  }
  for (Eigen::Index t = 0; t < field.rows(); ++t)
  {
    if (!field.row(t).allFinite())
    {
      throw InputError(context + ": the vector of triangle " + std::to_string(t) + " is not finite");
    }
  }
  const LinearElements elements = ComputeLinearElements(vertices, triangles, context);
  const Eigen::Index n = vertices.rows();
  const Eigen::SparseMatrix<double> stiffness = StiffnessMatrix(elements, triangles, n);

  // Connected components (union-find over triangle edges) and boundary vertices (on an edge used by one triangle).
  std::vector<Eigen::Index> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), Eigen::Index(0));
  std::vector<bool> used(std::size_t(n), false);
  std::unordered_map<long long, int> edgeUses;
  edgeUses.reserve(std::size_t(triangles.rows()) * 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Index i = triangles(t, c);
      const Eigen::Index j = triangles(t, (c + 1) % 3);
      used[std::size_t(i)] = true;
      parent[std::size_t(Root(parent, i))] = Root(parent, j);
      ++edgeUses[std::min(i, j) * static_cast<long long>(n) + std::max(i, j)];
    }
  }
  std::vector<bool> boundary(std::size_t(n), false);
  for (const auto & [key, uses] : edgeUses)
  {
    if (uses == 1)
    {
      boundary[std::size_t(key / n)] = true;
      boundary[std::size_t(key % n)] = true;
    }
  }

  // f: the area-weighted least-squares fit min sum_T |T| |grad f - v_T|^2, whose normal equations are K f = b with
  // b_i = sum_T |T| grad phi_i . v_T (natural boundary conditions: the discrete divergence of grad f matches that
  // of v at every vertex, boundary vertices included). K is singular, its kernel the constants of each connected
  // component: pin the first vertex of each component (and every vertex no triangle uses) at 0, which makes the
  // reduced matrix positive definite; the mean is fixed afterwards.
  std::vector<Eigen::Index> unknown(std::size_t(n), -1);
  std::vector<bool> componentPinned(std::size_t(n), false);
  Eigen::Index unknowns = 0;
  for (Eigen::Index v = 0; v < n; ++v)
  {
    if (!used[std::size_t(v)])
    {
      continue;
    }
    const Eigen::Index root = Root(parent, v);
    if (!componentPinned[std::size_t(root)])
    {
      componentPinned[std::size_t(root)] = true;
      continue;
    }
    unknown[std::size_t(v)] = unknowns++;
  }
  HodgeDecomposition result;
  result.Potential = SolveReduced(stiffness, LoadVector(elements, triangles, field, n), unknown, unknowns, context);
  // Mean 0: the uniform mean over the vertices (not the area-weighted one) of each connected component, so that the
  // whole of f has vertex mean 0 too. Unused vertices keep f = 0.
  {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(n);
    for (Eigen::Index v = 0; v < n; ++v)
    {
      if (used[std::size_t(v)])
      {
        sum(Root(parent, v)) += result.Potential(v);
        count(Root(parent, v)) += 1.0;
      }
    }
    for (Eigen::Index v = 0; v < n; ++v)
    {
      if (used[std::size_t(v)])
      {
        const Eigen::Index root = Root(parent, v);
        result.Potential(v) -= sum(root) / count(root);
      }
    }
  }

  // psi: Eq. 5.8, sum_k |T_k| grad phi_ik x (J grad psi)_k = sum_k |T_k| grad phi_ik x v_k at every interior vertex
  // i, with psi = 0 on the boundary; the right-hand side is the discrete curl of v, Eq. 5.7. With the 2-D cross
  // product a x b = a_x b_y - a_y b_x and J (x, y) = (-y, x):
  //   a x (J b) = a_x b_x + a_y b_y = a . b,      a x v = a . (v_y, -v_x) = a . (J^-1 v),
  // so Eq. 5.8 reads K_II psi_I = b'_I with b'_i = sum_k |T_k| grad phi_ik . (J^-1 v_k): the stiffness matrix again,
  // restricted to the interior vertices. It is also the normal equations of min sum_T |T| |J grad psi - v_T|^2 over
  // psi vanishing on the boundary, since |J grad psi - v| = |grad psi - J^-1 v| (J is orthogonal).
  std::fill(unknown.begin(), unknown.end(), -1);
  std::fill(componentPinned.begin(), componentPinned.end(), false);
  unknowns = 0;
  for (Eigen::Index v = 0; v < n; ++v)
  {
    if (used[std::size_t(v)] && boundary[std::size_t(v)])
    {
      componentPinned[std::size_t(Root(parent, v))] = true;
    }
  }
  for (Eigen::Index v = 0; v < n; ++v)
  {
    if (!used[std::size_t(v)])
    {
      continue;
    }
    // A planar counter-clockwise mesh always has a boundary; a component without one (only possible for a
    // non-manifold mesh whose every edge is shared) would leave K_II singular.
    if (!componentPinned[std::size_t(Root(parent, v))])
    {
      throw InputError(context + ": the connected component of vertex " + std::to_string(v) +
                       " has no boundary edge (an edge used by one triangle), so psi = 0 on the boundary does not "
                       "determine the stream function");
    }
    if (!boundary[std::size_t(v)])
    {
      unknown[std::size_t(v)] = unknowns++;
    }
  }
  FieldMatrix rotatedBack(field.rows(), 2); // J^-1 v = (v_y, -v_x)
  rotatedBack.col(0) = field.col(1);
  rotatedBack.col(1) = -field.col(0);
  result.StreamFunction =
    SolveReduced(stiffness, LoadVector(elements, triangles, rotatedBack, n), unknown, unknowns, context);

  result.Gradient = ElementGradients(elements, triangles, result.Potential);
  const FieldMatrix streamGradient = ElementGradients(elements, triangles, result.StreamFunction);
  result.Rotational.resize(field.rows(), 2);
  result.Rotational.col(0) = -streamGradient.col(1);
  result.Rotational.col(1) = streamGradient.col(0);
  // grad f and J grad psi are exactly orthogonal in the area-weighted inner product (J grad psi has continuous
  // normal components across edges and none through the boundary), so h is orthogonal to both.
  result.Harmonic = field - result.Gradient - result.Rotational;
  return result;
}

Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>
PiecewiseLinearGradient(const PointMatrix<2> & vertices,
                        const TriangleMatrix & triangles,
                        const Eigen::VectorXd & values)
{
  const std::string context = "PiecewiseLinearGradient";
  if (values.size() != vertices.rows())
  {
    throw InputError(context + ": " + std::to_string(values.size()) + " values for " + std::to_string(vertices.rows()) +
                     " vertices (one value per vertex is needed)");
  }
  if (!values.allFinite())
  {
    throw InputError(context + ": the values are not all finite");
  }
  return ElementGradients(ComputeLinearElements(vertices, triangles, context), triangles, values);
}

} // namespace foldfree
