// The example of docs/ADDING_AN_OPTIMIZER.md builds, honours its budget,
// improves on its seed and repeats itself: the guide cannot rot unnoticed.
#include "examples/optimizers/one_plus_one_es.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "seeders/catalog.hpp"
#include "seeders/two_velocity.hpp"
#include "solver/solve.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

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

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// Whether `block` is in `file` in order: runs of consecutive lines, a "..."
// line standing for any lines between two runs.
bool holds(const std::vector<std::string>& file, const std::vector<std::string>& block) {
  std::size_t at = 0;  // where the next run may start
  std::size_t b = 0;
  while (b < block.size()) {
    std::size_t end = b;
    while (end < block.size() && block[end] != "...") ++end;
    bool found = false;
    for (std::size_t f = at; !found && f + (end - b) <= file.size(); ++f) {
      if (!std::equal(block.begin() + static_cast<std::ptrdiff_t>(b), block.begin() + static_cast<std::ptrdiff_t>(end),
                      file.begin() + static_cast<std::ptrdiff_t>(f)))
        continue;
      found = true;
      at = f + (end - b);
    }
    if (!found) return false;
    b = end + 1;
  }
  return true;
}

// Every code block of the guide, and each marked one of the README, follows
// a line "<!-- snippet: PATH -->" and is found in PATH, a file the tests
// build or run, or is a step of the guide's in-tree path, after a line
// "<!-- in-tree step -->", which the test in_tree_guide carries out: the docs
// cannot drift from the code unnoticed.
TEST(AddingAnOptimizer, EverySnippetOfTheGuidesIsInAFileTheTestsBuild) {
  const std::string root = DECONFLICT_SOURCE_DIR;
  int checked = 0;
  for (const auto& [doc, every_block] : {std::pair{"docs/ADDING_AN_OPTIMIZER.md", true}, {"README.md", false}}) {
    const std::vector<std::string> lines = lines_of(root + "/" + doc);
    ASSERT_FALSE(lines.empty()) << doc;
    std::string source;  // the marker's file, for the next block
    bool step = false;   // the next block is an in-tree step
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::string& line = lines[k];
      if (line.starts_with("<!-- snippet: ")) {
        source = line.substr(14, line.size() - 14 - 4);
        continue;
      }
      if (line == "<!-- in-tree step -->") {
        step = true;
        continue;
      }
      if (!line.starts_with("```") || line == "```") continue;
      std::vector<std::string> block;
      for (++k; k < lines.size() && lines[k] != "```"; ++k) block.push_back(lines[k]);
      if (step) {
        step = false;
        continue;
      }
      if (source.empty()) {
        EXPECT_FALSE(every_block) << doc << ": the block ending at line " << k + 1 << " names no file";
        continue;
      }
      const std::vector<std::string> file = lines_of(root + "/" + source);
      EXPECT_FALSE(file.empty()) << doc << ": " << source << " is missing";
      EXPECT_TRUE(holds(file, block)) << doc << ": the block ending at line " << k + 1 << " is not in " << source;
      ++checked;
      source.clear();
    }
  }
  EXPECT_GE(checked, 8);
}

TEST(AddingAnOptimizer, TheSnippetCheckSeesAChange) {
  const std::vector<std::string> file = {"a", "b", "c", "d"};
  EXPECT_TRUE(holds(file, {"b", "c"}));
  EXPECT_TRUE(holds(file, {"a", "...", "d"}));
  EXPECT_FALSE(holds(file, {"a", "c"}));
  EXPECT_FALSE(holds(file, {"c", "...", "b"}));
  EXPECT_FALSE(holds(file, {"b", "x"}));
}

}  // namespace
}  // namespace deconflict
