// `mpirun -n 2 deconflict study run` (built only when the build has MPI):
// the ranks' shards gathered on rank 0 are the unsharded run row for row,
// also when the ranks see different folders (no shared file system); running
// again resumes; bad input ends every rank with status 2 and one line.
#include "study/csv.hpp"
#include "study/execution.hpp"
#include "study/rows.hpp"
#include "study/spec.hpp"
#include "tests/study_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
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

// The lines our ranks print (mpirun adds its own notice when a rank fails).
int our_lines(const std::string& err) {
  int n = 0;
  std::istringstream lines(err);
  for (std::string line; std::getline(lines, line);) n += line.rfind("deconflict: ", 0) == 0;
  return n;
}

struct Launch {
  int status = -1;
  std::string out, err;
};

class StudyMpi : public test::StudyFolderTest {
 protected:
  // mpirun with `contexts` (e.g. "-n 2 CLI ARGS"; CLI is replaced by the
  // program). As root Open MPI wants to be told; two ranks may share a core.
  Launch mpirun(std::string contexts) const {
    for (std::size_t at; (at = contexts.find("CLI")) != std::string::npos;)
      contexts.replace(at, 3, std::string("'") + DECONFLICT_CLI + "'");
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '") +
                            DECONFLICT_MPIEXEC + "' --oversubscribe " + contexts + " >'" + out.string() + "' 2>'" +
                            err.string() + "' </dev/null";
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  }
  // The same study unsharded, in this process.
  void run_whole(const std::string& study_file, const fs::path& out) const {
    StudyRunOptions o;
    o.out = out.string();
    o.jobs = 2;
    ASSERT_TRUE(run_study(plan_study(read_study(study_file)), o).complete);
  }
};

const std::string kSmoke = std::string(DECONFLICT_SOURCE_DIR) + "/examples/studies/smoke.json";

TEST_F(StudyMpi, TwoRanksGatherOnRankZeroTheUnshardedRunAndResume) {
  run_whole(kSmoke, dir_ / "whole");
  const fs::path out = dir_ / "mpi";
  const std::string command = "-n 2 CLI study run '" + kSmoke + "' --jobs 1 --out '" + out.string() + "'";
  const Launch first = mpirun(command);
  ASSERT_EQ(first.status, 0) << first.out << first.err;
  EXPECT_THAT(first.out, HasSubstr("study smoke on 2 MPI ranks: 8 of 8 runs done (0 found in"));
  EXPECT_THAT(first.out, HasSubstr(", 8 run now)"));
  EXPECT_EQ(our_lines(first.err), 0) << first.err;
  expect_same_rows(dir_ / "whole/runs.csv", out / "runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", out / "traces.csv");
  EXPECT_EQ(slurp(out / "ioh/none/IOHprofiler_f1_random.json"),
            slurp(dir_ / "whole/ioh/none/IOHprofiler_f1_random.json"));
  const json meta = json::parse(slurp(out / "run.json"));
  EXPECT_EQ(meta["shard"], "1/1");
  EXPECT_EQ(meta["complete"], true);
  EXPECT_EQ(json::parse(slurp(out / "study.json")), json::parse(slurp(kSmoke)));

  // Each rank ran its own shard: 8 runs, ids of rank r with id % 2 == r.
  const fs::path rank0 = out / ".ranks/shard-1-of-2", rank1 = out / ".ranks/shard-2-of-2";
  for (int r = 0; r < 2; ++r) {
    const Table t = table_of(r == 0 ? rank0 / "runs.csv" : rank1 / "runs.csv");
    EXPECT_EQ(t.ids.size(), 4u);
    for (const long long id : t.ids) EXPECT_EQ(id % 2, r);
  }
  EXPECT_FALSE(fs::exists(out / ".ranks/received"));
  EXPECT_FALSE(fs::exists(out / ".ranks/merged"));

  // Again: every run is found done, none is run, the result stays.
  const std::string rank1_runs = slurp(rank1 / "runs.csv");
  const Launch again = mpirun(command);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("8 of 8 runs done (8 found in"));
  EXPECT_THAT(again.out, HasSubstr(", 0 run now)"));
  EXPECT_EQ(slurp(rank1 / "runs.csv"), rank1_runs);
  expect_same_rows(dir_ / "whole/runs.csv", out / "runs.csv");

  // As after a kill: rank 1 had finished one of its 4 runs. Running again
  // runs its 3 others and nothing else.
  std::istringstream lines(rank1_runs);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  std::ofstream(rank1 / "runs.csv", std::ios::binary | std::ios::trunc) << header << "\n" << row << "\n";
  const Launch resumed = mpirun(command);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr("8 of 8 runs done (5 found in"));
  EXPECT_THAT(resumed.out, HasSubstr(", 3 run now)"));
  expect_same_rows(dir_ / "whole/runs.csv", out / "runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", out / "traces.csv");
}

