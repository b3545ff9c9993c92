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

#include <functional>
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
  // snap() of component i alone, holding the value v.
  bool snap(std::size_t i, double& v) const;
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
  // x holding each variable UAV's trajectory in `preferred` where x can
  // hold it, its trajectory in `fallback` otherwise: encode() of the plan
  // so mixed; nullopt when a fallback trajectory cannot be held either.
  // This default (exact when x can hold every fallback trajectory) finds
  // out UAV by UAV, each with an encode() of the whole plan (quadratic in
  // the UAVs); an encoding whose x is one block per UAV, read off that UAV
  // alone, answers in one pass (encode_by_blocks).
  virtual std::optional<std::vector<double>> encode_preferring(const Solution& preferred,
                                                               const Solution& fallback) const;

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
bool same_flight(const Trajectory4D& a, const Trajectory4D& b, double tolerance = 1e-9);
// same_flight() for every UAV.
bool same_plan(const Solution& a, const Solution& b, double tolerance = 1e-9);

// x read off solution by an encoding, snapped onto its bounds, when
// decoding it reproduces solution: what encode() returns, since the
// encoding can hold nothing else.
std::optional<std::vector<double>> reproducing(const Encoding& encoding, std::vector<double> x,
                                               const Solution& solution);

// Appends variable k's block of x read off its trajectory's points; false
// when the points do not have the block's shape.
using BlockReader = std::function<bool(std::size_t k, const std::vector<Point4D>& points, std::vector<double>& x)>;

// Encoding::encode_preferring() for an encoding whose x is one block per
// variable UAV (decoders, in variables() order), read off that UAV's
// trajectory alone by `read`: a block holds a trajectory when, snapped onto
// its bounds, it decodes back to it. A UAV that is no variable must fly in
// one of the two plans as in `nominal`, the plan decode() gives it.
std::optional<std::vector<double>> encode_by_blocks(const Bounds& bounds, std::span<const UavDecoder> decoders,
                                                    const Solution& nominal, const Solution& preferred,
                                                    const Solution& fallback, const BlockReader& read);

// Nominal arrival time at every route waypoint of uav (its nominal plan).
std::vector<double> nominal_waypoint_times(const UavSpec& uav);

}  // namespace deconflict
