// The `loops` family: UAVs flying closed circuits through shared corridors,
// like the paper's indoor experiment (Alejo et al. 2014, §6), where several
// quadrotors lap a testbed along the same aisles. The corridors are two sets
// of parallel lanes `spacing` apart, west-east and south-north; each UAV's
// circuit is a rectangle whose sides lie on lanes (one to three lane gaps
// wide and deep), flown clockwise or counter-clockwise at one altitude,
// every side cut into 3 or 4 legs. Each UAV takes off from its pad, a
// point of its circuit at the lowest altitude its envelope allows, climbs
// to its circuit, laps it once and comes down to the pad: 15 or 19
// waypoints, the last one the first. A UAV on its pad is below the lanes'
// traffic, so waiting there is always a way out (the paper's one-at-a-time
// seed finds a plan). Circuits overlap on shared lanes and cross at lane
// junctions: conflicts are head-on, overtaking and crossing at once.
#include "generators/family_support.hpp"
#include "generators/random_stream.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace deconflict::generators {

namespace {

// Draws of one UAV's circuit before the square counts as full.
constexpr int kPlacementTries = 2000;
// A circuit side spans 1 to kMaxSpan lane gaps.
constexpr int kMaxSpan = 3;

// Positions of the lanes along one axis of the inner square: lo, lo +
// spacing, ... while inside.
std::vector<double> lanes(double lo, double hi, double spacing) {
  std::vector<double> out;
  for (int k = 0; lo + k * spacing <= hi + 1e-9; ++k) out.push_back(lo + k * spacing);
  return out;
}

// The closed circuit around the rectangle [x0,x1]x[y0,y1] at altitude z,
// counter-clockwise from (x0, y0) (or clockwise), each side cut into `legs`
// equal legs; the first point is not repeated.
std::vector<Vec3> circuit(double x0, double x1, double y0, double y1, double z, int legs, bool clockwise) {
  std::vector<Vec3> corners = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  if (clockwise) std::reverse(corners.begin() + 1, corners.end());
  std::vector<Vec3> points;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const Vec3& a = corners[c];
    const Vec3& b = corners[(c + 1) % corners.size()];
    for (int k = 0; k < legs; ++k) points.push_back(a + (b - a) * (static_cast<double>(k) / legs));
  }
  return points;
}

class LoopDraw {
 public:
  LoopDraw(const FamilyOptions& options, const Placement& square, RandomStream& rng)
      : options_(options),
        pad_altitude_(square.lo.z()),
        xs_(lanes(square.lo.x(), square.hi.x(), options.spacing)),
        ys_(lanes(square.lo.y(), square.hi.y(), options.spacing)),
        rng_(rng),
        clearance_(options.envelope, options.margin) {}

  void add_uavs(Scenario& scenario) {
    for (int i = 0; i < options_.uavs; ++i) scenario.uavs.push_back(uav(i));
  }

 private:
  // UAV i's circuit, from and back to a pad under one of its waypoints,
  // clear of every other UAV's pad.
  UavSpec uav(int i) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      const auto [x0, x1] = span(xs_);
      const auto [y0, y1] = span(ys_);
      const double z = rng_.uniform(options_.altitude_min, options_.altitude_max);
      const int legs = 3 + rng_.below(2);
      const bool clockwise = rng_.below(2) == 1;
      std::vector<Vec3> points = circuit(x0, x1, y0, y1, z, legs, clockwise);
      const int first = rng_.below(static_cast<int>(points.size()));
      const double speed = rng_.uniform(options_.nominal_speed_min, options_.nominal_speed_max);
      std::rotate(points.begin(), points.begin() + first, points.end());
      const Vec3 pad(points.front().x(), points.front().y(), pad_altitude_);
      if (!clearance_.is_clear(pad, i)) continue;
      clearance_.add(pad, i);
      points.push_back(points.front());
      points.insert(points.begin(), pad);
      points.push_back(pad);
      UavSpec u = straight_uav(i, pad, pad, 1.0, options_.envelope);
      u.waypoints = points;
      u.eta = u.route_length() / speed;
      return u;
    }
    throw InputError("loops: cannot place the start of UAV" + std::to_string(i) + " clear of the others after " +
                     std::to_string(kPlacementTries) + " tries: " + std::to_string(options_.uavs) +
                     " UAVs are too many for a " + metres(options_.size) + " square; use a larger size");
  }

  // Two lanes 1 to kMaxSpan gaps apart.
  std::pair<double, double> span(const std::vector<double>& lane) {
    const int gaps = static_cast<int>(lane.size()) - 1;
    const int width = 1 + rng_.below(std::min(kMaxSpan, gaps));
    const int from = rng_.below(gaps - width + 1);
    return {lane[static_cast<std::size_t>(from)], lane[static_cast<std::size_t>(from + width)]};
  }

  const FamilyOptions& options_;
  double pad_altitude_;
  std::vector<double> xs_;
  std::vector<double> ys_;
  RandomStream& rng_;
  ClearanceGrid clearance_;
};

}  // namespace

Scenario build_loops(const FamilyOptions& options, int index) {
  const std::string family = "loops";
  const Placement square = drawn_placement(family, options);
  check_altitude(family, square, options.altitude_min, "altitude_min");
  check_altitude(family, square, options.altitude_max, "altitude_max");
  // A UAV on its pad must be clear of the traffic above it.
  const Vec3 pad(0.0, 0.0, square.lo.z());
  if (!envelopes_clear(pad, Vec3(0.0, 0.0, options.altitude_min), options.envelope, options.margin))
    throw InputError("loops: altitude_min " + metres(options.altitude_min) +
                     " leaves no room for the UAVs parked on their pads below the lanes; raise it");
  if (std::min(square.width(), square.depth()) < options.spacing)
    throw InputError("loops: a " + metres(options.size) + " square holds fewer than two lanes " +
                     metres(options.spacing) + " apart; use a larger size or a smaller spacing");

  return first_draw_with_conflict(family, options, index, [&](Scenario& scenario, RandomStream& rng) {
    LoopDraw(options, square, rng).add_uavs(scenario);
  });
}

}  // namespace deconflict::generators
