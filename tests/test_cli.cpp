// The command line as a user runs it: exit statuses of docs/FORMATS.md, one clear
// line on stderr for bad input with nothing written, and the files it writes.
#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include "cli_support.hpp"
#include "detectors/catalog.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/catalog.hpp"
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <utility>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using namespace deconflict::test;

TEST_F(Cli, DetectListsAllPairsOfAnEightUavCircle) {
  ASSERT_EQ(run("generate circle --uavs 8 --out '" + dir_.string() + "/sc'").status, 0);
  fs::path file;
  for (const auto& e : fs::directory_iterator(dir_ / "sc")) file = e.path();
  const Result r = run("detect '" + file.string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& c : j["conflicts"]) {
    EXPECT_LT(c["t_begin"].get<double>(), c["t_end"].get<double>());
    pairs.insert({c["a"].get<std::string>(), c["b"].get<std::string>()});
  }
  EXPECT_EQ(pairs.size(), 28u);
  const Result human = run("detect '" + file.string() + "'");
  EXPECT_THAT(human.out, HasSubstr("28 pairs"));
}

TEST_F(Cli, MissingFileIsExitTwoWithOneLine) {
  const Result r = run("detect '" + (dir_ / "nope.json").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_THAT(r.err, HasSubstr("nope.json"));
}

TEST_F(Cli, StudyReportWithAMissingBestKnownSourceIsExitTwo) {
  fs::create_directories(dir_ / "study");
  const Result r = run("study report '" + (dir_ / "study").string() + "' --best '" + (dir_ / "nope").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_THAT(r.err, HasSubstr("--best"));
  EXPECT_FALSE(fs::exists(dir_ / "study" / "report.md"));
}

// `study report` writes DIR/ioh-precision through `study ioh`: per run the
// gap to the problem's best known (here the study's cheapest feasible cost,
// smoke.json naming no suite), so each problem's best run ends at 0.
TEST_F(Cli, StudyReportWritesTheIohExportInRelativePrecision) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib, scipy, statsmodels' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no matplotlib, scipy or statsmodels for /usr/bin/python3";
  const std::string study = (dir_ / "smoke").string();
  ASSERT_EQ(run("study run '" + std::string(DECONFLICT_SOURCE_DIR) + "/examples/studies/smoke.json' --out '" + study +
                "' --quiet").status, 0);
  const Result r = run("study report '" + study + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path folder = dir_ / "smoke" / "ioh-precision" / "pso_swarm=10_";
  const auto meta = nlohmann::json::parse(std::ifstream(folder / "IOHprofiler_f1_random.json"));
  EXPECT_EQ(meta["algorithm"]["info"], "deconflict study, relative precision");
  EXPECT_EQ(meta["attributes"], nlohmann::json::parse(R"(["evaluations", "raw_y", "wall_s"])"));
  ASSERT_EQ(meta["scenarios"].size(), 1u);
  EXPECT_EQ(meta["scenarios"][0]["dimension"], 2);
  std::map<int, double> least;  // by instance: the lowest final gap of its runs
  for (const auto& run : meta["scenarios"][0]["runs"]) {
    const double y = run["best"]["y"].get<double>();
    EXPECT_GE(y, 0.0);
    const int instance = run["instance"].get<int>();
    least[instance] = least.contains(instance) ? std::min(least[instance], y) : y;
  }
  EXPECT_EQ(least.size(), 2u);
  for (const auto& [instance, y] : least) EXPECT_EQ(y, 0.0) << "instance " << instance;
  EXPECT_TRUE(fs::exists(dir_ / "smoke" / "ioh-precision" / "none" / "IOHprofiler_f1_random.json"));
  EXPECT_FALSE(fs::exists(dir_ / "smoke" / ".ioh-precision.tmp"));

  // `study ioh` itself: a file that is no best-known table is refused.
  std::ofstream(dir_ / "table.json") << "[1, 2]";
  const Result bad = run("study ioh '" + study + "' --best '" + (dir_ / "table.json").string() + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(lines(bad.err), 1);
  EXPECT_THAT(bad.err, HasSubstr("not a best-known table"));
}

TEST_F(Cli, UsageErrorsAreExitTwo) {
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
  EXPECT_EQ(run("solve").status, 2);
  EXPECT_EQ(run("solve '" + example("crossing-2.json") + "' --evaluations banana").status, 2);
  EXPECT_EQ(run("generate nosuchfamily --out '" + dir_.string() + "/x'").status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  EXPECT_EQ(run("--help").status, 0);
  EXPECT_EQ(run("solve --help").status, 0);
}

TEST_F(Cli, BadSetIsExitTwoAndWritesNothing) {
  const std::string out = (dir_ / "s.json").string();
  for (const std::string set : {"pso.nosuch=1", "pso.swarm=0", "pso.swarm=abc", "swarm=3", "ga.swarm=3",
                                "lns.inner=nosuch", "lns.inner=7", "lns.size=pso"}) {
    const Result r = run("solve '" + example("crossing-2.json") + "' --set " + set + " --out '" + out + "'");
    EXPECT_EQ(r.status, 2) << set;
    EXPECT_EQ(lines(r.err), 1) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
}

TEST_F(Cli, ANamedChoiceIsSetByName) {
  const std::string out = (dir_ / "s.json").string();
  const Result r = run("solve '" + example("star-4.json") + "' --optimizer lns --set lns.inner=pso --evaluations 2000 --out '" +
                       out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(slurp(out))["feasible"].get<bool>());
  const Result listed = run("list --json");
  ASSERT_EQ(listed.status, 0) << listed.err;
  const auto catalog = nlohmann::json::parse(listed.out);
  bool found = false;
  for (const auto& o : catalog["optimizers"])
    if (o["name"] == "lns")
      for (const auto& p : o["parameters"])
        if (p["name"] == "inner") {
          found = true;
          EXPECT_EQ(p["default_name"], "pso");
          EXPECT_EQ(p["choices"][1], "planner");
        }
  EXPECT_TRUE(found);
  EXPECT_THAT(run("list").out, HasSubstr("= pso      one of pso, planner, "));
}

TEST_F(Cli, SolveWritesAFeasibleOnTimeSolutionThatEvaluateAgreesWith) {
  const std::string out = (dir_ / "s.json").string();
  const Result r = run("solve '" + example("star-4.json") + "' --evaluations 4000 --seed 3 --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto sol = nlohmann::json::parse(slurp(out));
  EXPECT_TRUE(sol["feasible"].get<bool>());
  EXPECT_TRUE(sol["on_time"].get<bool>());
  EXPECT_EQ(sol["optimizer"], "auto");
  EXPECT_EQ(sol["uavs"].size(), 4u);
  EXPECT_FALSE(sol["trace"].empty());
  const Result e = run("evaluate '" + example("star-4.json") + "' '" + out + "' --json");
  ASSERT_EQ(e.status, 0) << e.err;
  const auto ev = nlohmann::json::parse(e.out);
  EXPECT_TRUE(ev["feasible"].get<bool>());
  EXPECT_NEAR(ev["cost"].get<double>(), sol["cost"].get<double>(), 1e-9);
  EXPECT_TRUE(ev["conflicts"].empty());
}

TEST_F(Cli, SolveWithOptimizerNoneKeepsTheSeed) {
  const std::string out = (dir_ / "s.json").string();
  const Result r = run("solve '" + example("crossing-2.json") + "' --optimizer none --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto sol = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(sol["optimizer"], "none");
  EXPECT_LE(sol["evaluations"].get<int>(), 5);  // one per seed of auto's five seeders, nothing more
  EXPECT_EQ(sol["improved_by"], sol["seed_origin"]);
}

TEST_F(Cli, CtrlCWritesTheBestSolutionSoFar) {
  const std::string out = (dir_ / "s.json").string();
  const std::string scenario = example("star-4.json");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::execl(DECONFLICT_CLI, DECONFLICT_CLI, "solve", scenario.c_str(), "--time", "60", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  ::usleep(700 * 1000);  // well into the optimisation, far from its 60 s budget
  ::kill(pid, SIGINT);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  const auto sol = nlohmann::json::parse(slurp(out));
  EXPECT_TRUE(sol["feasible"].get<bool>());
  EXPECT_LT(sol["wall_s"].get<double>(), 10.0);
}

// `list` output parsed: section title -> its components' lines (a name and
// its doc at indent 2, each parameter's name and default at indent 6).
struct ListedComponent {
  std::string name;
  std::string doc;
  std::vector<std::pair<std::string, std::string>> params;  // name, default as printed
};

std::vector<std::pair<std::string, std::vector<ListedComponent>>> parse_list(const std::string& out) {
  std::vector<std::pair<std::string, std::vector<ListedComponent>>> sections;
  std::istringstream lines(out);
  std::string line;
  const auto word_and_rest = [](const std::string& text) {
    const std::size_t end = text.find(' ');
    const std::size_t rest = text.find_first_not_of(' ', end);
    return std::pair{text.substr(0, end), rest == std::string::npos ? "" : text.substr(rest)};
  };
  while (std::getline(lines, line)) {
    if (line.empty() || line.starts_with("Set a parameter")) continue;
    if (line[0] != ' ') {
      sections.push_back({line, {}});
    } else if (line.starts_with("      ") && !sections.empty() && !sections.back().second.empty()) {
      const auto [name, rest] = word_and_rest(line.substr(6));
      const auto [equals, after] = word_and_rest(rest);
      EXPECT_EQ(equals, "=") << line;
      sections.back().second.back().params.push_back({name, word_and_rest(after).first});
    } else if (!sections.empty()) {
      EXPECT_TRUE(line.starts_with("  ") && line[2] != ' ') << line;
      const auto [name, doc] = word_and_rest(line.substr(2));
      sections.back().second.push_back({name, doc, {}});
    }
  }
  return sections;
}

TEST_F(Cli, ListShowsEveryKindOfComponent) {
  const Result r = run("list");
  ASSERT_EQ(r.status, 0);
  const std::vector<std::pair<std::string, std::vector<deconflict::ComponentInfo>>> expected = {
      {"optimizers (solve --optimizer):", deconflict::optimizer_catalog()},
      {"seeders (solve --seeder):", deconflict::seeder_catalog()},
      {"encodings (solve --encoding):", deconflict::encoding_catalog()},
      {"detectors (--detector):", deconflict::detector_catalog()},
      {"scenario families (generate FAMILY, parameters with --set or --uavs/--size/--seed):",
       deconflict::family_catalog()},
  };
  const auto sections = parse_list(r.out);
  ASSERT_EQ(sections.size(), expected.size()) << r.out;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const auto& [title, listed] = sections[k];
    EXPECT_EQ(title, expected[k].first);
    ASSERT_EQ(listed.size(), expected[k].second.size()) << title;
    for (std::size_t c = 0; c < listed.size(); ++c) {
      const deconflict::ComponentInfo& info = expected[k].second[c];
      EXPECT_EQ(listed[c].name, info.name) << title;
      EXPECT_EQ(listed[c].doc, info.doc) << info.name;
      ASSERT_EQ(listed[c].params.size(), info.params.size()) << info.name;
      for (std::size_t p = 0; p < info.params.size(); ++p) {
        EXPECT_EQ(listed[c].params[p].first, info.params[p].name) << info.name;
        EXPECT_EQ(listed[c].params[p].second, deconflict::param_text(info.params[p], info.params[p].default_value))
            << info.name;
      }
    }
  }
  // The components users ask for by name are there, each once.
  std::multiset<std::string> names;
  for (const auto& [title, listed] : sections)
    for (const ListedComponent& c : listed) names.insert(title.substr(0, title.find(' ')) + "/" + c.name);
  for (const char* name : {"optimizers/pso", "optimizers/none", "optimizers/ga", "optimizers/chain",
                           "seeders/auto", "seeders/priority", "encodings/waypoint-speed", "encodings/speed-only",
                           "detectors/exact", "detectors/sampled", "scenario/random", "scenario/circle"})
    EXPECT_EQ(names.count(name), 1u) << name;
}

TEST_F(Cli, EvaluateOfTheNominalConflictIsInfeasible) {
  // A hand-written solution: the nominal plan of crossing-2, which conflicts at the centre.
  const std::string sol = (dir_ / "nominal.json").string();
  std::ofstream(sol) << R"({"uavs": [{"id": "UAV0", "trajectory": [[0, 1, 5, 1.5], [8, 9, 5, 1.5]]},
                                     {"id": "UAV1", "trajectory": [[0, 5, 1, 1.5], [8, 5, 9, 1.5]]}]})";
  const Result r = run("evaluate '" + example("crossing-2.json") + "' '" + sol + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_TRUE(j["on_time"].get<bool>());
  ASSERT_EQ(j["conflicts"].size(), 1u);
  // Both at (5, 5) at t = 4 at 1 m/s on perpendicular tracks: |dx| < 1 and |dy| < 1 for t in (3, 5).
  EXPECT_NEAR(j["conflicts"][0]["t_begin"].get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(j["conflicts"][0]["t_end"].get<double>(), 5.0, 1e-12);
  EXPECT_NEAR(j["cost_breakdown"]["length"].get<double>(), 16.0, 1e-12);
}

// list --json: the whole catalogue as data, every registered optimizer in
// the registry's order, each parameter with its default, range and kind.
TEST_F(Cli, ListJsonIsTheCatalogueAsData) {
  const Result r = run("list --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  const auto j = nlohmann::json::parse(r.out);
  for (const char* kind : {"optimizers", "seeders", "encodings", "detectors", "families"})
    EXPECT_FALSE(j.at(kind).empty()) << kind;
  std::vector<std::string> listed, registered;
  for (const auto& o : j["optimizers"]) listed.push_back(o["name"]);
  for (const deconflict::OptimizerEntry& e : deconflict::optimizer_registry()) registered.push_back(e.info.name);
  EXPECT_EQ(listed, registered);
  EXPECT_EQ(j["seeders"].size(), deconflict::seeder_catalog().size());
  EXPECT_EQ(j["chain"]["parameters"][0]["name"], "share");
  const auto pso = std::find_if(j["optimizers"].begin(), j["optimizers"].end(),
                                [](const nlohmann::json& o) { return o["name"] == "pso"; });
  ASSERT_NE(pso, j["optimizers"].end());
  EXPECT_FALSE((*pso)["doc"].get<std::string>().empty());
  bool swarm = false;
  for (const auto& p : (*pso)["parameters"]) {
    EXPECT_LE(p["min"].get<double>(), p["default"].get<double>()) << p;
    EXPECT_LE(p["default"].get<double>(), p["max"].get<double>()) << p;
    if (p["name"] == "swarm") {
      swarm = true;
      EXPECT_TRUE(p["integer"].get<bool>());
      EXPECT_TRUE(p["default"].is_number_integer());
    }
  }
  EXPECT_TRUE(swarm);
}

// solve --json: the summary as one JSON object, the only thing on stdout.
TEST_F(Cli, SolveJsonPrintsTheSummaryAsOneObject) {
  const std::string out = (dir_ / "s.json").string();
  const Result r = run("solve '" + example("star-4.json") + "' --evaluations 600 --seed 2 --json --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto sol = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["cost"].get<double>(), sol["cost"].get<double>());
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_TRUE(j["on_time"].get<bool>());
  EXPECT_EQ(j["evaluations"].get<long long>(), 600);
  EXPECT_GT(j["wall_s"].get<double>(), 0.0);
  EXPECT_GE(j["seed_cost"].get<double>(), j["cost"].get<double>());
  EXPECT_EQ(j["optimizer"], "auto");
  EXPECT_EQ(j["out"], out);
}

// A chain's stages in the summary, the solution file and the summary line;
// one optimizer has none.
TEST_F(Cli, SolveReportsWhatEachStageOfAChainUsed) {
  const std::string out = (dir_ / "s.json").string();
  const Result r = run("solve '" + example("star-4.json") + "' --optimizer pso+ceres --evaluations 600 --json --out '" +
                       out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto sol = nlohmann::json::parse(slurp(out));
  ASSERT_GE(j["stages"].size(), 2u) << r.out;
  EXPECT_EQ(sol["stages"], j["stages"]);
  EXPECT_EQ(j["stages"][0]["name"], "pso");
  EXPECT_EQ(j["stages"][1]["name"], "ceres");
  long long evaluations = 0;
  for (const auto& stage : j["stages"]) {
    evaluations += stage["evaluations"].get<long long>();
    EXPECT_GE(stage["wall_s"].get<double>(), 0.0);
    EXPECT_GE(stage["iterations"].get<long long>(), 0);
  }
  EXPECT_LE(evaluations, j["evaluations"].get<long long>());        // seeds aside
  EXPECT_GE(evaluations, j["evaluations"].get<long long>() - 10);  // a handful of seeds
  EXPECT_NEAR(j["stages"].back()["best_cost"].get<double>(), j["cost"].get<double>(), 1e-9);
  const Result text = run("solve '" + example("star-4.json") + "' --optimizer pso+ceres --evaluations 600 --out '" + out + "'");
  EXPECT_THAT(text.out + text.err, HasSubstr("  stage   ceres  "));
  const Result one = run("solve '" + example("star-4.json") + "' --optimizer pso --evaluations 600 --json --out '" +
                         out + "'");
  EXPECT_FALSE(nlohmann::json::parse(one.out).contains("stages"));
  EXPECT_FALSE(nlohmann::json::parse(slurp(out)).contains("stages"));
  // The default pipeline on a small problem: lns, then CMA-ES on the whole plan.
  const Result auto_run = run("solve '" + example("star-4.json") + "' --evaluations 600 --json --out '" + out + "'");
  const auto stages = nlohmann::json::parse(auto_run.out)["stages"];
  ASSERT_GE(stages.size(), 2u) << auto_run.out;
  EXPECT_EQ(stages[0]["name"], "lns");
  EXPECT_EQ(stages[1]["name"], "pagmo:cmaes");
}

// "auto" names the default seeder and the default optimizer: `--set auto.NAME`
// reaches whichever declares NAME, and a name neither declares is refused.
TEST_F(Cli, SetAutoReachesTheSeederOrTheOptimizerThatDeclaresTheName) {
  const std::string out = (dir_ / "s.json").string();
  const std::string solve = "solve '" + example("star-4.json") + "' --evaluations 600 --json --out '" + out + "'";
  const Result above = run(solve + " --set auto.whole_variables=3");
  const Result lns = run(solve + " --optimizer lns");
  ASSERT_EQ(above.status, 0) << above.err;
  ASSERT_EQ(lns.status, 0) << lns.err;
  EXPECT_FALSE(nlohmann::json::parse(above.out).contains("stages")) << above.out;
  EXPECT_EQ(nlohmann::json::parse(above.out)["cost"], nlohmann::json::parse(lns.out)["cost"]);
  const Result both = run(solve + " --set auto.whole_variables=3 --set auto.max_repairs=2");
  EXPECT_EQ(both.status, 0) << both.err;
  const Result neither = run(solve + " --set auto.nonsense=1");
  EXPECT_EQ(neither.status, 2);
  EXPECT_EQ(lines(neither.err), 1) << neither.err;
  EXPECT_THAT(neither.err, HasSubstr("nonsense"));
}

// --out -: the solution is all of stdout; the summary goes to stderr.
TEST_F(Cli, OutDashWritesOnlyTheSolutionToStdout) {
  const Result r = run("solve '" + example("crossing-2.json") + "' --evaluations 300 --out -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto sol = nlohmann::json::parse(r.out);
  EXPECT_EQ(sol["uavs"].size(), 2u);
  EXPECT_TRUE(sol["feasible"].get<bool>());
  EXPECT_THAT(r.err, HasSubstr("standard output"));
  EXPECT_FALSE(fs::exists(fs::current_path() / "-"));
  const Result quiet = run("solve '" + example("crossing-2.json") + "' --evaluations 300 --out - --quiet");
  const auto again = nlohmann::json::parse(quiet.out);  // the same seed: the same plan
  EXPECT_EQ(again["uavs"], sol["uavs"]);
  EXPECT_EQ(again["cost"], sol["cost"]);
  EXPECT_TRUE(quiet.err.empty());
  const Result both = run("solve '" + example("crossing-2.json") + "' --out - --json");
  EXPECT_EQ(both.status, 2);
  EXPECT_EQ(lines(both.err), 1);
  EXPECT_TRUE(both.out.empty());
}

// A plugin (examples/external/plugin.cpp) adds "compass": listed, solved
// with by name and in a chain, run in a study, from DECONFLICT_PLUGINS or --plugin.
TEST_F(Cli, PluginsAddOptimizersEverywhere) {
  const std::string plugin = DECONFLICT_TEST_PLUGIN;
  const Result list = run_with("DECONFLICT_PLUGINS='" + plugin + "'", "list --json");
  ASSERT_EQ(list.status, 0) << list.err;
  const auto j = nlohmann::json::parse(list.out);
  EXPECT_EQ(j["optimizers"].back()["name"], "compass");
  EXPECT_EQ(j["optimizers"].back()["parameters"].size(), 2u);
  EXPECT_THAT(run("list --plugin '" + plugin + "'").out, HasSubstr("compass search"));
  const Result solve = run("--plugin '" + plugin + "' solve '" + example("star-4.json") +
                           "' --optimizer compass+ceres --evaluations 400 --json --out '" + (dir_ / "s.json").string() + "'");
  ASSERT_EQ(solve.status, 0) << solve.err;
  EXPECT_EQ(nlohmann::json::parse(solve.out)["optimizer"], "compass+ceres");
  const fs::path study = dir_ / "study.json";
  std::ofstream(study) << R"({"name": "plugged", "problems": [{"family": "random", "uavs": 3, "count": 2, "seed": 1}],
                              "optimizers": ["compass", "compass[step=0.2]"], "budget": {"evaluations": 200}})";
  const Result ran = run_with("DECONFLICT_PLUGINS='" + plugin + "'",
                              "study run '" + study.string() + "' --out '" + (dir_ / "out").string() + "' --quiet");
  ASSERT_EQ(ran.status, 0) << ran.err;
  EXPECT_EQ(lines(slurp(dir_ / "out/runs.csv")), 1 + 4);
  EXPECT_EQ(run("study run '" + study.string() + "' --out '" + (dir_ / "out2").string() + "'").status, 2);
  // Loading the same file twice registers it once.
  EXPECT_EQ(run_with("DECONFLICT_PLUGINS='" + plugin + ":" + plugin + "'", "--plugin '" + plugin + "' list").status, 0);
}

// The plugin's optimizer is lns's repair operator, from --set and in a
// study's label; without the plugin the name is refused with the known ones.
TEST_F(Cli, APluginOptimizerRepairsInsideLns) {
  const std::string plugin = DECONFLICT_TEST_PLUGIN;
  const Result listed = run("--plugin '" + plugin + "' list");
  EXPECT_THAT(listed.out, HasSubstr(", compass"));
  ASSERT_EQ(run("generate crossing --uavs 12 --size 20 --out '" + dir_.string() + "'").status, 0);
  const fs::path generated = dir_ / "crossing-12u-s1-000.json";
  const std::string args = " solve '" + generated.string() +
                           "' --optimizer lns --set lns.inner=compass --set lns.inner_evaluations=40 --evaluations 1500 "
                           "--json --out '" + (dir_ / "lns.json").string() + "'";
  const Result solved = run("--plugin '" + plugin + "'" + args);
  ASSERT_EQ(solved.status, 0) << solved.err;
  const auto j = nlohmann::json::parse(solved.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_LE(j["evaluations"].get<long long>(), 1500);
  const Result unknown = run(args);
  EXPECT_EQ(unknown.status, 2);
  EXPECT_THAT(unknown.err, HasSubstr("'compass'"));
  EXPECT_THAT(unknown.err, HasSubstr("known: pso, planner,"));
  const fs::path study = dir_ / "inner.json";
  std::ofstream(study) << R"({"name": "inner", "problems": [{"family": "crossing", "uavs": 12, "count": 1, "size": 20}],
                              "optimizers": ["lns[inner=compass]", "lns[inner=planner]"], "budget": {"evaluations": 600}})";
  const Result ran = run("--plugin '" + plugin + "' study run '" + study.string() + "' --out '" +
                         (dir_ / "inner-out").string() + "' --quiet");
  ASSERT_EQ(ran.status, 0) << ran.err;
  EXPECT_THAT(slurp(dir_ / "inner-out/runs.csv"), HasSubstr("lns[inner=compass]"));
}

TEST_F(Cli, BadPluginsAreOneLineAndExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(dir_ / "nosuch.so").string(), "no such file"},
      {"/etc/hostname", "cannot load"},
      {DECONFLICT_PAGMO_MODULE, "deconflict_register"},  // a shared library, but no plugin
  };
  for (const auto& [file, why] : cases) {
    const Result r = run("--plugin '" + file + "' list");
    EXPECT_EQ(r.status, 2) << file;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(why));
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(run_with("DECONFLICT_PLUGINS='" + file + "'", "list").status, 2);
  }
}

// pagmo's adapter is a module loaded only for a pagmo:* optimizer: the
// program does not link libpagmo, and without the module everything else works.
TEST_F(Cli, PagmoIsLoadedOnlyForItsOptimizers) {
  EXPECT_THAT(run_with("LD_TRACE_LOADED_OBJECTS=1", "").out, Not(HasSubstr("libpagmo")));
  const std::string missing = "DECONFLICT_MODULE_DIR='" + (dir_ / "none").string() + "'";
  const std::string out = " --out '" + (dir_ / "s.json").string() + "'";
  EXPECT_THAT(run_with(missing, "list").out, HasSubstr("pagmo:cmaes"));
  EXPECT_EQ(run_with(missing, "solve '" + example("crossing-2.json") + "' --optimizer none" + out).status, 0);
  const Result r = run_with(missing, "solve '" + example("crossing-2.json") + "' --optimizer pagmo:de" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("deconflict_pagmo.so"));
  const Result found = run("solve '" + example("crossing-2.json") + "' --optimizer pagmo:de --evaluations 200 --json" + out);
  ASSERT_EQ(found.status, 0) << found.err;
  EXPECT_EQ(nlohmann::json::parse(found.out)["evaluations"].get<long long>(), 200);
}

// The shared objects a run initialised, from the dynamic loader's log
// (LD_DEBUG=libs on stderr): one "calling init: FILE" line each.
std::string initialised_objects(const std::string& err) {
  std::string files;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (const std::size_t at = line.find("calling init: "); at != std::string::npos) files += line.substr(at + 14) + "\n";
  return files;
}

// Ceres, NLopt, pagmo and MPI are modules: a run loads each outside library
// only when it uses it, and `list` shows their optimizers without loading any.
TEST_F(Cli, OutsideLibrariesAreLoadedOnlyWhenUsed) {
  const std::string solve = "solve '" + example("crossing-2.json") + "' --out '" + (dir_ / "s.json").string() + "' ";
  // Debian's CMake package of Ceres links libceres.a: its dependencies show it.
  const std::vector<std::string> heavy = {"deconflict_", "libcholmod", "libglog",     "liblapack",
                                          "libnlopt",    "libpagmo",   "libmpi",      "libopen-pal"};
  const auto loaded = [&](const std::string& args) {
    const Result r = run_with("LD_DEBUG=libs", args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err.substr(0, 2000);
    const std::string files = initialised_objects(r.err);
    EXPECT_THAT(files, HasSubstr("libc.so")) << "no loader log for " << args;
    return files;
  };
  for (const std::string& args :
       {solve + "--optimizer none", std::string("list --json"),
        "study run '" + std::string(DECONFLICT_SOURCE_DIR) + "/examples/studies/smoke.json' --jobs 1 --quiet --out '" +
            (dir_ / "study").string() + "'"}) {
    const std::string files = loaded(args);
    for (const std::string& lib : heavy) EXPECT_THAT(files, Not(HasSubstr(lib))) << args;
  }
  const std::string ceres = loaded(solve + "--optimizer pso+ceres --evaluations 300");
  EXPECT_THAT(ceres, HasSubstr("deconflict_ceres.so"));
  EXPECT_THAT(ceres, HasSubstr("libcholmod"));
  EXPECT_THAT(ceres, Not(HasSubstr("libnlopt")));
  const std::string nlopt = loaded(solve + "--optimizer nlopt:LN_COBYLA --evaluations 300");
  EXPECT_THAT(nlopt, HasSubstr("deconflict_nlopt.so"));
  EXPECT_THAT(nlopt, HasSubstr("libnlopt"));
  EXPECT_THAT(nlopt, Not(HasSubstr("libcholmod")));
}

// The program loads TBB at its first parallel call (apps/tbb_on_demand.cpp):
// a small solve never loads it, a study on two workers does and completes.
TEST_F(Cli, TbbIsLoadedOnlyForParallelWork) {
  const Result small = run_with("LD_DEBUG=libs", "solve '" + example("crossing-2.json") + "' --optimizer none --out '" +
                                                     (dir_ / "s.json").string() + "'");
  ASSERT_EQ(small.status, 0) << small.err.substr(0, 2000);
  EXPECT_THAT(initialised_objects(small.err), HasSubstr("libc.so"));
  EXPECT_THAT(initialised_objects(small.err), Not(HasSubstr("libtbb")));
  const Result study = run_with("LD_DEBUG=libs", "study run '" + std::string(DECONFLICT_SOURCE_DIR) +
                                                     "/examples/studies/smoke.json' --jobs 2 --quiet --out '" +
                                                     (dir_ / "study").string() + "'");
  ASSERT_EQ(study.status, 0) << study.err.substr(0, 2000);
  EXPECT_THAT(initialised_objects(study.err), HasSubstr("libtbb"));
  EXPECT_TRUE(fs::exists(dir_ / "study" / "runs.csv"));
}

// Without its module a stage is refused in one line, before any work; the
// rest of the program works, and `list` still shows the stage and its parameters.
TEST_F(Cli, AMissingModuleIsOneLineAndExitTwo) {
  const std::string missing = "DECONFLICT_MODULE_DIR='" + (dir_ / "none").string() + "'";
  const std::string out = (dir_ / "s.json").string();
  const Result list = run_with(missing, "list --json");
  ASSERT_EQ(list.status, 0) << list.err;
  const nlohmann::json optimizers = nlohmann::json::parse(list.out)["optimizers"];
  for (const std::string name : {"ceres", "nlopt:LN_COBYLA"}) {
    const auto listed = std::find_if(optimizers.begin(), optimizers.end(),
                                     [&](const nlohmann::json& o) { return o["name"] == name; });
    ASSERT_NE(listed, optimizers.end()) << name;
    EXPECT_FALSE((*listed)["parameters"].empty()) << name;
  }
  for (const auto& [optimizer, module] : std::vector<std::pair<std::string, std::string>>{
           {"pso+ceres", "deconflict_ceres.so"}, {"nlopt:LN_SBPLX", "deconflict_nlopt.so"}}) {
    const Result r = run_with(missing, "solve '" + example("crossing-2.json") + "' --optimizer " + optimizer +
                                           " --out '" + out + "'");
    EXPECT_EQ(r.status, 2) << optimizer;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(module));
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(fs::exists(out)) << "a solution written with the module missing";
  }
}

}  // namespace
