// Shared plumbing of the `deconflict` subcommands: each subcommand file adds
// itself to the CLI11 app and returns the action to run once parsing is done;
// main() maps InputError to one line on stderr and exit status 2 (docs/FORMATS.md).
#pragma once

#include "core/conflict.hpp"
#include "core/number_text.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/separation.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace deconflict::cli {

// Exit statuses of docs/FORMATS.md.
inline constexpr int kExitOk = 0;
inline constexpr int kExitNoFeasible = 1;
inline constexpr int kExitBadInput = 2;

using Action = std::function<int()>;

// Each registers its subcommand on app and sets *action when it is chosen.
void add_detect(CLI::App& app, Action& action);
void add_evaluate(CLI::App& app, Action& action);
void add_generate(CLI::App& app, Action& action);
void add_convert(CLI::App& app, Action& action);
void add_list(CLI::App& app, Action& action);
void add_solve(CLI::App& app, Action& action);
void add_demo(CLI::App& app, Action& action);
void add_plot(CLI::App& app, Action& action);
void add_study(CLI::App& app, Action& action);
void add_suite(CLI::App& app, Action& action);
void add_view(CLI::App& app, Action& action);

// Runs the Python tool `python3 -m deconflict_tools.MODULE ARGS` (the
// package in scripts/, found beside an installed executable or in the source
// tree: apps/cmd_plot.cpp) with the package on PYTHONPATH, and waits; its
// exit status, or 2 when it died of a signal. InputError, naming `command`,
// when Python or the package is missing.
int run_python_tool(const std::string& module, std::vector<std::string> args, const std::string& command);

// Separation margins of a plan for pictures (apps/cmd_view.cpp): `samples`
// instants plus the conflicts' ends and middles, the `pairs` closest pairs,
// margins above `reach` not examined; default_reach() is twice the largest
// envelope. margins_json() gives them as the page and deconflict_tools.plot_solution read
// them: times, worst, worst_a, worst_b, pairs [{a, b, least, margin}].
MarginSeries plan_margins(const Scenario& sc, const Solution& plan, const std::vector<Conflict>& conflicts,
                          int samples, int pairs, double reach);
double default_reach(const Scenario& sc);
nlohmann::json margins_json(const MarginSeries& m);

}  // namespace deconflict::cli
