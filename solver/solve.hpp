// One resolution, end to end: detect the nominal plan's conflicts, seed a
// feasible plan, build the problem over the UAVs in conflict (and those a
// seed moved), run an optimizer under a budget, and return the best plan with
// its cost, conflicts and anytime trace. The CLI's `solve` and the study
// runner both call this, so they cannot drift apart. Large swarms are
// resolved by parts (solver/decompose.hpp), chosen by SolveOptions::decompose.
#pragma once

#include "core/anytime.hpp"
#include "core/json_io.hpp"
#include "core/scenario.hpp"
#include "optimizers/optimizer.hpp"
#include "optimizers/run.hpp"
#include "solver/summary.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace deconflict {

// Resolution by parts hands parts of at least this many UAVs to lns.
inline constexpr int kLnsPartsFrom = 16;

struct SolveOptions {
  std::string optimizer = "auto";  // the default pipeline (optimizers/portfolio.hpp)
  std::string seeder = "auto";
  std::string encoding = "waypoint-speed";
  std::string detector = "exact";
  // Parameters by component name, e.g. params["pso"]["swarm"] = 40.
  std::map<std::string, std::map<std::string, double>> params;
  bool all_uavs = false;
  // With no time, evaluation or iteration limit (a target alone is no
  // limit: it may never be reached), solve() runs the CLI's default:
  // kDefaultIterations iterations, at most kDefaultTimeCap seconds.
  Budget budget;
  std::uint64_t seed = 1;
  bool parallel = false;             // evaluate batches on TBB (same results)
  Observer* observer = nullptr;      // progress and stop requests
  // "auto": by parts (the conflict graph's components, in parallel) from
  // kDecomposeMinUavs UAVs on, monolithic below; "on"; "off".
  std::string decompose = "auto";
  // By parts: a part of at least this many UAVs is optimised by lns instead
  // of `optimizer` (0: never; `auto` chooses for itself).
  int lns_parts_from = kLnsPartsFrom;
};

// The default budget, the paper's run: 100 iterations, capped in time.
inline constexpr long long kDefaultIterations = 100;
inline constexpr double kDefaultTimeCap = 10.0;  // s

// budget, or, when it sets no time, evaluation or iteration limit, the same
// with kDefaultIterations and kDefaultTimeCap (its target kept): the budget
// solve() runs with, and the CLI's.
Budget with_default_limits(Budget budget);

// `auto` decomposes scenarios of at least this many UAVs: below it the
// monolithic run is as fast and optimises every UAV jointly.
inline constexpr int kDecomposeMinUavs = 13;

// Whether solve() resolves this scenario by parts.
bool decomposes(const SolveOptions& options, int uavs);

// Throws InputError for unknown names or parameters (before any work).
SolveResult solve(const Scenario& scenario, const SolveOptions& options);

// The same with an optimizer built by the caller (options.optimizer is then
// only its name in the record): for trying an optimizer before registering it.
SolveResult solve(const Scenario& scenario, const SolveOptions& options, const Optimizer& optimizer);

// What solve() hands its optimizer: the seeds (their vectors encoded where
// the encoding holds them) and the problem over the UAVs in conflict and
// those a seed moved (all with options.all_uavs). The Python module's
// Problem is built by the same function, so it is the problem solve() sees.
struct PreparedProblem {
  Solution nominal;
  std::vector<Conflict> nominal_conflicts;
  std::vector<Seed> seeds;
  std::string seed_note;  // what each seeder did
  double seed_s = 0.0;    // from t0 to the last seed
  Problem problem;
};
// Monolithic (no resolution by parts); InputError for unknown names or parameters.
PreparedProblem prepare_problem(const Scenario& scenario, const SolveOptions& options,
                                std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now());

// A plan with the exact detector's verdict: its conflicts, cost, feasibility
// and punctuality (what a solution file states), whichever detector guided
// the search.
SolutionRecord checked_record(const Scenario& scenario, Solution plan);

// Checks that every component of options exists and every parameter is known
// and in range; InputError otherwise. solve() calls it first.
void check_solve_options(const SolveOptions& options);

// The parameters the optimizer stages and the seeder get. "auto" names both
// the default optimizer and the default seeder, so `--set auto.NAME` may
// mean either: where a seeder and a stage share their name, each gets the
// keys it declares (one that neither declares is refused by both).
ComponentParams optimizer_params(const SolveOptions& options);
std::map<std::string, double> seeder_params(const SolveOptions& options);

// The detector options choose, with its parameters. Shared with the
// resolution by parts.
std::shared_ptr<const Detector> chosen_detector(const SolveOptions& options);

// Conflicting pairs in a sorted conflict list.
int conflicting_pairs(const std::vector<Conflict>& conflicts);

// The plans of run_seeders() (seeders/auto_seeds.hpp: the chosen seeder,
// or every one in turn for `auto`) as seeds, each stamped with the time it
// was found on the clock started at t0; note says what each seeder did.
// Shared with the resolution by parts.
std::vector<Seed> find_seeds(const Scenario& scenario, const Detector& detector, const SolveOptions& options,
                             std::chrono::steady_clock::time_point t0, std::string& note);

}  // namespace deconflict
