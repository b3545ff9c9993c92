// Building blocks the seeders share: a UAV by its index, which UAVs a set of
// conflicts touches, a builder that times a path point by point, a checker
// that tests one UAV's candidate trajectory against a fixed set of others
// through the detector, and the last gate every seed passes (conflict-free
// and well formed, or a note).
#pragma once

#include "core/conflict.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/detector.hpp"
#include "detectors/plan_overlay.hpp"
#include "seeders/seeder.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace deconflict {

inline const UavSpec& uav_at(const Scenario& scenario, int i) { return scenario.uavs[static_cast<std::size_t>(i)]; }

// Scenario indices of every UAV in at least one of the conflicts, ascending.
std::vector<int> conflicting_uavs(const std::vector<Conflict>& conflicts);

// The UAVs in the conflicts, earliest first conflict first (ties by index):
// the order the greedy seeders fix them in, since the earliest conflict is
// the one a real system must settle first.
std::vector<int> earliest_conflict_order(const std::vector<Conflict>& conflicts);

// Scenario indices not among `variables` (ascending, as conflicting_uavs
// gives): the UAVs a greedy seeder leaves on their nominal plan.
std::vector<int> fixed_uavs(const Scenario& scenario, const std::vector<int>& variables);

// "QR0, QR3": the ids of the given scenario indices, for notes.
std::string id_list(const Scenario& scenario, const std::vector<int>& indices);

// Appends timed points to a trajectory that starts at (t0, p0). A move closer
// than kMergeDistance to the current position adds no point, so the times
// stay strictly increasing however the path was built.
class TrajectoryBuilder {
 public:
  static constexpr double kMergeDistance = 1e-9;  // m, far below kPositionTolerance

  TrajectoryBuilder(double t0, const Vec3& p0);

  // Hovers where it is until t (nothing when t is not later than now).
  void hover_until(double t);
  // Flies straight to p at the given speed.
  void fly_to(const Vec3& p, double speed);
  // Flies straight to p, arriving at time t (t later than now).
  void fly_to_at(const Vec3& p, double t);

  double time() const { return points_.back().t; }
  std::size_t size() const { return points_.size(); }
  const Vec3& position() const { return points_.back().p; }
  Trajectory4D build() const { return Trajectory4D(points_); }

 private:
  std::vector<Point4D> points_;
};

// Whether every moving segment of traj flies within uav's speed bounds
// (up to a relative 1e-12: the rounding of times computed from speeds).
bool within_speed_bounds(const UavSpec& uav, const Trajectory4D& traj);

// The route of uav flown at constant speed from time t0, waypoint by waypoint.
Trajectory4D fly_route(const UavSpec& uav, double t0, double speed);

// A trajectory that holds p from t0 to t1: a parked UAV.
Trajectory4D parked_at(const Vec3& p, double t0, double t1);

// True when UAV i flying trajectory ti and UAV j flying tj conflict (the
// detector on the two-UAV sub-scenario {i, j}).
bool pair_conflict(const Scenario& scenario, const Detector& detector, int i, const Trajectory4D& ti, int j,
                   const Trajectory4D& tj);

// The scenario with only the UAVs listed, in that order (same workspace,
// presence and cost): the detector's view of a subset.
Scenario sub_scenario(const Scenario& scenario, const std::vector<int>& indices);

// Tests candidate trajectories of one UAV (the subject) against fixed
// trajectories of others, one two-UAV sub-scenario per other so that the
// detector can stop at the first conflicting pair. The pair that blocked the
// last candidate is tried first next time: neighbouring candidates tend to be
// blocked by the same UAV.
class PairwiseChecker {
 public:
  PairwiseChecker(const Scenario& scenario, const Detector& detector, int subject);
  // Also against every UAV `overlay` sees but the subject, found near the
  // candidate by its index, not one by one (a repair among many fixed UAVs;
  // the detector must be the exact one). `overlay` must outlive the checker
  // and not change while it is used.
  PairwiseChecker(const Scenario& scenario, const Detector& detector, int subject, const PlanOverlay* overlay);

