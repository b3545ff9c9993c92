// `deconflict generate`: write a batch of scenarios of a named family.
#include "apps/cli.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/params.hpp"
#include "generators/families.hpp"
#include "geo/geo_files.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace deconflict::cli {

namespace {

struct GenerateOptions {
  std::string family;
  std::optional<int> uavs;
  std::optional<double> size;
  int count = 1;
  long long seed = 1;
  std::string out = "scenarios";
  std::vector<std::string> sets;
  bool geojson = false;
  std::string origin;
};

int run_generate(const GenerateOptions& o) {
  if (o.count < 1) throw InputError("--count must be at least 1, got " + std::to_string(o.count));
  std::map<std::string, double> values;
  for (const std::string& text : o.sets) {
    const auto [key, value] = parse_assignment(text);
    values[key] = value;
  }
  if (o.uavs) values["uavs"] = *o.uavs;
  if (o.size) values["size"] = *o.size;
  values["seed"] = static_cast<double>(o.seed);
  const FamilyOptions options = family_options(o.family, values);
  const GeoPoint origin = o.origin.empty() ? kDefaultOrigin : parse_origin(o.origin, "--origin");
  if (!o.origin.empty() && !o.geojson) throw InputError("--origin places GeoJSON files: give --geojson too");
  // Generate every scenario before writing any, so bad options write nothing.
  std::vector<Scenario> batch;
  batch.reserve(static_cast<std::size_t>(o.count));
  for (int k = 0; k < o.count; ++k) batch.push_back(generate_scenario(o.family, options, k));
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw InputError(o.out + ": cannot create directory: " + ec.message());
  for (const Scenario& sc : batch) {
    const std::string path = (std::filesystem::path(o.out) / (sc.name + (o.geojson ? ".geojson" : ".json"))).string();
    write_scenario_file(path, sc, origin);
    std::cout << path << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_generate(CLI::App& app, Action& action) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate", "write COUNT scenario files of a family (see `deconflict list`)");
  cmd->add_option("FAMILY", o->family, "scenario family: random, circle, head-on, crossing, ...")->required();
  cmd->add_option("--uavs", o->uavs, "number of UAVs (default: the family's)");
  cmd->add_option("--size", o->size, "side of the square workspace in metres (default: the family's)");
  cmd->add_option("--count", o->count, "number of scenarios")->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed; the same seed gives the same files")->capture_default_str();
  cmd->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  cmd->add_option("--set", o->sets, "family parameter KEY=VALUE (see `deconflict list`), e.g. speed=1.2");
  cmd->add_flag("--geojson", o->geojson, "write GeoJSON (NAME.geojson, WGS84) instead of the JSON scenario file");
  cmd->add_option("--origin", o->origin,
                  "LON,LAT[,HEIGHT]: where the local origin (0, 0, 0) is on the Earth, with --geojson "
                  "(default: Seville, -5.9845,37.3891,0)");
  cmd->callback([o, &action] { action = [o] { return run_generate(*o); }; });
}

}  // namespace deconflict::cli
