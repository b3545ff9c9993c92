// GeoJSON scenarios and solutions: the round trip through WGS84 to a
// millimetre (in fact to nanometres), a hand-written file read with its
// defaults, and the refusals of what is not a flight plan.
#include "geo/geojson.hpp"
#include "geo/local_frame.hpp"

#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/solution.hpp"
#include "generators/families.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <functional>
#include <string>

namespace deconflict {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr double kMillimetre = 1e-3;

Scenario urban_scenario(int uavs) {
  return generate_scenario("urban", family_options("urban", {{"uavs", uavs}}), 0);
}

double largest_gap(const Scenario& a, const Scenario& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < a.uavs.size(); ++i)
    for (std::size_t k = 0; k < a.uavs[i].waypoints.size(); ++k)
      gap = std::max(gap, (a.uavs[i].waypoints[k] - b.uavs[i].waypoints[k]).cwiseAbs().maxCoeff());
  return gap;
}

TEST(LocalFrame, DistancesFromTheOriginAreGeodesicAndHeightsStayHeights) {
  const LocalFrame frame(kDefaultOrigin);
  const GeoPoint g = frame.to_geo(Vec3(12000.0, -5000.0, 80.0));
  double distance = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(kDefaultOrigin.lat, kDefaultOrigin.lon, g.lat, g.lon, distance);
  EXPECT_NEAR(distance, 13000.0, 1e-6);  // sqrt(12000^2 + 5000^2)
  EXPECT_DOUBLE_EQ(g.height, 80.0);
  EXPECT_GT(g.lon, kDefaultOrigin.lon);  // east
  EXPECT_LT(g.lat, kDefaultOrigin.lat);  // south
  EXPECT_LT((frame.to_local(g) - Vec3(12000.0, -5000.0, 80.0)).norm(), 1e-8);
}

TEST(GeoJson, ScenarioRoundTripIsExactToAMillimetre) {
  const Scenario s = urban_scenario(300);
  const GeoPoint origin{2.3522, 48.8566, 35.0};
  const json text = json::parse(geo_scenario_to_json(s, origin).dump());
  const GeoScenario back = geo_scenario_from_json(text, "s.geojson");
  EXPECT_EQ(back.origin.lon, origin.lon);
  EXPECT_EQ(back.origin.lat, origin.lat);
  EXPECT_EQ(back.origin.height, origin.height);
  EXPECT_LT(largest_gap(s, back.scenario), kMillimetre);
  EXPECT_LT(largest_gap(s, back.scenario), 1e-7);  // what GeographicLib gives
  // Everything else is carried as it is.
  json a = scenario_to_json(s);
  json b = scenario_to_json(back.scenario);
  for (json* j : {&a, &b})
    for (json& u : (*j)["uavs"]) u.erase("waypoints");
  EXPECT_EQ(a, b);
}

TEST(GeoJson, SolutionRoundTripIsExactToAMillimetreWithDelayAndDeviation) {
  const Scenario s = urban_scenario(20);
  SolutionRecord record;
  record.solution = nominal_plan(s);
  // F3 flies 40 m to the side of its cruise and arrives 5 s late.
  Trajectory4D& t = record.solution.trajectories[3];
  Trajectory4D moved;
  const std::vector<Point4D> p = t.points();
  const double half = (p[2].p - p[1].p).norm() / 2;
  moved.push_back(p[0].t, p[0].p);
  moved.push_back(p[1].t, p[1].p);
  const Vec3 cruise = p[2].p - p[1].p;
  const Vec3 side = Vec3(-cruise.y(), cruise.x(), 0.0).normalized() * 40.0;
  moved.push_back(0.5 * (p[1].t + p[2].t), 0.5 * (p[1].p + p[2].p) + side);
  moved.push_back(p[2].t + 5.0, p[2].p);
  moved.push_back(p[3].t + 5.0, p[3].p);
  t = moved;
  const GeoPoint origin = kDefaultOrigin;
  const json text = json::parse(geo_solution_to_json(s, record, origin).dump());
  const json& f3 = text["features"][3]["properties"];
  EXPECT_EQ(f3["id"], "F3");
  EXPECT_DOUBLE_EQ(f3["delay_s"].get<double>(), 5.0);
  EXPECT_NEAR(f3["max_deviation_m"].get<double>(), 40.0, 1e-6);
  EXPECT_NEAR(f3["extra_length_m"].get<double>(), 2 * std::hypot(half, 40.0) - 2 * half, 1e-6);
  EXPECT_EQ(text["features"][0]["properties"]["delay_s"], 0.0);

  const Solution back = geo_solution_from_json(text, s, origin, "sol.geojson");
  double gap = 0.0;
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    const auto& a = record.solution.trajectories[i].points();
    const auto& b = back.trajectories[i].points();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].t, b[k].t);
      gap = std::max(gap, (a[k].p - b[k].p).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(gap, kMillimetre);
}

