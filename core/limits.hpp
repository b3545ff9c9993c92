// The ranges of input this implementation accepts (docs/FORMATS.md, "Input
// limits"). Within them every cost and detector computation stays finite and
// rounding stays far below the detectors' prefilter slack (1e-6 m): positions
// below 1e6 m round to about 1e-10 m. A reader refuses anything outside them
// rather than compute an answer that could be wrong.
#pragma once

#include <cstddef>
#include <string>

namespace deconflict::limits {

inline constexpr double kCoordinate = 1e6;     // |x|, |y|, |z| of workspace, waypoints, trajectory points (m)
inline constexpr double kBoxExtent = 1e3;      // |centre| and half size of an envelope box (m)
inline constexpr double kMinHalfSize = 1e-6;   // smallest half size of an envelope box (m)
inline constexpr double kTime = 1e7;           // |start_time|, |eta|, |t| of trajectory points (s)
inline constexpr double kSpeed = 1e3;          // speed_max (m/s)
inline constexpr double kSegmentSpeed = 1e9;   // speed of any segment of a trajectory in a solution (m/s)
inline constexpr double kWeight = 1e6;         // cost.k and cost.eta_weight
inline constexpr std::size_t kUavs = 100000;   // UAVs in a scenario
inline constexpr std::size_t kBoxes = 16;      // boxes in one envelope
inline constexpr std::size_t kWaypoints = 1000;          // waypoints of one route
inline constexpr std::size_t kTotalWaypoints = 1000000;  // waypoints of all routes together
inline constexpr std::size_t kTrajectoryPoints = 100000;  // points of one trajectory in a solution
inline constexpr std::size_t kNameLength = 200;           // bytes of a scenario name or UAV id

// Why `text` cannot be an id or a name (empty when it can): names go into CSV
// rows, file names and one-line messages, so no control characters (U+0000 to
// U+001F, U+007F) and at most kNameLength bytes.
std::string name_problem(const std::string& text);

}  // namespace deconflict::limits
