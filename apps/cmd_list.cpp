// `deconflict list`: every named component with its parameters and defaults,
// as a table or (--json) as data for tuners: docs/FORMATS.md.
#include "apps/cli.hpp"
#include "solver/catalog.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

namespace deconflict::cli {

namespace {

std::string range_of(const ParamSpec& p) {
  if (is_choice(p)) return "one of " + joined_names(choice_names(p));
  std::ostringstream out;
  out << "[" << p.min << ", " << p.max << "]" << (p.integer ? " integer" : "");
  return out.str();
}

void print_section(const std::string& title, const std::vector<ComponentInfo>& items) {
  std::cout << title << ":\n";
  for (const ComponentInfo& info : items) {
    std::cout << "  " << std::left << std::setw(24) << info.name << " " << info.doc << "\n";
    for (const ParamSpec& p : info.params) {
      std::cout << "      " << std::setw(22) << p.name << " = " << std::setw(8) << param_text(p, p.default_value) << " "
                << std::setw(22) << range_of(p) << " " << p.doc << "\n";
    }
  }
  std::cout << "\n";
}

// A bound JSON can hold, or null for an unbounded one.
nlohmann::json bound(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json parameter_json(const ParamSpec& p) {
  nlohmann::json j = {{"name", p.name}, {"doc", p.doc}, {"integer", p.integer}};
  j["default"] = p.integer ? nlohmann::json(static_cast<long long>(p.default_value)) : nlohmann::json(p.default_value);
  j["min"] = bound(p.min);
  j["max"] = bound(p.max);
  // A named choice: the value may be given by name or by its index.
  if (is_choice(p)) {
    const std::vector<std::string> names = choice_names(p);
    j["choices"] = names;
    j["max"] = static_cast<double>(names.size()) - 1.0;
    j["default_name"] = names[static_cast<std::size_t>(p.default_value)];
  }
  return j;
}

nlohmann::json catalog_json() {
  nlohmann::json out = nlohmann::json::object();
  for (const CatalogSection& section : full_catalog()) {
    nlohmann::json& items = out[section.kind] = nlohmann::json::array();
    for (const ComponentInfo& info : section.items) {
      nlohmann::json params = nlohmann::json::array();
      for (const ParamSpec& p : info.params) params.push_back(parameter_json(p));
      const nlohmann::json item = {{"name", info.name}, {"doc", info.doc}, {"parameters", params}};
      // "chain" is no optimizer of its own (a reserved name): its share is set as chain.share.
      if (section.kind == "optimizers" && info.name == "chain")
        out["chain"] = item;
      else
        items.push_back(item);
    }
  }
  return out;
}

int run_list(bool json) {
  if (json) {
    std::cout << catalog_json().dump(1) << "\n";
    return kExitOk;
  }
  for (const CatalogSection& section : full_catalog()) print_section(section.title, section.items);
  std::cout << "Set a parameter with --set NAME.KEY=VALUE (e.g. --set pso.swarm=40).\n";
  return kExitOk;
}

}  // namespace

void add_list(CLI::App& app, Action& action) {
  CLI::App* cmd = app.add_subcommand(
      "list", "the optimizers, seeders, detectors, encodings and scenario families, with parameters and defaults");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "the catalogue as one JSON object: kinds, names, docs, parameters (docs/FORMATS.md)");
  cmd->callback([&action, json] { action = [json] { return run_list(*json); }; });
}

}  // namespace deconflict::cli
