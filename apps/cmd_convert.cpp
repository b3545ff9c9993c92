// `deconflict convert`: a scenario or a solution from JSON to GeoJSON or
// back, through the local tangent plane at an origin (geo/geo_files.hpp).
#include "apps/cli.hpp"
#include "core/error.hpp"
#include "geo/geo_files.hpp"
#include "solver/solve.hpp"

#include <iostream>
#include <memory>
#include <optional>

namespace deconflict::cli {

namespace {

struct ConvertOptions {
  std::string in;
  std::string out;
  std::string scenario;  // given: `in` is a solution of it
  std::optional<std::string> origin;
};

int run_convert(const ConvertOptions& o) {
  if (o.out == "-") throw InputError("OUT: give a file name (.geojson for GeoJSON, else JSON)");
  const std::optional<GeoPoint> given =
      o.origin ? std::optional<GeoPoint>(parse_origin(*o.origin, "--origin")) : std::nullopt;
  if (o.scenario.empty()) {
    const ScenarioFile file = read_scenario_file(o.in);
    const GeoPoint origin = origin_for(file, given);
    write_scenario_file(o.out, file.scenario, origin);
    std::cout << o.out << ": scenario " << file.scenario.name << ", " << file.scenario.size() << " UAVs, origin "
              << origin.lon << "," << origin.lat << "," << origin.height << "\n";
    return kExitOk;
  }
  const ScenarioFile file = read_scenario_file(o.scenario);
  // The verdicts are recomputed with the exact detector, as solve states them.
  const SolutionRecord record = checked_record(file.scenario, read_solution_file(o.in, file));
  write_solution_file(o.out, file.scenario, record, origin_for(file, given));
  std::cout << o.out << ": solution of " << file.scenario.name << ", " << (record.feasible ? "feasible" : "not feasible")
            << ", cost " << fixed(record.cost.total(), 4) << "\n";
  return kExitOk;
}

}  // namespace

void add_convert(CLI::App& app, Action& action) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "a scenario (or with --scenario a solution) from JSON to GeoJSON or back, by the files' extensions");
  cmd->add_option("IN", o->in, "scenario or solution file (.geojson: GeoJSON, else JSON)")->required();
  cmd->add_option("OUT", o->out, "file to write (.geojson: GeoJSON, else JSON)")->required();
  cmd->add_option("--scenario", o->scenario, "IN is a solution of this scenario (JSON or GeoJSON)");
  cmd->add_option("--origin", o->origin,
                  "LON,LAT[,HEIGHT]: where the local origin (0, 0, 0) is, for GeoJSON written from local "
                  "coordinates (default: a GeoJSON scenario's own origin, else Seville, -5.9845,37.3891,0)");
  cmd->callback([o, &action] { action = [o] { return run_convert(*o); }; });
}

}  // namespace deconflict::cli
