// The report and plot tools (python3 -m deconflict_tools.report and
// deconflict_tools.plot_solution, scripts/deconflict_tools/) on small inputs
// written here: the tables hold hand-computed figures, every
// figure the report links exists, and bad input is refused with one line,
// exit status 2 and nothing written. Skipped only when /usr/bin/python3 or
// matplotlib is missing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct Result {
  int status = -1;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

bool is_png(const fs::path& p) { return slurp(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class Scripts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/python3";
    if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0)
      GTEST_SKIP() << "no matplotlib for /usr/bin/python3";
    dir_ = fs::temp_directory_path() / ("deconflict-report-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  // Runs `python3 -m deconflict_tools.MODULE ARGS` with the package on the path.
  Result tool(const std::string& module, const std::string& args) const {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = std::string("PYTHONPATH='") + DECONFLICT_SOURCE_DIR +
                            "/scripts' PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -m deconflict_tools." + module + " " +
                            args + " >/dev/null 2>'" + err.string() + "' </dev/null";
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(err)};
  }
  // Appends rather than "'" + text: GCC 12 warns (-Wrestrict) on the latter.
  static std::string quoted(const fs::path& p) {
    std::string q = "'";
    q += p.string();
    q += "'";
    return q;
  }

  fs::path dir_;
};

// A study folder whose figures are worked out by hand below. Problem p1
// (2 UAVs): best feasible cost any run found 20, worst 40, so normalised
// cost = (c - 20) / 20.
//   A = pso[phi_g=0.5,phi_p=0.1], seeds 1-3, each 2000 evaluations in 2.0 s:
//     s1: 40 @1 (0.01 s), 30 @100 (0.1 s), 20 @1000 (1.0 s); final 20, on time
//     s2: infeasible @1, 40 @10 (0.05 s), 25 @500 (0.5 s); final 25, late
//     s3: 30 @1 (0.01 s), 22 @50 (0.2 s); final 22, on time
//   B = pso[phi_g=0.9,phi_p=0.1]: s1 40 @1 only; s2 never a solution
//   C = pso[phi_g=0.5,phi_p=0.3]: s1 35 @1; final 35
// Problem p2 (3 UAVs): A s1 60 @1 (0.01 s), 50 @200 (0.3 s), 1000 evaluations in 1 s.
// One trace row of a run runs.csv lacks (killed before it finished). Rows
// match their run by run_id, as `deconflict study run` writes them.
void write_study(const fs::path& dir) {
  // Configurations hold commas, so runs.csv quotes them (RFC 4180).
  const std::string A = "pso,\"pso[phi_g=0.5,phi_p=0.1]\"", B = "pso,\"pso[phi_g=0.9,phi_p=0.1]\"",
                    C = "pso,\"pso[phi_g=0.5,phi_p=0.3]\"";
  spit(dir / "runs.csv",
       "run_id,problem,uavs,optimizer,config,seed,cost,feasible,on_time,evaluations,wall_s,first_feasible_s\n"
       "0,p1,2," + A + ",1,20,1,1,2000,2.0,0.01\n"
       "1,p1,2," + A + ",2,25,1,0,2000,2.0,0.05\n"
       "2,p1,2," + A + ",3,22,1,1,2000,2.0,0.01\n"
       "3,p1,2," + B + ",1,40,1,1,2000,2.0,0.01\n"
       "4,p1,2," + B + ",2,,0,0,2000,2.0,\n"
       "5,p1,2," + C + ",1,35,1,1,2000,2.0,0.01\n"
       "6,p2,3," + A + ",1,50,1,1,1000,1.0,0.01\n");
  spit(dir / "traces.csv",
       "run_id,problem,optimizer,config,seed,evaluations,wall_s,cost,feasible\n"
       "0,p1," + A + ",1,1,0.01,40,1\n"
       "0,p1," + A + ",1,100,0.1,30,1\n"
       "0,p1," + A + ",1,1000,1.0,20,1\n"
       "1,p1," + A + ",2,1,0.02,1000050,0\n"
       "1,p1," + A + ",2,10,0.05,40,1\n"
       "1,p1," + A + ",2,500,0.5,25,1\n"
       "2,p1," + A + ",3,1,0.01,30,1\n"
       "2,p1," + A + ",3,50,0.2,22,1\n"
       "3,p1," + B + ",1,1,0.01,40,1\n"
       "5,p1," + C + ",1,1,0.01,35,1\n"
       "6,p2," + A + ",1,1,0.01,60,1\n"
       "6,p2," + A + ",1,200,0.3,50,1\n"
       "99,p1," + C + ",9,1,0.01,30,1\n");
  spit(dir / "study.json", R"({"name": "hand", "checkpoints": {"evaluations": [1, 100, 1000]}})");
}

