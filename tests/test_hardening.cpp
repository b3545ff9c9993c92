// Inputs a hostile user sends, as the library sees them: the corpus of cases
// that once broke a property (tests/fuzz/corpus) is refused with one line,
// conflicts are found next to boxes far off their UAV, and limits on study
// sizes and folders hold before anything is allocated or written.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/json_io.hpp"
#include "core/limits.hpp"
#include "core/solution.hpp"
#include "detectors/bounded.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "solver/solve.hpp"
#include "study/execution.hpp"
#include "study/spec.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace deconflict {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kCorpus = fs::path(DECONFLICT_SOURCE_DIR) / "tests" / "fuzz" / "corpus";

bool is_study_file(const fs::path& file) { return read_json_file(file.string()).contains("optimizers"); }

std::string refusal(const fs::path& file) {
  try {
    if (is_study_file(file))
      read_study(file.string());
    else
      read_scenario(file.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Corpus, EveryCaseThatBrokeAPropertyIsRefusedWithOneLine) {
  int cases = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (entry.path().extension() != ".json") continue;
    ++cases;
    const std::string why = refusal(entry.path());
    EXPECT_FALSE(why.empty()) << entry.path() << " was accepted";
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
  EXPECT_GE(cases, 10);
}

TEST(Corpus, RefusalsNameTheField) {
  EXPECT_THAT(refusal(kCorpus / "far-box-1e16.json"), HasSubstr("envelope[1].center[2]"));
  EXPECT_THAT(refusal(kCorpus / "misspelt-key.json"), HasSubstr("start_tim: unknown field"));
  EXPECT_THAT(refusal(kCorpus / "misspelt-presence.json"), HasSubstr("presense: unknown field"));
  EXPECT_THAT(refusal(kCorpus / "name-line-break.json"), HasSubstr("control characters"));
  EXPECT_THAT(refusal(kCorpus / "id-escape.json"), HasSubstr("control characters"));
  EXPECT_THAT(refusal(kCorpus / "cost-k-1e308.json"), HasSubstr("cost.k"));
  EXPECT_THAT(refusal(kCorpus / "many-boxes.json"), HasSubstr("at most 16"));
  EXPECT_THAT(refusal(kCorpus / "study-repetitions-1e9.json"), HasSubstr("repetitions"));
  EXPECT_THAT(refusal(kCorpus / "study-name-dotdot.json"), HasSubstr("plain folder name"));
  EXPECT_THAT(refusal(kCorpus / "study-duplicate-config.json"), HasSubstr("runs the same as"));
}

// A head-on pair (U0 and U1 meet at t = 4 s) and a bystander, with U0's
// envelope given a second tiny box `far_box_height` metres above it.
Scenario head_on(double far_box_height) {
  Scenario sc;
  sc.name = "head-on";
  sc.workspace = {Vec3(0, 0, 0), Vec3(10, 10, 3)};
  const Box box{Vec3::Zero(), Vec3::Constant(0.15)};
  const auto uav = [&](const std::string& id, Vec3 a, Vec3 b, Envelope envelope) {
    UavSpec u;
    u.id = id;
    u.waypoints = {a, b};
    u.eta = 8.0;
    u.envelope = std::move(envelope);
    return u;
  };
  sc.uavs.push_back(uav("U0", {1, 5, 1.5}, {9, 5, 1.5},
                        Envelope({box, Box{Vec3(0, 0, far_box_height), Vec3::Constant(0.005)}})));
  sc.uavs.push_back(uav("U1", {9, 5, 1.5}, {1, 5, 1.5}, Envelope({box})));
  sc.uavs.push_back(uav("U2", {1, 1, 1}, {9, 1, 1}, Envelope({box})));
  return sc;
}

TEST(FarBoxes, TheHeadOnConflictIsFoundWithABoxFarAboveOneUav) {
  // 999 m is within the limits; 1e16 m is refused by the reader but may come
  // from a program's own scenario, and the detector must still be right.
  for (const double far : {1.0, 999.0, 1e16}) {
    const Scenario sc = head_on(far);
    const Solution plan = nominal_plan(sc);
    for (const int broad_phase_from : {-1, 2}) {
      const ExactDetector detector(broad_phase_from);
      const std::vector<Conflict> conflicts = detector.report(sc, plan);
      ASSERT_EQ(conflicts.size(), 1u) << "far box at " << far << " m, broad phase from " << broad_phase_from;
      EXPECT_EQ(conflicts[0].a, 0);
      EXPECT_EQ(conflicts[0].b, 1);
      EXPECT_NEAR(conflicts[0].t_begin, 3.85, 1e-9);
      EXPECT_NEAR(conflicts[0].t_end, 4.15, 1e-9);
      EXPECT_TRUE(detector.any_conflict(sc, plan));
      EXPECT_GT(detector.severity(sc, plan), 0.0);
    }
  }
}

TEST(FarBoxes, EnvelopeBoundsHoldEveryBoxDespiteRounding) {
  for (const double far : {1e6, 1e12, 1e16, 1e300}) {
    const Envelope e({Box{Vec3::Zero(), Vec3::Constant(0.15)}, Box{Vec3(0, 0, far), Vec3::Constant(0.005)}});
    for (const Box& b : e.boxes())
      for (Eigen::Index k = 0; k < 3; ++k) {
        EXPECT_LE(e.bounds().center[k] - e.bounds().half_size[k], b.center[k] - b.half_size[k]) << far;
        EXPECT_GE(e.bounds().center[k] + e.bounds().half_size[k], b.center[k] + b.half_size[k]) << far;
      }
  }
}

TEST(Names, ControlCharactersAndLengthAreRefused) {
  EXPECT_EQ(limits::name_problem("QR-1 ok é"), "");
  EXPECT_THAT(limits::name_problem(std::string("a\0b", 3)), HasSubstr("control"));
  EXPECT_THAT(limits::name_problem("a\rb"), HasSubstr("control"));
  EXPECT_THAT(limits::name_problem("\x7f"), HasSubstr("control"));
  EXPECT_THAT(limits::name_problem(std::string(limits::kNameLength + 1, 'x')), HasSubstr("at most"));
}

TEST(SolutionReader, RefusesASolutionMadeForAnotherScenario) {
  const Scenario sc = head_on(1.0);
  SolutionRecord record;
  record.solution = nominal_plan(sc);
  nlohmann::json j = solution_to_json(sc, record);
  EXPECT_NO_THROW(solution_from_json(j, sc, "sol.json"));
  j["scenario"] = "another";
  try {
    solution_from_json(j, sc, "sol.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("for scenario \"another\", not \"head-on\""));
  }
  j["scenario"] = "head-on";
  j["uavs"][0]["trajectory"][1][0] = 1e300;  // a time beyond the limits
  EXPECT_THROW(solution_from_json(j, sc, "sol.json"), InputError);
}

class StudyFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deconflict-hardening-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

StudySpec tiny_study() {
  return study_from_json(nlohmann::json::parse(R"({"name": "tiny", "problems": [{"family": "random", "uavs": 3}],
      "optimizers": ["none"], "budget": {"evaluations": 5}})"),
                         "tiny.json");
}