// A file as a GIS user writes it: no deconflict member, one envelope a flight.
json hand_written() {
  return json::parse(R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[-5.99, 37.38, 5], [-5.98, 37.39, 60]]},
     "properties": {"id": "A", "start_time": 10, "eta": 100, "speed_min": 5, "speed_max": 25,
                    "envelope": [{"center": [0, 0, 0], "half_size": [25, 25, 5]}]}},
    {"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[-5.98, 37.38, 5], [-5.99, 37.39, 60]]},
     "properties": {"id": "B", "start_time": 0, "eta": 90, "speed_min": 5, "speed_max": 25,
                    "envelope": [{"center": [0, 0, 0], "half_size": [25, 25, 5]}]}}]})");
}

TEST(GeoJson, AFileWithoutHeaderGetsTheSouthWestOriginAndTheRoutesBox) {
  const GeoScenario g = geo_scenario_from_json(hand_written(), "mine.geojson");
  EXPECT_EQ(g.origin.lon, -5.99);
  EXPECT_EQ(g.origin.lat, 37.38);
  EXPECT_EQ(g.scenario.name, "mine");
  EXPECT_EQ(g.scenario.presence, Presence::in_flight);
  const Vec3 a0 = g.scenario.uavs[0].waypoints[0];
  EXPECT_NEAR(a0.norm(), 5.0, 1e-9);  // at the origin, 5 m up
  EXPECT_LT((g.scenario.workspace.min - Vec3(-25, -25, 0)).norm(), 1e-9);
  EXPECT_GT(g.scenario.workspace.max.x(), 880.0);  // 0.01 degree of longitude at 37.4 N is 885 m
  EXPECT_NEAR(g.scenario.workspace.max.z(), 65.0, 1e-9);
}

// What geo_scenario_from_json refuses `j` with; "" when it reads it.
std::string refusal(const json& j) {
  try {
    geo_scenario_from_json(j, "bad.geojson");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

json edited(const std::function<void(json&)>& edit) {
  json j = hand_written();
  edit(j);
  return j;
}

TEST(GeoJson, RefusesWhatIsNotAFlightPlanNamingTheFeatureAndTheField) {
  EXPECT_EQ(refusal(hand_written()), "");
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][1]["geometry"] = {{"type", "Point"}, {"coordinates", {1, 2}}}; })),
              HasSubstr("bad.geojson: features[1] (id \"B\"): geometry.type: must be \"LineString\", got \"Point\""));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["properties"].erase("eta"); })),
              HasSubstr("features[0] (id \"A\"): properties.eta: required field is missing"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["properties"].erase("start_time"); })),
              HasSubstr("properties.start_time: required field is missing"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][1]["geometry"]["coordinates"][1][1] = 95.0; })),
              HasSubstr("features[1] (id \"B\"): geometry.coordinates[1][1]: latitude must be in [-90, 90], got 95"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["geometry"]["coordinates"][0][0] = -181; })),
              HasSubstr("longitude must be in [-180, 180]"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["geometry"]["coordinates"][0] = {-5.99, 37.38}; })),
              HasSubstr("geometry.coordinates[0]: must be [longitude, latitude, height] (3 numbers), got an array of 2"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["geometry"]["coordinates"] = {{-5.99, 37.38, 5}}; })),
              HasSubstr("must hold at least 2 positions, got 1"));
  // 30 degrees away from the origin is no local frame.
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["geometry"]["coordinates"][1] = {25.0, 37.38, 5}; })),
              HasSubstr("beyond the input limits"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["properties"]["colour"] = "red"; })),
              HasSubstr("properties.colour: unknown field"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][0]["properties"].erase("envelope"); })),
              HasSubstr("properties.envelope: required field is missing"));
  EXPECT_THAT(refusal(edited([](json& j) { j["type"] = "Feature"; })), HasSubstr("type: must be \"FeatureCollection\""));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"] = json::array(); })), HasSubstr("at least one flight"));
  EXPECT_THAT(refusal(edited([](json& j) { j["deconflict"] = {{"kind", "solution"}}; })),
              HasSubstr("deconflict.kind: must be \"scenario\" here, got \"solution\""));
  EXPECT_THAT(refusal(edited([](json& j) {
                j["crs"] = {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::25830"}}}};
              })),
              HasSubstr("crs: must name WGS84"));
  // The scenario file's own rules, once the geography is read.
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][1]["properties"]["id"] = "A"; })),
              HasSubstr("id: duplicate of uavs[0]"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][1]["properties"]["eta"] = 1; })),
              HasSubstr("eta: cannot be met"));
  EXPECT_THAT(refusal(edited([](json& j) { j["features"][1]["properties"]["eta"] = "late"; })),
              HasSubstr("eta: must be a number, got string"));
}

}  // namespace
}  // namespace deconflict
