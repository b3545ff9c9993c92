// The plan index's overlay (detectors/plan_overlay.hpp): through random
// places and lifts of its free UAVs, with queries between them that look at
// the same cells again (which the overlay remembers until it changes), its
// blockers are those an index built afresh on the plan it sees gives, the
// free UAVs not placed left out.
#include "detectors/plan_index.hpp"
#include "detectors/plan_overlay.hpp"
#include "generators/families.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace deconflict {
namespace {

// `t` moved by (dx, dy) and `dt` later.
Trajectory4D moved(const Trajectory4D& t, double dx, double dy, double dt) {
  Trajectory4D out = t;
  for (Point4D& p : out.points()) {
    p.t += dt;
    p.p.x() += dx;
    p.p.y() += dy;
  }
  return out;
}

TEST(PlanOverlay, BlockersAreThoseOfAFreshIndexOfThePlanItSees) {
  for (const Presence presence : {Presence::in_flight, Presence::always}) {
    Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 60}, {"seed", 8}, {"size", 30}}), 0);
    sc.presence = presence;
    const Solution nominal = nominal_plan(sc);
    const PlanIndex index(sc, nominal);
    std::vector<int> free;
    for (int i = 0; i < sc.size(); i += 2) free.push_back(i);
    PlanOverlay overlay(index, free);
    Solution seen = nominal;  // what the overlay's UAVs fly, where placed
    std::vector<char> placed(free.size(), 0);
    std::mt19937_64 rng(5);
    const auto draw = [&](double span) { return span * (static_cast<double>(rng() % 1001) / 500.0 - 1.0); };
    int blocked = 0;
    for (int round = 0; round < 60; ++round) {
      const std::size_t k = rng() % free.size();
      const int uav = free[k];
      if (rng() % 3 == 0) {
        overlay.lift(uav);
        placed[k] = 0;
      } else {
        const Trajectory4D t = moved(nominal.trajectories[static_cast<std::size_t>(uav)], draw(4.0), draw(4.0), draw(2.0));
        overlay.place(uav, t);
        seen.trajectories[static_cast<std::size_t>(uav)] = t;
        placed[k] = 1;
      }
      std::vector<int> unseen;
      for (std::size_t f = 0; f < free.size(); ++f)
        if (!placed[f]) unseen.push_back(free[f]);
      const PlanIndex fresh(sc, seen);
      // Each UAV asked about twice, nearly where it flies: the second query
      // looks at the cells the first did.
      for (int q = 0; q < sc.size(); ++q) {
        const Trajectory4D& at = nominal.trajectories[static_cast<std::size_t>(q)];
        for (const Trajectory4D& t : {moved(at, draw(3.0), draw(3.0), 0.0), moved(at, draw(3.0), draw(3.0), 0.0)}) {
          const std::vector<int> want = fresh.blockers(q, t, unseen, 1000);
          const std::vector<int> got = overlay.blockers(q, t, {}, 1000);
          ASSERT_EQ(got, want) << "round " << round << ", UAV " << q;
          blocked += got.empty() ? 0 : 1;
        }
      }
    }
    EXPECT_GT(blocked, 100);
  }
}

}  // namespace
}  // namespace deconflict
