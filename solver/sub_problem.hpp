// One part of a resolution by parts (solver/decompose.hpp) as a problem of
// its own: the sub-scenario of its UAVs and their obstacles, the problem the
// optimizer runs on, and the start points it is given.
#pragma once

#include "detectors/obstacles.hpp"
#include "problems/problem.hpp"
#include "solver/solve.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

namespace deconflict {

// One part as a problem of its own: its UAVs first (the variables), then
// its obstacles, each parked at one point of the sub-problem's workspace in
// the sub-scenario (so they add nothing to its cost and break none of its
// bounds) while the detector flies them on their real trajectories.
struct SubProblem {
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

// The sub-problem of `members` (scenario indices, ascending) among
// `obstacles` flying their trajectories in `plan`, judged by `base` around
// the obstacles. Its workspace: the members' routes and current
// trajectories, grown horizontally, at every height, within the whole's.
SubProblem make_sub_problem(const Scenario& scenario, const Solution& plan, const std::vector<int>& members,
                            const std::vector<int>& obstacles, const std::shared_ptr<const Detector>& base);

// The problem of the part's UAVs in options' encoding, the obstacles fixed.
Problem make_part_problem(const SubProblem& sub, const SolveOptions& options);

// Sectors a leg is cut into when the encoding reshapes it: M waypoints give
// M + 1 (waypoint-speed), or the encoding's `sectors` (speed-only).
int sectors_per_leg(const SolveOptions& options);

// A seed the encoding cannot hold (one of its UAVs waits, say, and is
// late) is still a good place to start from: the UAVs it can hold as they
// are, the others on their nominal routes. No vector when some route has
// more than two waypoints.
std::optional<std::vector<double>> nearest_vector(const SubProblem& sub, const Encoding& encoding, const Solution& seed,
                                                 int sectors);

}  // namespace deconflict
