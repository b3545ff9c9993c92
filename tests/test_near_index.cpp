// The near-index of resolution by parts (detectors/near_index.hpp): a query
// with no margin and no slop finds every UAV in conflict with the one asked
// about, before and after UAVs are moved, and after a move it answers as an
// index built afresh on the new plan does (nothing stale of the old places),
// and so does one rebuilt on the new plan.
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "detectors/near_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

namespace deconflict {
namespace {

Scenario dense_scenario(Presence presence) {
  Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 60}, {"seed", 3}, {"size", 30}}), 0);
  sc.presence = presence;
  return sc;
}

std::set<int> near_set(const NearIndex& index, const Scenario& sc, const Solution& plan, int uav) {
  std::vector<int> out;
  index.near(plan.trajectories[static_cast<std::size_t>(uav)], sc.uavs[static_cast<std::size_t>(uav)].envelope, 0.0,
             0, out);
  std::set<int> found(out.begin(), out.end());
  found.erase(uav);
  return found;
}

void expect_every_conflict_found(const NearIndex& index, const Scenario& sc, const Solution& plan) {
  const std::vector<Conflict> conflicts = ExactDetector().report(sc, plan);
  ASSERT_FALSE(conflicts.empty());
  for (const Conflict& c : conflicts) {
    EXPECT_TRUE(near_set(index, sc, plan, c.a).contains(c.b)) << c.a << " misses " << c.b;
    EXPECT_TRUE(near_set(index, sc, plan, c.b).contains(c.a)) << c.b << " misses " << c.a;
  }
}

// Every third UAV's trajectory moved sideways by `dx`, times kept (so the
// index's slices, which follow the plan's horizon, stay the same).
Solution moved_sideways(const Solution& plan, double dx) {
  Solution moved = plan;
  for (std::size_t i = 0; i < moved.trajectories.size(); i += 3)
    for (Point4D& p : moved.trajectories[i].points()) p.p.x() += dx;
  return moved;
}

const std::vector<Presence> kPresences = {Presence::in_flight, Presence::always};

TEST(NearIndex, FindsEveryConflictOfTheNominalPlan) {
  for (const Presence presence : kPresences) {
    const Scenario sc = dense_scenario(presence);
    const Solution plan = nominal_plan(sc);
    expect_every_conflict_found(NearIndex(sc, plan, 0.0), sc, plan);
  }
}

TEST(NearIndex, AfterMovesAnswersAsAFreshIndexOfTheNewPlan) {
  for (const Presence presence : kPresences) {
    const Scenario sc = dense_scenario(presence);
    NearIndex index(sc, nominal_plan(sc), 0.0);
    Solution now = nominal_plan(sc);
    for (const double dx : {7.0, -3.0}) {  // the second move moves UAVs that have moved already
      const Solution next = moved_sideways(now, dx);
      for (std::size_t i = 0; i < next.trajectories.size(); i += 3)
        index.replace(static_cast<int>(i), next.trajectories[i]);
      now = next;
      expect_every_conflict_found(index, sc, now);
      const NearIndex fresh(sc, now, 0.0);
      NearIndex rebuilt = index;
      rebuilt.rebuild(now);
      for (int i = 0; i < sc.size(); ++i) {
        EXPECT_EQ(near_set(index, sc, now, i), near_set(fresh, sc, now, i)) << i;
        EXPECT_EQ(near_set(rebuilt, sc, now, i), near_set(fresh, sc, now, i)) << i;
      }
    }
  }
}

}  // namespace
}  // namespace deconflict
