// `deconflict plot SCENARIO SOL --out DIR`: pictures of a solution (the
// paper's Figs. 9-13). The drawing is the Python tool
// deconflict_tools.plot_solution (matplotlib); this command reads both files
// first with the library's own readers, so a bad scenario or solution is
// refused with the same one line as everywhere else, before Python starts,
// and hands the tool the separation margins over time worked out by the
// library (detectors/separation.hpp) in a temporary file. Also here: how the
// CLI finds and starts the Python tools (run_python_tool).
#include "apps/cli.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "detectors/exact.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

extern char** environ;

namespace deconflict::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kPackage = "deconflict_tools";
constexpr std::string_view kPythonPath = "PYTHONPATH=";

struct PlotOptions {
  std::string scenario;
  std::string solution;
  std::string out = ".";
};


// Runs args[0] with args and the environment env, and waits; its exit
// status, or 2 when it died of a signal (the tools' own errors already exit 2).
int run_and_wait(std::vector<std::string> args, std::vector<std::string> env) {
  const auto pointers = [](std::vector<std::string>& strings) {
    std::vector<char*> out;
    for (std::string& s : strings) out.push_back(s.data());
    out.push_back(nullptr);
    return out;
  };
  std::vector<char*> argv = pointers(args), envp = pointers(env);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), envp.data()) != 0)
    throw InputError(std::string("cannot start ") + argv[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw InputError(std::string("lost track of ") + args[0]);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitBadInput;
}

// The closest pairs the separation picture shows, and its time resolution.
constexpr int kPlotPairs = 10;
constexpr int kPlotSamples = 2000;

// A file in the temporary folder, removed when this goes out of scope.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& content) {
    std::string name = (fs::temp_directory_path() / "deconflict-margins-XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw InputError("cannot create a temporary file in " + fs::temp_directory_path().string());
    ::close(fd);
    path_ = name;
    write_file_atomically(path_, content);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

int run_plot(const PlotOptions& o) {
  // The tool reads the two files again itself; the margins come from here.
  const Scenario scenario = read_scenario(o.scenario);
  const Solution solution = read_solution(o.solution, scenario);
  const double reach = default_reach(scenario);
  const MarginSeries margins = plan_margins(scenario, solution, ExactDetector().report(scenario, solution),
                                            kPlotSamples, kPlotPairs, reach);
  const TemporaryFile data(nlohmann::json{{"reach", reach}, {"margins", margins_json(margins)}}.dump());
  return run_python_tool("plot_solution", {o.scenario, o.solution, "--out", o.out, "--margins", data.path()},
                         "plot");
}

// The folder that holds the package deconflict_tools/: scripts/ beside an
// installed executable (PREFIX/bin, PREFIX/share/deconflict), in the source
// tree above a build folder (SOURCE/build-x/apps), or in the source tree the
// build came from.
std::optional<fs::path> find_python_tools() {
  std::vector<fs::path> places;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    places.push_back(exe.parent_path() / "../share/deconflict/scripts");
    places.push_back(exe.parent_path() / "../../scripts");
  }
#ifdef DECONFLICT_SOURCE_DIR
  places.push_back(fs::path(DECONFLICT_SOURCE_DIR) / "scripts");
#endif
  for (const fs::path& p : places)
    if (fs::is_regular_file(p / kPackage / "__init__.py", ec)) return fs::weakly_canonical(p, ec);
  return std::nullopt;
}

// This process's environment with `folder` first on PYTHONPATH.
std::vector<std::string> environment_with_python_path(const fs::path& folder) {
  std::vector<std::string> env;
  std::string path = std::string(kPythonPath) + folder.string();
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view entry(*e);
    if (!entry.starts_with(kPythonPath)) env.emplace_back(entry);
    else if (entry.size() > kPythonPath.size()) path += ":" + std::string(entry.substr(kPythonPath.size()));
  }
  env.push_back(std::move(path));
  return env;
}

}  // namespace

int run_python_tool(const std::string& module, std::vector<std::string> args, const std::string& command) {
  if (::access(kPython, X_OK) != 0)
    throw InputError(command + " needs " + kPython + " (Python 3 with matplotlib); not found");
  const auto tools = find_python_tools();
  if (!tools)
    throw InputError(command + " needs scripts/" + kPackage +
                     " (looked beside the executable and in the source tree); not found");
  // -P: the current folder (a study folder, say) does not go on the path,
  // where a file named like a standard module would shadow it.
  args.insert(args.begin(), {kPython, "-P", "-m", std::string(kPackage) + "." + module});
  return run_and_wait(std::move(args), environment_with_python_path(*tools));
}

void add_plot(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "pictures of a solution: top and 3D views, altitude and speed, separation margins against time");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md)")->required();
  cmd->add_option("SOL", o->solution, "solution file (docs/FORMATS.md)")->required();
  cmd->add_option("--out", o->out,
                  "folder for top.png, 3d.png, altitude-speed.png and separation.png (created if missing)")
      ->capture_default_str();
  cmd->callback([o, &action] { action = [o] { return run_plot(*o); }; });
}

}  // namespace deconflict::cli
