// Lower bounds of a scenario's best cost: no conflict-free plan costs less.
// Σ route lengths holds because every trajectory passes through its route's
// waypoints and the other terms of J are never negative. Two UAVs that must
// pass each other on one line (a head-on pair on its lane, antipodes on one
// diameter) add more: at some instant the two are level along the line, so
// the envelopes must then be apart across it, and whoever leaves the line
// flies farther (and, with little time to spare, arrives late). Over
// disjoint such pairs these extras add up. docs/SUITE.md, "Lower bounds",
// gives the argument.
#pragma once

#include "core/scenario.hpp"

namespace deconflict {

struct LowerBound {
  double route_lengths = 0.0;  // Σ route lengths
  double passing = 0.0;        // what the pairs that must pass each other add
  int pairs = 0;               // how many such pairs (disjoint) it counts

  double total() const { return route_lengths + passing; }
};

LowerBound lower_bound(const Scenario& scenario);

// The least distance across `direction` (a unit vector) at which envelopes a
// and b, their centres level along it, do not overlap: the least |d| over d
// orthogonal to `direction` with no box of a at d overlapping a box of b
// (the two largest boxes of each). Exposed for tests.
double passing_distance(const Envelope& a, const Envelope& b, const Vec3& direction);

}  // namespace deconflict
