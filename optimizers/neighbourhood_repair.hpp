// A numeric optimizer as lns's repair operator (lns.inner): the freed UAVs
// of one neighbourhood become a problem of their own
// (problems/plan_part.hpp), the UAVs over their region flying their
// incumbent trajectories as moving obstacles, in the waypoint-speed
// encoding with as many waypoints per route as the trajectories it starts
// from have corners (up to 8). The optimizer starts from the incumbent's
// trajectories of the freed UAVs and from the planner's repair, as far as
// the encoding holds them (a UAV it cannot hold starts on its route), and
// runs on a budget of its own. lns then judges the whole plan, so the
// sub-problem only has to lead the search, not to be exact about the rest.
#pragma once

#include "problems/problem.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace deconflict {

struct NeighbourhoodSearch {
  std::string optimizer;        // a registered optimizer's name
  long long evaluations = 300;  // of the neighbourhood's problem
  std::optional<std::chrono::steady_clock::time_point> deadline;
  std::uint64_t seed = 0;
};

// `plan` with the UAVs of `freed` flying the best the optimizer found from
// `starts` (whole plans; the first is the incumbent), or nullopt when the
// encoding cannot hold the neighbourhood (a route of more than two
// waypoints), holds none of the starts as they are (a freed UAV late or
// waiting in each: the search is then not run), or no time is left. `work` grows by the UAV units spent
// (Run::charge_uav_work): three per freed UAV per evaluation, a trajectory
// built and priced and then tested, as the planner counts its candidates.
std::optional<Solution> search_neighbourhood(const Problem& problem, const Solution& plan, std::vector<int> freed,
                                             const std::vector<const Solution*>& starts,
                                             const NeighbourhoodSearch& search, long long& work);

}  // namespace deconflict
