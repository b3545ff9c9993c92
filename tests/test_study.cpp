// Studies end to end: the study file's checks and its unrolled runs, the
// result files, resuming after a kill, shards merging to the whole run, and
// the CLI's exit statuses.
#include "core/error.hpp"
#include "solver/summary.hpp"
#include "study/csv.hpp"
#include "study/execution.hpp"
#include "study/report.hpp"
#include "study/rows.hpp"
#include "study/spec.hpp"
#include "tests/study_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace deconflict;
using nlohmann::json;
using ::testing::HasSubstr;
using test::expect_same_rows;
using test::slurp;
using test::table_of;

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto k = text.find(what); k != std::string::npos; k = text.find(what, k + 1)) ++n;
  return n;
}

// 2 UAV counts x 2 scenarios = 4 problems; 2 configurations; 2 repetitions:
// 4 * 2 * 2 = 16 runs of at most 200 evaluations each.
json tiny_study() {
  return json::parse(R"({
    "name": "tiny",
    "problems": [{"family": "random", "uavs": [2, 3], "count": 2, "seed": 3}],
    "optimizers": [{"name": "pso", "params": {"swarm": 10}}, "none"],
    "budget": {"evaluations": 200},
    "repetitions": 2,
    "checkpoints": {"evaluations": [50, 200]}
  })");
}

class StudyTest : public test::StudyFolderTest {
 protected:
  // Writes j as a study file and reads it back as the CLI would.
  StudySpec study_of(const json& j, const std::string& file = "study.json") const {
    spit(dir_ / file, j.dump(2));
    return read_study((dir_ / file).string());
  }
  StudyRunSummary run(const StudySpec& study, const std::string& out, Shard shard = {},
                      std::function<bool()> stop = nullptr) const {
    return run_into(study, out, shard, std::move(stop));
  }
  std::string refusal(const json& j) const {
    return test::refusal_of([&] { study_of(j, "bad.json"); });
  }
};

// --- the study file ---------------------------------------------------------

TEST_F(StudyTest, ListsSweepEveryCombinationInAFixedOrder) {
  json j = tiny_study();
  j["optimizers"] = json::parse(R"([{"name": "pso", "params": {"phi_g": [0.5, 0.9], "swarm": [10, 20]}},
                                    "pso[phi_p=0.2]", {"name": "none", "encoding": "speed-only"}])");
  const StudySpec s = study_of(j);
  std::vector<std::string> labels;
  for (const StudyConfig& c : s.configs) labels.push_back(c.label);
  // 2 x 2 sweep, first key outermost, then the two single configurations.
  EXPECT_EQ(labels, (std::vector<std::string>{"pso[phi_g=0.5,swarm=10]", "pso[phi_g=0.5,swarm=20]",
                                              "pso[phi_g=0.9,swarm=10]", "pso[phi_g=0.9,swarm=20]",
                                              "pso[phi_p=0.2]", "none[encoding=speed-only]"}));
  EXPECT_EQ(s.configs[2].options.params.at("pso").at("phi_g"), 0.9);
  EXPECT_EQ(s.configs[2].options.params.at("pso").at("swarm"), 10);
  EXPECT_EQ(s.configs[4].options.params.at("pso").at("phi_p"), 0.2);
  EXPECT_EQ(s.configs[5].options.encoding, "speed-only");

  ASSERT_EQ(s.problems.size(), 4u);
  EXPECT_EQ(s.problems[0].uavs, 2);
  EXPECT_EQ(s.problems[3].uavs, 3);
  EXPECT_EQ(s.problems[3].instance, 1);
  // 4 problems x 6 configurations x 2 repetitions.
  const StudyPlan plan = plan_study(s);
  EXPECT_EQ(plan.total(), 48);
  // Run 19 = problem 19 / 12 = 1, then (19 % 12) / 2 = configuration 3, repetition 1 (seed 1 + 1).
  const PlannedRun r = plan.run(19);
  EXPECT_EQ(r.problem, &plan.spec().problems[1]);
  EXPECT_EQ(r.config, &plan.spec().configs[3]);
  EXPECT_EQ(r.repetition, 1);
  EXPECT_EQ(r.seed, 2u);
}

// A shard's runs are every N-th id from K - 1, each carrying the options it
// is solved with: the configuration's, the study's budget, its repetition's
// seed, one core.
TEST_F(StudyTest, APlanListsItsShardsRunsWithTheOptionsEachIsSolvedWith) {
  const StudySpec s = study_of(tiny_study());  // 4 problems x 2 configurations x 2 repetitions
  EXPECT_EQ(plan_study(s).size(), 16);
  const StudyPlan plan = plan_study(s, Shard{2, 3});
  EXPECT_EQ(plan.total(), 16);
  std::vector<long long> ids;
  for (long long k = 0; k < plan.size(); ++k) ids.push_back(plan.id(k));
  EXPECT_EQ(ids, (std::vector<long long>{1, 4, 7, 10, 13}));
  for (long long id = 0; id <= 16; ++id) EXPECT_EQ(plan.holds(id), id < 16 && id % 3 == 1) << id;

  // Run 13: problem 13 / 4 = 3, configuration (13 % 4) / 2 = 0, repetition 1.
  const PlannedRun run = plan.run(13);
  EXPECT_EQ(run.problem->name, s.problems[3].name);
  EXPECT_EQ(run.set, &plan.spec().problem_sets[0]);
  EXPECT_EQ(run.config->label, "pso[swarm=10]");
  EXPECT_EQ(run.repetition, 1);
  const SolveOptions o = run.solve_options();
  EXPECT_EQ(o.optimizer, "pso");
  EXPECT_EQ(o.params.at("pso").at("swarm"), 10);
  EXPECT_EQ(o.budget.evaluations.value_or(0), 200);
  EXPECT_EQ(o.seed, 2u);
  EXPECT_FALSE(o.parallel);

  EXPECT_EQ(plan_study(s, Shard{16, 20}).size(), 1);
  EXPECT_EQ(plan_study(s, Shard{17, 20}).size(), 0);
  EXPECT_THROW(plan_study(s, Shard{4, 3}), InputError);
}

