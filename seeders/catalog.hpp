// The seeders by name, for the CLI (`--seeder NAME`, `--set NAME.KEY=VALUE`,
// `deconflict list`) and the study runner: their descriptions with typed
// parameters, and a factory that checks parameters against them.
#pragma once

#include "core/params.hpp"
#include "seeders/seeder.hpp"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace deconflict {

// identity, one-at-a-time, two-velocity, vertical, roundabout, priority and auto, with one-line
// docs and their parameters, then the seeders registered at run time. The
// built-in parameter names are unique across seeders, so auto takes every
// other built-in seeder's parameters under the same names.
std::vector<ComponentInfo> seeder_catalog();
// The entry of the seeder called `name`; InputError naming the known ones
// when there is none. Cheaper than searching seeder_catalog().
ComponentInfo seeder_component(const std::string& name);

// A seeder added at run time: its description and a factory given the
// checked parameters and the deadline (which it may ignore).
struct SeederEntry {
  ComponentInfo info;
  std::function<std::unique_ptr<Seeder>(const ParamValues& params,
                                        std::optional<std::chrono::steady_clock::time_point> deadline)>
      make;
};

// Adds a seeder for the rest of the process (auto does not try it; name it
// with --seeder). Thread-safe. InputError for an empty name, a character
// outside [A-Za-z0-9_:.-], a name taken, an empty factory or a default outside
// its range.
void register_seeder(SeederEntry entry);
// Removes a seeder registered at run time; false when there is none.
bool unregister_seeder(const std::string& name);

// The seeder called name with params (unset ones take their defaults).
// InputError for an unknown name (the message lists the known ones), an
// unknown parameter or a value out of its range. A seeder that can stop
// early (priority) gives up at `deadline` with a note.
std::unique_ptr<Seeder> make_seeder(const std::string& name, const ParamValues& params = {},
                                    std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);

}  // namespace deconflict
