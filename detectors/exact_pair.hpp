// The exact detector's test of one pair, for callers that hold the two
// trajectories and their segment velocities themselves (the plan index,
// detectors/plan_index.hpp) rather than a whole Solution. Conflicts come
// out as the exact detector's report gives them for that pair. Internal to
// detectors/.
#pragma once

#include "core/conflict.hpp"
#include "detectors/motion.hpp"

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

}  // namespace deconflict::detail
