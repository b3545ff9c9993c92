// Helpers the study test programs share (test_study, test_study_suite,
// test_study_mpi): a folder of its own per test, a study run into it, what a
// refused study says, a file's bytes, a result file read back, and two
// result files compared row for row with the wall-time columns aside.
#pragma once

#include "core/error.hpp"
#include "study/csv.hpp"
#include "study/execution.hpp"
#include "study/rows.hpp"
#include "tests/shell_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace deconflict::test {

// A fresh folder dir_ for each test, named after it, removed after it.
class StudyFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("deconflict-" + std::string(info->test_suite_name()) + "-" + std::to_string(::getpid()) + "-" +
            info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Runs study into dir_/out on two jobs.
  StudyRunSummary run_into(const StudySpec& study, const std::string& out, Shard shard = {},
                           std::function<bool()> stop = nullptr) const {
    StudyRunOptions o;
    o.out = (dir_ / out).string();
    o.jobs = 2;
    o.stop_requested = std::move(stop);
    return run_study(plan_study(study, shard), o);
  }

  std::filesystem::path dir_;
};

// What read() refuses a study with, or "(accepted)".
template <class Read>
std::string refusal_of(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// A result file, which must have no torn or invalid line.
inline Table table_of(const std::filesystem::path& path) {
  TableNotes notes;
  Table t = read_table(path.string(), {}, notes);
  EXPECT_EQ(notes.torn + notes.invalid, 0) << path;
  return t;
}

// The rows of two result files, timing columns aside, must be the same.
inline void expect_same_rows(const std::filesystem::path& a, const std::filesystem::path& b) {
  const Table ta = table_of(a), tb = table_of(b);
  ASSERT_EQ(ta.header, tb.header);
  ASSERT_EQ(ta.ids, tb.ids) << a << " vs " << b;
  for (std::size_t k = 0; k < ta.rows.size(); ++k) {
    const auto fa = *csv::split(ta.rows[k]), fb = *csv::split(tb.rows[k]);
    for (std::size_t c = 0; c < ta.header.size(); ++c) {
      if (!timing_column(ta.header[c])) {
        EXPECT_EQ(fa[c], fb[c]) << ta.header[c] << " of run " << ta.ids[k];
      }
    }
  }
}

}  // namespace deconflict::test
