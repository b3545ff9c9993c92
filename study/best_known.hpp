// The best-known table of a suite (bench/suite/SUITE-best.json): per
// instance the lowest cost any checked run found, what found it (the
// configuration label, protocol, budget and seed, so that it can be run
// again) and the lower bound Σ route lengths beside it. The report measures
// every run's precision against it; `deconflict suite refresh-best` improves
// it from study folders, taking a run's cost only after re-checking its
// solution file against the suite's own scenario with the exact detector.
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace deconflict {

struct BestKnown {
  std::string family;
  int uavs = 0;
  double lower_bound = 0.0;        // Σ route lengths
  std::optional<double> cost;      // none found yet
  std::string config;              // the configuration label that found it
  std::string protocol;            // anytime or search
  nlohmann::json budget;           // the study's budget, as written
  long long seed = 0;
  std::string study;               // the study's name
};

struct BestTable {
  std::string suite;
  std::map<std::string, BestKnown> instances;  // by instance name
};

// Every instance of `suite` with its lower bound and no cost yet.
BestTable empty_best_table(const std::string& suite);

nlohmann::json best_table_to_json(const BestTable& table);
// InputError "SOURCE: what" for a table that is not one of a known suite
// (unknown instance names included).
BestTable best_table_from_json(const nlohmann::json& j, const std::string& source);

struct RefreshSummary {
  std::vector<std::string> improved;  // "NAME: OLD -> NEW (config, seed)"
  int checked = 0;                    // solutions re-checked
  int considered = 0;                 // instances of the table the folder ran
};

// Takes from `study_dir` (a study folder with "solutions": true) every
// instance's cheapest feasible run that beats the table. Each such run's
// solution file is read against the suite's own scenario, its conflicts
// found by the exact detector and its cost evaluated again; InputError,
// with the table unchanged, when a solution is missing, has a conflict or
// another violation, or does not cost what runs.csv says.
RefreshSummary refresh_best(BestTable& table, const std::string& study_dir);

}  // namespace deconflict
