// What a pass of the prioritized planner (seeders/priority_planner.hpp) has
// placed and what it places each UAV against. Two kinds, one interface:
//   plain    a whole plan and the UAVs seen so far (the fixed ones, then
//            each one placed), each held pair by pair in a checker, with
//            any detector: a seed, or a repair without an index;
//   indexed  an overlay of a plan index (detectors/plan_overlay.hpp): the
//            index's plan, its UAVs being placed unseen until placed, every
//            other UAV looked up near each candidate. Nothing in it costs
//            what the plan's size does, so a repair of a few UAVs of a
//            100,000-UAV plan costs what those UAVs' surroundings cost.
// A part of the planner, apart so that each file says one thing.
#pragma once

#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "detectors/detector.hpp"
#include "detectors/plan_index.hpp"
#include "detectors/plan_overlay.hpp"
#include "seeders/seed_tools.hpp"

#include <optional>
#include <vector>

namespace deconflict::planner {

class Board {
 public:
  // Every UAV flies `base`; the UAVs of `seen`, in that order, are seen.
  Board(const Scenario& scenario, Solution base, std::vector<int> seen);
  // The index's plan, its UAVs `free` unseen until placed.
  Board(const PlanIndex& index, std::vector<int> free);

  bool indexed() const { return overlay_.has_value(); }
  const Trajectory4D& at(int i) const;
  bool is_seen(int i) const;
  // UAV i flies t and is seen from now on.
  void place(int i, const Trajectory4D& t);
  // UAV i is not seen any more (displaced: it is placed again later).
  void lift(int i);

  // A checker of candidates of UAV i against every UAV seen but i; each
  // candidate tested adds one to *tally.
  PairwiseChecker checker(const Detector& detector, int i, long long* tally) const;
  // The same with the UAVs seen in index order rather than the order they
  // were placed in (what a UAV re-planned among all the others is checked
  // against; the order decides which blocker is met first).
  PairwiseChecker checker_by_index(const Detector& detector, int i, long long* tally) const;
  // The first and last instants at which UAV i, flying `trajectory`, meets
  // the UAVs seen but i, folded into [first, last].
  void meeting_times(const Detector& detector, int i, const Trajectory4D& trajectory, double& first,
                     double& last) const;
  // The latest arrival among the UAVs seen when the board was made (the
  // fixed ones), or -inf.
  double fixed_arrival() const { return fixed_arrival_; }
  // The latest arrival of every UAV but i, each where the board has it
  // (a free UAV not placed: where the index's plan has it), or -inf.
  double latest_arrival_but(int i) const;

  // The plain board's whole plan, or the index's plan with the placed UAVs
  // flying as placed (a copy of the whole plan: for callers that want one).
  Solution whole() const;

 private:
  const Scenario* scenario_;
  double fixed_arrival_;
  // plain
  Solution plan_;
  std::vector<int> seen_;
  std::vector<char> seen_flag_;
  // indexed
  std::optional<PlanOverlay> overlay_;
};

}  // namespace deconflict::planner
