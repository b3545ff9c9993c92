// The command line as a user runs it: exit statuses of SPEC §4, one clear
// line on stderr for bad input with nothing written, and the files it writes.
#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include "cli_support.hpp"
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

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
  for (const std::string set : {"pso.nosuch=1", "pso.swarm=0", "pso.swarm=abc", "swarm=3", "ga.swarm=3"}) {
    const Result r = run("solve '" + example("crossing-2.json") + "' --set " + set + " --out '" + out + "'");
    EXPECT_EQ(r.status, 2) << set;
    EXPECT_EQ(lines(r.err), 1) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
}

TEST_F(Cli, SolveWritesAFeasibleOnTimeSolutionThatEvaluateAgreesWith) {
  const std::string out = (dir_ / "s.json").string();
  const Result r = run("solve '" + example("star-4.json") + "' --evaluations 4000 --seed 3 --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto sol = nlohmann::json::parse(slurp(out));
  EXPECT_TRUE(sol["feasible"].get<bool>());
  EXPECT_TRUE(sol["on_time"].get<bool>());
  EXPECT_EQ(sol["optimizer"], "pso");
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

TEST_F(Cli, ListShowsEveryKindOfComponent) {
  const Result r = run("list");
  ASSERT_EQ(r.status, 0);
  for (const char* name : {"pso", "none", "exact", "sampled", "waypoint-speed", "speed-only", "one-at-a-time",
                           "two-velocity", "roundabout", "random", "circle", "head-on", "crossing", "phi_g"})
    EXPECT_THAT(r.out, HasSubstr(name));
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

}  // namespace
