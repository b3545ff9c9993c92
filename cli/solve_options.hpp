// The solver's options as `solve` and `demo` read them from their command
// line (and bench/'s study programs with them): the choices (optimizer,
// seeder, ...), --set COMPONENT.KEY=VALUE and the budget.
#pragma once

#include "solver/solve.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace deconflict::cli {

// Each --set COMPONENT.KEY=VALUE into options.params (a named choice by
// name, lns.inner=pso); InputError otherwise.
void apply_sets(const std::vector<std::string>& sets, SolveOptions& options);
// The budget of --time, --evaluations, --iterations and --target, checked.
Budget make_budget(std::optional<double> time_s, std::optional<long long> evaluations,
                   std::optional<long long> iterations, std::optional<double> target);
void add_solve_options(CLI::App& cmd, SolveOptions& s);
void add_budget_options(CLI::App& cmd, std::optional<double>& time_s, std::optional<long long>& evaluations,
                        std::optional<long long>& iterations, std::optional<double>& target);

}  // namespace deconflict::cli
