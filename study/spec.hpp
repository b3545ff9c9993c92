// The first step of a study (README "Studies"): its file read and checked
// whole before anything runs (docs/FORMATS.md) into the study's spec, the
// value the later steps are handed: the scenarios (generated, read from
// folders or taken from a suite), the optimizer configurations, the budget,
// the repetitions and the checkpoints. The steps after it, each a file of
// its own: study/plan.hpp (the spec's runs), study/execution.hpp (the runs
// executed into a folder), study/rows.hpp (a run's rows in that folder) and
// study/report.hpp (the folder's sorted tables and IOH export).
#pragma once

#include "core/anytime.hpp"
#include "core/scenario.hpp"
#include "solver/solve.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace deconflict {

// One entry of "problems": a generated family, a folder of scenario files or
// a subset of a named suite (generators/suite.hpp).
struct ProblemSet {
  std::string name;    // the family's name, the folder as written, or the suite's name
  std::string family;  // empty for a folder or a suite
  std::string folder;  // the folder as found on disk; empty for a family or a suite
  std::string suite;   // the suite's name; empty otherwise
  std::vector<int> uavs;                  // family: the UAV counts
  int count = 0;                          // family: scenarios per UAV count
  std::map<std::string, double> options;  // family: every option given (seed, size, ...)
};

struct StudyProblem {
  std::string name;  // the scenario's name; unique in the study
  int set = 0;       // index into StudySpec::problem_sets
  int uavs = 0;
  int instance = 0;  // index within its set and UAV count (a folder: within the folder; a suite: within its cell)
  std::shared_ptr<const Scenario> scenario;
};

// How a configuration's runs start. `anytime`: the seeders' plans first,
// then the optimizer (what `solve` does). `search`: no seed at all (the
// seeder is `identity`, which offers nothing when the nominal plan has a
// conflict), so the optimizer starts from its own initialisation and must
// find feasibility by its search alone (monolithically: resolving by parts
// needs a seed for each part). The study field "protocol" (or an
// optimizer entry's) is one of them or a list of both; a `search`
// configuration's label says "protocol=search".
enum class Protocol { anytime, search };

// One optimizer configuration: options with everything but the budget, the
// seed and the observer set.
struct StudyConfig {
  std::string label;  // canonical name, e.g. "pso[phi_g=0.5,phi_p=0.1]"; unique in the study
  SolveOptions options;
  Protocol protocol = Protocol::anytime;
};

// Where fixed-budget tables read each run's best cost.
struct Checkpoints {
  std::vector<long long> evaluations;  // increasing
  std::vector<double> time_s;          // increasing
};

struct StudySpec {
  std::string name;
  std::string source;  // the study file's path
  nlohmann::json json;  // the file as read
  std::vector<ProblemSet> problem_sets;
  std::vector<StudyProblem> problems;
  std::vector<StudyConfig> configs;
  Budget budget;
  int repetitions = 1;
  std::uint64_t first_seed = 1;  // repetition r runs with seed first_seed + r
  Checkpoints checkpoints;
  // Also write each run's solution file (docs/FORMATS.md) and each scenario, for
  // figures that need the trajectories (the report's speed changes).
  bool save_solutions = false;
};

// Checks and unrolls a study file's content: every field, every optimizer
// configuration (through check_solve_options), every family option; generates
// the scenarios and reads the folders. InputError "SOURCE: FIELD: reason" for
// the first thing wrong. Folders are looked up from the current directory,
// then from the study file's directory.
StudySpec study_from_json(const nlohmann::json& j, const std::string& source);
StudySpec read_study(const std::string& path);

// How many runs the study makes: problems x configurations x repetitions.
long long run_count(const StudySpec& study);

// "pso[phi_g=0.5]" -> optimizer "pso" with phi_g = 0.5 (how the study file
// may name a configuration, and how labels read). Exposed for tests.
struct ConfigName {
  std::string optimizer;
  std::map<std::string, std::string> settings;  // KEY -> VALUE text, as written
};
ConfigName parse_config_name(const std::string& text);

}  // namespace deconflict
