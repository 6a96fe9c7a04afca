#include "ffDiskEmbedding.h"

#include "ffInputError.h"

#include <Eigen/Geometry>

#include <Eigen/SparseLU>

#include <cmath>

namespace foldfree
{

Eigen::VectorXd
DoubleSignedAreas(const PointMatrix<2> & uv, const TriangleMatrix & triangles)
{
  Eigen::VectorXd areas(triangles.rows());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::RowVector2d a = uv.row(triangles(t, 0));
    const Eigen::RowVector2d e1 = uv.row(triangles(t, 1)) - a;
    const Eigen::RowVector2d e2 = uv.row(triangles(t, 2)) - a;
    areas(t) = e1.x() * e2.y() - e1.y() * e2.x();
  }
  return areas;
}

Eigen::SparseMatrix<double>
CotangentLaplacian(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(triangles.rows()) * 12);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      // The angle at corner c weighs the opposite edge (i, j): cot = (e_i . e_j) / |e_i x e_j|.
      const int k = triangles(t, c);
      const int i = triangles(t, (c + 1) % 3);
      const int j = triangles(t, (c + 2) % 3);
      const Eigen::Vector3d ei = (vertices.row(i) - vertices.row(k)).transpose();
      const Eigen::Vector3d ej = (vertices.row(j) - vertices.row(k)).transpose();
      const double w = 0.5 * ei.dot(ej) / ei.cross(ej).norm();
      entries.emplace_back(i, j, -w);
      entries.emplace_back(j, i, -w);
      entries.emplace_back(i, i, w);
      entries.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> laplacian(vertices.rows(), vertices.rows());
  laplacian.setFromTriplets(entries.begin(), entries.end());
  return laplacian;
}

void
SolveMeanValueInterior(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const std::vector<char> & fixed,
                       PointMatrix<2> & uv,
                       const std::string & context)
{
  const Eigen::Index n = vertices.rows();
  // Mean-value weights (Floater 2003): w_ij = (tan(alpha/2) + tan(beta/2)) / |v_j - v_i|, alpha and beta the angles
  // at v_i of the two triangles on edge ij; positive, so the embedding is a Tutte embedding.
  std::vector<int> unknown(std::size_t(n), -1);
  std::vector<char> used(std::size_t(n), 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      used[std::size_t(triangles(t, c))] = 1;
    }
  }
  int unknowns = 0;
  for (Eigen::Index v = 0; v < n; ++v)
  {
    if (!fixed[std::size_t(v)] && used[std::size_t(v)])
    {
      unknown[std::size_t(v)] = unknowns++;
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 2);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = triangles(t, c);
      if (unknown[std::size_t(i)] < 0)
      {
        continue;
      }
      const int j = triangles(t, (c + 1) % 3);
      const int k = triangles(t, (c + 2) % 3);
      const Eigen::Vector3d eij = (vertices.row(j) - vertices.row(i)).transpose();
      const Eigen::Vector3d eik = (vertices.row(k) - vertices.row(i)).transpose();
      const double angle = std::atan2(eij.cross(eik).norm(), eij.dot(eik));
      const double half = std::tan(0.5 * angle);
      for (const auto & [neighbour, length] : { std::pair<int, double>{ j, eij.norm() }, { k, eik.norm() } })
      {
        const double w = half / length;
        entries.emplace_back(unknown[std::size_t(i)], unknown[std::size_t(i)], w);
        if (unknown[std::size_t(neighbour)] >= 0)
        {
          entries.emplace_back(unknown[std::size_t(i)], unknown[std::size_t(neighbour)], -w);
        }
        else
        {
          rhs.row(unknown[std::size_t(i)]) += w * uv.row(neighbour);
        }
      }
    }
  }
  if (unknowns > 0)
  {
    Eigen::SparseMatrix<double> system(unknowns, unknowns);
    system.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
    solver.compute(system);
    if (solver.info() != Eigen::Success)
    {
      throw InputError(context + ": the embedding's linear system is singular (is every vertex connected to the "
                                 "outer boundary?)");
    }
    const Eigen::MatrixXd solution = solver.solve(rhs);
    for (Eigen::Index v = 0; v < n; ++v)
    {
      if (unknown[std::size_t(v)] >= 0)
      {
        uv.row(v) = solution.row(unknown[std::size_t(v)]);
      }
    }
  }
}

