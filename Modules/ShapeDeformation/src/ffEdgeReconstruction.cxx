#include "ffEdgeReconstruction.h"

#include "ffInputError.h"

#include <Eigen/CholmodSupport>
#include <Eigen/LU>
#include <Eigen/SparseCore>

namespace foldfree
{

struct EdgeReconstruction::Factorization
{
  Eigen::SparseMatrix<double> Coupling; // reduced rows x all columns: what the known vertices contribute
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> Solver;
};

EdgeReconstruction::EdgeReconstruction(const PointMatrix<2> & rest,
                                       const TriangleMatrix & triangles,
                                       const std::vector<int> & fixed)
  : m_Rest(rest), m_Triangles(triangles), m_Fixed(fixed), m_Factorization(std::make_unique<Factorization>())
{
  const Eigen::Index n = rest.rows();
  m_Unknown.assign(std::size_t(n), 0);
  for (const int v : fixed)
  {
    if (v < 0 || v >= n)
    {
      throw InputError("edge reconstruction: fixed vertex " + std::to_string(v) + " is out of range");
    }
    m_Unknown[std::size_t(v)] = -1;
  }
  if (fixed.empty() && n > 0)
  {
    m_Unknown[0] = -1; // the translation: vertex 0 is pinned, the result is shifted afterwards
  }
  int unknowns = 0;
  for (int & row : m_Unknown)
  {
    row = row < 0 ? -1 : unknowns++;
  }
  std::vector<Eigen::Triplet<double>> system, coupling;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = triangles(t, c);
      const int j = triangles(t, (c + 1) % 3);
      // d/dY of |Y_j - Y_i - ...|^2: +1 on the diagonal, -1 off it, for both ends.
      for (const auto & [a, b] : { std::pair<int, int>{ i, j }, std::pair<int, int>{ j, i } })
      {
        const int row = m_Unknown[std::size_t(a)];
        if (row < 0)
        {
          continue;
        }
        system.emplace_back(row, row, 1.0);
        if (m_Unknown[std::size_t(b)] >= 0)
        {
          system.emplace_back(row, m_Unknown[std::size_t(b)], -1.0);
        }
        else
        {
          coupling.emplace_back(row, b, -1.0);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> matrix(unknowns, unknowns);
  matrix.setFromTriplets(system.begin(), system.end());
  m_Factorization->Coupling.resize(unknowns, n);
  m_Factorization->Coupling.setFromTriplets(coupling.begin(), coupling.end());
  if (unknowns > 0)
  {
    m_Factorization->Solver.compute(matrix);
    if (m_Factorization->Solver.info() != Eigen::Success)
    {
      throw InputError("edge reconstruction: the mesh's edge graph is not connected (CHOLMOD could not factorize)");
    }
  }
}

EdgeReconstruction::~EdgeReconstruction() = default;

Eigen::Matrix<double, Eigen::Dynamic, 2>
EdgeReconstruction::RightHandSide(const TriangleJacobians & jacobians) const
{
  if (Eigen::Index(jacobians.size()) != m_Triangles.rows())
  {
    throw InputError("edge reconstruction: " + std::to_string(jacobians.size()) + " Jacobians for " +
                     std::to_string(m_Triangles.rows()) + " triangles");
  }
  const Eigen::Index unknowns = m_Factorization->Coupling.rows();
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(unknowns, 2);
  for (Eigen::Index t = 0; t < m_Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = m_Triangles(t, c);
      const int j = m_Triangles(t, (c + 1) % 3);
      const Eigen::RowVector2d edge =
        (jacobians[std::size_t(t)] * (m_Rest.row(j) - m_Rest.row(i)).transpose()).transpose();
      if (m_Unknown[std::size_t(j)] >= 0)
      {
        rhs.row(m_Unknown[std::size_t(j)]) += edge;
      }
      if (m_Unknown[std::size_t(i)] >= 0)
      {
        rhs.row(m_Unknown[std::size_t(i)]) -= edge;
      }
    }
  }
  return rhs;
}

PointMatrix<2>
EdgeReconstruction::Solve(const TriangleJacobians & jacobians,
                          const std::vector<int> & anchors,
                          const Eigen::RowVector2d & anchorMean) const
{
  if (!m_Fixed.empty())
  {
    throw InputError("edge reconstruction: Solve is for a system without fixed vertices; use SolveWithFixed");
  }
  const Eigen::Index n = m_Rest.rows();
  PointMatrix<2> result = PointMatrix<2>::Zero(n, 2);
  const Eigen::Matrix<double, Eigen::Dynamic, 2> rhs = RightHandSide(jacobians);
  if (rhs.rows() > 0)
  {
    const Eigen::Matrix<double, Eigen::Dynamic, 2> solution = m_Factorization->Solver.solve(rhs);
    for (Eigen::Index v = 0; v < n; ++v)
    {
      if (m_Unknown[std::size_t(v)] >= 0)
      {
        result.row(v) = solution.row(m_Unknown[std::size_t(v)]);
      }
    }
  }
  Eigen::RowVector2d mean = Eigen::RowVector2d::Zero();
  if (anchors.empty())
  {
    mean = result.colwise().mean();
  }
  else
  {
    for (const int v : anchors)
    {
      mean += result.row(v);
    }
    mean /= double(anchors.size());
  }
  result.rowwise() += anchorMean - mean;
  return result;
}

PointMatrix<2>
EdgeReconstruction::SolveWithFixed(const TriangleJacobians & jacobians, const PointMatrix<2> & fixedPositions) const
{
  if (fixedPositions.rows() != Eigen::Index(m_Fixed.size()))
  {
    throw InputError("edge reconstruction: " + std::to_string(fixedPositions.rows()) + " positions for " +
                     std::to_string(m_Fixed.size()) + " fixed vertices");
  }
  const Eigen::Index n = m_Rest.rows();
  PointMatrix<2> known = PointMatrix<2>::Zero(n, 2);
  for (std::size_t k = 0; k < m_Fixed.size(); ++k)
  {
    known.row(m_Fixed[k]) = fixedPositions.row(Eigen::Index(k));
  }
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs = RightHandSide(jacobians);
  PointMatrix<2> result = known;
  if (rhs.rows() > 0)
  {
    rhs -= m_Factorization->Coupling * Eigen::Matrix<double, Eigen::Dynamic, 2>(known);
    const Eigen::Matrix<double, Eigen::Dynamic, 2> solution = m_Factorization->Solver.solve(rhs);
    for (Eigen::Index v = 0; v < n; ++v)
    {
      if (m_Unknown[std::size_t(v)] >= 0)
      {
        result.row(v) = solution.row(m_Unknown[std::size_t(v)]);
      }
    }
  }
  return result;
}

TriangleJacobians
ComputeTriangleJacobians(const PointMatrix<2> & rest, const PointMatrix<2> & deformed, const TriangleMatrix & triangles)
{
  TriangleJacobians jacobians(std::size_t(triangles.rows()));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    Eigen::Matrix2d x, y;
    x.col(0) = (rest.row(triangles(t, 1)) - rest.row(triangles(t, 0))).transpose();
    x.col(1) = (rest.row(triangles(t, 2)) - rest.row(triangles(t, 0))).transpose();
    y.col(0) = (deformed.row(triangles(t, 1)) - deformed.row(triangles(t, 0))).transpose();
    y.col(1) = (deformed.row(triangles(t, 2)) - deformed.row(triangles(t, 0))).transpose();
    jacobians[std::size_t(t)] = y * x.inverse(); // Eq. 5.2: Y = A X
  }
  return jacobians;
}

} // namespace foldfree
