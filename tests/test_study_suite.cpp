// Studies on the benchmark suite: a study's problems naming a suite subset,
// the two protocols, and the best-known table's refresh, which takes a
// run's cost only after re-checking its solution file exactly.
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "generators/suite.hpp"
#include "study/best_known.hpp"
#include "study/execution.hpp"
#include "study/spec.hpp"
#include "tests/study_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace deconflict;
using nlohmann::json;
using ::testing::HasSubstr;

// Three 5-UAV circles and three random scenarios of the paper's set; pso
// under both protocols; 150 evaluations: 12 short runs.
json suite_study() {
  return json::parse(R"({
    "name": "suite-tiny",
    "problems": [{"suite": "deconflict-v1", "families": ["circle", "random"], "uavs": [5]}],
    "optimizers": [{"name": "pso", "params": {"swarm": 10}}],
    "protocol": ["anytime", "search"],
    "budget": {"evaluations": 150},
    "solutions": true
  })");
}

class StudySuiteTest : public test::StudyFolderTest {
 protected:
  StudySpec study_of(const json& j) const { return study_from_json(j, (dir_ / "study.json").string()); }
  std::string refusal(const json& j) const {
    return test::refusal_of([&] { study_of(j); });
  }
  std::string run(const StudySpec& study) const {
    run_into(study, "out");
    return (dir_ / "out").string();
  }
};

TEST_F(StudySuiteTest, ProblemsNameASuiteSubset) {
  const StudySpec s = study_of(suite_study());
  ASSERT_EQ(s.problems.size(), 6u);
  // In the suite's order, whatever the order of "families".
  EXPECT_EQ(s.problems[0].name, "random-5u-i0");
  EXPECT_EQ(s.problems[3].name, "circle-5u-i0");
  EXPECT_EQ(s.problems[5].instance, 2);
  EXPECT_EQ(s.problem_sets.at(0).suite, "deconflict-v1");
  // The study's scenarios are the suite's own.
  const auto cell = suite_instances("deconflict-v1", SuiteSubset{{"circle"}, {5}});
  EXPECT_EQ(scenario_to_json(*s.problems[4].scenario).dump(), scenario_to_json(suite_scenario(cell[1])).dump());

  json all = suite_study();
  all["problems"][0].erase("families");
  all["problems"][0].erase("uavs");
  EXPECT_EQ(study_of(all).problems.size(), 120u);

  json bad = suite_study();
  bad["problems"][0]["families"] = {"spiral"};
  EXPECT_THAT(refusal(bad), HasSubstr("problems[0]: suite deconflict-v1 has no family 'spiral'"));
  bad = suite_study();
  bad["problems"][0]["suite"] = "deconflict-v9";
  EXPECT_THAT(refusal(bad), HasSubstr("unknown suite 'deconflict-v9'"));
  bad = suite_study();
  bad["problems"][0]["count"] = 2;
  EXPECT_THAT(refusal(bad), HasSubstr("problems[0].count: unknown field"));
  bad = suite_study();
  bad["problems"][0]["family"] = "random";
  EXPECT_THAT(refusal(bad), HasSubstr("give one of \"family\", \"folder\" or \"suite\""));
}

