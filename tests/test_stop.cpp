// Why a solve stopped: each reason of StopReason, as the monolithic and the
// by-parts resolutions report it in their summary and in the solution file.
#include "core/json_io.hpp"
#include "solver/solve.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace deconflict {
namespace {

using test::random_scenario;

SolveOptions with_evaluations(long long evaluations, const std::string& optimizer = "pso") {
  SolveOptions o;
  o.optimizer = optimizer;
  o.budget.evaluations = evaluations;
  return o;
}

// Two UAVs on parallel routes 8 m apart: no conflict, nothing to optimise.
Scenario conflict_free() {
  Scenario sc = random_scenario(2, 0);
  for (std::size_t i = 0; i < 2; ++i) {
    const double y = i == 0 ? 1.0 : 9.0;
    sc.uavs[i].waypoints = {Vec3(1, y, 1), Vec3(9, y, 1)};
    sc.uavs[i].start_time = 0.0;
    sc.uavs[i].eta = 8.0;
  }
  return sc;
}

// A user who asks to stop from the start, as a signal handler does.
class AlwaysStop final : public Observer {
 public:
  bool stop_requested() const override { return true; }
};

TEST(Stop, EachBudgetKindIsNamedWithItsLimit) {
  struct Case {
    Budget budget;
    StopReason reason;
    std::string message;
  };
  const std::vector<Case> cases = {
      {Budget{std::nullopt, 700, std::nullopt, std::nullopt}, StopReason::evaluations,
       "the evaluation budget (700) is spent"},
      {Budget{std::nullopt, std::nullopt, 5, std::nullopt}, StopReason::iterations,
       "the iteration budget (5) is spent"},
      {Budget{0.05, std::nullopt, std::nullopt, std::nullopt}, StopReason::time, "the time budget (0.05 s) is spent"},
  };
  for (const Case& c : cases) {
    SolveOptions o;
    o.budget = c.budget;
    const SolveResult r = solve(random_scenario(5, 2), o);
    EXPECT_EQ(r.summary.stop, c.reason) << c.message;
    EXPECT_EQ(r.summary.stop_message, c.message);
  }
}

TEST(Stop, TheTargetBeforeTheBudget) {
  const Scenario sc = random_scenario(3, 4);
  SolveOptions o = with_evaluations(3000);
  o.budget.target_cost = solve(sc, o).record.trace.front().cost - 1e-9;  // anything better than the seed
  const SolveResult r = solve(sc, o);
  EXPECT_EQ(r.summary.stop, StopReason::target);
  EXPECT_LT(r.summary.evaluations, 3000);
}

TEST(Stop, TheObserverAndASignal) {
  test::StopAt at(3);
  SolveOptions o = with_evaluations(100000);
  o.observer = &at;
  EXPECT_EQ(solve(random_scenario(4, 1), o).summary.stop, StopReason::stopped);
  AlwaysStop signal;
  o.observer = &signal;
  const SolveResult r = solve(random_scenario(4, 1), o);
  EXPECT_EQ(r.summary.stop, StopReason::stopped);
  EXPECT_EQ(r.summary.stop_message, "stopped by the observer or a signal");
}

TEST(Stop, NothingToOptimiseWhenNoUavIsAVariable) {
  for (const std::string decompose : {"off", "on"}) {
    SolveOptions o = with_evaluations(1000);
    o.decompose = decompose;
    const SolveResult r = solve(conflict_free(), o);
    EXPECT_EQ(r.summary.variables, 0) << decompose;
    EXPECT_EQ(r.summary.stop, StopReason::nothing_to_optimize) << decompose;
  }
}

TEST(Stop, AnOptimizerThatEndsOnItsOwnFinishes) {
  SolveOptions o;
  o.optimizer = "none";
  o.budget.iterations = 100;
  const SolveResult r = solve(random_scenario(4, 1), o);
  EXPECT_EQ(r.summary.stop, StopReason::finished);
  EXPECT_EQ(r.summary.iterations, 0);
}

TEST(Stop, AChainStopsAtTheSharedBudget) {
  EXPECT_EQ(solve(random_scenario(4, 1), with_evaluations(1500, "pso+ceres")).summary.stop, StopReason::evaluations);
}

TEST(Stop, ByPartsTheWholePlansLimitsAndThenTheParts) {
  const Scenario sc = generate_scenario(
      "random", family_options("random", {{"uavs", 30}, {"seed", 3}, {"route_length", 20.0}}), 0);
  SolveOptions o = with_evaluations(10);  // fewer than the parts' first plans take
  o.decompose = "on";
  EXPECT_EQ(solve(sc, o).summary.stop, StopReason::evaluations);
  // Each pass leaves a tenth of the evaluations for the next, and a pass
  // that changes nothing ends the resolution with those left: what ended
  // it is what ended the parts' runs, their shares of the evaluations.
  o.budget.evaluations = 3000;
  const SolveResult passes = solve(sc, o);
  EXPECT_EQ(passes.summary.stop, StopReason::evaluations);
  EXPECT_LT(passes.summary.evaluations, 3000);
  o.optimizer = "none";  // nothing runs on the parts
  EXPECT_EQ(solve(sc, o).summary.stop, StopReason::finished);
  o.optimizer = "pso";
  o.budget = Budget{};
  o.budget.iterations = 20;
  EXPECT_EQ(solve(sc, o).summary.stop, StopReason::iterations);
  AlwaysStop signal;
  o.observer = &signal;
  EXPECT_EQ(solve(sc, o).summary.stop, StopReason::stopped);
}

TEST(Stop, TheSolutionFileHoldsTheReasonAndIsReadBack) {
  const Scenario sc = random_scenario(4, 1);
  const SolveResult r = solve(sc, with_evaluations(700));
  const nlohmann::json j = solution_to_json(sc, r.record);
  ASSERT_TRUE(j.contains("stop"));
  EXPECT_EQ(j.at("stop").at("reason"), "evaluations");
  EXPECT_EQ(j.at("stop").at("message"), r.summary.stop_message);
  EXPECT_NO_THROW(solution_from_json(j, sc, "memory"));
}

TEST(Stop, EveryReasonHasItsOwnName) {
  std::set<std::string> names;
  for (const StopReason reason : {StopReason::evaluations, StopReason::iterations, StopReason::time,
                                  StopReason::target, StopReason::stopped, StopReason::nothing_to_optimize,
                                  StopReason::finished})
    names.insert(stop_reason_name(reason));
  EXPECT_EQ(names, (std::set<std::string>{"evaluations", "iterations", "time", "target", "stopped", "nothing",
                                          "finished"}));
}

}  // namespace
}  // namespace deconflict
