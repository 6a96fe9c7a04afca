#include "ffLaplacianDetailTransfer.h"

#include "ffInputError.h"
#include "ffRotationScaleShear.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace foldfree
{

namespace
{

// A pivot of the LDL^T below this fraction of the largest one means the system has a null space.
constexpr double kSingularPivotTolerance = 1e-12;

void
ValidateTriangles(const TriangleMatrix & triangles, Eigen::Index vertexCount, const std::string & context)
{
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int v = triangles(t, c);
      if (v < 0 || v >= vertexCount)
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has corner index " + std::to_string(v) +
                         " outside [0, " + std::to_string(vertexCount) + ")");
      }
    }
    if (triangles(t, 0) == triangles(t, 1) || triangles(t, 1) == triangles(t, 2) || triangles(t, 0) == triangles(t, 2))
    {
      throw InputError(context + ": triangle " + std::to_string(t) + " repeats a corner index");
    }
  }
}

void
ValidateFinite(const PointMatrix<3> & vertices, const std::string & context, const std::string & name)
{
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
  {
    if (!vertices.row(i).allFinite())
    {
      throw InputError(context + ": " + name + " vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

// Area-weighted (|e1 x e2|) vertex normals, unnormalized, oriented like the triangles.
PointMatrix<3>
AreaWeightedNormals(const PointMatrix<3> & vertices, const TriangleMatrix & triangles)
{
  PointMatrix<3> normals = PointMatrix<3>::Zero(vertices.rows(), 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d p1 = vertices.row(triangles(t, 1)).transpose();
    const Eigen::Vector3d p2 = vertices.row(triangles(t, 2)).transpose();
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    for (int c = 0; c < 3; ++c)
    {
      normals.row(triangles(t, c)) += n.transpose();
    }
  }
  return normals;
}

// An orthonormal frame (columns t1, t2, n) with t1 the part of `tangentHint` orthogonal to n (any perpendicular
// when the hint is parallel to n).
Eigen::Matrix3d
FrameFromNormal(const Eigen::Vector3d & n, const Eigen::Vector3d & tangentHint)
{
  Eigen::Vector3d t1 = tangentHint - tangentHint.dot(n) * n;
  if (t1.norm() <= 1e-12 * std::max(1.0, tangentHint.norm()))
  {
    t1 = n.unitOrthogonal();
  }
  t1.normalize();
  Eigen::Matrix3d frame;
  frame.col(0) = t1;
  frame.col(1) = n.cross(t1);
  frame.col(2) = n;
  return frame;
}

void
ValidateSameSize(const PointMatrix<3> & a,
                 const PointMatrix<3> & b,
                 const std::string & context,
                 const std::string & nameA,
                 const std::string & nameB)
{
  if (a.rows() != b.rows())
  {
    throw InputError(context + ": " + nameA + " has " + std::to_string(a.rows()) + " vertices but " + nameB + " has " +
                     std::to_string(b.rows()));
  }
}

} // namespace

Eigen::SparseMatrix<double>
UniformLaplacian(Eigen::Index vertexCount, const TriangleMatrix & triangles)
{
  const std::string context = "UniformLaplacian";
  if (vertexCount < 1)
  {
    throw InputError(context + ": the vertex count must be positive, got " + std::to_string(vertexCount));
  }
  ValidateTriangles(triangles, vertexCount, context);

  // Unique undirected edges -> 0/1 adjacency W.
  std::vector<Eigen::Triplet<double>> adjacency;
  adjacency.reserve(static_cast<size_t>(triangles.rows()) * 6);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(t, c);
      const int b = triangles(t, (c + 1) % 3);
      adjacency.emplace_back(a, b, 1.0);
      adjacency.emplace_back(b, a, 1.0);
    }
  }
  Eigen::SparseMatrix<double> w(vertexCount, vertexCount);
  w.setFromTriplets(adjacency.begin(), adjacency.end(), [](double, double) { return 1.0; });

  Eigen::SparseMatrix<double, Eigen::RowMajor> rows(w);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(rows.nonZeros() + vertexCount));
  for (Eigen::Index i = 0; i < vertexCount; ++i)
  {
    const Eigen::Index degree = rows.outerIndexPtr()[i + 1] - rows.outerIndexPtr()[i];
    if (degree == 0)
    {
      throw InputError(context + ": vertex " + std::to_string(i) +
                       " is in no triangle (its row of D^-1 W is undefined)");
    }
    entries.emplace_back(i, i, 1.0);
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, i); it; ++it)
    {
      entries.emplace_back(i, it.col(), -1.0 / static_cast<double>(degree));
    }
  }
  Eigen::SparseMatrix<double> laplacian(vertexCount, vertexCount);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  return laplacian;
}