TEST_F(StudySuiteTest, TheSearchProtocolRunsWithoutASeed) {
  const StudySpec s = study_of(suite_study());
  ASSERT_EQ(s.configs.size(), 2u);
  EXPECT_EQ(s.configs[0].label, "pso[swarm=10]");
  EXPECT_EQ(s.configs[0].protocol, Protocol::anytime);
  EXPECT_EQ(s.configs[0].options.seeder, "auto");
  EXPECT_EQ(s.configs[1].label, "pso[protocol=search,swarm=10]");
  EXPECT_EQ(s.configs[1].protocol, Protocol::search);
  EXPECT_EQ(s.configs[1].options.seeder, "identity");
  EXPECT_EQ(s.configs[1].options.decompose, "off");
  EXPECT_EQ(s.configs[0].options.decompose, "auto");

  // A label reads back as its configuration.
  json named = suite_study();
  named.erase("protocol");
  named["optimizers"] = {"ga[protocol=search]", "ga"};
  const StudySpec n = study_of(named);
  EXPECT_EQ(n.configs[0].protocol, Protocol::search);
  EXPECT_EQ(n.configs[1].protocol, Protocol::anytime);

  json bad = suite_study();
  bad["protocol"] = "lazy";
  EXPECT_THAT(refusal(bad), HasSubstr("protocol: protocol 'lazy' is neither"));
  bad = suite_study();
  bad["optimizers"][0]["seeder"] = "vertical";
  EXPECT_THAT(refusal(bad), HasSubstr("the search protocol runs without a seeder"));

  const std::string out = run(s);
  const Table runs = test::table_of(fs::path(out) / "runs.csv");
  const std::size_t config = runs.column("config"), origin = runs.column("seed_origin"),
                    seeds = runs.column("seed_cost");
  int search = 0;
  for (const auto& row : runs.rows) {
    const auto f = *csv::split(row);
    if (f[config] == "pso[protocol=search,swarm=10]") {
      ++search;
      EXPECT_EQ(f[origin], "");
      EXPECT_EQ(f[seeds], "");
    } else {
      EXPECT_NE(f[origin], "");
    }
  }
  EXPECT_EQ(search, 6);
}

TEST_F(StudySuiteTest, RefreshTakesOnlyCheckedImprovements) {
  const std::string out = run(study_of(suite_study()));
  BestTable table = empty_best_table("deconflict-v1");
  EXPECT_EQ(table.instances.size(), 120u);
  EXPECT_FALSE(table.instances.at("circle-5u-i0").cost);
  const std::string path = (dir_ / "best.json").string();
  const RefreshSummary first = refresh_best(table, out, path);
  EXPECT_EQ(first.considered, 6);
  EXPECT_EQ(first.improved.size(), 6u);
  EXPECT_EQ(first.solutions.size(), 6u);
  const BestKnown& b = table.instances.at("random-5u-i1");
  ASSERT_TRUE(b.cost);
  EXPECT_GT(*b.cost, b.lower_bound);
  EXPECT_EQ(b.study, "suite-tiny");
  EXPECT_EQ(b.budget, json({{"evaluations", 150}}));
  EXPECT_EQ(b.seed, 1);
  EXPECT_TRUE(b.protocol == "anytime" || b.protocol == "search");
  EXPECT_EQ(b.solution, "best/random-5u-i1.sol.json");
  // The study's effort on the instance: both protocols' runs, their CPU.
  ASSERT_EQ(b.effort.count("suite-tiny"), 1u);
  EXPECT_EQ(b.effort.at("suite-tiny").runs, 2);
  EXPECT_GT(b.effort.at("suite-tiny").cpu_s, 0.0);

  // Written beside the table, every entry holds against its file; the
  // file is a solution `evaluate` reads, costing the entry.
  write_best_table(table, path, first.solutions);
  EXPECT_TRUE(check_best_table(table, path).empty());
  const Scenario sc = suite_scenario(suite_instances("deconflict-v1", SuiteSubset{{"random"}, {5}})[1]);
  const json file = read_json_file((dir_ / b.solution).string());
  EXPECT_EQ(file["config"], b.config);
  EXPECT_NEAR(file["cost"].get<double>(), *b.cost, 1e-12 * *b.cost);
  EXPECT_TRUE(solution_problem(sc, solution_from_json(file, sc, "f"), *b.cost).empty());

  // Nothing to take twice; the table survives its JSON; a second reading
  // of the same study replaces its effort, it does not add to it.
  const RefreshSummary again = refresh_best(table, out, path);
  EXPECT_TRUE(again.improved.empty());
  EXPECT_TRUE(again.solutions.empty());
  EXPECT_EQ(table.instances.at("random-5u-i1").effort.at("suite-tiny").runs, 2);
  const BestTable back = best_table_from_json(best_table_to_json(table), "t");
  EXPECT_EQ(best_table_to_json(back), best_table_to_json(table));
}

