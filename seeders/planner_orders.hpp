// The orders of the prioritized planner (seeders/priority_planner.hpp): who
// is placed first in a free pass, and who takes a turn before whom in a
// sequential one (a UAV landing where another waits goes after it; UAVs
// that must be in the air together take their turn as one flight group).
#pragma once

#include "core/scenario.hpp"

#include <vector>

namespace deconflict::planner {

// Least time to spare first (slack = D - L/speed_max), ties by index.
std::vector<int> slack_order(const Scenario& scenario, std::vector<int> uavs);

// `order` (a priority order) made to respect what taking turns needs: a
// UAV whose goal overlaps another's start flies after that one has left.
// Kahn's algorithm over the flight groups (the strongly connected parts of
// that relation: UAVs on a cycle of it, two exchanging places say, can fly
// in no order one at a time), taking the group of the earliest UAV of
// `order` that is free, its members together in their order. `group` gets
// each UAV's group (by UAV index, -1 for those not in `order`).
std::vector<int> turn_order(const Scenario& scenario, const std::vector<int>& order, std::vector<int>& group);

}  // namespace deconflict::planner
