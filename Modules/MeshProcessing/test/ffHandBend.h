#pragma once
// Test helper shared by the MeshProcessing tests: CGAL's hand.off bent at a joint by this project's own foldover-free
// map. Data/Landmarks/hand-bend.csv holds the landmarks of BendHandAtJoint(before, 50, 12, 0.55, 0.3).

#include "ffFoldoverFreeDeformation.h"
#include "ffPointMatrix.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <limits>
#include <string>
#include <vector>

namespace foldfree::testing
{

/** Farthest-point sample of `count` of the rows `candidates` of `points`, starting from the first candidate. */
inline std::vector<Eigen::Index>
FarthestPoints(const PointMatrix<3> & points, const std::vector<Eigen::Index> & candidates, int count)
{
  std::vector<Eigen::Index> chosen{ candidates.front() };
  std::vector<double> distance(candidates.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count && chosen.size() < candidates.size())
  {
    std::size_t best = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k)
    {
      distance[k] = std::min(distance[k], (points.row(candidates[k]) - points.row(chosen.back())).norm());
      if (distance[k] > distance[best])
      {
        best = k;
      }
    }
    chosen.push_back(candidates[best]);
  }
  return chosen;
}

/** M0 under this project's own foldover-free map (Core, DeformFoldoverFree): the top 15 % along the principal axis
 * e1 rotated by `angle` degrees about the second principal axis e2 through a joint at 70 % of the length, the bottom
 * `hold` fraction held fixed (`landmarks` farthest-point landmarks each). The joint lies `shift` of the inner
 * half-extent towards the inner side (the side the top moves to). */
struct HandBend
{
  PointMatrix<3> After;
  Eigen::Vector3d Axis;
  Eigen::Vector3d Inner;
  Eigen::Vector3d Joint;
  double Length{ 0.0 };
  /** The landmark pairs: the moved vertices first, then the held ones. */
  PointMatrix<3> Source;
  PointMatrix<3> Target;
  bool Converged{ false };
  std::string Failure;
};

inline HandBend
BendHandAtJoint(const PointMatrix<3> & before, double angle, int landmarks, double hold, double shift)
{
  HandBend bend;
  const Eigen::RowVector3d c = before.colwise().mean();
  const Eigen::MatrixXd centred = before.rowwise() - c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(centred.transpose() * centred);
  const Eigen::Vector3d e1 = pca.eigenvectors().col(2);
  const Eigen::Vector3d e2 = pca.eigenvectors().col(1);
  const Eigen::Vector3d e3 = pca.eigenvectors().col(0);
  const Eigen::VectorXd t = centred * e1;
  const double tMin = t.minCoeff();
  bend.Length = t.maxCoeff() - tMin;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(angle * EIGEN_PI / 180.0, e2).toRotationMatrix();
  bend.Axis = e1;
  bend.Inner = (rotation * e1).dot(e3) > 0.0 ? e3 : Eigen::Vector3d(-e3);
  bend.Joint = c.transpose() + (tMin + 0.7 * bend.Length) * e1 + shift * (centred * bend.Inner).maxCoeff() * bend.Inner;
  std::vector<Eigen::Index> top;
  std::vector<Eigen::Index> bottom;
  for (Eigen::Index v = 0; v < before.rows(); ++v)
  {
    if (t(v) >= tMin + 0.85 * bend.Length)
    {
      top.push_back(v);
    }
    if (t(v) <= tMin + hold * bend.Length)
    {
      bottom.push_back(v);
    }
  }
  const std::vector<Eigen::Index> moved = FarthestPoints(before, top, landmarks);
  const std::vector<Eigen::Index> held = FarthestPoints(before, bottom, landmarks);
  PointMatrix<3> source(static_cast<Eigen::Index>(moved.size() + held.size()), 3);
  PointMatrix<3> target(source.rows(), 3);
  Eigen::Index k = 0;
  for (const Eigen::Index v : moved)
  {
    source.row(k) = before.row(v);
    target.row(k++) = (bend.Joint + rotation * (before.row(v).transpose() - bend.Joint)).transpose();
  }
  for (const Eigen::Index v : held)
  {
    source.row(k) = before.row(v);
    target.row(k++) = before.row(v);
  }
  bend.Source = source;
  bend.Target = target;
  const DeformationResult<3> deformation = DeformFoldoverFree<3>(before, source, target);
  bend.Converged = deformation.Converged && deformation.LogJacobianDeterminant.allFinite();
  bend.Failure = deformation.StopReason + ", residual " + std::to_string(deformation.Residual);
  bend.After = deformation.Positions;
  return bend;
}

} // namespace foldfree::testing
