// One part of a plan as a problem of its own: some UAVs (the members) free,
// the others near them flying their fixed trajectories as moving obstacles.
// Resolution by parts (solver/decompose.hpp) solves its parts this way, and
// large-neighbourhood search repairs a neighbourhood with a numeric
// optimizer this way (optimizers/lns.hpp).
#pragma once

#include "detectors/obstacles.hpp"
#include "problems/encoding.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

namespace deconflict {

// One part as a problem of its own: its UAVs first (the variables), then
// its obstacles, each parked at one point of the sub-problem's workspace in
// the sub-scenario (so they add nothing to its cost and break none of its
// bounds) while the detector flies them on their real trajectories.
struct PlanPart {
  std::shared_ptr<const Scenario> scenario;
  std::shared_ptr<const ObstacleDetector> detector;
  std::size_t members = 0;
  std::vector<int> obstacles;  // scenario indices in the whole
  Solution parked;             // the sub-scenario's nominal plan

  Solution with(const std::vector<Trajectory4D>& own) const {
    Solution s = parked;
    std::copy(own.begin(), own.end(), s.trajectories.begin());
    return s;
  }
  std::vector<Trajectory4D> own(const Solution& s) const {
    return {s.trajectories.begin(), s.trajectories.begin() + static_cast<std::ptrdiff_t>(members)};
  }
};

// The workspace a part's plans may use: its members' routes and current
// trajectories in `plan`, grown horizontally, at every height, within the
// whole's.
Workspace part_region(const Scenario& scenario, const Solution& plan, const std::vector<int>& members);

// The UAVs other than `members` whose trajectories in `plan` pass over
// `region` (their horizontal extents, envelopes included, overlap it):
// every UAV a plan within the region could meet, ascending.
std::vector<int> uavs_over(const Scenario& scenario, const Solution& plan, const Workspace& region,
                           const std::vector<int>& members);

// The part of `members` (scenario indices, ascending) among
// `obstacles` flying their trajectories in `plan`, judged by `base` around
// the obstacles. Its workspace: part_region(), or `region`.
PlanPart make_plan_part(const Scenario& scenario, const Solution& plan, const std::vector<int>& members,
                        const std::vector<int>& obstacles, const std::shared_ptr<const Detector>& base);
PlanPart make_plan_part(const Scenario& scenario, const Solution& plan, const std::vector<int>& members,
                        const std::vector<int>& obstacles, const std::shared_ptr<const Detector>& base,
                        const Workspace& region);

// A seed the encoding cannot hold (one of its UAVs waits, say, and is
// late) is still a good place to start from: the UAVs it can hold as they
// are, the others on their nominal routes. No vector when some route has
// more than two waypoints.
std::optional<std::vector<double>> nearest_vector(const PlanPart& sub, const Encoding& encoding, const Solution& seed,
                                                 int sectors);

}  // namespace deconflict
