#include "ffConstraintRerouting.h"

#include "ffCoreTestCases.h"

#include <gtest/gtest.h>

TEST(ConstraintRerouting, RotatesASwappedPairAboutItsMidpoint)
{
  const auto landmarks = foldfree::testing::SwapCase<2>();
  const auto plan = foldfree::PlanWaypoints<2>(landmarks.Source, landmarks.Target, 0.35);
  ASSERT_EQ(plan.Pairs.size(), 1u);
  EXPECT_EQ(plan.Pairs[0], std::make_pair(Eigen::Index(4), Eigen::Index(5)));
  // (-10, 0) and (10, 0) rotated by 90 degrees about the origin: (0, -10) and (0, 10).
  EXPECT_LT((plan.Targets.row(4) - Eigen::RowVector2d(0, -10)).norm(), 1e-12);
  EXPECT_LT((plan.Targets.row(5) - Eigen::RowVector2d(0, 10)).norm(), 1e-12);
  // Corners are not rerouted.
  EXPECT_LT((plan.Targets.topRows(4) - landmarks.Target.topRows(4)).norm(), 1e-12);
  // From the waypoints the straight legs stay apart: no further rerouting.
  EXPECT_TRUE(foldfree::PlanWaypoints<2>(plan.Targets, landmarks.Target, 0.35).Pairs.empty());
}

TEST(ConstraintRerouting, KeepsThreeDimensionalWaypointsClearOfOtherPoints)
{
  auto landmarks = foldfree::testing::SwapCase<3>();
  const auto plan = foldfree::PlanWaypoints<3>(landmarks.Source, landmarks.Target, 0.35);
  ASSERT_EQ(plan.Pairs.size(), 1u);
  const Eigen::RowVector3d w0 = plan.Targets.row(8);
  const Eigen::RowVector3d w1 = plan.Targets.row(9);
  // Still 20 apart, centred on the midpoint, perpendicular to the swap axis.
  EXPECT_NEAR((w0 - w1).norm(), 20.0, 1e-12);
  EXPECT_LT((w0 + w1).norm(), 1e-12);
  EXPECT_NEAR(w0(0), 0.0, 1e-12);
  // The rotation goes towards a face of the corner cube, (0, +-10, 0) or (0, 0, +-10): nearest corner at
  // sqrt(40^2 + 30^2 + 40^2); a diagonal direction would come to sqrt(40^2 + 2 (40 - 7.07)^2) = 61.3.
  double clearance = 1e9;
  for (int c = 0; c < 8; ++c)
  {
    clearance = std::min({ clearance, (landmarks.Source.row(c) - w0).norm(), (landmarks.Source.row(c) - w1).norm() });
  }
  EXPECT_NEAR(clearance, std::sqrt(4100.0), 1e-9);
}

TEST(ConstraintRerouting, LeavesNonCrossingPathsAlone)
{
  // Parallel motion and motion apart never bring a pair closer than its present distance.
  foldfree::PointMatrix<2> current(4, 2);
  current << 0, 0, 10, 0, 0, 10, 10, 10;
  foldfree::PointMatrix<2> goal = current;
  goal.col(1).array() += 5.0;
  goal(0, 0) -= 3.0;
  const auto plan = foldfree::PlanWaypoints<2>(current, goal, 0.35);
  EXPECT_TRUE(plan.Pairs.empty());
  EXPECT_EQ(plan.Targets, goal);
}

TEST(ConstraintRerouting, DetoursAnAngledCrossingThroughTheBisector)
{
  // Point 1 at (10, 0) heads to (-10, 2), point 0 at (-10, 0) to (10, -2): the relative vector turns from
  // (20, 0) to (-20, 4), passing 1.96 from 0 (ratio 0.1). The waypoint's relative vector bisects that turn.
  foldfree::PointMatrix<2> current(2, 2);
  current << -10, 0, 10, 0;
  foldfree::PointMatrix<2> goal(2, 2);
  goal << 10, -2, -10, 2;
  const auto plan = foldfree::PlanWaypoints<2>(current, goal, 0.35);
  ASSERT_EQ(plan.Pairs.size(), 1u);
  const Eigen::Vector2d p(20, 0);
  const Eigen::Vector2d q(-20, 4);
  const Eigen::Vector2d expectedDirection = (p.normalized() + q.normalized()).normalized();
  const Eigen::Vector2d relative = (plan.Targets.row(1) - plan.Targets.row(0)).transpose();
  EXPECT_LT((relative.normalized() - expectedDirection).norm(), 1e-12);
  EXPECT_NEAR(relative.norm(), 0.5 * (p.norm() + q.norm()), 1e-12);
  // Both legs are clear: no conflict from here to the waypoint, nor from the waypoint to the goal.
  EXPECT_TRUE(foldfree::PlanWaypoints<2>(current, plan.Targets, 0.35).Pairs.empty());
  EXPECT_TRUE(foldfree::PlanWaypoints<2>(plan.Targets, goal, 0.35).Pairs.empty());
}
