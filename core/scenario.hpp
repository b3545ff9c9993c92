// A deconfliction scenario (docs/FORMATS.md): the UAVs with their routes, time
// windows, speed bounds and envelopes, the shared workspace, and the cost
// weights. Plain value types; validation lives with the JSON reader.
#pragma once

#include "core/geometry.hpp"

#include <string>
#include <vector>

namespace deconflict {

struct UavSpec {
  std::string id;
  double start_time = 0.0;
  std::vector<Vec3> waypoints;  // the route p_0 ... p_m; p_1..p_{m-1} must be kept
  double eta = 0.0;
  double speed_min = 0.3;
  double speed_max = 2.0;
  Envelope envelope;

  double duration() const { return eta - start_time; }
  double route_length() const;
  // v_i^0 = route length / (eta - start_time).
  double nominal_speed() const { return route_length() / duration(); }
};

struct Workspace {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  bool contains(const Vec3& p, double tolerance = 0.0) const;
  // Distance by which p lies outside (0 inside).
  double outside_distance(const Vec3& p) const;
};

// Where a UAV is outside its trajectory's time span.
enum class Presence {
  always,     // hovering at its first point before, at its last point after
  in_flight,  // absent
};

struct CostParams {
  double k = 5.0;            // weight of the squared speed changes
  double eta_weight = 10.0;  // per second of lateness or earliness
};

struct Scenario {
  std::string name;
  Workspace workspace;
  Presence presence = Presence::always;
  CostParams cost;
  std::vector<UavSpec> uavs;

  int size() const { return static_cast<int>(uavs.size()); }
};

}  // namespace deconflict
