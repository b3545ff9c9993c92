// Separation margins: how far two UAVs' envelopes are from overlapping, in
// the exact detector's terms, for viewers and plots. Two boxes overlap
// strictly when every axis does (|d_k| < H_k), so a box pair's margin is
// max_k (|d_k| − H_k): positive by the clearance on its most separated axis,
// negative by the penetration when they overlap. A UAV pair's margin is the
// least over its box pairs, so it is below zero exactly when they conflict.
// The detector decides conflicts in continuous time; these functions
// evaluate margins at given instants.
#pragma once

#include "core/geometry.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"

#include <cstddef>
#include <vector>

namespace deconflict {

// The margin of envelope a at position pa and envelope b at pb (m).
double envelope_margin(const Vec3& pa, const Envelope& a, const Vec3& pb, const Envelope& b);

// One UAV pair's margin at each instant of a time grid.
struct PairMargins {
  int a = 0;  // scenario index, a < b
  int b = 0;
  double least = 0.0;           // the least of `margin`
  std::vector<double> margin;   // one per instant; NaN where one of them is absent (Presence::in_flight)
};

// Margins of a whole plan at each instant of `times` (non-decreasing).
struct MarginSeries {
  std::vector<double> times;
  std::vector<double> worst;   // least margin over all pairs, at most `reach` (no pair nearer than that)
  std::vector<int> worst_a;    // the pair giving it, −1 where none is within reach
  std::vector<int> worst_b;
  std::vector<PairMargins> closest;  // the pairs that come within reach, least margin first, at most `keep`
};

// Pairs whose envelopes' bounding boxes stay `reach` apart on some axis are
// never examined, so the cost grows with the pairs that come near, not with
// all pairs.
MarginSeries margin_series(const Scenario& scenario, const Solution& solution, const std::vector<double>& times,
                           double reach, std::size_t keep);

// `samples` evenly spaced instants over the plan's horizon, with extra ones at
// the ends and middle of each given interval (conflicts), sorted: a sampled
// margin curve then dips below zero at every conflict, however short.
std::vector<double> margin_sample_times(const Solution& solution, std::size_t samples,
                                        const std::vector<std::pair<double, double>>& intervals);

}  // namespace deconflict
