// Every catalogue of named components gathered in one list: the optimizers
// (the registry's), seeders, encodings, detectors and scenario families,
// each component with its typed parameters. `deconflict list` prints it
// (and `list --json` writes it), the Python module's catalog() gives it,
// and --set, study files and the Python module's params look a parameter
// up in it.
#pragma once

#include "core/params.hpp"

#include <optional>
#include <string>
#include <vector>

namespace deconflict {

struct CatalogSection {
  std::string kind;   // the key of `list --json` and of Python's catalog(): "optimizers", "seeders", ...
  std::string title;  // the heading of `list`
  std::vector<ComponentInfo> items;
};

// The sections in `list`'s order.
std::vector<CatalogSection> full_catalog();

// The parameter `param` of the component called `component`, from the first
// section that has one; nothing when none does.
std::optional<ParamSpec> find_component_param(const std::string& component, const std::string& param);

// The value `text` gives parameter `param` of `component`: a number, or a
// name of that parameter's named choice (`lns.inner=pso`); InputError
// otherwise. The catalogue is gathered only for a name.
double component_param_value(const std::string& component, const std::string& param, const std::string& text);

}  // namespace deconflict
