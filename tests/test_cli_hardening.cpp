// The command line against a hostile user: values that would never end or
// would wrap, outputs that are not plain files, signals from `timeout` and
// schedulers, misspelt commands. Each case once misbehaved.
#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

namespace {

using namespace deconflict::test;
using ::testing::HasSubstr;

void expect_refused(const Result& r, const std::string& why) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(why));
}

TEST_F(Cli, BudgetsThatCouldNeverEndAreRefused) {
  const std::string sc = "solve '" + example("crossing-2.json") + "' --out '" + (dir_ / "s.json").string() + "' ";
  expect_refused(run(sc + "--time inf"), "--time must be in (0, 1e+06]");
  expect_refused(run(sc + "--time 1e300"), "--time must be in (0, 1e+06]");
  expect_refused(run(sc + "--target nan"), "--target must be a finite cost");
  expect_refused(run(sc + "--target -inf"), "--target must be a finite cost");
  EXPECT_FALSE(fs::exists(dir_ / "s.json"));
}

TEST_F(Cli, ANegativeOrHugeSeedIsRefusedNotWrapped) {
  const std::string sc = "solve '" + example("crossing-2.json") + "' --out '" + (dir_ / "s.json").string() + "' ";
  expect_refused(run(sc + "--seed -1"), "--seed");
  expect_refused(run(sc + "--seed 18446744073709551615"), "--seed");
  ASSERT_EQ(run(sc + "--seed 9007199254740991 --quiet").status, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "s.json"))["seed"].get<long long>(), 9007199254740991LL);
}

TEST_F(Cli, AMisspeltCommandIsNamed) {
  expect_refused(run("solv x.json"), "unknown command 'solv'");
}

TEST_F(Cli, AnUnofferedNloptAlgorithmSaysWhy) {
  expect_refused(run("solve '" + example("crossing-2.json") + "' --optimizer nlopt:LN_NEWUOA_BOUND"),
                 "LN_NEWUOA_BOUND is not offered: it solves each trust-region step with MMA");
}

TEST_F(Cli, SolveWritesToStandardOutputWithDash) {
  const Result r = run("solve '" + example("crossing-2.json") + "' --out - --iterations 3");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["uavs"].size(), 2u);
  EXPECT_THAT(r.err, HasSubstr("wrote standard output"));
  EXPECT_FALSE(fs::exists(dir_ / "-"));
}

TEST_F(Cli, OutputThroughASymlinkReachesItsTargetAndFifosAreRefused) {
  const fs::path target = dir_ / "target.json", link = dir_ / "link.json";
  fs::create_symlink(target, link);
  ASSERT_EQ(run("solve '" + example("crossing-2.json") + "' --quiet --iterations 2 --out '" + link.string() + "'").status,
            0);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_regular_file(target));

  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  expect_refused(run("solve '" + example("crossing-2.json") + "' --quiet --iterations 2 --out '" + fifo.string() + "'"),
                 "not a regular file");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

// Starts `deconflict solve` on star-4 with a long budget, sends `signal`
// after `delay_ms` and returns how the process ended (waitpid's status).
int solve_and_signal(const fs::path& sol, int signal, int delay_ms) {
  const std::string scenario = std::string(DECONFLICT_SOURCE_DIR) + "/examples/scenarios/star-4.json";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(DECONFLICT_CLI, DECONFLICT_CLI, "solve", scenario.c_str(), "--time", "60", "--quiet", "--out",
            sol.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// SIGTERM (what `timeout` and schedulers send) and SIGHUP stop a long run
// and the best plan so far is written, as Ctrl-C does.
TEST_F(Cli, SigtermAndSighupStopARunAndTheBestPlanIsWritten) {
  for (const int signal : {SIGTERM, SIGHUP}) {
    // Appended piece by piece: GCC 12 sees a false -Wrestrict in "s" + ...
    std::string name = std::to_string(signal);
    name += ".sol.json";
    const fs::path sol = dir_ / name;
    // A signal that comes before the handlers are installed (a slow start
    // on a loaded machine, or under the sanitizers) kills the process as it
    // should; try again later then. A run that ignored the signal would go
    // on for a minute and fail the test's own timeout.
    int status = 0;
    for (const int delay_ms : {1000, 3000, 8000}) {
      status = solve_and_signal(sol, signal, delay_ms);
      if (!WIFSIGNALED(status)) break;
    }
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << signal;
    EXPECT_EQ(WEXITSTATUS(status), 0);
    ASSERT_TRUE(fs::exists(sol)) << "signal " << signal;
    const Result check = run("evaluate '" + example("star-4.json") + "' '" + sol.string() + "' --json");
    ASSERT_EQ(check.status, 0) << check.err;
    EXPECT_TRUE(nlohmann::json::parse(check.out)["feasible"].get<bool>());
  }
}

}  // namespace
