#include "geo/geo_files.hpp"

#include "core/error.hpp"
#include "geo/geojson.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace deconflict {

bool is_geojson_path(const std::string& path) {
  constexpr std::string_view kExtension = ".geojson";
  return path.size() >= kExtension.size() && path.compare(path.size() - kExtension.size(), kExtension.size(), kExtension) == 0;
}

ScenarioFile read_scenario_file(const std::string& path) {
  if (!is_geojson_path(path)) return {read_scenario(path), std::nullopt};
  GeoScenario geo = geo_scenario_from_json(read_json_file(path), path);
  return {std::move(geo.scenario), geo.origin};
}

Solution read_solution_file(const std::string& path, const ScenarioFile& file) {
  if (!is_geojson_path(path)) return read_solution(path, file.scenario);
  return geo_solution_from_json(read_json_file(path), file.scenario, file.origin.value_or(kDefaultOrigin), path);
}

void write_scenario_file(const std::string& path, const Scenario& scenario, const GeoPoint& origin) {
  if (!is_geojson_path(path)) return write_scenario(path, scenario);
  write_file_atomically(path, geo_scenario_to_json(scenario, origin).dump(1) + "\n");
}

void write_solution_file(const std::string& path, const Scenario& scenario, const SolutionRecord& record,
                         const GeoPoint& origin) {
  if (!is_geojson_path(path)) return write_solution(path, scenario, record);
  write_file_atomically(path, geo_solution_to_json(scenario, record, origin).dump(1) + "\n");
}

GeoPoint parse_origin(const std::string& text, const std::string& option) {
  const auto refuse = [&](const std::string& why) -> GeoPoint {
    throw InputError(option + ": " + why + " (give LON,LAT or LON,LAT,HEIGHT in degrees and m), got '" + text + "'");
  };
  std::vector<double> values;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      return refuse("not a number");
    }
    if (used != part.size() || !std::isfinite(v)) return refuse("not a number");
    values.push_back(v);
  }
  if (values.size() < 2 || values.size() > 3) return refuse("needs 2 or 3 numbers");
  const GeoPoint g{values[0], values[1], values.size() == 3 ? values[2] : 0.0};
  if (std::abs(g.lon) > 180.0) return refuse("longitude outside [-180, 180]");
  if (std::abs(g.lat) > 90.0) return refuse("latitude outside [-90, 90]");
  if (std::abs(g.height) > 1e4) return refuse("height outside [-1e4, 1e4] m");
  return g;
}

GeoPoint origin_for(const ScenarioFile& file, const std::optional<GeoPoint>& given) {
  if (given) return *given;
  return file.origin.value_or(kDefaultOrigin);
}

}  // namespace deconflict
