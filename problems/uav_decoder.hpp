// One variable UAV's decoder as data: where its block of x starts and which
// encoding's templated decode turns it into its trajectory. An encoding whose
// decode is written on any scalar hands these out (Encoding::uav_decoders),
// so that code needing derivatives (the Ceres stage) runs the encoding's own
// decode on its number type, not a copy of it. A new encoding of that kind
// adds its alternative to `Shape` and its branch to decode_uav().
#pragma once

#include "core/solution.hpp"
#include "problems/speed_only_decode.hpp"
#include "problems/waypoint_speed_decode.hpp"

#include <span>
#include <variant>

namespace deconflict {

struct UavDecoder {
  using Shape = std::variant<WaypointSpeedUav, SpeedOnlyUav>;

  int uav = 0;              // scenario index
  std::size_t offset = 0;   // first index of its block in x
  Shape shape;

  std::size_t size() const {
    return std::visit([](const auto& s) { return s.size(); }, shape);
  }
  std::size_t max_segments() const {
    return std::visit([](const auto& s) { return s.max_segments(); }, shape);
  }
};

// The UAV's trajectory from its block of x (x + offset), into the sink.
template <class T, class Sink>
void decode_uav(const UavDecoder& d, const T* block, Sink& out) {
  if (const auto* ws = std::get_if<WaypointSpeedUav>(&d.shape))
    decode_waypoint_speed(*ws, block, out);
  else
    decode_speed_only(std::get<SpeedOnlyUav>(d.shape), block, out);
}

// A whole plan on double: the UAVs with a decoder (ascending uav) from x,
// every other one as in nominal. Reuses out's storage (the hot loop).
void decode_plan(std::span<const UavDecoder> decoders, const Solution& nominal, std::span<const double> x,
                 Solution& out);

}  // namespace deconflict
