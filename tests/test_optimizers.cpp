// Every registered optimizer, whatever it is, keeps the contract of
// optimizers/optimizer.hpp: on a small scenario with a fixed seed and an
// evaluation budget it returns an on-time, conflict-free solution no worse
// than its seed, stops within its budget, and repeats its result for the same
// seed; it also solves the shipped example scenarios, and where random
// search can improve on the seeds, it does no worse than random search.
#include "core/json_io.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "solver/solve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>

namespace deconflict {
namespace {

std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  for (const OptimizerEntry& e : optimizer_registry()) names.push_back(e.info.name);
  return names;
}

class EveryOptimizer : public ::testing::TestWithParam<std::string> {};

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

// Whether the registry says `optimizer` uses its seed (OptimizerEntry::seeded).
bool seeded(const std::string& optimizer) {
  for (const OptimizerEntry& e : optimizer_registry())
    if (e.info.name == optimizer) return e.seeded;
  return true;
}

bool same_run(const SolveResult& a, const SolveResult& b) {
  return a.record.cost.total() == b.record.cost.total() && a.summary.evaluations == b.summary.evaluations &&
         a.record.trace.size() == b.record.trace.size() &&
         std::equal(a.record.trace.begin(), a.record.trace.end(), b.record.trace.begin(),
                    [](const TraceEntry& x, const TraceEntry& y) {
                      return x.cost == y.cost && x.evaluations == y.evaluations;
                    });
}

// What `optimizer` breaks of the contract of optimizers/optimizer.hpp on a
// generated scenario, one line each; empty when it keeps it. Under an
// evaluation budget: a feasible solution no worse than its seed, on time
// when the optimizer improved it, within the budget; at least one
// evaluation of its own (but `none`); the same run for the same seed, and
// another for another seed somewhere the seed is late, unless registered as
// unseeded (then never another). Under an iteration budget: no more
// iterations than it allows.
std::vector<std::string> contract_violations(const std::string& optimizer) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 3}, {"seed", 4}}), 1);
  std::vector<std::string> broken;
  SolveOptions o;
  o.optimizer = optimizer;
  o.budget.evaluations = 1500;
  o.seed = 9;
  const SolveResult a = solve(sc, o);
  if (!a.summary.seed_cost) return {"no seed to compare with"};
  if (!a.record.feasible || !ExactDetector().report(sc, a.record.solution).empty()) broken.push_back("not feasible");
  if (a.record.cost.total() > *a.summary.seed_cost) broken.push_back("worse than its seed");
  if (a.summary.evaluations > 1500) broken.push_back("over the evaluation budget");
  if (a.record.extra["improved_by"] != a.summary.seed_origin && !a.record.on_time) broken.push_back("improved but late");
  if (optimizer != "none" && a.summary.evaluations <= a.summary.seeds) broken.push_back("never evaluates");
  // Where the best seed is late every optimizer that searches beats it, so
  // what it draws shows in the run: on one of these three scenarios another
  // seed gives another run (a search may end at the same optimum on one).
  const auto late = [](int index) {
    return generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 1}}), index);
  };
  // One-at-a-time's plan (taking turns) is always late; the planner, which
  // `auto` runs when no other seed is on time, makes these on time.
  SolveOptions on_turns = o;
  on_turns.seeder = "one-at-a-time";
  const SolveResult on_late = solve(late(35), on_turns);
  bool repeats = same_run(a, solve(sc, o)) && same_run(on_late, solve(late(35), on_turns));
  for (const int index : {108, 142})
    repeats = repeats && same_run(solve(late(index), on_turns), solve(late(index), on_turns));
  if (!repeats) broken.push_back("not repeatable for the same seed");
  SolveOptions other = on_turns;
  other.seed = 10;
  bool seed_shows = !same_run(on_late, solve(late(35), other));
  for (const int index : {108, 142})
    seed_shows = seed_shows || !same_run(solve(late(index), on_turns), solve(late(index), other));
  if (!seed_shows) {  // DIRECT draws only when it restarts, which these budgets are too short for
    SolveOptions longer = on_turns;
    longer.budget.evaluations = 5000;
    SolveOptions longer_other = longer;
    longer_other.seed = other.seed;
    seed_shows = !same_run(solve(late(35), longer), solve(late(35), longer_other));
  }
  if (seeded(optimizer) && !seed_shows) broken.push_back("ignores its seed");
  if (!seeded(optimizer) && seed_shows) broken.push_back("changes with the seed it is registered as ignoring");
  SolveOptions iterations = o;
  iterations.budget = Budget{};
  iterations.budget.iterations = 20;
  if (solve(sc, iterations).summary.iterations > 20) broken.push_back("over the iteration budget");
  return broken;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += (out.empty() ? "" : "; ") + line;
  return out;
}

