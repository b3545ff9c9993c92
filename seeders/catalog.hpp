// The seeders by name, for the CLI (`--seeder NAME`, `--set NAME.KEY=VALUE`,
// `deconflict list`) and the study runner: their descriptions with typed
// parameters, and a factory that checks parameters against them.
#pragma once

#include "core/params.hpp"
#include "seeders/seeder.hpp"

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace deconflict {

// identity, one-at-a-time, two-velocity, vertical, roundabout, priority and auto, with one-line
// docs and their parameters. Parameter names are unique across seeders, so
// auto takes every other seeder's parameters under the same names.
std::vector<ComponentInfo> seeder_catalog();

// The seeder called name with params (unset ones take their defaults).
// InputError for an unknown name (the message lists the known ones), an
// unknown parameter or a value out of its range. A seeder that can stop
// early (priority) gives up at `deadline` with a note.
std::unique_ptr<Seeder> make_seeder(const std::string& name, const ParamValues& params = {},
                                    std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);

}  // namespace deconflict