TEST_F(StudyTest, ALabelNamesAnEntryAndItsSweepAlone) {
  json j = tiny_study();
  j["optimizers"] = json::parse(R"([{"name": "pso", "label": "mine", "seeder": "two-velocity",
                                     "params": {"phi_g": [0.5, 0.9], "swarm": 10}}])");
  const StudySpec s = study_of(j);
  ASSERT_EQ(s.configs.size(), 2u);
  EXPECT_EQ(s.configs[0].label, "mine[phi_g=0.5]");  // swarm and the seeder are fixed: not in the label
  EXPECT_EQ(s.configs[1].label, "mine[phi_g=0.9]");
  EXPECT_EQ(s.configs[1].options.seeder, "two-velocity");
  EXPECT_EQ(s.configs[1].options.params.at("pso").at("swarm"), 10);
}

TEST_F(StudyTest, EveryPartRunsTheNamedOptimizerUnlessTheEntryAsksForLns) {
  json j = tiny_study();
  j["optimizers"] = json::parse(R"(["pso", "pso[lns_parts=16]", {"name": "ga", "lns_parts": 8}])");
  const StudySpec s = study_of(j);
  ASSERT_EQ(s.configs.size(), 3u);
  EXPECT_EQ(s.configs[0].options.lns_parts_from, 0);  // the solver's own default would send big parts to lns
  EXPECT_EQ(s.configs[1].label, "pso[lns_parts=16]");
  EXPECT_EQ(s.configs[1].options.lns_parts_from, 16);
  EXPECT_EQ(s.configs[2].label, "ga[lns_parts=8]");
  EXPECT_EQ(s.configs[2].options.lns_parts_from, 8);
  for (const json& bad : {json(1.5), json(-1), json("16")}) {
    json k = tiny_study();
    k["optimizers"] = json::array({{{"name", "pso"}, {"lns_parts", bad}}});
    EXPECT_THAT(refusal(k), HasSubstr("optimizers[0].lns_parts")) << bad.dump();
  }
  json twice = tiny_study();
  twice["optimizers"] = json::parse(R"(["pso[lns_parts=0]", "pso"])");
  EXPECT_THAT(refusal(twice), HasSubstr("runs the same as"));
}

TEST_F(StudyTest, AnEntryMayResolveTheWholePlanAtOnce) {
  json j = tiny_study();
  j["optimizers"] = json::parse(R"(["pso", "pso[decompose=off]", {"name": "ga", "decompose": "on"}])");
  const StudySpec s = study_of(j);
  ASSERT_EQ(s.configs.size(), 3u);
  EXPECT_EQ(s.configs[0].options.decompose, "auto");
  EXPECT_EQ(s.configs[1].label, "pso[decompose=off]");
  EXPECT_EQ(s.configs[1].options.decompose, "off");
  EXPECT_EQ(s.configs[2].options.decompose, "on");
  json bad = tiny_study();
  bad["optimizers"] = json::parse(R"(["pso[decompose=sometimes]"])");
  EXPECT_THAT(refusal(bad), HasSubstr("decompose must be auto, on or off"));
  json search = tiny_study();
  search["optimizers"] = json::parse(R"(["pso[protocol=search,decompose=on]"])");
  EXPECT_THAT(refusal(search), HasSubstr("the search protocol runs the whole plan at once"));
}

TEST_F(StudyTest, ANamedChoiceIsGivenAndLabelledByName) {
  json j = tiny_study();
  j["optimizers"] = json::parse(R"(["lns[inner=pso]", {"name": "lns", "params": {"inner": ["planner", "ga"]}},
                                     "lns[lns.inner=1,size=8]"])");
  const StudySpec s = study_of(j);
  ASSERT_EQ(s.configs.size(), 4u);
  EXPECT_EQ(s.configs[0].label, "lns[inner=pso]");
  EXPECT_EQ(s.configs[0].options.params.at("lns").at("inner"), 0);  // its index among LnsParams::inner_choices()
  EXPECT_EQ(s.configs[1].label, "lns[inner=planner]");
  EXPECT_EQ(s.configs[2].label, "lns[inner=ga]");
  EXPECT_EQ(s.configs[3].label, "lns[lns.inner=planner,size=8]");
  for (const char* bad : {R"(["lns[inner=nosuch]"])", R"(["pso[swarm=many]"])", R"(["lns[inner=9999]"])"}) {
    json k = tiny_study();
    k["optimizers"] = json::parse(bad);
    EXPECT_THAT(refusal(k), HasSubstr("optimizers[0]")) << bad;
  }
  json k = tiny_study();
  k["optimizers"] = json::parse(R"(["lns[inner=nosuch]"])");
  EXPECT_THAT(refusal(k), HasSubstr("pso, planner"));
}

