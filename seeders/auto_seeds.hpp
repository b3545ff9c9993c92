// `--seeder auto`, the default: the built-in seeders in turn, in an order
// that gives a feasible plan early, every plan found kept as a seed (the
// optimizer starts from all of them, and each is offered as soon as it is
// found). Not a Seeder: it returns several plans and needs the solve's
// clock. solve() and the resolution by parts call run_seeders().
#pragma once

#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/detector.hpp"

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace deconflict {

// From this many UAVs on `auto` runs the prioritized planner first.
inline constexpr int kPriorityFirstUavs = 13;

// The seeders `auto` tries on a scenario of `uavs` UAVs, in order.
const std::vector<std::string>& auto_order(int uavs);

// A plan a seeder found, and when (seconds on the solve's clock).
struct FoundPlan {
  std::string seeder;
  Solution solution;
  double found_s = 0.0;
};

// Runs seeder `name` with `params`, or for "auto" every seeder of
// auto_order() with the parameters each knows. Each plan is stamped with
// the time since t0; `note` gets what each seeder did. A time budget (from
// t0) is the planner's deadline; every seeder's detector calls end at it or
// at `stop` (when given), and past it no further seeder starts, plan in hand
// or not. InputError for an unknown seeder or parameter.
std::vector<FoundPlan> run_seeders(const std::string& name, const Scenario& scenario, const Detector& detector,
                                   const std::map<std::string, double>& params,
                                   std::chrono::steady_clock::time_point t0, std::optional<double> time_budget_s,
                                   const std::function<bool()>& stop, std::string& note);

}  // namespace deconflict