// An entry without its file, or whose file no longer holds, fails the check;
// a run of the same cost gives an entry without a file its file.
TEST_F(StudySuiteTest, CheckRefusesAnEntryWithoutItsFileAndRefreshFillsIt) {
  const std::string out = run(study_of(suite_study()));
  const std::string path = (dir_ / "best.json").string();
  BestTable table = empty_best_table("deconflict-v1");
  const RefreshSummary first = refresh_best(table, out, path);
  write_best_table(table, path, first.solutions);

  BestTable bare = table;
  bare.instances.at("circle-5u-i2").solution.clear();
  const std::vector<std::string> missing = check_best_table(bare, path);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_THAT(missing[0], HasSubstr("circle-5u-i2: no solution file"));
  // Such a table is not written.
  const std::string before = test::slurp(path);
  EXPECT_THROW(write_best_table(bare, path, {}), InputError);
  EXPECT_EQ(test::slurp(path), before);
  const RefreshSummary filled = refresh_best(bare, out, path);
  EXPECT_TRUE(filled.improved.empty());
  ASSERT_EQ(filled.filled.size(), 1u);
  EXPECT_THAT(filled.filled[0], HasSubstr("circle-5u-i2"));
  EXPECT_EQ(bare.instances.at("circle-5u-i2").solution, "best/circle-5u-i2.sol.json");
  write_best_table(bare, path, filled.solutions);
  EXPECT_TRUE(check_best_table(bare, path).empty());

  // An entry claiming less than its plan costs, and a file whose plan was
  // replaced by the nominal one (every pair of the circle in conflict).
  BestTable cheaper = table;
  *cheaper.instances.at("random-5u-i0").cost -= 1e-6;
  const std::vector<std::string> cost = check_best_table(cheaper, path);
  ASSERT_EQ(cost.size(), 1u);
  EXPECT_THAT(cost[0], HasSubstr("random-5u-i0"));
  EXPECT_THAT(cost[0], HasSubstr("the solution costs"));
  const fs::path file = dir_ / table.instances.at("circle-5u-i0").solution;
  json sol = read_json_file(file.string());
  const Scenario sc = suite_scenario(suite_instances("deconflict-v1", SuiteSubset{{"circle"}, {5}}).front());
  for (std::size_t i = 0; i < sc.uavs.size(); ++i) {
    const Vec3 a = sc.uavs[i].waypoints.front(), z = sc.uavs[i].waypoints.back();
    sol["uavs"][i]["trajectory"] = {{sc.uavs[i].start_time, a.x(), a.y(), a.z()}, {sc.uavs[i].eta, z.x(), z.y(), z.z()}};
  }
  std::ofstream(file) << sol.dump();
  const std::vector<std::string> conflict = check_best_table(table, path);
  ASSERT_EQ(conflict.size(), 1u);
  EXPECT_THAT(conflict[0], HasSubstr("circle-5u-i0"));
  EXPECT_THAT(conflict[0], HasSubstr("conflict"));
}