TEST_F(StudyFolder, ASecondRunOnALockedFolderIsRefusedAndWritesNothing) {
  const fs::path out = dir_ / "tiny";
  fs::create_directories(out);
  // What a first `study run` still running holds.
  const int fd = ::open((out / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  StudyRunOptions o;
  o.out = out.string();
  try {
    run_study(plan_study(tiny_study()), o);
    FAIL() << "ran beside another run";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another `study run` is using this folder"));
  }
  EXPECT_FALSE(fs::exists(out / "runs.csv"));
  EXPECT_FALSE(fs::exists(out / "study.json"));
  ::close(fd);  // the first run ends: the folder is free again
  EXPECT_EQ(run_study(plan_study(tiny_study()), o).total, 1);
}

TEST_F(StudyFolder, ATamperedRunRecordIsRefusedWithOneLine) {
  StudyRunOptions o;
  o.out = (dir_ / "tiny").string();
  run_study(plan_study(tiny_study()), o);
  write_file_atomically(o.out + "/run.json", R"({"shard": 1, "runs_total": 1, "complete": true})");
  try {
    run_study(plan_study(tiny_study()), o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not the run record"));
  }
}

TEST(StudyLimits, SizesAreCheckedBeforeAnythingIsMade) {
  const auto refusal_of = [](const std::string& text) {
    try {
      study_from_json(nlohmann::json::parse(text), "s.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = R"({"name": "s", "optimizers": ["none"], "budget": {"evaluations": 5}, )";
  EXPECT_THAT(refusal_of(head + R"("problems": [{"family": "random", "uavs": 3, "count": 2147483648}]})"),
              HasSubstr("count: must be from 1 to 100000"));
  EXPECT_THAT(refusal_of(head + R"("problems": [{"family": "random", "uavs": 3}], "repetitions": 1e9})"),
              HasSubstr("repetitions: must be from 1 to 100000"));
  EXPECT_THAT(refusal_of(head + R"("problems": [{"family": "random", "uavs": 3, "count": 101}],
                                  "repetitions": 100000})"),
              HasSubstr("at most 10000000 in one study"));
}

// Seeders are bounded through their detector: past the deadline, or once a
// stop is asked for, every call throws instead of running.
TEST(Budgets, ABoundedDetectorRefusesToRunPastItsDeadlineOrAStop) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}}), 0);
  const Solution plan = nominal_plan(sc);
  const ExactDetector exact;
  const auto now = std::chrono::steady_clock::now();
  EXPECT_EQ(BoundedDetector(exact, std::nullopt).report(sc, plan).size(), exact.report(sc, plan).size());
  EXPECT_EQ(BoundedDetector(exact, now + std::chrono::hours(1)).severity(sc, plan), exact.severity(sc, plan));
  EXPECT_THROW(BoundedDetector(exact, now).any_conflict(sc, plan), BudgetSpent);
  EXPECT_THROW(BoundedDetector(exact, std::nullopt, [] { return true; }).report_for(sc, plan, 0), BudgetSpent);
}

struct StopAtOnce : Observer {
  bool stop_requested() const override { return true; }
};

// A stop asked for before the seeding ends the first seeder at its first
// detector call and starts no other: nothing is left running.
TEST(Budgets, AStopEndsTheSeedingAtTheFirstDetectorCall) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}}), 3);
  SolveOptions o;
  o.budget.time_s = 10.0;
  StopAtOnce stop;
  o.observer = &stop;
  std::string note;
  const std::vector<Seed> seeds = find_seeds(sc, ExactDetector(), o, std::chrono::steady_clock::now(), note);
  EXPECT_TRUE(seeds.empty());
  EXPECT_THAT(note, HasSubstr("identity: stopped at the time budget or by a stop"));
}

// Past the time budget no further seeder starts, whether or not a seed is in
// hand (the first one always runs, bounded by its detector).
TEST(Budgets, PastTheTimeBudgetNoFurtherSeederStarts) {
  const Scenario sc = generate_scenario("random", family_options("random", {{"uavs", 5}}), 3);
  SolveOptions o;
  o.budget.time_s = 1e-9;
  std::string note;
  find_seeds(sc, ExactDetector(), o, std::chrono::steady_clock::now() - std::chrono::seconds(1), note);
  EXPECT_THAT(note, HasSubstr("one-at-a-time: not run (time budget spent)"));
  EXPECT_THAT(note, HasSubstr("vertical: not run (time budget spent)"));
}

}  // namespace
}  // namespace deconflict
