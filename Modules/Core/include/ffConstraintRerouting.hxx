#pragma once

#include "ffConstraintRerouting.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace foldfree
{
namespace detail
{
// Unit vectors perpendicular to the unit vector a: candidates for the rotation direction of a head-on pair.
template <unsigned int VDimension>
std::vector<VectorType<VDimension>>
PerpendicularDirections(const VectorType<VDimension> & a)
{
  std::vector<VectorType<VDimension>> directions;
  if constexpr (VDimension == 2)
  {
    directions.push_back(VectorType<2>(-a(1), a(0)));
  }
  else
  {
    const Eigen::Vector3d helper = std::abs(a(2)) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = a.cross(helper).normalized();
    const Eigen::Vector3d e2 = a.cross(e1).normalized();
    // b and -b give the same pair of waypoints, so half a turn covers every choice.
    constexpr int count = 6;
    for (int k = 0; k < count; ++k)
    {
      const double angle = M_PI * k / count;
      directions.push_back(std::cos(angle) * e1 + std::sin(angle) * e2);
    }
  }
  return directions;
}
} // namespace detail

template <unsigned int VDimension>
WaypointPlan<VDimension>
PlanWaypoints(const PointMatrix<VDimension> & current, const PointMatrix<VDimension> & goal, double fraction)
{
  using VectorT = VectorType<VDimension>;
  const Eigen::Index count = current.rows();
  WaypointPlan<VDimension> plan;
  plan.Targets = goal;

  // (closest approach / nearer endpoint distance, i, j) for every pair whose paths come too close. Relative to
  // the nearer endpoint, so pairs that merely end close together are not counted as crossing.
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> conflicts;
  for (Eigen::Index j = 0; j < count; ++j)
  {
    for (Eigen::Index i = 0; i < j; ++i)
    {
      const VectorT p = (current.row(j) - current.row(i)).transpose();
      const VectorT q = (goal.row(j) - goal.row(i)).transpose();
      const VectorT v = q - p;
      const double vv = v.squaredNorm();
      if (vv == 0.0)
      {
        continue;
      }
      // The iteration moves every point by the same fraction of its remaining displacement, so the relative
      // position runs along the straight segment p + t v, t in [0, 1].
      const double t = std::clamp(-p.dot(v) / vv, 0.0, 1.0);
      const double ratio = (p + t * v).norm() / std::min(p.norm(), q.norm());
      if (ratio < fraction)
      {
        conflicts.emplace_back(ratio, i, j);
      }
    }
  }
  std::sort(conflicts.begin(), conflicts.end());

  std::vector<bool> rerouted(count, false);
  for (const auto & [ratio, i, j] : conflicts)
  {
    if (rerouted[i] || rerouted[j])
    {
      continue;
    }
    const VectorT p = (current.row(j) - current.row(i)).transpose();
    const VectorT q = (goal.row(j) - goal.row(i)).transpose();
    // The waypoint's relative vector bisects the angle from p to q (each leg then turns by at most 90 degrees,
    // and its straight path stays >= cos(45 deg) of the pair distance apart); its midpoint is halfway between
    // the present and final midpoints; its length is the mean of the two.
    const VectorT mid = 0.25 * (current.row(i) + current.row(j) + goal.row(i) + goal.row(j)).transpose();
    const double halfLength = 0.25 * (p.norm() + q.norm());
    const VectorT bisector = p.normalized() + q.normalized();
    VectorT b = VectorT::Zero();
    if (bisector.norm() > 1e-6)
    {
      b = bisector.normalized();
    }
    else
    {
      // Head-on (a swap): rotate by 90 degrees, towards where the waypoints stay clearest of every other point
      // and target.
      double bestClearance = -1.0;
      for (const VectorT & candidate : detail::PerpendicularDirections<VDimension>(p.normalized()))
      {
        double clearance = std::numeric_limits<double>::infinity();
        for (Eigen::Index k = 0; k < count; ++k)
        {
          if (k == i || k == j)
          {
            continue;
          }
          for (const VectorT & waypoint :
               { VectorT(mid + halfLength * candidate), VectorT(mid - halfLength * candidate) })
          {
            clearance = std::min(clearance, (current.row(k).transpose() - waypoint).norm());
            clearance = std::min(clearance, (goal.row(k).transpose() - waypoint).norm());
          }
        }
        if (clearance > bestClearance)
        {
          bestClearance = clearance;
          b = candidate;
        }
      }
    }
    plan.Targets.row(j) = (mid + halfLength * b).transpose();
    plan.Targets.row(i) = (mid - halfLength * b).transpose();
    plan.Pairs.emplace_back(i, j);
    rerouted[i] = true;
    rerouted[j] = true;
  }
  return plan;
}

} // namespace foldfree
