// Broad phase for many UAVs: a conservative superset of the conflicting pairs,
// so that a thousand UAVs with few conflicts are not tested pair by pair.
//
// Every trajectory becomes pieces: each straight segment cut at the
// boundaries of equal time slices, and further into pieces at most two
// cells wide (a moving piece), and each stretch during which it does not
// move (a still piece: its hovers and, under Presence::always, the waits
// before its start and after its arrival), however long. A piece's box holds
// everything its envelope covers while the piece lasts. Each slice's moving
// pieces are sorted by the (x, y) cell of their box's low corner, so two
// whose boxes overlap lie in the same or neighbouring cells. Still pieces go
// into an (x, y) index of their own, each cell's sorted along the axis its
// stills spread on (the rows of UAVs waiting along a side of the square): a
// moving piece is cut to the time it spends in a cell's box of stills and
// meets one stretch of them. Two pieces whose boxes and times overlap are
// then tested on their motion: both are straight lines over their common
// time, so whether their envelopes' bounding boxes can overlap is a per-axis
// interval test. At any instant t of a conflict, each UAV has a piece that
// holds t, and those two pieces pass every test (all of them closed, with
// slack), so no conflicting pair is ever missed; the exact test then
// decides. Slices run in parallel, in blocks that find their moving UAVs once.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "core/scenario.hpp"
#include "core/solution.hpp"

namespace deconflict {

// How the grid was laid out, for benchmarks and tuning.
struct BroadPhaseStats {
  double cell_size = 0.0;       // m, in x and y
  double slice_duration = 0.0;  // s
  std::size_t cells = 0;
  std::size_t pieces = 0;
  std::size_t candidates = 0;
  std::size_t piece_pairs = 0;  // pairs of pieces sharing a cell, tested
  std::size_t motion_tests = 0; // of those, tested on their motion
};

// Candidate pairs (a, b), a < b, sorted and without duplicates. Only UAVs with
// a non-empty trajectory and envelope take part.
std::vector<std::pair<int, int>> broad_phase_pairs(const Scenario& scenario, const Solution& solution,
                                                   BroadPhaseStats* stats = nullptr);

}  // namespace deconflict