TEST_F(StudyTest, ChainParametersGoToTheStageThatHasThem) {
  json j = tiny_study();
  j["optimizers"] = json::parse(R"([{"name": "pso+none", "params": {"swarm": 12, "chain.share": 0.5}}])");
  const StudySpec s = study_of(j);
  ASSERT_EQ(s.configs.size(), 1u);
  EXPECT_EQ(s.configs[0].options.params.at("pso").at("swarm"), 12);
  EXPECT_EQ(s.configs[0].options.params.at("chain").at("share"), 0.5);
}

TEST_F(StudyTest, BadStudyFilesAreRefusedNamingTheFileAndTheField) {
  const auto with = [](const std::string& pointer, const json& value) {
    json j = tiny_study();
    j[json::json_pointer(pointer)] = value;
    return j;
  };
  json no_budget = tiny_study();
  no_budget.erase("budget");
  const std::vector<std::pair<json, std::string>> cases = {
      {with("/optimizers/0/name", "annealing"), "optimizers[0]"},
      {with("/optimizers/0/params/swarmm", 3), "swarmm"},
      {with("/optimizers/0/params/swarm", 0), "swarm"},
      {with("/optimizers/0/params/swarm", json::array()), "optimizers[0].params.swarm: the list is empty"},
      {with("/optimizers", json::array()), "optimizers: the list is empty"},
      {with("/problems", json::array()), "problems: the list is empty"},
      {with("/problems/0/family", "spiral"), "problems[0]"},
      {with("/problems/0/count", 0), "problems[0].count"},
      {with("/problems/0/uavs", json::array()), "problems[0].uavs: the list is empty"},
      {with("/budget", json::object()), "budget: give at least one of"},
      {with("/budget/evaluations", 0), "budget.evaluations"},
      {with("/budget/time", -1.0), "budget.time"},
      {with("/budget/evals", 10), "budget.evals: unknown field"},
      {no_budget, "budget: missing"},
      {with("/repetition", 3), "repetition: unknown field"},
      {with("/repetitions", 0), "repetitions"},
      {with("/checkpoints/evaluations", json::array({100, 500})), "checkpoints.evaluations[1]"},
      {with("/optimizers/1", "pso[swarm=10]"), "optimizers[1]"},  // pso[swarm=10] twice
      {with("/problems/0", json::object({{"folder", "no/such/folder"}})), "problems[0].folder"},
  };
  for (const auto& [j, field] : cases) {
    const std::string message = refusal(j);
    EXPECT_THAT(message, HasSubstr("bad.json: ")) << j.dump();
    EXPECT_THAT(message, HasSubstr(field)) << j.dump();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST_F(StudyTest, ConfigNamesParseBackIntoSettings) {
  const ConfigName c = parse_config_name("pso[phi_g=0.5,phi_p=0.1]");
  EXPECT_EQ(c.optimizer, "pso");
  EXPECT_EQ(c.settings, (std::map<std::string, std::string>{{"phi_g", "0.5"}, {"phi_p", "0.1"}}));
  EXPECT_THROW(parse_config_name("pso[phi_g]"), InputError);
  EXPECT_THROW(parse_config_name("pso[phi_g=1"), InputError);
  EXPECT_THROW(parse_config_name("[phi_g=1]"), InputError);
}

TEST(StudyCsv, QuotesOnlyWhatMustBeAndReadsItBack) {
  EXPECT_EQ(csv::field("pso"), "pso");
  EXPECT_EQ(csv::field("pso[a=1,b=2]"), "\"pso[a=1,b=2]\"");
  EXPECT_EQ(csv::field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(*csv::split("1,\"pso[a=1,b=2]\",,x"), (std::vector<std::string>{"1", "pso[a=1,b=2]", "", "x"}));
  EXPECT_FALSE(csv::split("1,\"open"));
  std::vector<std::string_view> views;
  ASSERT_TRUE(csv::scan("7,\"a,b\",,2.5", views));
  EXPECT_EQ(views, (std::vector<std::string_view>{"7", "\"a,b\"", "", "2.5"}));
  EXPECT_FALSE(csv::scan("7,\"a", views));
  EXPECT_FALSE(csv::scan("7,a\"b", views));
  EXPECT_EQ(csv::number(0.1), "0.1");
  EXPECT_EQ(csv::number(40.0), "40");
  EXPECT_EQ(*csv::to_double(csv::number(1.0 / 3.0)), 1.0 / 3.0);
}

// --- running -------------------------------------------------------------------

TEST_F(StudyTest, RunWritesEveryRunWithTheSpecColumnsAndTheIohExport) {
  const StudySpec s = study_of(tiny_study());
  const StudyPlan plan = plan_study(s);
  const StudyRunSummary sum = run(s, "out");
  EXPECT_TRUE(sum.complete);
  EXPECT_EQ(sum.total, 16);
  EXPECT_EQ(sum.ran, 16);

  const Table runs = table_of(dir_ / "out/runs.csv");
  const std::vector<std::string> spec_columns = {"problem", "uavs",     "optimizer",   "config", "seed",
                                                 "cost",    "feasible", "on_time",     "evaluations",
                                                 "wall_s",  "first_feasible_s"};
  for (const std::string& c : spec_columns) EXPECT_NO_THROW(runs.column(c)) << c;
  std::vector<long long> ids(16);
  for (long long k = 0; k < 16; ++k) ids[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(runs.ids, ids);  // every run once, sorted

  const Table traces = table_of(dir_ / "out/traces.csv");
  std::map<long long, std::vector<double>> costs;
  for (std::size_t k = 0; k < traces.rows.size(); ++k)
    costs[traces.ids[k]].push_back(*csv::to_double((*csv::split(traces.rows[k]))[traces.column("cost")]));
  for (std::size_t k = 0; k < runs.rows.size(); ++k) {
    const auto f = *csv::split(runs.rows[k]);
    const auto at = [&](const std::string& c) { return f[runs.column(c)]; };
    const PlannedRun planned = plan.run(runs.ids[k]);
    EXPECT_EQ(at("problem"), planned.problem->name);
    EXPECT_EQ(at("config"), planned.config->label);
    EXPECT_EQ(at("seed"), std::to_string(planned.seed));
    EXPECT_LE(*csv::to_integer(at("evaluations")), 200);
    const std::vector<double>& c = costs[runs.ids[k]];
    ASSERT_FALSE(c.empty());
    EXPECT_EQ(*csv::to_integer(at("improvements")), static_cast<long long>(c.size()));
    for (std::size_t i = 1; i < c.size(); ++i) EXPECT_LT(c[i], c[i - 1]);  // improvements only
    // The budget is 200 evaluations, so the 200 checkpoint holds the trace's last cost.
    EXPECT_EQ(*csv::to_double(at("cost_e200")), c.back());
    EXPECT_NEAR(*csv::to_double(at("cost")), c.back(), 1e-9 * c.back());
    EXPECT_GE(*csv::to_double(at("cost_e50")), c.back());
  }

  // IOH: one folder per configuration, one function (the one problem set),
  // dimensions 2 and 3, each with 2 scenarios x 2 repetitions = 4 runs.
  const fs::path meta = dir_ / "out/ioh/pso_swarm=10_/IOHprofiler_f1_random.json";
  ASSERT_TRUE(fs::exists(meta));
  const json m = json::parse(slurp(meta));
  EXPECT_EQ(m["algorithm"]["name"], "pso[swarm=10]");
  EXPECT_EQ(m["maximization"], false);
  ASSERT_EQ(m["scenarios"].size(), 2u);
  EXPECT_EQ(m["scenarios"][0]["dimension"], 2);
  EXPECT_EQ(m["scenarios"][0]["runs"].size(), 4u);
  const std::string dat = slurp(dir_ / "out/ioh/pso_swarm=10_" / m["scenarios"][1]["path"].get<std::string>());
  EXPECT_EQ(count_of(dat, "evaluations raw_y wall_s\n"), 4);
  EXPECT_TRUE(fs::exists(dir_ / "out/ioh/none/IOHprofiler_f1_random.json"));
  // What IOHanalyzer's reader needs: a version from 0.3.3 on (else it takes
  // the old five-column format), the columns named, and per scenario one
  // .dat block per run in the meta file's order, counts from 1 rising, the
  // last one the run's "evals" (its budget), the block's best the run's best.
  EXPECT_EQ(m["version"], "0.3.3");
  EXPECT_EQ(m["attributes"], json::parse(R"(["evaluations", "raw_y", "wall_s"])"));
  for (const json& scenario : m["scenarios"]) {
    std::istringstream in(slurp(dir_ / "out/ioh/pso_swarm=10_" / scenario["path"].get<std::string>()));
    std::vector<std::vector<std::pair<long long, double>>> blocks;
    for (std::string line; std::getline(in, line);) {
      if (line == "evaluations raw_y wall_s") {
        blocks.emplace_back();
        continue;
      }
      ASSERT_FALSE(blocks.empty()) << line;
      std::istringstream fields(line);
      long long e = 0;
      double y = 0.0, wall = 0.0;
      ASSERT_TRUE(fields >> e >> y >> wall) << line;
      blocks.back().emplace_back(e, y);
    }
    ASSERT_EQ(blocks.size(), scenario["runs"].size());
    for (std::size_t r = 0; r < blocks.size(); ++r) {
      const json& info = scenario["runs"][r];
      ASSERT_FALSE(blocks[r].empty());
      EXPECT_GE(blocks[r].front().first, 1);
      for (std::size_t i = 1; i < blocks[r].size(); ++i) EXPECT_GT(blocks[r][i].first, blocks[r][i - 1].first);
      EXPECT_EQ(blocks[r].back().first, info["evals"].get<long long>());
      EXPECT_EQ(blocks[r].back().second, info["best"]["y"].get<double>());
      EXPECT_LE(info["best"]["evals"].get<long long>(), info["evals"].get<long long>());
    }
  }
  EXPECT_EQ(json::parse(slurp(dir_ / "out/run.json"))["complete"], true);
  EXPECT_EQ(json::parse(slurp(dir_ / "out/study.json")), tiny_study());
  EXPECT_FALSE(fs::exists(dir_ / "out/solutions"));  // only when the study asks

  // Running again finds everything done and runs nothing.
  const StudyRunSummary again = run(s, "out");
  EXPECT_EQ(again.resumed, 16);
  EXPECT_EQ(again.ran, 0);
}

// Result files written by hand for the IOH export: p and r share an instance
// index in one set and UAV count (as two families of a suite do), q is the
// next; run 3 (on r) has no trace.
void write_ioh_results(const fs::path& dir) {
  spit(dir / "runs.csv",
       "run_id,problem,config,set,set_name,uavs,instance,evaluations,cost,wall_s\n"
       "0,p,a,0,s,2,0,0,4.9,0.5\n"
       "1,p,a,0,s,2,0,10,5.000000000001,1.5\n"
       "2,q,a,0,s,2,1,10,3,2\n"
       "3,r,a,0,s,2,0,10,4,1\n");
  spit(dir / "traces.csv",
       "run_id,evaluations,wall_s,cost\n"
       "0,0,0.1,4.9\n"
       "1,0,0.1,9\n"
       "1,1,0.2,8\n"
       "1,4,0.7,5.000000000001\n");
}

// A finished folder's report: its rows sorted by run id, a run's traces in
// the order they came, and the IOH export of them.
TEST_F(StudyTest, AReportSortsTheRowsByRunIdAndExportsThem) {
  write_ioh_results(dir_);
  const std::string runs = slurp(dir_ / "runs.csv"), traces = slurp(dir_ / "traces.csv");
  spit(dir_ / "runs.csv",
       "run_id,problem,config,set,set_name,uavs,instance,evaluations,cost,wall_s\n"
       "2,q,a,0,s,2,1,10,3,2\n"
       "0,p,a,0,s,2,0,0,4.9,0.5\n"
       "3,r,a,0,s,2,0,10,4,1\n"
       "1,p,a,0,s,2,0,10,5.000000000001,1.5\n");
  spit(dir_ / "traces.csv",
       "run_id,evaluations,wall_s,cost\n"
       "1,0,0.1,9\n"
       "0,0,0.1,4.9\n"
       "1,1,0.2,8\n"
       "1,4,0.7,5.000000000001\n");
  write_report(dir_.string(), table_of(dir_ / "runs.csv"), table_of(dir_ / "traces.csv"));
  EXPECT_EQ(slurp(dir_ / "runs.csv"), runs);
  EXPECT_EQ(slurp(dir_ / "traces.csv"), traces);
  EXPECT_THAT(slurp(dir_ / "ioh/a/data_f1_s/IOHprofiler_f1_DIM2.dat"),
              HasSubstr("evaluations raw_y wall_s\n1 8 0.2\n4 5.000000000001 0.7\n"));
}

// The IOH export's edge cases: a best before the first evaluation (a
// decomposition with nothing to solve) is counted at 1, as IOH counts and as
// IOHanalyzer needs (it drops running times below 1); two improvements at one
// count keep the later; every run's block ends at its final count and wall
// time, which the meta file gives as its "evals"; a run with no trace is one
// line at that count; instances are numbered apart within a set and UAV count
// even where their indices are the same.
TEST_F(StudyTest, IohExportCountsFromOneAndEndsEachRunAtItsFinalCount) {
  write_ioh_results(dir_);
  TableNotes notes;
  const Table runs = read_table((dir_ / "runs.csv").string(), {}, notes);
  const Table traces = read_table((dir_ / "traces.csv").string(), {}, notes);
  write_ioh_export(runs, traces, dir_.string());

  EXPECT_EQ(slurp(dir_ / "ioh/a/data_f1_s/IOHprofiler_f1_DIM2.dat"),
            "evaluations raw_y wall_s\n1 4.9 0.1\n"
            "evaluations raw_y wall_s\n1 8 0.2\n4 5.000000000001 0.7\n10 5.000000000001 1.5\n"
            "evaluations raw_y wall_s\n10 3 2\n"
            "evaluations raw_y wall_s\n10 4 1\n");
  const json m = json::parse(slurp(dir_ / "ioh/a/IOHprofiler_f1_s.json"));
  EXPECT_EQ(m["function_id"], 1);
  EXPECT_EQ(m["function_name"], "s");
  EXPECT_EQ(m["attributes"], json::parse(R"(["evaluations", "raw_y", "wall_s"])"));
  ASSERT_EQ(m["scenarios"].size(), 1u);
  EXPECT_EQ(m["scenarios"][0]["dimension"], 2);
  EXPECT_EQ(m["scenarios"][0]["path"], "data_f1_s/IOHprofiler_f1_DIM2.dat");
  const json& r = m["scenarios"][0]["runs"];
  ASSERT_EQ(r.size(), 4u);
  const std::vector<std::array<double, 4>> expected = {
      {1, 1, 1, 4.9}, {1, 10, 4, 5.000000000001}, {3, 10, 10, 3}, {2, 10, 10, 4}};
  for (std::size_t k = 0; k < 4; ++k) {  // instance, evals, best evals, best y
    EXPECT_EQ(r[k]["instance"], expected[k][0]) << k;
    EXPECT_EQ(r[k]["evals"], expected[k][1]) << k;
    EXPECT_EQ(r[k]["best"]["evals"], expected[k][2]) << k;
    EXPECT_EQ(r[k]["best"]["y"], expected[k][3]) << k;
  }
}

// In relative precision raw_y is the gap to the problem's best known: 0 for
// a cost below it or within rounding (1e-12) above it; a problem with no
// best known (r) is left out. Instances keep their numbers.
TEST_F(StudyTest, IohPrecisionExportWritesTheGapToTheBestKnown) {
  write_ioh_results(dir_);
  TableNotes notes;
  const Table runs = read_table((dir_ / "runs.csv").string(), {}, notes);
  const Table traces = read_table((dir_ / "traces.csv").string(), {}, notes);
  const fs::path out = dir_ / "precision";
  EXPECT_EQ(write_ioh_precision(runs, traces, {{"p", 5.0}, {"q", 2.0}}, out.string()), 1);

  EXPECT_EQ(slurp(out / "a/data_f1_s/IOHprofiler_f1_DIM2.dat"),
            "evaluations raw_y wall_s\n1 0 0.1\n"
            "evaluations raw_y wall_s\n1 0.6 0.2\n4 0 0.7\n10 0 1.5\n"
            "evaluations raw_y wall_s\n10 0.5 2\n");
  const json m = json::parse(slurp(out / "a/IOHprofiler_f1_s.json"));
  EXPECT_EQ(m["algorithm"]["info"], "deconflict study, relative precision");
  const json& r = m["scenarios"][0]["runs"];
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[1]["best"]["y"], 0.0);
  EXPECT_EQ(r[2]["instance"], 3);
  EXPECT_EQ(r[2]["best"]["y"], 0.5);

  // The costs come from a best-known table: the entries with one.
  spit(dir_ / "best.json", R"({"suite": "x", "instances": {"p": {"cost": 5}, "q": {"cost": 2.5}, "r": {"uavs": 2}}})");
  const std::map<std::string, double> costs = read_best_costs((dir_ / "best.json").string());
  EXPECT_EQ(costs, (std::map<std::string, double>{{"p", 5.0}, {"q", 2.5}}));
  spit(dir_ / "best.json", R"({"p": 5})");
  EXPECT_THROW(read_best_costs((dir_ / "best.json").string()), InputError);
}

TEST_F(StudyTest, ResumeAfterAKillLosesNothingAndRepeatsNothing) {
  const StudySpec s = study_of(tiny_study());
  ASSERT_TRUE(run(s, "whole").complete);

  // A study stopped after 5 runs, as Ctrl-C does; then a kill tears the
  // last line of each file.
  std::atomic<int> finished{0};
  StudyRunOptions o;
  o.out = (dir_ / "killed").string();
  o.jobs = 2;
  o.on_progress = [&](const StudyProgress&) { ++finished; };
  o.stop_requested = [&] { return finished.load() >= 5; };
  const StudyRunSummary stopped = run_study(plan_study(s), o);
  EXPECT_FALSE(stopped.complete);
  EXPECT_GE(stopped.ran, 5);
  EXPECT_LT(stopped.ran, 16);
  EXPECT_FALSE(fs::exists(dir_ / "killed/ioh"));
  const std::string whole_runs = slurp(dir_ / "whole/runs.csv");
  const std::string some_row = whole_runs.substr(whole_runs.rfind('\n', whole_runs.size() - 2) + 1);
  {
    std::ofstream(dir_ / "killed/runs.csv", std::ios::app) << some_row.substr(0, some_row.size() / 2);
    std::ofstream(dir_ / "killed/traces.csv", std::ios::app) << "15,random-2u";
  }
  const StudyRunSummary resumed = run(s, "killed");
  EXPECT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.resumed, stopped.ran);
  EXPECT_EQ(resumed.ran, 16 - stopped.ran);  // nothing run twice
  EXPECT_GE(resumed.dropped_lines, 2);       // the two torn lines
  expect_same_rows(dir_ / "whole/runs.csv", dir_ / "killed/runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", dir_ / "killed/traces.csv");

  // A finished folder cut to its header and 6 rows, plus half a row, and its
  // traces kept whole (traces of runs not in runs.csv must go).
  const fs::path cut = dir_ / "cut";
  fs::copy(dir_ / "whole", cut, fs::copy_options::recursive);
  std::istringstream lines(whole_runs);
  std::string text, line;
  for (int k = 0; k < 7 && std::getline(lines, line); ++k) text += line + "\n";
  std::getline(lines, line);
  spit(cut / "runs.csv", text + line.substr(0, 9));
  const StudyRunSummary refill = run(s, "cut");
  EXPECT_EQ(refill.resumed, 6);
  EXPECT_EQ(refill.ran, 10);
  expect_same_rows(dir_ / "whole/runs.csv", cut / "runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", cut / "traces.csv");
}

// runs.csv's result columns are the run's summary fields (solver/summary.hpp)
// under the same names: the cost terms its breakdown's, stop its reason.
TEST_F(StudyTest, ARunsRowHoldsTheSummaryOfItsRun) {
  const StudyPlan plan = plan_study(study_of(tiny_study()));
  const PlannedRun run = plan.run(0);
  const SolveResult result = solve(*run.problem->scenario, run.solve_options());
  const json summary = summary_json(result);
  const std::vector<std::string> header = runs_header(plan.spec().checkpoints);
  const std::string text = rows_of(run, result, 0.0).run;
  ASSERT_EQ(text.back(), '\n');
  const std::vector<std::string> row = *csv::split(text.substr(0, text.size() - 1));
  ASSERT_EQ(row.size(), header.size());
  const auto at = [&](const std::string& c) {
    return row[static_cast<std::size_t>(std::find(header.begin(), header.end(), c) - header.begin())];
  };
  // Numbers are compared as numbers: both forms read back exactly.
  const auto number = [](const json& v) { return v.is_null() ? std::nullopt : std::optional(v.get<double>()); };
  for (const char* c : {"cost", "evaluations", "iterations", "improvements", "seed_cost", "variables",
                        "conflicts_before", "conflicts_after"})
    EXPECT_EQ(csv::to_double(at(c)), number(summary[c])) << c;
  for (const char* c : {"length", "speed", "eta", "collision"})
    EXPECT_EQ(csv::to_double(at(c)), number(summary["breakdown"][c])) << c;
  EXPECT_EQ(at("feasible"), summary["feasible"].get<bool>() ? "1" : "0");
  EXPECT_EQ(at("seed_origin"), summary["seed_origin"]);
  EXPECT_EQ(at("stop"), summary["stop"]["reason"]);
  EXPECT_EQ(at("stop"), "evaluations");  // pso under 200 evaluations
}

// A folder whose runs.csv was written before it had the stop column is
// resumed, and one complete then is run again: the rows it had get an empty
// stop, the runs made now their reason, and every other column is what a
// run of today writes.
TEST_F(StudyTest, AFolderWrittenBeforeTheStopColumnResumes) {
  const StudySpec s = study_of(tiny_study());
  ASSERT_TRUE(run(s, "whole").complete);
  const Table whole = table_of(dir_ / "whole/runs.csv");
  const std::size_t stop = whole.column("stop");
  const auto without_stop = [stop](std::vector<std::string> fields) {
    fields.erase(fields.begin() + static_cast<std::ptrdiff_t>(stop));
    return csv::join(fields) + "\n";
  };
  for (const std::size_t kept : {std::size_t{6}, whole.rows.size()}) {
    const fs::path folder = dir_ / ("old" + std::to_string(kept));
    fs::copy(dir_ / "whole", folder, fs::copy_options::recursive);
    std::string old = without_stop(whole.header);
    for (std::size_t k = 0; k < kept; ++k) old += without_stop(*csv::split(whole.rows[k]));
    spit(folder / "runs.csv", old);

    const StudyRunSummary again = run(s, folder.filename().string());
    EXPECT_TRUE(again.complete);
    EXPECT_EQ(again.resumed, static_cast<long long>(kept));
    EXPECT_EQ(again.ran, static_cast<long long>(whole.rows.size() - kept));
    const Table runs = table_of(folder / "runs.csv");
    ASSERT_EQ(runs.header, whole.header);
    ASSERT_EQ(runs.rows.size(), whole.rows.size());
    for (std::size_t k = 0; k < runs.rows.size(); ++k) {
      const std::vector<std::string> f = *csv::split(runs.rows[k]), w = *csv::split(whole.rows[k]);
      EXPECT_EQ(f[stop], k < kept ? "" : w[stop]) << "run " << runs.ids[k];
      for (std::size_t c = 0; c < f.size(); ++c) {
        if (c == stop || timing_column(runs.header[c])) continue;
        EXPECT_EQ(f[c], w[c]) << runs.header[c] << " of run " << k;
      }
    }
  }
}

TEST_F(StudyTest, ShardsMergeToTheWholeRun) {
  const StudySpec s = study_of(tiny_study());
  ASSERT_TRUE(run(s, "whole").complete);
  std::vector<std::string> parts;
  for (int k = 1; k <= 3; ++k) {
    const std::string name = "shard" + std::to_string(k);
    const StudyRunSummary sum = run(s, name, Shard{k, 3});
    // 16 runs: ids 0..15 with id % 3 == k - 1 -> 6, 5 and 5 runs.
    EXPECT_EQ(sum.total, k == 1 ? 6 : 5);
    for (const long long id : table_of(dir_ / name / "runs.csv").ids) EXPECT_EQ(id % 3, k - 1);
    parts.push_back((dir_ / name).string());
  }
  const MergeSummary m = merge_study_folders(parts, (dir_ / "merged").string());
  EXPECT_EQ(m.merged, 16);
  EXPECT_EQ(m.total, 16);
  expect_same_rows(dir_ / "whole/runs.csv", dir_ / "merged/runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", dir_ / "merged/traces.csv");
  EXPECT_EQ(slurp(dir_ / "merged/ioh/none/IOHprofiler_f1_random.json"),
            slurp(dir_ / "whole/ioh/none/IOHprofiler_f1_random.json"));

  // Two of three shards leave 5 runs missing; `study run` into the merge fills them.
  const MergeSummary partial = merge_study_folders({parts[0], parts[2]}, (dir_ / "partial").string());
  EXPECT_EQ(partial.merged, 11);
  const StudyRunSummary fill = run(s, "partial");
  EXPECT_EQ(fill.ran, 5);
  expect_same_rows(dir_ / "whole/runs.csv", dir_ / "partial/runs.csv");
}

TEST_F(StudyTest, SolutionsAndScenariosAreSavedWhenAskedAndMerged) {
  json j = tiny_study();
  j["solutions"] = true;
  const StudySpec s = study_of(j);
  ASSERT_TRUE(run(s, "one", Shard{1, 2}).complete);
  ASSERT_TRUE(run(s, "two", Shard{2, 2}).complete);
  const MergeSummary m = merge_study_folders({(dir_ / "one").string(), (dir_ / "two").string()},
                                             (dir_ / "both").string());
  EXPECT_EQ(m.merged, 16);
  const Table runs = table_of(dir_ / "both/runs.csv");
  for (std::size_t k = 0; k < runs.rows.size(); ++k) {
    const auto f = *csv::split(runs.rows[k]);
    const json sol = json::parse(slurp(dir_ / "both/solutions" / (std::to_string(runs.ids[k]) + ".json")));
    EXPECT_EQ(sol["run_id"], runs.ids[k]);
    EXPECT_EQ(sol["problem"], f[runs.column("problem")]);
    EXPECT_EQ(sol["config"], f[runs.column("config")]);
    EXPECT_EQ(csv::number(sol["cost"].get<double>()), f[runs.column("cost")]);
  }
  int scenarios = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "both/scenarios")) scenarios += e.path().extension() == ".json";
  EXPECT_EQ(scenarios, 4);  // 2 UAV counts x 2 scenarios
}

