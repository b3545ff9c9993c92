// The exact detector's test of one pair, for callers that hold the two
// trajectories and their segment velocities themselves (the plan index,
// detectors/plan_index.hpp) rather than a whole Solution. Conflicts come
// out as the exact detector's report gives them for that pair. Internal to
// detectors/.
#pragma once

#include "core/conflict.hpp"
#include "detectors/motion.hpp"

#include <algorithm>
#include <vector>

namespace deconflict::detail {

// One UAV of a pair: its scenario index, trajectory, the velocity of each
// segment (segment_velocity) and envelope.
struct Flight {
  int index = 0;
  const Trajectory4D* trajectory = nullptr;
  const Vec3* velocity = nullptr;
  const Envelope* envelope = nullptr;
};

// Appends the conflicts of a and b (a.index < b.index) over span.
void exact_pair_report(const Flight& a, const Flight& b, TimeSpan span, std::vector<Conflict>& out);
// Whether a and b conflict over span.
bool exact_pair_conflicts(const Flight& a, const Flight& b, TimeSpan span);

// A flight with the box it sweeps (swept_bounds), for the prefilter.
struct SweptFlight {
  Flight flight;
  Aabb swept;
};

// The span a pair is checked over as the scenario of the two alone would
// check it: under Presence::always over their own horizon (the earliest
// start to the latest end of the two). What a seeder's pairwise check asks.
inline TimeSpan own_pair_span(const Trajectory4D& a, const Trajectory4D& b, Presence presence) {
  const Horizon h{std::min(a.start_time(), b.start_time()), std::max(a.end_time(), b.end_time())};
  return pair_span(a, b, presence, h);
}

// Whether a and b (in either order) conflict as the scenario of the two
// alone says.
bool own_pair_conflicts(const SweptFlight& a, const SweptFlight& b, Presence presence);
// Appends their conflicts as that scenario reports them, with the UAVs'
// indices (smaller first).
void own_pair_report(const SweptFlight& a, const SweptFlight& b, Presence presence, std::vector<Conflict>& out);

}  // namespace deconflict::detail
