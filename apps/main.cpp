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
  cli::add_detect(app, action);
  cli::add_evaluate(app, action);
  cli::add_solve(app, action);
  cli::add_generate(app, action);
  cli::add_list(app, action);
  cli::add_demo(app, action);
  cli::add_plot(app, action);
  cli::add_study(app, action);
  cli::add_suite(app, action);
  cli::add_view(app, action);
  // CLI11 would answer a misspelt command with "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == word;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "deconflict: unknown command '" << word << "' (commands: " << names << "; see --help)\n";
      return cli::kExitBadInput;
    }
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