// How `study run` under MPI gathers: a folder packed into bytes and written
// back elsewhere, then merged over a folder that holds an earlier result and
// the ranks' folders.
TEST_F(StudyTest, PackedFoldersMergeOverAnEarlierResult) {
  json j = tiny_study();
  j["solutions"] = true;
  const StudySpec s = study_of(j);
  ASSERT_TRUE(run(s, "whole").complete);
  ASSERT_TRUE(run(s, "one", Shard{1, 2}).complete);
  ASSERT_TRUE(run(s, "two", Shard{2, 2}).complete);
  const std::string packed = pack_study_folder((dir_ / "two").string());
  unpack_study_folder(packed, (dir_ / "got").string());
  for (const char* name : {"study.json", "run.json", "runs.csv", "traces.csv", "solutions/1.json"})
    EXPECT_EQ(slurp(dir_ / "got" / name), slurp(dir_ / "two" / name)) << name;
  EXPECT_FALSE(fs::exists(dir_ / "got/ioh"));  // a merge writes it anew

  const fs::path over = dir_ / "over";
  fs::create_directories(over / ".ranks");
  spit(over / ".ranks/keep.txt", "mine");
  const std::string scratch = (over / ".ranks/merged").string();
  EXPECT_EQ(merge_study_folders_over({(dir_ / "one").string()}, over.string(), scratch).merged, 8);
  const MergeSummary m =
      merge_study_folders_over({(dir_ / "one").string(), (dir_ / "got").string()}, over.string(), scratch);
  EXPECT_EQ(m.merged, 16);
  expect_same_rows(dir_ / "whole/runs.csv", over / "runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", over / "traces.csv");
  EXPECT_EQ(slurp(over / "ioh/none/IOHprofiler_f1_random.json"),
            slurp(dir_ / "whole/ioh/none/IOHprofiler_f1_random.json"));
  EXPECT_TRUE(fs::exists(over / "solutions/15.json"));
  EXPECT_EQ(json::parse(slurp(over / "run.json"))["complete"], true);
  EXPECT_EQ(slurp(over / ".ranks/keep.txt"), "mine");
  EXPECT_FALSE(fs::exists(scratch));

  json other = tiny_study();
  other["repetitions"] = 1;
  const StudySpec o = study_of(other, "other.json");
  EXPECT_THROW(check_study_folder(o, over.string()), InputError);
  EXPECT_NO_THROW(check_study_folder(s, over.string()));
  ASSERT_TRUE(run(o, "o").complete);
  EXPECT_THROW(merge_study_folders_over({(dir_ / "o").string()}, over.string(), scratch), InputError);

  const std::string magic = packed.substr(0, packed.find('\n') + 1);
  EXPECT_THROW(unpack_study_folder(magic + "../evil.csv\n1\nx", (dir_ / "bad").string()), InputError);
  EXPECT_THROW(unpack_study_folder(magic + "runs.csv\n9\nx", (dir_ / "bad").string()), InputError);
  EXPECT_THROW(unpack_study_folder("not packed", (dir_ / "bad").string()), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "evil.csv"));
}