TEST_F(Scripts, ReportTablesHoldHandComputedFigures) {
  write_study(dir_);
  const Result r = tool("report", quoted(dir_) + " --no-plots");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(dir_ / "report.md");
  const std::string A = "| pso[phi_g=0.5,phi_p=0.1] ";
  // Summary of A on 2 UAVs: success 2/3 (s2 is late); first feasible
  // median(0.01, 0.05, 0.01) = 0.01; t90 (normalised <= 0.1, cost <= 22):
  // s1 1.0 s @1000, s2 never, s3 0.2 s @50 -> medians 1.0 s and 1000;
  // final costs 20, 22, 25: median 22, quartiles 21 and 23.5; gaps to the
  // best (20) 0, 10, 25 % -> 10 %. ECDF area over 10 targets, log10 budget 2000:
  // s1 0.5@100 and nine @1000, s2 0.5 and 0.3 @500, s3 0.5@1, three @50:
  // (0.394132 + 9 * 0.091192 + 2 * 0.182386 + 1 + 3 * 0.485324) / 30 = 0.1345.
  // Each run took 2.0 s.
  EXPECT_THAT(md, HasSubstr(A + "| 2 | 3 | 66.7 % | 100.0 % | 10.00 | 1000 | 1000 | 22.000 [21.000, 23.500] "
                                "| 10.00 | 0.135 | 2000 |"));
  // B: one run without any solution: first feasible median of (0.01, inf).
  EXPECT_THAT(md, HasSubstr("| pso[phi_g=0.9,phi_p=0.1] | 2 | 2 | 50.0 % | 50.0 % | – | – | – |"));
  // A on 3 UAVs: best 50, worst 60; 0.1 reached at 200 evaluations, 0.3 s.
  EXPECT_THAT(md, HasSubstr(A + "| 3 | 1 | 100.0 % | 100.0 % | 10.00 | 300.0 | 200 | 50.000 [50.000, 50.000] "
                                "| 0 | "));
  // Times are in ms. Tables 1-2 layout. At 1 evaluation: costs 40, 1000050, 30 -> median 40,
  // quartiles 35 and (40 + 1000050) / 2; times 0.01, 0.02, 0.01.
  EXPECT_THAT(md, HasSubstr("### Table 1: 2 UAVs"));
  EXPECT_THAT(md, HasSubstr("### Table 2: 3 UAVs"));
  EXPECT_THAT(md, HasSubstr(A + "| 1 | 10.00 | 40.000 | [35.000, 500045.000] | 100.0 % |"));
  // At 100: costs 30, 40, 22; times 0.1, 0.05 + 90/490 * 0.45 = 0.13265
  // (between 10 and 500 evaluations) and 0.2 + 50/1950 * 1.8 = 0.24615.
  EXPECT_THAT(md, HasSubstr(A + "| 100 | 132.7 | 30.000 | [26.000, 35.000] | 100.0 % |"));
  // At 1000: times 1.0, 1.0 and 0.2 + 950/1950 * 1.8 = 1.0769 -> 1.0.
  EXPECT_THAT(md, HasSubstr(A + "| 1000 | 1000 | 22.000 | [21.000, 23.500] | 100.0 % |"));
  // B s2 never has a solution: it ranks last, so the median of (40, none)
  // is none, and so is the lower quartile (a quarter of the way to it). Its
  // time at 1 evaluation: 0.01 s for s1, 1/2000 of 2.0 s for s2 -> 0.0055.
  EXPECT_THAT(md, HasSubstr("| pso[phi_g=0.9,phi_p=0.1] | 1 | 5.500 | – | [–, –] | 50.0 % |"));
  // ERT of A on 2 UAVs. 0.5: hits @100, @500, @1 -> 601 / 3 = 200.3
  // evaluations, 0.61 / 3 = 0.2033 s. 0.1: hits @1000 and @50, s2 counts its
  // whole 2000 -> 3050 / 2 = 1525, 3.2 / 2 = 1.6 s. 0.01: only s1 @1000 ->
  // (1000 + 2000 + 2000) / 1 = 5000, 5.0 s.
  EXPECT_THAT(md, HasSubstr(A + "| 2 | 0.5 | 3/3 | 200.3 | 203.3 |"));
  EXPECT_THAT(md, HasSubstr(A + "| 2 | 0.1 | 2/3 | 1525 | 1600 |"));
  EXPECT_THAT(md, HasSubstr(A + "| 2 | 0.01 | 1/3 | 5000 | 5000 |"));
  EXPECT_THAT(md, HasSubstr("| pso[phi_g=0.9,phi_p=0.1] | 2 | 0.5 | 0/2 | – | – |"));
  // Sweep phi_g x phi_p, median gap to the best in % (success): A over all
  // its runs 0, 25, 10, 0 -> 5 (3 of 4); B 100 and none -> none (1 of 2);
  // C (35 - 20) / 20 = 75.
  EXPECT_THAT(md, HasSubstr("### pso: phi_p (rows) × phi_g (columns)"));
  EXPECT_THAT(md, HasSubstr("| 0.1 | 5.00 (75 %) | – (50 %) |"));
  EXPECT_THAT(md, HasSubstr("| 0.3 | 75.0 (100 %) |  |"));
  EXPECT_THAT(md, HasSubstr("left out: 1."));
  EXPECT_THAT(md, HasSubstr("no `solutions/` folder in the study output: Fig. 6 skipped"));
  EXPECT_THAT(md, Not(HasSubstr("![")));
  EXPECT_FALSE(fs::exists(dir_ / "fig5-cost-vs-time.png")) << "--no-plots draws nothing";
  // The IOH export is the program's (`study ioh`): without --cli, none.
  EXPECT_FALSE(fs::exists(dir_ / "ioh-precision"));
  EXPECT_THAT(r.err, HasSubstr("without --cli (the deconflict program) ioh-precision/ is not written"));
}

