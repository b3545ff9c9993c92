// The paper's encoding, generalised to routes of many waypoints: for every
// variable UAV, M free 3D waypoints inside the workspace are inserted into a
// leg of its route (the leg of its first conflict, or every leg with a
// conflict), with the speed of every sector of that leg but the last; the
// last sector's speed is whatever makes the UAV reach the leg's end at its
// nominal time, so the ETA is met. Every other leg is flown as in the nominal
// plan. With a 2-waypoint route and M = 1 this is exactly the paper's vector
// (waypoint, first-sector speed).
//
// x layout per variable UAV, per reshaped leg in route order:
// w_1 (x, y, z), ..., w_M, u_1, ..., u_M.
#pragma once

#include "problems/encoding.hpp"
#include "problems/waypoint_speed_decode.hpp"

namespace deconflict {

class WaypointSpeedEncoding final : public Encoding {
 public:
  // layout.legs[k] are the reshaped legs of layout.variables[k].
  WaypointSpeedEncoding(Scenario scenario, EncodingLayout layout, int waypoints_per_leg = 1);

  std::string name() const override { return "waypoint-speed"; }
  const Bounds& bounds() const override { return bounds_; }
  const std::vector<int>& variables() const override { return layout_.variables; }
  void decode_into(std::span<const double> x, Solution& out) const override;
  std::optional<std::vector<double>> encode(const Solution& solution) const override;
  std::optional<std::vector<double>> encode_preferring(const Solution& preferred,
                                                       const Solution& fallback) const override;
  std::span<const UavDecoder> uav_decoders() const override { return decoders_; }

 private:
  // Appends UAV k's part of x read off trajectory points; false if the
  // points do not have the encoding's shape.
  bool extract_uav(std::size_t k, const std::vector<Point4D>& pts, std::vector<double>& x) const;

  Scenario scenario_;
  EncodingLayout layout_;
  int m_;
  Bounds bounds_;
  std::vector<UavDecoder> decoders_;  // per variable (problems/waypoint_speed_decode.hpp)
  Solution nominal_;
};

}  // namespace deconflict
