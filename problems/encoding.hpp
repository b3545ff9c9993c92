// An Encoding maps a vector x within box bounds to a Solution (decode) and,
// where it can, a Solution back to x (encode): the search space an optimizer
// sees. Only the UAVs listed as variables are encoded; every other UAV keeps
// its nominal trajectory. Decoding never repairs: a timing that cannot be met
// shows up as a speed out of bounds (penalised by the cost), never as a
// silently late arrival.
#pragma once

#include "core/params.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "problems/uav_decoder.hpp"

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace deconflict {

struct Bounds {
  std::vector<double> lower;
  std::vector<double> upper;

  std::size_t size() const { return lower.size(); }
  bool contains(std::span<const double> x) const;
  // Moves components within rounding (1e-9 relative) of a bound onto it;
  // false when x is further out than that.
  bool snap(std::vector<double>& x) const;
};

class Encoding {
 public:
  virtual ~Encoding() = default;

  virtual std::string name() const = 0;
  std::size_t dimension() const { return bounds().size(); }
  virtual const Bounds& bounds() const = 0;
  // Scenario indices of the UAVs that x encodes, ascending.
  virtual const std::vector<int>& variables() const = 0;

  // Writes the solution of x into out, reusing its storage (the hot loop).
  virtual void decode_into(std::span<const double> x, Solution& out) const = 0;
  Solution decode(std::span<const double> x) const {
    Solution s;
    decode_into(x, s);
    return s;
  }
  // x such that decode(x) reproduces solution (within 1e-9), if there is one.
  virtual std::optional<std::vector<double>> encode(const Solution& solution) const = 0;

  // The decoder of every variable UAV, in variables() order, when decode is
  // written on any scalar (problems/uav_decoder.hpp): code that needs
  // derivatives (the Ceres stage) runs it on its own number type. Empty
  // when the encoding's decode has no such form.
  virtual std::span<const UavDecoder> uav_decoders() const { return {}; }
};

// Which UAVs are variables and, for each, the legs of its route that are
// reshaped (route leg l runs from waypoint l to waypoint l + 1).
struct EncodingLayout {
  std::vector<int> variables;          // ascending scenario indices
  std::vector<std::vector<int>> legs;  // per variable: ascending leg indices
};

// Same number of points, each within tolerance in time (s) and place (m).
bool same_plan(const Solution& a, const Solution& b, double tolerance = 1e-9);

// x read off solution by an encoding, snapped onto its bounds, when
// decoding it reproduces solution: what encode() returns, since the
// encoding can hold nothing else.
std::optional<std::vector<double>> reproducing(const Encoding& encoding, std::vector<double> x,
                                               const Solution& solution);

// Nominal arrival time at every route waypoint of uav (its nominal plan).
std::vector<double> nominal_waypoint_times(const UavSpec& uav);

}  // namespace deconflict