TEST_F(Scripts, ReportLinksEveryFigureItWrites) {
  write_study(dir_);
  // Fig. 6 material: one solution of A on p1 and p1's scenario. UAV 1 flies
  // 10 m in 10 s (nominal 1 m/s) at 0.5 then 1.5 m/s: change
  // sqrt((0.5 - 1)^2 + (1.5 - 0.5)^2) = sqrt(1.25) = 1.118, median speed 1.0.
  const std::string box = R"([{"center": [0, 0, 0], "half_size": [0.5, 0.5, 0.05]}])";
  spit(dir_ / "scenarios" / "p1.json",
       R"({"name": "p1", "workspace": {"min": [0, 0, 0], "max": [10, 10, 3]}, "uavs": [
         {"id": "a", "waypoints": [[0, 0, 1], [10, 0, 1]], "eta": 10, "envelope": )" + box + R"(},
         {"id": "b", "waypoints": [[0, 5, 1], [10, 5, 1]], "eta": 10, "envelope": )" + box + "}]}");
  spit(dir_ / "solutions" / "0.json",
       R"({"scenario": "p1", "problem": "p1", "optimizer": "pso", "config": "pso[phi_g=0.5,phi_p=0.1]",
           "uavs": [{"id": "a", "trajectory": [[0, 0, 0, 1], [5, 2.5, 0, 1], [10, 10, 0, 1]]},
                    {"id": "b", "trajectory": [[0, 0, 5, 1], [10, 10, 5, 1]]}]})");
  const Result r = tool("report", quoted(dir_));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(dir_ / "report.md");
  for (const char* name : {"fig5-cost-vs-evaluations.png", "fig5-cost-vs-time.png", "fig4-time-vs-evaluations.png",
                           "fig7-normalised-cost.png", "ecdf-runtimes.png", "heatmap-pso-phi_g-phi_p.png",
                           "fig6-speeds-pso_phi_g=0.5_phi_p=0.1.png", "ecdf-precision-anytime.png"}) {
    EXPECT_THAT(md, HasSubstr(std::string("](") + name + ")"));
    EXPECT_TRUE(is_png(dir_ / name)) << name;
  }
  const std::regex link(R"(\]\(([^)]+\.png)\))");
  int links = 0;
  for (std::sregex_iterator it(md.begin(), md.end(), link), end; it != end; ++it, ++links)
    EXPECT_TRUE(is_png(dir_ / (*it)[1].str())) << (*it)[1].str();
  EXPECT_EQ(links, 8);
  EXPECT_THAT(md, HasSubstr("| pso[phi_g=0.5,phi_p=0.1] | 2 | UAV 1 | 1 | 1.000 | 1.118 |"));
  EXPECT_THAT(md, HasSubstr("| pso[phi_g=0.5,phi_p=0.1] | 2 | UAV 2 | 1 | 1.000 | 0.000 |"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp"))) << "a temporary file was left behind";
  // Written through temporary files, yet with the permissions of any new
  // file (not the temporary's private 0600).
  spit(dir_ / "probe.txt", "x");
  EXPECT_EQ(fs::status(dir_ / "report.md").permissions(), fs::status(dir_ / "probe.txt").permissions());
  EXPECT_EQ(fs::status(dir_ / "ecdf-runtimes.png").permissions(), fs::status(dir_ / "probe.txt").permissions());
}

TEST_F(Scripts, ReportLeavesOutATornLastLine) {
  write_study(dir_);
  // A kill mid-write leaves a last line without its newline: not a run yet.
  std::ofstream(dir_ / "runs.csv", std::ios::app) << "7,p1,2,pso,\"pso[phi_g=0.5";
  const Result r = tool("report", quoted(dir_) + " --no-plots");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(dir_ / "report.md");
  EXPECT_THAT(md, HasSubstr("A torn last line (a write cut short) was left out of runs.csv."));
  EXPECT_THAT(md, HasSubstr("7 runs: 2 problems"));
}

TEST_F(Scripts, ReportRefusesBadInputWithOneLineAndKeepsTheOldReport) {
  write_study(dir_);
  spit(dir_ / "report.md", "old report\n");
  const auto refused = [&](const std::string& what) {
    const Result r = tool("report", quoted(dir_) + " --no-plots");
    EXPECT_EQ(r.status, 2) << what;
    EXPECT_EQ(lines(r.err), 1) << what << ": " << r.err;
    EXPECT_EQ(slurp(dir_ / "report.md"), "old report\n") << what;
    return r.err;
  };
  fs::rename(dir_ / "traces.csv", dir_ / "traces.bak");
  EXPECT_THAT(refused("no traces.csv"), HasSubstr("traces.csv: cannot read"));
  fs::rename(dir_ / "traces.bak", dir_ / "traces.csv");

  const std::string runs = slurp(dir_ / "runs.csv");
  spit(dir_ / "runs.csv", std::regex_replace(runs, std::regex(",wall_s,"), ",wall,"));
  EXPECT_THAT(refused("no wall_s column"), HasSubstr("runs.csv: missing column 'wall_s'"));
  spit(dir_ / "runs.csv", std::regex_replace(runs, std::regex(",25,1,0,"), ",25,maybe,0,"));
  EXPECT_THAT(refused("bad boolean"), HasSubstr("runs.csv: line 3: feasible: not a boolean"));
  spit(dir_ / "runs.csv", runs + "7,p1,2,pso,\"pso[phi_g=0.5,phi_p=0.1]\",1,20,1,1,2000,2.0,0.01\n");
  EXPECT_THAT(refused("a run twice"),
              HasSubstr("line 9: run p1 / pso[phi_g=0.5,phi_p=0.1] / seed 1 (run_id 7) appears twice"));
  spit(dir_ / "runs.csv", runs);
  spit(dir_ / "study.json", "{\"checkpoints\": ");
  EXPECT_THAT(refused("malformed study.json"), HasSubstr("study.json: malformed JSON"));
  EXPECT_EQ(tool("report", quoted(dir_ / "nowhere")).status, 2);
}

// A two-UAV crossing at 1.5 m: QR1 climbs to 2.5 m over an added waypoint.
const char* kScenario = R"({"name": "cross", "workspace": {"min": [0, 0, 0], "max": [10, 10, 3]}, "uavs": [
  {"id": "QR0", "waypoints": [[1, 5, 1.5], [9, 5, 1.5]], "eta": 10, "speed_min": 0.3, "speed_max": 2,
   "envelope": [{"center": [0, 0, 0], "half_size": [0.5, 0.5, 0.05]},
                {"center": [0, 0, -0.2], "half_size": [0.15, 0.15, 0.2]}]},
  {"id": "QR1", "waypoints": [[5, 1, 1.5], [5, 9, 1.5]], "eta": 10, "speed_min": 0.3, "speed_max": 2,
   "envelope": [{"center": [0, 0, 0], "half_size": [0.5, 0.5, 0.05]},
                {"center": [0, 0, -0.2], "half_size": [0.15, 0.15, 0.2]}]}]})";
