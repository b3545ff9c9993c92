// The prioritized space-time planner (seeders/priority_planner.hpp): its
// plans are conflict-free by the exact detector and well formed on dense
// traffic, it finds the late plan where no on-time one exists, it plans
// around obstacles that move (the view a part of a decomposed resolution
// has), and it says why when it cannot.
#include "seeders/priority_planner.hpp"

#include "core/cost.hpp"
#include "detectors/exact.hpp"
#include "detectors/obstacles.hpp"
#include "generators/families.hpp"
#include "seeders/catalog.hpp"
#include "seeders/seed_tools.hpp"
#include "seeders/two_velocity.hpp"
#include "seeders/vertical.hpp"

#include "tests/seed_checks.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

namespace deconflict {
namespace {

const ExactDetector kDetector;

using test::expect_well_formed;
using test::quadrotor;

Scenario generated(const std::string& family, int uavs, double size, int index = 0, long long seed = 1) {
  FamilyOptions o = family_options(family, {{"uavs", uavs}, {"size", size}, {"seed", static_cast<double>(seed)}});
  return generate_scenario(family, o, index);
}

TEST(PriorityPlanner, DenseRandomTrafficGetsAConflictFreePlan) {
  // The paper's side-to-side family at ten times its UAVs on half the
  // density-preserving side: the greedy seeders fail here.
  const Scenario s = generated("random", 50, 15.8);
  const SeedResult r = PriorityPlannerSeeder().seed(s, kDetector);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_EQ(r.note.rfind("priority: ", 0), 0u) << r.note;
  EXPECT_TRUE(kDetector.report(s, *r.solution).empty());
  expect_well_formed(s, *r.solution);
  EXPECT_EQ(kinematic_violations(s, *r.solution).any(), false);
}

TEST(PriorityPlanner, OnlyALatePlanExistsAndItIsFound) {
  // Four UAVs through the centre together, speeds fixed at nominal
  // (speed_min = speed_max) and no room above or below: a moving segment
  // always flies v0, so arriving on time needs the straight route without a
  // hover, the nominal plan, which conflicts. Only turns (late) remain.
  Scenario s = generated("crossing", 4, 10.0);
  for (UavSpec& u : s.uavs) u.speed_min = u.speed_max = u.nominal_speed();
  s.workspace.min.z() = s.uavs.front().waypoints.front().z() - 0.05;
  s.workspace.max.z() = s.uavs.front().waypoints.front().z() + 0.05;
  ASSERT_FALSE(kDetector.report(s, nominal_plan(s)).empty());
  EXPECT_FALSE(VerticalSeeder().seed(s, kDetector).solution);
  const SeedResult r = PriorityPlannerSeeder().seed(s, kDetector);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_TRUE(kDetector.report(s, *r.solution).empty());
  expect_well_formed(s, *r.solution);
  EXPECT_FALSE(on_time(s, *r.solution));
  EXPECT_NE(r.note.find("late"), std::string::npos) << r.note;
}

TEST(PriorityPlanner, PrefersOnTimeWhenSpeedsAllowIt) {
  // The same crossing with the generator's speed bounds: on time.
  const Scenario s = generated("crossing", 4, 10.0);
  const SeedResult r = PriorityPlannerSeeder().seed(s, kDetector);
  ASSERT_TRUE(r.solution) << r.note;
  EXPECT_TRUE(kDetector.report(s, *r.solution).empty());
  EXPECT_TRUE(on_time(s, *r.solution)) << r.note;
}

TEST(PriorityPlanner, PlansAroundAnObstacleThatMoves) {
  // A part's view: A is its only UAV, O an obstacle of another part, parked
  // in the sub-scenario while the detector flies it across A's route, at
  // A's height, reaching the crossing when A does. A plan that takes O as
  // hovering where the sub-scenario puts it meets O in flight.
  Scenario whole;
  whole.name = "moving-obstacle";
  whole.workspace = Workspace{Vec3(0, 0, 0), Vec3(10, 10, 3)};
  whole.uavs = {quadrotor("A", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 8.0),
                quadrotor("O", {Vec3(5, 1, 1.5), Vec3(5, 9, 1.5)}, 8.0)};
  const Trajectory4D o_flies = nominal_trajectory(whole.uavs[1]);
  Scenario part = whole;
  part.uavs[1].waypoints = {Vec3(5, 1, 1.5), Vec3(5, 1, 1.5)};  // parked, as make_plan_part puts it
  const auto base = std::make_shared<const ExactDetector>();
  const ObstacleDetector sees_o_fly(base, {FixedTrajectory{"O", o_flies}});
  ASSERT_FALSE(sees_o_fly.report(part, nominal_plan(part)).empty());
  const SeedResult r = PriorityPlannerSeeder().seed(part, sees_o_fly);
  ASSERT_TRUE(r.solution) << r.note;
  Solution flown = *r.solution;
  flown.trajectories[1] = o_flies;
  EXPECT_TRUE(kDetector.report(whole, flown).empty()) << r.note;
  EXPECT_TRUE(on_time(whole, flown)) << r.note;
}

TEST(PriorityPlanner, SaysWhyWhenNoPlanExists) {
  // B's goal is A's start, A's goal is B's start, both in a corridor with
  // no room above, below or beside: a swap no order, wait or detour cures.
  Scenario s;
  s.name = "corridor-swap";
  s.workspace = Workspace{Vec3(0, 4.6, 1.4), Vec3(10, 5.4, 1.6)};
  s.uavs = {quadrotor("A", {Vec3(1, 5, 1.5), Vec3(9, 5, 1.5)}, 8.0),
            quadrotor("B", {Vec3(9, 5, 1.5), Vec3(1, 5, 1.5)}, 8.0)};
  const SeedResult r = PriorityPlannerSeeder().seed(s, kDetector);
  EXPECT_FALSE(r.solution);
  EXPECT_EQ(r.note.rfind("priority: ", 0), 0u) << r.note;
  EXPECT_NE(r.note.find("finds no clear candidate"), std::string::npos) << r.note;
  EXPECT_EQ(r.note.find('\n'), std::string::npos);
}

TEST(PriorityPlanner, ADeadlineInThePastEndsTheSearchWithANote) {
  const Scenario s = generated("random", 50, 15.8);
  PriorityOptions o;
  o.deadline = std::chrono::steady_clock::now();
  const SeedResult r = PriorityPlannerSeeder(o).seed(s, kDetector);
  EXPECT_FALSE(r.solution);
  EXPECT_NE(r.note.find("time budget"), std::string::npos) << r.note;
}

TEST(PriorityPlanner, IsInTheCatalogWithItsParameters) {
  const auto seeder = make_seeder("priority");
  EXPECT_EQ(seeder->name(), "priority");
  bool found = false;
  for (const ComponentInfo& info : seeder_catalog())
    if (info.name == "priority") {
      found = true;
      EXPECT_FALSE(info.params.empty());
    }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace deconflict
