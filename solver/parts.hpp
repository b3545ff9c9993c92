// The parts of a resolution by parts (solver/decompose.hpp) and how their
// UAVs move between them: the conflict graph's components to begin with;
// merges when a plan does not fit or nothing places a part among its
// obstacles; new parts of the UAVs the planner left out, of the late UAVs of
// a part, and of late UAVs with the UAVs in their way. Every UAV is in one
// part at most, and a part's own cost is the sum of its UAVs' in the whole
// plan.
#pragma once

#include "core/conflict.hpp"
#include "solver/whole_plan.hpp"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::decompose_detail {

struct Part {
  std::vector<int> members;  // ascending
  std::vector<int> lead;     // members placed first (UAVs left out before), in that order
  int attempts = 0;          // times its lead was left out again
  std::vector<int> extra;    // obstacles found by plans that did not fit
  std::vector<int> clashed;  // UAVs of other parts its plans met as they changed
  bool grouped = false;      // formed around late UAVs and what blocks them
  bool alive = true;
  bool accepted = false;  // its plan is in the whole plan
  bool failed = false;    // no seeder gives it a plan, alone or merged
  int accepted_wave = -1;
  double cost = std::numeric_limits<double>::infinity();  // its UAVs' share of J, accepted plan
  std::vector<std::pair<std::string, OwnPlan>> seeds;
  double seed_s = 0.0;  // how long its accepted seeding run took
};

class Parts {
 public:
  // One part per component of the whole plan's nominal conflicts; `whole`
  // must outlive the parts.
  explicit Parts(const WholePlan& whole);

  int size() const { return static_cast<int>(parts_.size()); }
  Part& operator[](int p) { return parts_[static_cast<std::size_t>(p)]; }
  const Part& operator[](int p) const { return parts_[static_cast<std::size_t>(p)]; }
  const std::vector<Part>& all() const { return parts_; }
  int merges() const { return merges_; }
  int splits() const { return splits_; }

  // The parts still waiting for a plan, smallest first (ties by first
  // UAV): the order that makes the most UAVs conflict-free soonest.
  std::vector<int> pending() const;
  // The parts whose plans are in the whole plan, by first UAV.
  std::vector<int> accepted() const;
  // `list` by its parts' first UAVs, each part once.
  std::vector<int> by_first_uav(std::vector<int> list) const;
  // UAV i belongs to a part that has no plan yet (it adapts to others).
  bool waiting(int i) const;
  // Part p's plan is in the whole plan and one of its UAVs is late there.
  bool has_late(int p) const;

  // UAV i joins part p: its part is merged with p, or, in none, it is taken
  // in. Returns p's part after that.
  int join(int p, int i);
  // A plan of part p did not fit the whole plan (`misfits`, nothing in them
  // from a part still waiting for its plan); `wave` is the wave it ran in.
  // A UAV whose part changed in that wave is an obstacle of p's next run,
  // on its new plan; if p's plan had met it that way before, or it was an
  // obstacle already (the detectors disagree), the two parts are merged.
  // For the other UAVs met, those near the plan become obstacles. Says so
  // in `note`; returns p's part after merges.
  int refit(int p, const OwnPlan& plan, const std::vector<Conflict>& misfits, const std::vector<int>& obstacles,
            int wave, std::string& note);
  // `conflicts`, of the whole plan: one between UAVs whose parts all have
  // plans is one no part saw, and their parts are merged to be seeded
  // again. True when that happened.
  bool repair(const std::vector<Conflict>& conflicts);

  // Part p's plan is in the whole plan but for the UAVs the planner left
  // out, which are in conflict there. Each goes first in a part of its own
  // with the UAVs in its way, to be placed again (the pass that failed
  // starts again with it first, locally): those it conflicts with and,
  // when it was left out before, those near it too. Parts that share a UAV
  // are one. Left out because the deadline came, they wait together.
  void split_left_out(int p, const std::vector<int>& left_out, bool out_of_time);
  // A part of several UAVs some of which are still late after its joint
  // run (one-at-a-time's turns, say, that the optimizer could not undo):
  // each late UAV becomes a part of its own, a small problem among the
  // others' plans, to be optimised in the next pass. Returns the new parts.
  std::vector<int> split_late(int p);
  // A part whose late UAVs could not improve (alone, or together with
  // blockers already) meets, on time, UAVs only they can clear: others pass
  // over a late UAV's parked goal, say. It takes those UAVs from their
  // parts into a new part with its own, accepted in `wave`, to be
  // optimised together. Returns the new part, or -1 when the late UAVs'
  // on-time routes meet nobody new.
  int group_with_blockers(int p, int wave);

 private:
  int merge(int a, int b);
  void absorb(int p, int i);
  void take_into_new_part(std::vector<int> members, std::vector<int> lead, int attempts);

  const WholePlan& whole_;
  std::vector<Part> parts_;
  std::vector<int> owner_;  // part of each UAV, -1 for none
  int merges_ = 0;
  int splits_ = 0;
};

}  // namespace deconflict::decompose_detail