const char* kSolution = R"({"scenario": "cross", "uavs": [
  {"id": "QR0", "trajectory": [[0, 1, 5, 1.5], [10, 9, 5, 1.5]]},
  {"id": "QR1", "trajectory": [[0, 5, 1, 1.5], [5, 5, 5, 2.5], [10, 5, 9, 1.5]]}],
  "conflicts": [{"a": "QR0", "b": "QR1", "t_begin": 4.5, "t_end": 5.5}]})";

// Margins as `deconflict plot` hands them to the tool.
const char* kMargins = R"({"reach": 2, "margins": {"times": [0, 5, 10], "worst": [2, -0.1, 2],
  "worst_a": [-1, 0, -1], "worst_b": [-1, 1, -1], "pairs": [{"a": 0, "b": 1, "least": -0.1, "margin": [4, -0.1, 4]}]}})";

TEST_F(Scripts, PlotSolutionWritesEveryView) {
  spit(dir_ / "cross.json", kScenario);
  spit(dir_ / "sol.json", kSolution);
  spit(dir_ / "margins.json", kMargins);
  const Result r = tool("plot_solution", quoted(dir_ / "cross.json") + " " + quoted(dir_ / "sol.json") +
                                                  " --out " + quoted(dir_ / "plots") + " --margins " +
                                                  quoted(dir_ / "margins.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"top.png", "3d.png", "altitude-speed.png", "separation.png"})
    EXPECT_TRUE(is_png(dir_ / "plots" / name)) << name;
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_ / "plots")) ++files;
  EXPECT_EQ(files, 4) << "only the four pictures, no temporary left behind";
}