PointMatrix<3>
DeltaCoordinates(const Eigen::SparseMatrix<double> & laplacian, const PointMatrix<3> & vertices)
{
  const std::string context = "DeltaCoordinates";
  if (laplacian.rows() != vertices.rows() || laplacian.cols() != vertices.rows())
  {
    throw InputError(context + ": the Laplacian is " + std::to_string(laplacian.rows()) + " x " +
                     std::to_string(laplacian.cols()) + " but there are " + std::to_string(vertices.rows()) +
                     " vertices");
  }
  ValidateFinite(vertices, context, "the");
  return PointMatrix<3>(laplacian * vertices);
}

std::vector<VertexTransform>
VertexTransforms(const PointMatrix<3> & base0, const PointMatrix<3> & based, const TriangleMatrix & triangles)
{
  const std::string context = "VertexTransforms";
  ValidateSameSize(base0, based, context, "base0", "based");
  ValidateFinite(base0, context, "base0");
  ValidateFinite(based, context, "based");
  ValidateTriangles(triangles, base0.rows(), context);

  const Eigen::Index n = base0.rows();
  std::vector<Eigen::Matrix3d> sums(static_cast<size_t>(n), Eigen::Matrix3d::Zero());
  std::vector<int> counts(static_cast<size_t>(n), 0);
  // A neighbour per vertex, to seed the tangent t1 of the rest frame.
  std::vector<int> neighbour(static_cast<size_t>(n), -1);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const int i0 = triangles(t, 0);
    const int i1 = triangles(t, 1);
    const int i2 = triangles(t, 2);
    Eigen::Matrix3d gradient;
    try
    {
      gradient = TriangleDeformationGradient(base0.row(i0).transpose(),
                                             base0.row(i1).transpose(),
                                             base0.row(i2).transpose(),
                                             based.row(i0).transpose(),
                                             based.row(i1).transpose(),
                                             based.row(i2).transpose());
    }
    catch (const InputError & error)
    {
      throw InputError(context + ": triangle " + std::to_string(t) + ": " + error.what());
    }
    for (int c = 0; c < 3; ++c)
    {
      const int v = triangles(t, c);
      sums[static_cast<size_t>(v)] += gradient;
      ++counts[static_cast<size_t>(v)];
      neighbour[static_cast<size_t>(v)] = triangles(t, (c + 1) % 3);
    }
  }

  const PointMatrix<3> restNormals = AreaWeightedNormals(base0, triangles);
  const PointMatrix<3> deformedNormals = AreaWeightedNormals(based, triangles);
  std::vector<VertexTransform> transforms(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    VertexTransform & transform = transforms[static_cast<size_t>(i)];
    const size_t k = static_cast<size_t>(i);
    if (counts[k] == 0)
    {
      throw InputError(context + ": vertex " + std::to_string(i) + " is in no triangle");
    }
    const Eigen::Vector3d n0 = restNormals.row(i).transpose();
    const Eigen::Vector3d nd = deformedNormals.row(i).transpose();
    if (!(n0.norm() > 0.0) || !(nd.norm() > 0.0))
    {
      throw InputError(context + ": the vertex normal of vertex " + std::to_string(i) + " vanishes");
    }
    transform.Affine = sums[k] / static_cast<double>(counts[k]);
    const Eigen::Vector3d hint = (base0.row(neighbour[k]) - base0.row(i)).transpose();
    transform.RestFrame = FrameFromNormal(n0.normalized(), hint);
    transform.DeformedFrame = FrameFromNormal(nd.normalized(), transform.Affine * transform.RestFrame.col(0));
    const Eigen::Matrix3d local = transform.DeformedFrame.transpose() * transform.Affine * transform.RestFrame;
    RotationScaleShear parts;
    try
    {
      parts = DecomposeRotationScaleShear(local);
    }
    catch (const InputError & error)
    {
      throw InputError(context + ": vertex " + std::to_string(i) + ": " + error.what());
    }
    transform.Rotation = parts.Rotation;
    transform.Scale = parts.Scale;
  }
  return transforms;
}