DiskEmbedding
EmbedDisk(const PointMatrix<3> & vertices,
          const TriangleMatrix & triangles,
          ConvexBoundary boundary,
          const std::string & context)
{
  DiskEmbedding embedding;
  embedding.Loops = ValidateDiskLikeMesh(vertices, triangles, context);
  const Eigen::Index holes = Eigen::Index(embedding.Loops.size()) - 1;
  embedding.InputVertices = vertices.rows();
  embedding.InputTriangles = triangles.rows();
  Eigen::Index fanTriangles = 0;
  for (std::size_t h = 1; h < embedding.Loops.size(); ++h)
  {
    fanTriangles += Eigen::Index(embedding.Loops[h].size());
  }
  // Holes filled virtually (Sec. 3.4.2, Fig. 3-6): a centre vertex per hole and a fan that walks the hole's
  // boundary edges the other way round, so the filled mesh is a consistently oriented disk.
  embedding.Vertices.resize(vertices.rows() + holes, 3);
  embedding.Vertices.topRows(vertices.rows()) = vertices;
  embedding.Triangles.resize(triangles.rows() + fanTriangles, 3);
  embedding.Triangles.topRows(triangles.rows()) = triangles;
  Eigen::Index row = triangles.rows();
  for (std::size_t h = 1; h < embedding.Loops.size(); ++h)
  {
    const std::vector<int> & loop = embedding.Loops[h];
    const int centre = int(vertices.rows() + Eigen::Index(h) - 1);
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int v : loop)
    {
      sum += vertices.row(v);
    }
    embedding.Vertices.row(centre) = sum / double(loop.size());
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      embedding.Triangles.row(row++) << loop[(k + 1) % loop.size()], loop[k], centre;
    }
  }

  const Eigen::Index n = embedding.Vertices.rows();
  embedding.UV = PointMatrix<2>::Constant(n, 2, 0.5);
  std::vector<char> fixed(std::size_t(n), 0);
  {
    const std::vector<int> & outer = embedding.Loops.front();
    std::vector<double> arc(outer.size() + 1, 0.0);
    for (std::size_t k = 0; k < outer.size(); ++k)
    {
      arc[k + 1] = arc[k] + (vertices.row(outer[(k + 1) % outer.size()]) - vertices.row(outer[k])).norm();
    }
    for (std::size_t k = 0; k < outer.size(); ++k)
    {
      const double s = arc[k] / arc.back();
      Eigen::RowVector2d p;
      if (boundary == ConvexBoundary::Circle)
      {
        p << 0.5 + 0.5 * std::cos(2.0 * M_PI * s), 0.5 + 0.5 * std::sin(2.0 * M_PI * s);
      }
      else
      {
        // The square's perimeter counter-clockwise from (0, 0).
        const double q = 4.0 * s;
        const int side = std::min(3, int(q));
        const double f = q - side;
        const double corners[5][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 }, { 0, 0 } };
        p << corners[side][0] + f * (corners[side + 1][0] - corners[side][0]),
          corners[side][1] + f * (corners[side + 1][1] - corners[side][1]);
      }
      embedding.UV.row(outer[k]) = p;
      fixed[std::size_t(outer[k])] = 1;
    }
  }

  SolveMeanValueInterior(embedding.Vertices, embedding.Triangles, fixed, embedding.UV, context);
  // The outer loop runs with the triangles; if they run clockwise in 3-D as seen from the chosen side, mirror u.
  if (DoubleSignedAreas(embedding.UV, embedding.Triangles).sum() < 0.0)
  {
    embedding.UV.col(0) = Eigen::VectorXd::Ones(n) - embedding.UV.col(0);
  }
  return embedding;
}

} // namespace foldfree
