// The vertical seed (flight levels, as air traffic separates crossing
// flows): each UAV in conflict keeps its horizontal path and its timing and
// crosses its conflicts at another height. On every leg of its route that
// holds one of its nominal conflicts, one waypoint is inserted where the UAV
// is at the middle of that leg's conflicts, lifted or lowered by an offset;
// the UAV reaches it at that same nominal instant and every route waypoint
// at its nominal time, so it is on time and exactly a `waypoint-speed`
// vector (M = 1, every conflict's leg): optimizers that need a vector to
// start from get one.
//
// Where no peak clears a UAV (a leg crosses a whole flow: the peak is back
// at the route's height before the flow is passed), it takes a cruise
// level: on each conflict leg it climbs so as to reach the offset when the
// leg's first nominal conflict begins, cruises along the ground track, and
// is back at the route's height once the last is over, every point at its
// nominal time (so still on time; the plan is then no longer an M = 1
// vector). Peaks are tried first at every offset, so wherever a peak works
// the seed is the same as without cruise levels.
//
// The UAVs are fixed one at a time, earliest nominal conflict first (ties by
// index), each taking the smallest offset (0, +s, −s, +2s, …, s = level_step
// × the tallest envelope) that keeps the waypoint inside the workspace, the
// sector speeds within bounds, and the UAV clear of those already fixed and
// of every UAV not in conflict. A UAV no offset clears goes first in a new
// pass, at most once each; failing while first ends it with a note.
#pragma once

#include "seeders/seeder.hpp"

namespace deconflict {

struct VerticalOptions {
  double level_step = 0.5;  // offsets in multiples of this fraction of the tallest envelope
  int max_levels = 12;      // offsets tried on each side (up and down)
};

class VerticalSeeder : public Seeder {
 public:
  explicit VerticalSeeder(VerticalOptions options = {});

  std::string name() const override { return "vertical"; }
  SeedResult seed(const Scenario& scenario, const Detector& detector) const override;
  const VerticalOptions& options() const { return options_; }

 private:
  VerticalOptions options_;
};

}  // namespace deconflict