TEST_P(EveryOptimizer, KeepsTheContractOnAGeneratedScenario) {
  const std::vector<std::string> broken = contract_violations(GetParam());
  EXPECT_TRUE(broken.empty()) << joined(broken);
}

TEST_P(EveryOptimizer, SolvesTheShippedExamples) {
  for (const char* name : {"crossing-2.json", "routes-2.json", "star-4.json"}) {
    const Scenario sc = read_scenario(std::string(DECONFLICT_SOURCE_DIR) + "/examples/scenarios/" + name);
    SolveOptions o;
    o.optimizer = GetParam();
    o.budget.evaluations = 2000;
    const SolveResult r = solve(sc, o);
    EXPECT_TRUE(r.record.feasible) << name;
    EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost) << name;
  }
}

// The median final cost over three scenarios whose best seed is late (of the
// 200 of `deconflict generate random --uavs 5 --count 200 --seed 1`, the kind
// where random search moves at all) and optimizer seeds 1-3, at 10,000
// evaluations.
double median_on_late_seeds(const std::string& optimizer) {
  std::vector<double> costs;
  for (const int index : {35, 108, 142}) {
    const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}, {"seed", 1}}), index);
    for (const std::uint64_t seed : {1, 2, 3}) {
      SolveOptions o;
      o.optimizer = optimizer;
      o.seeder = "one-at-a-time";  // late: see contract_violations()
      o.budget.evaluations = 10000;
      o.seed = seed;
      costs.push_back(solve(sc, o).record.cost.total());
    }
  }
  std::sort(costs.begin(), costs.end());
  return costs[costs.size() / 2];
}

TEST_P(EveryOptimizer, IsNoWorseThanRandomSearchWhereTheSeedIsLate) {
  // `none` is the seed itself, and `ceres` polishes a start point the
  // encoding holds: these seeds (one-at-a-time) are not, so alone it cannot
  // move. Both belong in chains (seed+ceres, pso+ceres), not on this floor.
  if (GetParam() == "none" || GetParam() == "ceres") GTEST_SKIP() << "needs a start point; see the comment";
  static const double random_median = median_on_late_seeds("random");  // 44.20
  EXPECT_LE(median_on_late_seeds(GetParam()), random_median);
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryOptimizer, ::testing::ValuesIn(registered_names()), test_name);

// Optimizers that break the contract on purpose, each in one way, to show
// that contract_violations() sees it: registered for the test only.
class Idle final : public Optimizer {  // returns without evaluating
 public:
  std::string name() const override { return "broken:idle"; }
  void run(Run& /*run*/, const std::vector<Seed>& /*seeds*/) const override {}
};

