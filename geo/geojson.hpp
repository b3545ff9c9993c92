// Scenarios and solutions as GeoJSON (RFC 7946) FeatureCollections, for GIS
// tools (QGIS, kepler.gl) and UTM data: one LineString Feature per flight,
// positions [longitude, latitude, height] in WGS84, times in its properties.
// Coordinates go through the local tangent plane at the collection's origin
// (geo/local_frame.hpp), so a scenario read from GeoJSON is the scenario of
// docs/FORMATS.md in metres, checked by the same rules (core/json_io.hpp)
// once its geography is. docs/FORMATS.md, "GeoJSON", has the fields.
#pragma once

#include "core/json_io.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "geo/local_frame.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace deconflict {

// A scenario with the place its local frame's origin is on the Earth.
struct GeoScenario {
  Scenario scenario;
  GeoPoint origin;
};

// InputError "SOURCE: features[i] (id "X"): FIELD: reason" for anything that
// is not a FeatureCollection of LineStrings with [lon, lat, height]
// positions in range, or lacks a flight's times, or breaks a rule of the
// scenario file (then the field is named as in a scenario file, uavs[i]
// being features[i]).
GeoScenario geo_scenario_from_json(const nlohmann::json& j, const std::string& source);
nlohmann::ordered_json geo_scenario_to_json(const Scenario& scenario, const GeoPoint& origin);

// The trajectories of a solution written by geo_solution_to_json (or by
// hand: a LineString and its `times` per flight), matched to the scenario by
// id; checked like a solution file's.
Solution geo_solution_from_json(const nlohmann::json& j, const Scenario& scenario, const GeoPoint& origin,
                                const std::string& source);
// The solution file's verdicts and cost, and per flight its trajectory with
// its times, delay (arrival - ETA) and deviations from its route.
nlohmann::ordered_json geo_solution_to_json(const Scenario& scenario, const SolutionRecord& record, const GeoPoint& origin);

}  // namespace deconflict
