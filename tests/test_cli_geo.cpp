// GeoJSON as a user runs it: an urban scenario generated as GeoJSON, solved
// into a GeoJSON solution, evaluated and converted back; bad geographic input
// is one line on stderr, exit 2 and nothing written.
#include "tests/cli_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

namespace deconflict::test {
namespace {

using nlohmann::json;

class CliGeo : public Cli {
 protected:
  std::string path(const std::string& name) const {
    std::string quoted = "'";  // appended: GCC 12 sees a false -Wrestrict in "'" + s
    quoted += (dir_ / name).string();
    quoted += "'";
    return quoted;
  }
  json load(const std::string& name) const { return json::parse(slurp(dir_ / name)); }
  void save(const std::string& name, const json& j) const { std::ofstream(dir_ / name) << j.dump(1); }
};

TEST_F(CliGeo, GenerateSolveEvaluateAndConvertAnUrbanScenarioInGeoJson) {
  ASSERT_EQ(run("generate urban --uavs 60 --set window=300 --geojson --origin=2.35,48.85,35 --out " + path("sc")).status,
            0);
  const std::string scenario = path("sc/urban-60u-s1-000.geojson");
  const json sc = load("sc/urban-60u-s1-000.geojson");
  EXPECT_EQ(sc["deconflict"]["origin"], json::array({2.35, 48.85, 35.0}));
  EXPECT_EQ(sc["features"].size(), 60u);

  const Result solved = run("solve " + scenario + " --evaluations 2000 --quiet --out " + path("sol.geojson"));
  ASSERT_EQ(solved.status, 0) << solved.err;
  const json sol = load("sol.geojson");
  EXPECT_EQ(sol["deconflict"]["kind"], "solution");
  EXPECT_EQ(sol["deconflict"]["feasible"], true);
  EXPECT_EQ(sol["features"][0]["geometry"]["type"], "LineString");
  for (const json& f : sol["features"]) {
    EXPECT_EQ(f["properties"]["times"].size(), f["geometry"]["coordinates"].size());
    EXPECT_GE(f["properties"]["max_deviation_m"].get<double>(), 0.0);
  }

  const Result evaluated = run("evaluate " + scenario + " " + path("sol.geojson") + " --json");
  ASSERT_EQ(evaluated.status, 0) << evaluated.err;
  EXPECT_EQ(json::parse(evaluated.out)["feasible"], true);
  // Read back through WGS84 the positions move by nanometres, the cost by as little.
  EXPECT_NEAR(json::parse(evaluated.out)["cost"].get<double>(), sol["deconflict"]["cost"].get<double>(), 1e-6);

  // Back to the JSON files, judged the same.
  ASSERT_EQ(run("convert " + scenario + " " + path("sc.json")).status, 0);
  ASSERT_EQ(run("convert " + path("sol.geojson") + " " + path("sol.json") + " --scenario " + path("sc.json")).status, 0);
  const Result again = run("evaluate " + path("sc.json") + " " + path("sol.json") + " --json");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NEAR(json::parse(again.out)["cost"].get<double>(), sol["deconflict"]["cost"].get<double>(), 1e-6);
}

TEST_F(CliGeo, BadGeographicInputIsOneLineExitTwoAndNothingWritten) {
  ASSERT_EQ(run("generate urban --uavs 20 --set window=120 --geojson --out " + path("sc")).status, 0);
  const json good = load("sc/urban-20u-s1-000.geojson");
  const auto refused = [&](const std::string& name, const std::function<void(json&)>& edit, const std::string& says) {
    json bad = good;
    edit(bad);
    save(name, bad);
    for (const std::string& command : {"solve " + path(name) + " --out " + path("out.geojson"),
                                       "convert " + path(name) + " " + path("out.json")}) {
      const Result r = run(command);
      EXPECT_EQ(r.status, 2) << command;
      EXPECT_EQ(lines(r.err), 1) << r.err;
      EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(dir_ / "out.geojson"));
      EXPECT_FALSE(fs::exists(dir_ / "out.json"));
    }
  };
  refused("point.geojson", [](json& j) { j["features"][2]["geometry"] = {{"type", "Point"}, {"coordinates", {0, 0}}}; },
          "features[2] (id \"F2\"): geometry.type: must be \"LineString\"");
  refused("no-eta.geojson", [](json& j) { j["features"][0]["properties"].erase("eta"); },
          "properties.eta: required field is missing");
  refused("lat.geojson", [](json& j) { j["features"][1]["geometry"]["coordinates"][0][1] = -91; },
          "latitude must be in [-90, 90]");
  const Result origin = run("generate urban --uavs 20 --geojson --origin=200,10 --out " + path("o"));
  EXPECT_EQ(origin.status, 2);
  EXPECT_NE(origin.err.find("--origin: longitude outside [-180, 180]"), std::string::npos) << origin.err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

}  // namespace
}  // namespace deconflict::test
