// The built CLI run through the shell as a user runs it, for every test
// program that needs it (DECONFLICT_CLI names it): its exit status, and its
// stdout and stderr captured into files of a given folder. Header only.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace deconflict::test {

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `deconflict ARGS` with the shell's variable assignments `env` ("NAME=VALUE
// ...") before it, standard input empty, its output kept in `dir`.
inline Result run_cli(const std::filesystem::path& dir, const std::string& env, const std::string& args) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = env + " '" + DECONFLICT_CLI + "' " + args + " >'" + out.string() + "' 2>'" +
                          err.string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

}  // namespace deconflict::test
