#include "cli/solve_options.hpp"

#include "solver/catalog.hpp"

#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/params.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace deconflict::cli {

namespace {

constexpr double kMaxTimeBudget = 1e6;  // s, as a study's budget.time

}  // namespace

void apply_sets(const std::vector<std::string>& sets, SolveOptions& options) {
  for (const std::string& text : sets) {
    const auto [key, raw] = split_assignment(text);
    const auto dot = key.rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == key.size())
      throw InputError("--set " + text + ": the key must be COMPONENT.PARAMETER, e.g. pso.swarm=40");
    options.params[key.substr(0, dot)][key.substr(dot + 1)] = component_param_value(key.substr(0, dot), key.substr(dot + 1), raw);
  }
}

Budget make_budget(std::optional<double> time_s, std::optional<long long> evaluations,
                   std::optional<long long> iterations, std::optional<double> target) {
  // A budget that can never end is refused, not run until killed.
  if (time_s && !(*time_s > 0.0 && *time_s <= kMaxTimeBudget))
    throw InputError("--time must be in (0, " + format_number(kMaxTimeBudget) + "] seconds, got " +
                     format_number(*time_s));
  if (target && !std::isfinite(*target)) throw InputError("--target must be a finite cost, got " + format_number(*target));
  if (evaluations && *evaluations < 1) throw InputError("--evaluations must be at least 1");
  if (iterations && *iterations < 0) throw InputError("--iterations must not be negative");
  return with_default_limits(Budget{time_s, evaluations, iterations, target});
}

void add_solve_options(CLI::App& cmd, SolveOptions& s) {
  cmd.add_option("--optimizer", s.optimizer, "optimizer (see `deconflict list`; none = the seed as it is)")
      ->capture_default_str();
  cmd.add_option("--seeder", s.seeder, "seeder: auto, identity, one-at-a-time, two-velocity, vertical, roundabout, priority")
      ->capture_default_str();
  cmd.add_option("--encoding", s.encoding, "encoding: waypoint-speed (the paper) or speed-only")->capture_default_str();
  cmd.add_option("--detector", s.detector, "detector used while optimising: exact or sampled")->capture_default_str();
  // Checked as text: CLI11 would read -1 into the unsigned seed as 2^64 - 1.
  // 2^53 - 1 is the largest seed a JSON number holds exactly.
  cmd.add_option("--seed", s.seed, "random seed; the same seed and budget give the same result")
      ->check(CLI::Range(0.0, 9007199254740991.0))
      ->capture_default_str();
  cmd.add_flag("--all-uavs", s.all_uavs, "make every UAV a variable, not only those in conflict");
  // On all cores unless told otherwise: the same results either way.
  s.parallel = true;
  cmd.add_flag("--parallel", s.parallel, "evaluate batches and lns's repairs on all cores (the default)");
  cmd.add_flag("--serial{false}", s.parallel, "evaluate on one core (the same results, more slowly)");
  cmd.add_option("--decompose", s.decompose,
                 "resolve by parts (the conflict graph's components, in parallel): auto (from " +
                     std::to_string(kDecomposeMinUavs) + " UAVs on), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd.add_option("--lns-parts", s.lns_parts_from,
                 "by parts: parts of at least this many UAVs are optimised by lns instead (0: never)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
}

void add_budget_options(CLI::App& cmd, std::optional<double>& time_s, std::optional<long long>& evaluations,
                        std::optional<long long>& iterations, std::optional<double>& target) {
  cmd.add_option("--time", time_s, "wall-time budget (s)");
  cmd.add_option("--evaluations", evaluations, "evaluation budget (seed evaluations count)");
  cmd.add_option("--iterations", iterations, "iteration budget (the optimizer's own iterations)");
  cmd.add_option("--target", target, "stop once the best cost is at or below this");
}

}  // namespace deconflict::cli
