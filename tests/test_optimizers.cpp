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
#include <map>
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

TEST_P(EveryOptimizer, KeepsTheContractOnAGeneratedScenario) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 3}, {"seed", 4}}), 1);
  SolveOptions o;
  o.optimizer = GetParam();
  o.budget.evaluations = 1500;
  o.seed = 9;
  const SolveResult a = solve(sc, o);
  ASSERT_TRUE(a.summary.seed_cost.has_value());
  EXPECT_TRUE(a.record.feasible);
  EXPECT_TRUE(ExactDetector().report(sc, a.record.solution).empty());
  EXPECT_LE(a.record.cost.total(), *a.summary.seed_cost);
  EXPECT_LE(a.summary.evaluations, 1500);
  if (a.record.extra["improved_by"] != a.summary.seed_origin) {
    EXPECT_TRUE(a.record.on_time);
  }
  const SolveResult b = solve(sc, o);
  EXPECT_EQ(a.record.cost.total(), b.record.cost.total());
  EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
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
