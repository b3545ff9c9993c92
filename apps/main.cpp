// deconflict: detect and resolve conflicts between UAVs flying 4D
// trajectories. See README.md and docs/FORMATS.md for the commands and exit statuses.
#include "apps/cli.hpp"
#include "core/error.hpp"
#include "optimizers/plugins.hpp"

#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace deconflict;

// CLI11's own error codes are not docs/FORMATS.md's: usage errors are status 2, help 0.
int usage_error(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
    std::ostringstream out;
    const int code = app.exit(e, out, std::cerr);
    std::cout << out.str();
    return code;
  }
  std::string what = e.what();
  std::cerr << "deconflict: " << what << " (see --help)\n";
  return cli::kExitBadInput;
}

struct Command {
  const char* name;
  void (*add)(CLI::App& app, cli::Action& action);
};

// In the order --help lists them.
constexpr Command kCommands[] = {
    {"detect", cli::add_detect}, {"evaluate", cli::add_evaluate}, {"solve", cli::add_solve},
    {"generate", cli::add_generate}, {"convert", cli::add_convert}, {"list", cli::add_list}, {"demo", cli::add_demo},
    {"plot", cli::add_plot}, {"study", cli::add_study}, {"suite", cli::add_suite},
    {"view", cli::add_view},
};

// The command word: the first argument that is neither an option nor the
// value of --plugin; empty when there is none, or a help flag comes first.
std::string command_word(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") return {};
    if (arg == "--plugin") {
      ++i;
      continue;
    }
    if (!arg.starts_with("-")) return arg;
  }
  return {};
}

std::string command_names() {
  std::string names;
  for (const Command& c : kCommands) names += (names.empty() ? "" : ", ") + std::string(c.name);
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deconflict: detect and resolve conflicts between UAVs flying 4D trajectories"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("deconflict 0.1.0"));
  cli::Action action;
  // Plugins register optimizers and seeders (optimizers/plugins.hpp): the
  // files in DECONFLICT_PLUGINS, then those given here, before any command.
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "shared library registering optimizers or seeders (extern \"C\" deconflict_register()), "
                 "repeatable; DECONFLICT_PLUGINS lists more, separated by ':'")
      ->type_name("FILE");
  app.fallthrough();  // --plugin also after the command's name
  // Only the command asked for is built: building all eleven costs more than
  // a small solve. Without one (--help, --version) all are, for the help.
  const std::string word = command_word(argc, argv);
  bool known = false;
  for (const Command& c : kCommands)
    if (word.empty() || word == c.name) {
      c.add(app, action);
      known = true;
    }
  // CLI11 would answer a misspelt command with "A subcommand is required".
  if (!known) {
    std::cerr << "deconflict: unknown command '" << word << "' (commands: " << command_names() << "; see --help)\n";
    return cli::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e);
  }
  try {
    load_plugins_from_environment();
    for (const std::string& plugin : plugins) load_plugin(plugin);
    return action();
  } catch (const InputError& e) {
    std::cerr << "deconflict: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    // Anything else is our bug, not the user's input: say so plainly.
    std::cerr << "deconflict: internal error: " << e.what() << "\n";
    return 3;
  }
}
