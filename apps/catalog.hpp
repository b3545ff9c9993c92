// Every catalog of named components, gathered for `deconflict list` and for
// checking `--set` names: the one place the CLI learns what exists.
#pragma once

#include "core/params.hpp"

#include <string>
#include <vector>

namespace deconflict::cli {

struct CatalogSection {
  std::string kind;   // the key of `list --json`: "optimizers", "seeders", ...
  std::string title;  // the heading of `list`
  std::vector<ComponentInfo> items;
};

std::vector<CatalogSection> full_catalog();

// The value `text` gives parameter `param` of `component`: a number, or a
// name of that parameter's named choice (`lns.inner=pso`); InputError
// otherwise. The catalog is gathered only for a name.
double component_param_value(const std::string& component, const std::string& param, const std::string& text);

}  // namespace deconflict::cli