PointMatrix<3>
TransferDetail(const PointMatrix<3> & detailed0,
               const PointMatrix<3> & base0,
               const PointMatrix<3> & based,
               const TriangleMatrix & triangles,
               const std::vector<int> & fixed,
               DetailTransfer method,
               const DetailTransferOptions & options)
{
  const std::string context = "TransferDetail";
  ValidateSameSize(detailed0, base0, context, "detailed0", "base0");
  ValidateSameSize(detailed0, based, context, "detailed0", "based");
  ValidateFinite(detailed0, context, "detailed0");
  ValidateFinite(base0, context, "base0");
  ValidateFinite(based, context, "based");
  const double weight = options.ConstraintWeight;
  if (!(weight > 0.0))
  {
    throw InputError(context + ": ConstraintWeight must be > 0 (or +infinity for hard constraints), got " +
                     std::to_string(weight));
  }
  if (fixed.empty())
  {
    throw InputError(context + ": no constrained (fixed) vertex; Eq. 6.16 would be singular");
  }
  const Eigen::Index n = detailed0.rows();
  std::vector<char> isFixed(static_cast<size_t>(n), 0);
  for (const int j : fixed)
  {
    if (j < 0 || j >= n)
    {
      throw InputError(context + ": fixed vertex " + std::to_string(j) + " outside [0, " + std::to_string(n) + ")");
    }
    isFixed[static_cast<size_t>(j)] = 1;
  }

  const Eigen::SparseMatrix<double> laplacian = UniformLaplacian(n, triangles);
  const PointMatrix<3> detail = DeltaCoordinates(laplacian, detailed0) - DeltaCoordinates(laplacian, base0);
  PointMatrix<3> target = DeltaCoordinates(laplacian, based);
  if (method == DetailTransfer::LinearInterpolation && !options.NormalDetailOnly)
  {
    target += detail;
  }
  else if (method == DetailTransfer::LinearInterpolation)
  {
    const std::vector<VertexTransform> transforms = VertexTransforms(base0, based, triangles);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const Eigen::Vector3d normal = transforms[static_cast<size_t>(i)].RestFrame.col(2);
      target.row(i) += normal.dot(detail.row(i).transpose()) * normal.transpose();
    }
  }
  else
  {
    const std::vector<VertexTransform> transforms = VertexTransforms(base0, based, triangles);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const VertexTransform & transform = transforms[static_cast<size_t>(i)];
      Eigen::Vector3d rest = transform.RestFrame.transpose() * detail.row(i).transpose();
      if (options.NormalDetailOnly)
      {
        rest.head<2>().setZero();
      }
      Eigen::Vector3d local = transform.Rotation * rest;
      if (method == DetailTransfer::RotationAndScale)
      {
        local = transform.Scale * local;
      }
      target.row(i) += (transform.DeformedFrame * local).transpose();
    }
  }

  // Eq. 6.16 by its normal equations.
  Eigen::SparseMatrix<double> system;
  PointMatrix<3> rhs;
  std::vector<Eigen::Index> freeIndex(static_cast<size_t>(n), -1);
  const bool hard = std::isinf(weight);
  if (hard)
  {
    Eigen::Index freeCount = 0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      if (!isFixed[static_cast<size_t>(i)])
      {
        freeIndex[static_cast<size_t>(i)] = freeCount++;
      }
    }
    if (freeCount == 0)
    {
      return based;
    }
    // L_free V_free = target - L_fixed V_fixed in the least-squares sense.
    std::vector<Eigen::Triplet<double>> freeEntries;
    PointMatrix<3> shifted = target;
    for (Eigen::Index c = 0; c < laplacian.outerSize(); ++c)
    {
      for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, c); it; ++it)
      {
        if (isFixed[static_cast<size_t>(c)])
        {
          shifted.row(it.row()) -= it.value() * based.row(c);
        }
        else
        {
          freeEntries.emplace_back(it.row(), freeIndex[static_cast<size_t>(c)], it.value());
        }
      }
    }
    Eigen::SparseMatrix<double> freeLaplacian(n, freeCount);
    freeLaplacian.setFromTriplets(freeEntries.begin(), freeEntries.end());
    system = freeLaplacian.transpose() * freeLaplacian;
    rhs = freeLaplacian.transpose() * shifted;
  }
  else
  {
    const double weight2 = weight * weight;
    Eigen::SparseMatrix<double> constraint(n, n);
    std::vector<Eigen::Triplet<double>> diagonal;
    rhs = PointMatrix<3>::Zero(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      if (isFixed[static_cast<size_t>(i)])
      {
        diagonal.emplace_back(i, i, weight2);
        rhs.row(i) = weight2 * based.row(i);
      }
    }
    constraint.setFromTriplets(diagonal.begin(), diagonal.end());
    system = laplacian.transpose() * laplacian + constraint;
    rhs += laplacian.transpose() * target;
  }

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  if (solver.info() != Eigen::Success)
  {
    throw InputError(context + ": the factorization of Eq. 6.16 failed");
  }
  const Eigen::VectorXd pivots = solver.vectorD().cwiseAbs();
  if (!(pivots.minCoeff() > kSingularPivotTolerance * pivots.maxCoeff()))
  {
    throw InputError(context + ": Eq. 6.16 is singular (a connected component of the mesh has no constrained vertex)");
  }
  Eigen::MatrixXd solution(rhs.rows(), 3);
  for (int d = 0; d < 3; ++d)
  {
    solution.col(d) = solver.solve(Eigen::VectorXd(rhs.col(d)));
  }

  if (!hard)
  {
    return PointMatrix<3>(solution);
  }
  PointMatrix<3> result = based;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const Eigen::Index f = freeIndex[static_cast<size_t>(i)];
    if (f >= 0)
    {
      result.row(i) = solution.row(f);
    }
  }
  return result;
}

} // namespace foldfree
