// `deconflict plot SCENARIO SOL --out DIR`: pictures of a solution (the
// paper's Figs. 9-13). The drawing is scripts/plot_solution.py (matplotlib);
// this command reads both files first with the library's own readers, so a
// bad scenario or solution is refused with the same one line as everywhere
// else, before Python starts.
#include "apps/cli.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

extern char** environ;

namespace deconflict::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kScript = "plot_solution.py";

struct PlotOptions {
  std::string scenario;
  std::string solution;
  std::string out = ".";
};


// Runs argv[0] with argv and waits; its exit status, or 2 when it died of a
// signal (the script's own errors already exit 2).
int run_and_wait(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw InputError(std::string("cannot start ") + argv[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw InputError(std::string("lost track of ") + args[0]);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitBadInput;
}

int run_plot(const PlotOptions& o) {
  // Only validation: the script reads the files again itself.
  const Scenario scenario = read_scenario(o.scenario);
  read_solution(o.solution, scenario);
  if (::access(kPython, X_OK) != 0)
    throw InputError(std::string("plot needs ") + kPython + " (Python 3 with matplotlib); not found");
  const auto script = find_script(kScript);
  if (!script)
    throw InputError(std::string("plot needs scripts/") + kScript +
                     " (looked beside the executable and in the source tree); not found");
  return run_and_wait({kPython, script->string(), o.scenario, o.solution, "--out", o.out});
}

}  // namespace

// scripts/NAME beside an installed executable (PREFIX/bin, PREFIX/share), in
// the source tree above a build folder (SOURCE/build-x/apps), or in the source
// tree the build came from.
std::optional<std::filesystem::path> find_script(const std::string& name) {
  std::vector<std::filesystem::path> places;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    places.push_back(exe.parent_path() / "../share/deconflict/scripts" / name);
    places.push_back(exe.parent_path() / "../../scripts" / name);
  }
#ifdef DECONFLICT_SOURCE_DIR
  places.push_back(std::filesystem::path(DECONFLICT_SOURCE_DIR) / "scripts" / name);
#endif
  for (const std::filesystem::path& p : places)
    if (std::filesystem::is_regular_file(p, ec)) return std::filesystem::weakly_canonical(p, ec);
  return std::nullopt;
}

void add_plot(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "pictures of a solution: top and 3D views, altitude and speed, separation of each pair");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md)")->required();
  cmd->add_option("SOL", o->solution, "solution file (docs/FORMATS.md)")->required();
  cmd->add_option("--out", o->out,
                  "folder for top.png, 3d.png, altitude-speed.png and separation.png (created if missing)")
      ->capture_default_str();
  cmd->callback([o, &action] { action = [o] { return run_plot(*o); }; });
}

}  // namespace deconflict::cli
