// The command line as a user runs it, for the test_cli* programs: a fresh
// folder per test, the CLI run through the shell with its exit status,
// stdout and stderr captured, and the examples' paths. Header only.
#pragma once

#include "tests/shell_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

namespace deconflict::test {

namespace fs = std::filesystem;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("deconflict-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) const { return run_with("", args); }
  // The same with the shell's variable assignments `env` ("NAME=VALUE ...") before the command.
  Result run_with(const std::string& env, const std::string& args) const { return run_cli(dir_, env, args); }
  std::string example(const std::string& name) const {
    return std::string(DECONFLICT_SOURCE_DIR) + "/examples/scenarios/" + name;
  }
  fs::path dir_;
};

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace deconflict::test