// A run whose solution file has a conflict is refused, and nothing is taken.
TEST_F(StudySuiteTest, RefreshRefusesASolutionWithAConflict) {
  const std::string out = run(study_of(suite_study()));
  const Table runs = test::table_of(fs::path(out) / "runs.csv");
  // The cheapest run of circle-5u-i0 (the one the refresh would take): its
  // trajectories replaced by the nominal plan, where every pair conflicts.
  const std::size_t problem = runs.column("problem"), cost = runs.column("cost");
  long long cheapest = -1;
  double lowest = 1e300;
  for (std::size_t r = 0; r < runs.rows.size(); ++r) {
    const auto f = *csv::split(runs.rows[r]);
    if (f[problem] == "circle-5u-i0" && std::stod(f[cost]) < lowest) {
      lowest = std::stod(f[cost]);
      cheapest = runs.ids[r];
    }
  }
  ASSERT_GE(cheapest, 0);
  const fs::path path = fs::path(out) / "solutions" / (std::to_string(cheapest) + ".json");
  json sol = read_json_file(path.string());
  const Scenario sc = suite_scenario(suite_instances("deconflict-v1", SuiteSubset{{"circle"}, {5}}).front());
  for (std::size_t i = 0; i < sc.uavs.size(); ++i) {
    const UavSpec& u = sc.uavs[i];
    const Vec3 a = u.waypoints.front(), z = u.waypoints.back();
    sol["uavs"][i]["trajectory"] = {{u.start_time, a.x(), a.y(), a.z()}, {u.eta, z.x(), z.y(), z.z()}};
  }
  std::ofstream(path) << sol.dump();

  BestTable table = empty_best_table("deconflict-v1");
  const json before = best_table_to_json(table);
  try {
    refresh_best(table, out, (dir_ / "best.json").string());
    ADD_FAILURE() << "a solution with conflicts was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("circle-5u-i0"));
    EXPECT_THAT(e.what(), HasSubstr("conflict"));
  }
  EXPECT_EQ(best_table_to_json(table), before);
}

TEST_F(StudySuiteTest, RefreshRefusesACostRunsCsvDoesNotBackUp) {
  json j = suite_study();
  j["problems"][0]["families"] = {"random"};
  const std::string out = run(study_of(j));
  // Lower every cost in runs.csv by one: the solutions do not cost that.
  Table runs = test::table_of(fs::path(out) / "runs.csv");
  const std::size_t cost = runs.column("cost");
  std::string edited = csv::join([&] {
    std::vector<std::string> h;
    for (const auto& name : runs.header) h.push_back(csv::field(name));
    return h;
  }()) + "\n";
  for (const auto& row : runs.rows) {
    auto f = *csv::split(row);
    f[cost] = csv::number(std::stod(f[cost]) - 1.0);
    std::vector<std::string> quoted;
    for (const auto& x : f) quoted.push_back(csv::field(x));
    edited += csv::join(quoted) + "\n";
  }
  std::ofstream(fs::path(out) / "runs.csv", std::ios::binary) << edited;
  BestTable table = empty_best_table("deconflict-v1");
  EXPECT_THROW(refresh_best(table, out, (dir_ / "best.json").string()), InputError);
  EXPECT_FALSE(table.instances.at("random-5u-i0").cost);
}

TEST_F(StudySuiteTest, TableReaderRefusesInstancesOfNoSuite) {
  json t = best_table_to_json(empty_best_table("deconflict-v1"));
  t["instances"]["spiral-5u-i0"] = json::object();
  EXPECT_THROW(best_table_from_json(t, "t.json"), InputError);
}

}  // namespace