TEST_F(Scripts, PlotSolutionRefusesBadInputAndWritesNothing) {
  spit(dir_ / "cross.json", kScenario);
  const auto refused = [&](const std::string& solution, const std::string& what) {
    spit(dir_ / "sol.json", solution);
    const Result r = tool("plot_solution", quoted(dir_ / "cross.json") + " " + quoted(dir_ / "sol.json") +
                                                    " --out " + quoted(dir_ / "plots"));
    EXPECT_EQ(r.status, 2) << what;
    EXPECT_EQ(lines(r.err), 1) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "plots")) << what;
    return r.err;
  };
  EXPECT_THAT(refused(std::regex_replace(kSolution, std::regex("\"QR1\", \"traj"), "\"QR9\", \"traj"), "missing UAV"),
              HasSubstr("no trajectory for UAV QR1"));
  EXPECT_THAT(refused(std::regex_replace(kSolution, std::regex("\\[5, 5, 5, 2.5\\]"), "[0, 5, 5, 2.5]"),
                      "times going back"),
              HasSubstr("UAV QR1: trajectory: times not strictly increasing"));
  EXPECT_THAT(refused("{\"uavs\": [", "malformed"), HasSubstr("malformed JSON"));
  // Margins of a pair that is not in the scenario.
  spit(dir_ / "sol.json", kSolution);
  spit(dir_ / "margins.json", std::regex_replace(kMargins, std::regex("\"b\": 1,"), "\"b\": 7,"));
  const Result r = tool("plot_solution", quoted(dir_ / "cross.json") + " " + quoted(dir_ / "sol.json") +
                                                  " --out " + quoted(dir_ / "plots") + " --margins " +
                                                  quoted(dir_ / "margins.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("UAV index out of range"));
  EXPECT_FALSE(fs::exists(dir_ / "plots"));
}

}  // namespace