  void add_other(int index, const Trajectory4D& trajectory);
  // True when the candidate conflicts with none of the others.
  bool clear(const Trajectory4D& candidate);
  // Scenario index of the other that blocked the last rejected candidate (-1 if none).
  int last_blocker() const { return last_blocker_; }
  // Scenario indices of the others the candidate conflicts with, in the
  // order they are held; stops after more than `limit` are found.
  std::vector<int> blockers(const Trajectory4D& candidate, std::size_t limit);
  // From now on, every candidate tested (clear() or blockers()) adds one to
  // *checks: the planner's work, which an optimizer's run is charged for.
  void tally_into(long long* checks) { tally_ = checks; }

 private:
  struct Pair {
    int other = 0;
    Scenario scenario;  // {other, subject}
    Solution solution;
  };

  const Scenario* scenario_;
  const Detector* detector_;
  int subject_;
  std::vector<Pair> pairs_;
  // An overlay's answer held as a pair from now on, tried first.
  void hold(int other);

  const PlanOverlay* overlay_ = nullptr;
  std::vector<int> held_;  // the UAVs the overlay is not asked about again: held pairs
  int last_blocker_ = -1;
  long long* tally_ = nullptr;
};

// The seed when the plan is conflict-free and well formed, noted "<seeder>:
// <note>"; otherwise no solution and a note naming what is wrong (a seeder bug guard: seeders check
// as they build, so this should not trigger).
SeedResult finish_seed(const std::string& seeder, const Scenario& scenario, const Detector& detector, Solution plan,
                       const std::string& note);

// One line for a failure: "<seeder>: <reason>".
SeedResult seed_failure(const std::string& seeder, const std::string& reason);

// The outcome of one greedy pass: the plan when every UAV found a place,
// else the UAV that found none and why.
struct GreedyPass {
  std::optional<Solution> plan;
  int failed = -1;
  std::string why;
};

// One greedy pass of the greedy seeders: the UAVs of `order` one by one, each
// tested against those fixed so far (`fixed`, then the ones of `order`
// already placed). place(i, checker, plan, fixed) returns UAV i's trajectory
// clear of them (checker holds them), or nothing; then the pass stops with
// why "<id>: <failure> avoids <ids fixed so far>".
template <class Place>
GreedyPass greedy_pass(const Scenario& scenario, const Detector& detector, Solution plan, const std::vector<int>& order,
                       std::vector<int> fixed, const std::string& failure, Place&& place) {
  for (const int i : order) {
    const auto ui = static_cast<std::size_t>(i);
    PairwiseChecker checker(scenario, detector, i);
    for (const int f : fixed) checker.add_other(f, plan.trajectories[static_cast<std::size_t>(f)]);
    std::optional<Trajectory4D> chosen = place(i, checker, std::as_const(plan), std::as_const(fixed));
    if (!chosen)
      return GreedyPass{std::nullopt, i, scenario.uavs[ui].id + ": " + failure + " avoids " + id_list(scenario, fixed)};
    plan.trajectories[ui] = std::move(*chosen);
    fixed.push_back(i);
  }
  return GreedyPass{std::move(plan), -1, ""};
}

// The restart loop of the greedy seeders. A pass can fail on a UAV that
// earlier ones boxed in; that UAV then goes first in the next pass. The
// passes end when the one that failed was already first, or after as many
// passes as there are UAVs. run(order) gives a GreedyPass; finish(order,
// pass) turns the first complete one into the seed. When none completes,
// the note is the first pass's why.
template <class RunPass, class Finish>
SeedResult greedy_passes(const std::string& seeder, std::vector<int> order, RunPass&& run, Finish&& finish) {
  std::string why;
  for (std::size_t pass = 0; pass < order.size(); ++pass) {
    GreedyPass result = run(std::as_const(order));
    if (result.plan) return finish(std::as_const(order), std::move(*result.plan));
    if (pass == 0) why = result.why;
    const auto failed = std::find(order.begin(), order.end(), result.failed);
    if (failed == order.begin() || failed == order.end()) break;
    std::rotate(order.begin(), failed, failed + 1);
  }
  return seed_failure(seeder, why);
}

}  // namespace deconflict
