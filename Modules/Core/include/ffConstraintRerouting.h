#pragma once

#include "ffPointMatrix.h"

#include <utility>
#include <vector>

namespace foldfree
{

/** \class WaypointPlan
 * \brief Intermediate targets for constraint points whose straight paths would cross.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
struct WaypointPlan
{
  /** #C by VDimension: the goal of each point for the next leg (its waypoint, or its final target). */
  PointMatrix<VDimension> Targets;
  /** The rerouted pairs (i, j), i < j, by 0-based constraint index. */
  std::vector<std::pair<Eigen::Index, Eigen::Index>> Pairs;
};

/** Reroutes crossing constraint paths (thesis Sec. 3.4.4, Fig. 3-3 / 4-4). The iteration moves all constraint
 * points by the same fraction of their remaining displacement, so a pair's relative vector runs straight
 * from p (now) to q (at the goal). When that segment passes closer to 0 than `fraction` times the nearer of
 * |p| and |q|, the step length shrinks towards 0 as the points meet (the thesis then stops at an
 * intermediate state). Such a pair first goes to a waypoint whose relative vector bisects the angle from p
 * to q, so each of the two legs turns the pair by at most 90 degrees. A head-on pair (a swap) is rotated by
 * 90 degrees about its midpoint, as the thesis rotates displacement vectors, towards the direction that keeps
 * the waypoints farthest from the other constraint points. Pairs are taken closest-approach first and a point
 * is rerouted by at most one pair per plan; the solver plans again when a leg is reached.
 * @param[in] current   #C by VDimension current constraint points
 * @param[in] goal      #C by VDimension final targets
 * @param[in] fraction  relative closest approach below which a pair is rerouted
 */
template <unsigned int VDimension>
WaypointPlan<VDimension>
PlanWaypoints(const PointMatrix<VDimension> & current, const PointMatrix<VDimension> & goal, double fraction);

} // namespace foldfree

#include "ffConstraintRerouting.hxx"
