// The invariants of docs/FORMATS.md a planned solution keeps (start and
// end, route waypoints in order, strictly increasing times, speed bounds on
// moving segments, workspace), checked independently of core/cost.cpp: the
// seeder and planner tests share them. Header only, like support.hpp.
#pragma once

#include "core/scenario.hpp"
#include "core/solution.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace deconflict::test {

inline bool near(const Vec3& a, const Vec3& b) { return (a - b).norm() <= 1e-6; }

// Every invariant of docs/FORMATS.md a solution must keep, checked directly.
inline void expect_well_formed(const Scenario& scenario, const Solution& solution) {
  ASSERT_EQ(solution.trajectories.size(), scenario.uavs.size());
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) {
    const UavSpec& u = scenario.uavs[i];
    const std::vector<Point4D>& q = solution.trajectories[i].points();
    SCOPED_TRACE(scenario.name + " " + u.id);
    ASSERT_GE(q.size(), 2u);
    EXPECT_NEAR(q.front().t, u.start_time, 1e-9);
    EXPECT_TRUE(near(q.front().p, u.waypoints.front()));
    EXPECT_TRUE(near(q.back().p, u.waypoints.back()));
    // Each inner route waypoint is one of the points, in order.
    std::size_t k = 0;
    for (std::size_t w = 1; w + 1 < u.waypoints.size(); ++w) {
      while (k < q.size() && !near(q[k].p, u.waypoints[w])) ++k;
      EXPECT_LT(k, q.size()) << "route waypoint " << w << " skipped";
    }
    for (std::size_t j = 0; j + 1 < q.size(); ++j) {
      const double dt = q[j + 1].t - q[j].t;
      ASSERT_GT(dt, 0.0) << "times not increasing at point " << j;
      const double d = (q[j + 1].p - q[j].p).norm();
      if (d == 0.0) continue;  // a hover
      EXPECT_GE(d / dt, u.speed_min * (1 - 1e-9)) << "segment " << j;
      EXPECT_LE(d / dt, u.speed_max * (1 + 1e-9)) << "segment " << j;
    }
    for (const Point4D& p : q) {
      EXPECT_TRUE(scenario.workspace.contains(p.p, 1e-9)) << p.p.transpose();
    }
  }
}

}  // namespace deconflict::test
