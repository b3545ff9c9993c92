// The example of docs/ADDING_AN_OPTIMIZER.md builds, honours its budget,
// improves on its seed and repeats itself: the guide cannot rot unnoticed.
#include "examples/optimizers/one_plus_one_es.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "seeders/catalog.hpp"
#include "seeders/two_velocity.hpp"
#include "solver/solve.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace deconflict {
namespace {

TEST(AddingAnOptimizer, TheOnePlusOneEsExampleWorks) {
  const OptimizerEntry entry = one_plus_one_es_entry();
  const auto es = entry.make(params_of({entry.info}, "optimizer", "es", {}), 3);
  SolveOptions o;
  o.optimizer = "es";
  o.budget.evaluations = 3000;
  int improved = 0;
  for (int k = 0; k < 6; ++k) {
    const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 4}, {"seed", 2}}), k);
    const SolveResult r = solve(sc, o, *es);
    EXPECT_EQ(r.summary.evaluations, 3000);
    EXPECT_TRUE(r.record.feasible);
    EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost);
    improved += r.record.cost.total() < *r.summary.seed_cost ? 1 : 0;
    const SolveResult again = solve(sc, o, *es);
    EXPECT_EQ(again.record.cost.total(), r.record.cost.total());
  }
  EXPECT_GE(improved, 3);
  EXPECT_THROW(entry.make(params_of({entry.info}, "optimizer", "es", {{"sigma", 0.0}}), 1), InputError);
}

bool listed(const std::vector<ComponentInfo>& catalog, const std::string& name) {
  return std::any_of(catalog.begin(), catalog.end(), [&name](const ComponentInfo& c) { return c.name == name; });
}

// Registered at run time, the example is an optimizer like the built-in ones:
// listed, made by name, chained, solved with; and it can be removed again.
TEST(AddingAnOptimizer, RegisteredAtRunTimeItRunsByNameAndInChains) {
  register_optimizer(one_plus_one_es_entry());
  EXPECT_TRUE(listed(optimizer_catalog(), "es"));
  EXPECT_EQ(optimizer_stages("es+ceres"), (std::vector<std::string>{"es", "ceres"}));
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 4}, {"seed", 2}}), 0);
  SolveOptions o;
  o.optimizer = "es";
  o.budget.evaluations = 2000;
  o.params["es"]["sigma"] = 0.1;
  const SolveResult r = solve(sc, o);
  EXPECT_EQ(r.summary.evaluations, 2000);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_LT(r.record.cost.total(), *r.summary.seed_cost);
  EXPECT_EQ(solve(sc, o).record.cost.total(), r.record.cost.total());
  o.optimizer = "es+ceres";
  EXPECT_TRUE(solve(sc, o).record.feasible);
  EXPECT_THROW(register_optimizer(one_plus_one_es_entry()), InputError);  // the name is taken
  EXPECT_TRUE(unregister_optimizer("es"));
  EXPECT_FALSE(listed(optimizer_catalog(), "es"));
  EXPECT_THROW(make_optimizer("es", {}, 1), InputError);
  EXPECT_FALSE(unregister_optimizer("es"));
  EXPECT_FALSE(unregister_optimizer("pso"));  // built-in ones stay
}

TEST(AddingAnOptimizer, RegistrationRefusesBadEntries) {
  OptimizerEntry entry = one_plus_one_es_entry();
  for (const std::string bad : {"", "es+x", "seed", "chain", "es x", "pso"}) {
    entry.info.name = bad;
    EXPECT_THROW(register_optimizer(entry), InputError) << bad;
  }
  entry = one_plus_one_es_entry();
  entry.info.params.front().default_value = entry.info.params.front().max * 2.0 + 1.0;
  EXPECT_THROW(register_optimizer(entry), InputError);
  entry = one_plus_one_es_entry();
  entry.make = nullptr;
  EXPECT_THROW(register_optimizer(entry), InputError);
}

// A seeder registered at run time is named with --seeder like a built-in one.
TEST(AddingAnOptimizer, ASeederRegisteredAtRunTimeIsUsedByName) {
  SeederEntry entry{{"slow-two-velocity", "two-velocity with a coarse grid", {{"grid", 3, 2, 10, "speeds", true}}},
                    [](const ParamValues& p, auto) {
                      TwoVelocityOptions t;
                      t.grid_u = static_cast<int>(p.get_int("grid"));
                      return std::make_unique<TwoVelocitySeeder>(t);
                    }};
  register_seeder(entry);
  EXPECT_THROW(register_seeder(entry), InputError);
  EXPECT_TRUE(listed(seeder_catalog(), "slow-two-velocity"));
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 4}, {"seed", 2}}), 0);
  SolveOptions o;
  o.seeder = "slow-two-velocity";
  o.optimizer = "none";
  o.params["slow-two-velocity"]["grid"] = 4;
  EXPECT_NO_THROW(solve(sc, o));
  o.params["slow-two-velocity"]["grid"] = 40;
  EXPECT_THROW(solve(sc, o), InputError);
  EXPECT_TRUE(unregister_seeder("slow-two-velocity"));
  EXPECT_FALSE(listed(seeder_catalog(), "slow-two-velocity"));
  entry.info.name = "vertical";
  EXPECT_THROW(register_seeder(entry), InputError);
}

}  // namespace
}  // namespace deconflict
