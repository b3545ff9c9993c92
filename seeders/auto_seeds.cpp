#include "seeders/auto_seeds.hpp"

#include "core/anytime.hpp"
#include "core/cost.hpp"
#include "detectors/bounded.hpp"
#include "seeders/catalog.hpp"

namespace deconflict {

namespace {

// Fastest first so that the first feasible plan comes early. Below
// kPriorityFirstUavs UAVs (the paper's cases) the prioritized planner comes
// last and runs only when no seed so far is on time, so wherever the others
// give an on-time seed the seeds are theirs alone. From kPriorityFirstUavs
// on it goes first, then vertical (cruise levels for crossing flows) and
// roundabout (circles); two-velocity's greedy passes and one-at-a-time's
// turns cost much on hundreds of UAVs (and fail where the planner is
// needed), so two-velocity runs only while no seed is on time,
// one-at-a-time only while there is no seed at all.
const std::vector<std::string> kAutoOrder = {"identity", "one-at-a-time", "vertical", "roundabout",
                                              "two-velocity", "priority"};
const std::vector<std::string> kAutoOrderDense = {"identity", "priority", "vertical", "roundabout", "two-velocity",
                                                   "one-at-a-time"};

// Only the parameters of `auto` that this candidate knows.
std::map<std::string, double> known_params(const std::string& seeder, const std::map<std::string, double>& all) {
  std::map<std::string, double> known;
  for (const ParamSpec& p : seeder_component(seeder).params)
    if (const auto it = all.find(p.name); it != all.end()) known.insert(*it);
  return known;
}

// Why `auto` skips seeder `name` now, or "" to run it.
std::string reason_to_skip(const std::string& name, bool dense, const std::vector<FoundPlan>& found,
                           bool have_on_time) {
  const bool optional = dense ? name == "two-velocity" || name == "one-at-a-time" : name == "priority";
  if (have_on_time && optional) return "an on-time seed is in hand";
  // One-at-a-time is always late, and slowest on large problems: on dense
  // ones any seed in hand (the planner's, late for a few UAVs) is better.
  if (dense && name == "one-at-a-time" && !found.empty()) return "a seed is in hand";
  return "";
}

}  // namespace

const std::vector<std::string>& auto_order(int uavs) { return uavs >= kPriorityFirstUavs ? kAutoOrderDense : kAutoOrder; }

std::vector<FoundPlan> run_seeders(const std::string& name, const Scenario& sc, const Detector& detector,
                                   const std::map<std::string, double>& params,
                                   std::chrono::steady_clock::time_point t0, std::optional<double> time_budget_s,
                                   const std::function<bool()>& stop, std::string& note) {
  const bool automatic = name == "auto";
  ParamValues(seeder_component(name).params, params, name);  // unknown names and values refused before any work
  const std::vector<std::string> names = automatic ? auto_order(sc.size()) : std::vector<std::string>{name};
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (time_budget_s)
    deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(*time_budget_s));
  std::vector<FoundPlan> found;
  const bool dense = sc.size() >= kPriorityFirstUavs;
  bool have_on_time = false;
  // Every seeder's detector calls end at the budget: a seeder's work then
  // stops within one call.
  const BoundedDetector bounded(detector, deadline, stop);
  for (const std::string& seeder_name : names) {
    // Past the time budget no further seeder starts, seed in hand or not.
    if (deadline && std::chrono::steady_clock::now() >= *deadline && seeder_name != names.front()) {
      note += (note.empty() ? "" : "; ") + seeder_name + ": not run (time budget spent)";
      continue;
    }
    if (automatic) {
      const std::string skip = reason_to_skip(seeder_name, dense, found, have_on_time);
      if (!skip.empty()) {
        note += "; " + seeder_name + ": not run (" + skip + ")";
        continue;
      }
    }
    const auto seeder = make_seeder(
        seeder_name,
        ParamValues(seeder_component(seeder_name).params, automatic ? known_params(seeder_name, params) : params,
                    seeder_name),
        deadline);
    SeedResult r;
    try {
      r = seeder->seed(sc, bounded);
    } catch (const BudgetSpent&) {
      r.note = seeder_name + ": stopped at the time budget or by a stop";
    }
    note += (note.empty() ? "" : "; ") + (r.solution ? seeder_name + ": ok" : r.note);
    if (r.solution) {
      have_on_time = have_on_time || on_time(sc, *r.solution);
      found.push_back(FoundPlan{seeder_name, std::move(*r.solution), seconds_since(t0)});
    }
    // The nominal plan is the cheapest plan there is: nothing else can beat it.
    if (automatic && seeder_name == "identity" && !found.empty()) break;
  }
  return found;
}

}  // namespace deconflict
