// The scenario and solution files the commands read and write, chosen by
// extension: a path ending in ".geojson" is GeoJSON (geo/geojson.hpp), any
// other the JSON files of docs/FORMATS.md. A scenario read from GeoJSON
// keeps its origin, so its solution is drawn back where it came from.
#pragma once

#include "core/json_io.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "geo/local_frame.hpp"

#include <optional>
#include <string>

namespace deconflict {

bool is_geojson_path(const std::string& path);

struct ScenarioFile {
  Scenario scenario;
  std::optional<GeoPoint> origin;  // a GeoJSON file's; none for a JSON scenario (local coordinates only)
};

ScenarioFile read_scenario_file(const std::string& path);
// A GeoJSON solution is read in the frame of its own origin, else of the
// scenario's, else kDefaultOrigin's (where a JSON scenario is drawn).
Solution read_solution_file(const std::string& path, const ScenarioFile& file);

// GeoJSON at `origin` or JSON, by the extension of `path`; atomically.
void write_scenario_file(const std::string& path, const Scenario& scenario, const GeoPoint& origin);
void write_solution_file(const std::string& path, const Scenario& scenario, const SolutionRecord& record,
                         const GeoPoint& origin);

// "LON,LAT" or "LON,LAT,HEIGHT" (degrees, degrees, m above the WGS84
// ellipsoid); InputError naming `option` otherwise.
GeoPoint parse_origin(const std::string& text, const std::string& option);

// The origin a GeoJSON file written for `file` uses: `given` (an --origin),
// else the scenario's own, else kDefaultOrigin.
GeoPoint origin_for(const ScenarioFile& file, const std::optional<GeoPoint>& given);

}  // namespace deconflict