TEST_F(StudyMpi, RanksNeedNoSharedFileSystem) {
  // Each rank in its own working folder, --out relative: rank 1's shard
  // (with its solutions) reaches rank 0 only through MPI.
  json study = json::parse(slurp(kSmoke));
  study["solutions"] = true;
  const fs::path file = dir_ / "smoke-solutions.json";
  std::ofstream(file) << study.dump(2);
  run_whole(file.string(), dir_ / "whole");
  fs::create_directories(dir_ / "node0");
  fs::create_directories(dir_ / "node1");
  const std::string args = " CLI study run '" + file.string() + "' --jobs 1 --out out";
  const Launch r = mpirun("-n 1 -wdir '" + (dir_ / "node0").string() + "'" + args + " : -n 1 -wdir '" +
                       (dir_ / "node1").string() + "'" + args);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const fs::path out = dir_ / "node0/out";
  expect_same_rows(dir_ / "whole/runs.csv", out / "runs.csv");
  expect_same_rows(dir_ / "whole/traces.csv", out / "traces.csv");
  const Table runs = table_of(out / "runs.csv");
  for (const long long id : runs.ids) {
    const std::string name = std::to_string(id) + ".json";
    const json sol = json::parse(slurp(out / "solutions" / name));
    const json whole = json::parse(slurp(dir_ / "whole/solutions" / name));
    EXPECT_EQ(sol["run_id"], id);
    EXPECT_EQ(sol["uavs"], whole["uavs"]) << name;  // the trajectories, not the timings
    EXPECT_EQ(sol["cost"], whole["cost"]) << name;
  }
  int scenarios = 0;
  for (const auto& e : fs::directory_iterator(out / "scenarios")) scenarios += e.path().extension() == ".json";
  EXPECT_EQ(scenarios, 2);
  // Rank 1 wrote only its own shard, in its own folder.
  EXPECT_FALSE(fs::exists(dir_ / "node0/out/.ranks/shard-2-of-2"));
  EXPECT_EQ(table_of(dir_ / "node1/out/.ranks/shard-2-of-2/runs.csv").ids.size(), 4u);
  EXPECT_FALSE(fs::exists(dir_ / "node1/out/runs.csv"));
}

TEST_F(StudyMpi, BadInputEndsEveryRankWithStatus2AndOneLine) {
  json bad = json::parse(slurp(kSmoke));
  bad["optimizers"] = json::array({"pso[swarm=-4]"});
  std::ofstream(dir_ / "bad.json") << bad.dump();
  const Launch refused =
      mpirun("-n 2 CLI study run '" + (dir_ / "bad.json").string() + "' --out '" + (dir_ / "x").string() + "'");
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(our_lines(refused.err), 1) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("bad.json: optimizers[0]"));
  EXPECT_FALSE(fs::exists(dir_ / "x"));  // nothing written

  const Launch shard = mpirun("-n 2 CLI study run '" + kSmoke + "' --shard 1/2 --out '" + (dir_ / "y").string() + "'");
  EXPECT_EQ(shard.status, 2);
  EXPECT_EQ(our_lines(shard.err), 1) << shard.err;
  EXPECT_THAT(shard.err, HasSubstr("drop --shard"));
  EXPECT_FALSE(fs::exists(dir_ / "y"));
}

// MPI is a module: without it an MPI run is refused on every rank, in one
// line, before anything is written.
TEST_F(StudyMpi, WithoutItsModuleEveryRankEndsWithStatus2AndOneLine) {
  const Launch missing = mpirun("-x DECONFLICT_MODULE_DIR='" + (dir_ / "none").string() + "' -n 2 CLI study run '" +
                                kSmoke + "' --out '" + (dir_ / "z").string() + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(our_lines(missing.err), 1) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("deconflict_mpi.so"));
  EXPECT_FALSE(fs::exists(dir_ / "z"));
}

}  // namespace
