// The waypoint-speed encoding's decode of one variable UAV
// (problems/waypoint_speed.hpp), templated on the scalar
// (problems/scalar_path.hpp): the encoding decodes with it on double, the
// Ceres stage on its Jets.
#pragma once

#include "problems/scalar_path.hpp"

#include <cstddef>
#include <vector>

namespace deconflict {

// A sector shorter than this (m) is no sector: its free waypoint is skipped.
inline constexpr double kSamePlace = 1e-12;

// What decoding one UAV needs. Its block of x holds, per reshaped leg in
// route order, the M free waypoints (x, y, z each) and then their M speeds.
struct WaypointSpeedUav {
  std::vector<Vec3> route;
  std::vector<double> times;  // nominal arrival at each route waypoint; times[0] is the start
  std::vector<int> legs;      // reshaped, ascending; leg l runs from route[l] to route[l + 1]
  int m = 1;                  // free waypoints per reshaped leg

  std::size_t size() const { return 4 * static_cast<std::size_t>(m) * legs.size(); }
  // The most segments a decoded trajectory can have (fewer when free
  // waypoints are skipped).
  std::size_t max_segments() const {
    std::size_t segments = 0;
    std::size_t next = 0;
    for (std::size_t leg = 0; leg + 1 < route.size(); ++leg) {
      if (next < legs.size() && legs[next] == static_cast<int>(leg)) {
        segments += static_cast<std::size_t>(m) + 1;
        ++next;
      } else if (route[leg + 1] != route[leg]) {
        ++segments;
      }
    }
    return segments;
  }
};

// Legs not reshaped are flown as in the nominal plan (an empty one adds no
// point). A reshaped leg visits its free waypoints at their speeds, and its
// last sector meets the leg's nominal end time. When the free sectors left
// that sector no time it gets kMinSectorDuration and an out-of-bounds speed
// (penalised), and everything after is late by as much (penalised again by
// the ETA term): never a silent repair.
template <class T, class Sink>
void decode_waypoint_speed(const WaypointSpeedUav& u, const T* xk, Sink& out) {
  out.add(T(u.times.front()), lift<T>(u.route.front()), false);
  T shift(0.0);  // lateness carried over from a leg whose last sector had no time
  std::size_t next = 0;
  for (std::size_t leg = 0; leg + 1 < u.route.size(); ++leg) {
    const Vec3& leg_end = u.route[leg + 1];
    const bool reshaped = next < u.legs.size() && u.legs[next] == static_cast<int>(leg);
    if (!reshaped) {
      if (leg_end != u.route[leg]) out.add(T(u.times[leg + 1]) + shift, lift<T>(leg_end), false);
      continue;
    }
    T t = T(u.times[leg]) + shift;
    Place<T> at = lift<T>(u.route[leg]);
    const T* speeds = xk + 3 * u.m;
    bool free_point_last = false;
    for (int w = 0; w < u.m; ++w) {
      const Place<T> p{xk[3 * w], xk[3 * w + 1], xk[3 * w + 2]};
      const T length = distance(p, at);
      if (value_of(length) < kSamePlace) continue;
      t += length / speeds[w];
      out.add(t, p, false);
      at = p;
      free_point_last = true;
    }
    const T end = T(u.times[leg + 1]) + shift;
    const T overrun = t + kMinSectorDuration - end;
    const T late = value_of(overrun) > 0.0 ? overrun : T(0.0);
    shift += late;
    const Place<T> end_place = lift<T>(leg_end);
    if (free_point_last && value_of(late) == 0.0 && value_of(distance(end_place, at)) < kSamePlace)
      out.replace_last(end, end_place, true);  // the last free waypoint is the leg's end
    else
      out.add(end + late, end_place, true);
    xk += 4 * u.m;
    ++next;
  }
}

}  // namespace deconflict