// Random search drawing from `seed`, at most `draws` vectors; `unbounded`
// ignores done() and the iteration budget and draws all `draws` vectors.
class Drawing final : public Optimizer {
 public:
  Drawing(std::string name, std::uint64_t seed, long long draws, bool unbounded)
      : name_(std::move(name)), seed_(seed), draws_(draws), unbounded_(unbounded) {}
  std::string name() const override { return name_; }
  void run(Run& run, const std::vector<Seed>& /*seeds*/) const override {
    run.set_optimizer_name(name_);
    const Bounds& b = run.problem().bounds();
    std::mt19937_64 rng(seed_);
    std::vector<double> x(b.size());
    for (long long k = 0; k < draws_ && (unbounded_ || !run.done()); ++k) {
      for (std::size_t d = 0; d < x.size(); ++d) x[d] = b.lower[d] + uniform01(rng) * (b.upper[d] - b.lower[d]);
      run.evaluate(x);
      run.end_iteration();
    }
  }

 private:
  std::string name_;
  std::uint64_t seed_;
  long long draws_;
  bool unbounded_;
};

constexpr long long kUntilDone = std::numeric_limits<long long>::max();

OptimizerEntry broken_entry(const std::string& name, std::function<std::unique_ptr<Optimizer>(std::uint64_t)> make,
                            bool seeded = true) {
  return {{name, "deliberately broken (test only)", {}},
          [make](const ParamValues&, std::uint64_t seed) { return make(seed); },
          seeded};
}

TEST(ContractChecks, SeeEachWayABrokenOptimizerBreaksIt) {
  const std::vector<std::pair<OptimizerEntry, std::string>> cases = {
      {broken_entry("broken:idle", [](std::uint64_t) { return std::make_unique<Idle>(); }), "never evaluates"},
      {broken_entry("broken:fixed-seed",
                    [](std::uint64_t) { return std::make_unique<Drawing>("broken:fixed-seed", 1, kUntilDone, false); }),
       "ignores its seed"},
      {broken_entry(
           "broken:unseeded",
           [](std::uint64_t seed) { return std::make_unique<Drawing>("broken:unseeded", seed, kUntilDone, false); },
           false),
       "changes with the seed it is registered as ignoring"},
      {broken_entry("broken:unrepeatable",
                    // Its run length is drawn afresh each run, as a run cut by
                    // the wall clock would be: whether its draws ever beat the
                    // seed or not, two runs differ in their evaluations.
                    [](std::uint64_t) {
                      std::random_device device;
                      return std::make_unique<Drawing>("broken:unrepeatable", device(), 200 + device() % 1000, false);
                    }),
       "not repeatable for the same seed"},
      {broken_entry("broken:unbounded",
                    [](std::uint64_t seed) { return std::make_unique<Drawing>("broken:unbounded", seed, 100, true); }),
       "over the iteration budget"},
  };
  for (const auto& [entry, expected] : cases) {
    register_optimizer(entry);
    const std::vector<std::string> broken = contract_violations(entry.info.name);
    unregister_optimizer(entry.info.name);
    EXPECT_NE(std::find(broken.begin(), broken.end(), expected), broken.end())
        << entry.info.name << ": expected '" << expected << "', got: " << joined(broken);
  }
  // The same optimizer, not broken, keeps the contract.
  register_optimizer(
      broken_entry("sound", [](std::uint64_t seed) { return std::make_unique<Drawing>("sound", seed, kUntilDone, false); }));
  const std::vector<std::string> sound = contract_violations("sound");
  unregister_optimizer("sound");
  EXPECT_TRUE(sound.empty()) << joined(sound);
}

TEST(Registry, NamesAreUniqueAndDocumented) {
  std::set<std::string> seen;
  for (const ComponentInfo& info : optimizer_catalog()) {
    EXPECT_TRUE(seen.insert(info.name).second) << info.name;
    EXPECT_FALSE(info.doc.empty()) << info.name;
    for (const ParamSpec& p : info.params) {
      EXPECT_FALSE(p.doc.empty()) << info.name << "." << p.name;
      EXPECT_GE(p.default_value, p.min) << info.name << "." << p.name;
      EXPECT_LE(p.default_value, p.max) << info.name << "." << p.name;
    }
  }
}

}  // namespace
}  // namespace deconflict