TEST_F(StudyTest, AFolderOfAnotherStudyOrShardIsRefused) {
  const StudySpec s = study_of(tiny_study());
  ASSERT_TRUE(run(s, "out", Shard{1, 2}).complete);
  json other = tiny_study();
  other["budget"]["evaluations"] = 300;
  try {
    run(study_of(other, "other.json"), "out", Shard{1, 2});
    ADD_FAILURE() << "resumed into a folder of another study";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("different study file"));
  }
  try {
    run(s, "out", Shard{2, 2});
    ADD_FAILURE() << "resumed into a folder of another shard";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("holds shard 1/2"));
  }
  EXPECT_THROW(merge_study_folders({(dir_ / "out").string()}, (dir_ / "out").string()), InputError);
  EXPECT_THROW(parse_shard("3/2"), InputError);
  EXPECT_THROW(parse_shard("0/2"), InputError);
  EXPECT_EQ(parse_shard("2/3").index, 2);
}

// --- the command line ----------------------------------------------------------

test::Result cli(const fs::path& dir, const std::string& args) { return test::run_cli(dir, "", args); }

TEST_F(StudyTest, CliRunsTheSmokeStudyAndRefusesBadFilesWithStatus2) {
  const std::string smoke = std::string(DECONFLICT_SOURCE_DIR) + "/examples/studies/smoke.json";
  const test::Result ok = cli(dir_, "study run '" + smoke + "' --out '" + (dir_ / "smoke").string() + "' --jobs 2");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("8 of 8 runs done"));
  EXPECT_EQ(table_of(dir_ / "smoke/runs.csv").rows.size(), 8u);

  json bad = tiny_study();
  bad["optimizers"][0]["params"]["swarm"] = -4;
  spit(dir_ / "bad.json", bad.dump());
  const test::Result refused = cli(dir_, "study run '" + (dir_ / "bad.json").string() + "' --out '" + (dir_ / "x").string() + "'");
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(count_of(refused.err, "\n"), 1) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("bad.json: optimizers[0]"));
  EXPECT_FALSE(fs::exists(dir_ / "x"));  // nothing written

  const test::Result shard = cli(dir_, "study run '" + smoke + "' --shard 4/3");
  EXPECT_EQ(shard.status, 2);
  const test::Result merge = cli(dir_, "study merge '" + (dir_ / "nowhere").string() + "' --out '" + (dir_ / "m").string() + "'");
  EXPECT_EQ(merge.status, 2);
}

}  // namespace