namespace {

const std::string kRepositoryTable = std::string(DECONFLICT_SOURCE_DIR) + "/bench/suite/deconflict-v1-best.json";

// Every entry of the repository's best-known table has its solution file,
// and the file holds: conflict-free by the exact detector and by the test
// of every pair, within bounds, costing the entry within 1e-9 relative.
// (tests/test_best_known.py checks the same files with code of its own.)
TEST_F(StudySuiteTest, RepositoryTableEntriesHoldAgainstTheirFiles) {
  const BestTable table = best_table_from_json(read_json_file(kRepositoryTable), kRepositoryTable);
  int entries = 0;
  for (const auto& [name, b] : table.instances) entries += b.cost ? 1 : 0;
  EXPECT_GE(entries, 117);
  const std::vector<std::string> problems = check_best_table(table, kRepositoryTable);
  for (const std::string& p : problems) ADD_FAILURE() << p;
}

// Entries of the repository's best-known table found under an evaluation
// budget are reproducible: the recorded configuration, budget and seed, run
// again on the suite's instance, give the recorded cost. A sample: the two
// smallest instances with such an entry, those without a Ceres polish first
// (the others take longer than a unit test should).
TEST_F(StudySuiteTest, BestKnownEntriesAreReproducible) {
  const std::string& path = kRepositoryTable;
  const BestTable table = best_table_from_json(read_json_file(path), path);
  std::vector<std::tuple<int, bool, std::string>> entries;
  for (const auto& [name, b] : table.instances)
    if (b.cost && b.budget.contains("evaluations") && !b.budget.contains("time"))
      entries.emplace_back(b.uavs, b.config.find("ceres") != std::string::npos, name);
  ASSERT_GE(entries.size(), 2u) << "the table has fewer than two entries";
  std::sort(entries.begin(), entries.end());
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string& name = std::get<2>(entries[k]);
    const BestKnown& b = table.instances.at(name);
    ASSERT_TRUE(b.budget.contains("evaluations") && !b.budget.contains("time")) << name << ": not reproducible";
    const SuiteInstance instance = [&] {
      for (const SuiteInstance& i : suite_instances("deconflict-v1"))
        if (i.name == name) return i;
      throw std::runtime_error("no instance " + name);
    }();
    json j = {{"name", "repro"},
              {"problems", {{{"suite", "deconflict-v1"}, {"families", {instance.family}}, {"uavs", {instance.uavs}}}}},
              {"optimizers", {b.config}},
              {"budget", b.budget},
              {"seed", b.seed}};
    const StudySpec s = study_of(j);
    fs::remove_all(dir_ / "out");
    const std::string out = run(s);
    const Table runs = test::table_of(fs::path(out) / "runs.csv");
    bool found = false;
    for (const auto& row : runs.rows) {
      const auto f = *csv::split(row);
      if (f[runs.column("problem")] != name) continue;
      found = true;
      EXPECT_NEAR(std::stod(f[runs.column("cost")]), *b.cost, 1e-9 * *b.cost) << name << " " << b.config;
    }
    EXPECT_TRUE(found) << name;
  }
}

}  // namespace

namespace {

test::Result cli(const fs::path& dir, const std::string& args) { return test::run_cli(dir, "", args); }

TEST_F(StudySuiteTest, CliWritesTheSameFilesTwiceAndRefusesBadNames) {
  for (const char* out : {"a", "b"}) {
    const test::Result ok = cli(dir_, "suite generate deconflict-v1 --family loops --family head-on --uavs 6 --uavs 10 --out '" +
                                 (dir_ / out).string() + "'");
    ASSERT_EQ(ok.status, 0) << ok.err;
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_ / "a")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"head-on-10u-i0.json", "head-on-10u-i1.json", "head-on-10u-i2.json",
                                             "head-on-6u-i0.json", "head-on-6u-i1.json", "head-on-6u-i2.json",
                                             "loops-10u-i0.json", "loops-10u-i1.json", "loops-10u-i2.json"}));
  for (const std::string& n : names) EXPECT_EQ(test::slurp(dir_ / "a" / n), test::slurp(dir_ / "b" / n)) << n;
  // The files are scenarios the reader accepts, named after the instance.
  EXPECT_EQ(read_scenario((dir_ / "a" / "loops-10u-i2.json").string()).name, "loops-10u-i2");

  const test::Result bad = cli(dir_, "suite generate deconflict-v1 --family spiral --out '" + (dir_ / "c").string() + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("no family 'spiral'"));
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(dir_ / "c"));

  const test::Result list = cli(dir_, "suite list --json");
  ASSERT_EQ(list.status, 0);
  EXPECT_EQ(json::parse(list.out)[0]["instances"].size(), 120u);
}

}  // namespace
