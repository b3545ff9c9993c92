// The speed-assignment baseline: every route is kept as it is and only the
// timing changes. Each leg is cut into `sectors` equal sectors (1 = the
// route's own legs, the encoding of the paper's indoor experiment); every
// sector but the route's last gets a speed, and the last one's speed is what
// meets the ETA. x layout per variable UAV: the sector speeds in flight order.
#pragma once

#include "problems/encoding.hpp"
#include "problems/speed_only_decode.hpp"

namespace deconflict {

class SpeedOnlyEncoding final : public Encoding {
 public:
  SpeedOnlyEncoding(Scenario scenario, std::vector<int> variables, int sectors_per_leg = 1);

  std::string name() const override { return "speed-only"; }
  const Bounds& bounds() const override { return bounds_; }
  const std::vector<int>& variables() const override { return variables_; }
  void decode_into(std::span<const double> x, Solution& out) const override;
  std::optional<std::vector<double>> encode(const Solution& solution) const override;
  std::optional<std::vector<double>> encode_preferring(const Solution& preferred,
                                                       const Solution& fallback) const override;
  std::span<const UavDecoder> uav_decoders() const override { return decoders_; }

 private:
  // The decoder of uav: its route's start, then every sector's end.
  SpeedOnlyUav sectors_of(const UavSpec& uav) const;
  // Appends variable k's sector speeds read off trajectory points; false if
  // the points do not have the encoding's shape.
  bool extract_uav(std::size_t k, const std::vector<Point4D>& pts, std::vector<double>& x) const;

  std::vector<int> variables_;
  int sectors_;
  Bounds bounds_;
  std::vector<UavDecoder> decoders_;  // per variable (problems/speed_only_decode.hpp)
  Solution nominal_;
};

}  // namespace deconflict
