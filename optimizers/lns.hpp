// Large-neighbourhood search (after MAPF-LNS, Li et al. 2021) over whole
// trajectories: keep a complete plan, free a small neighbourhood of UAVs,
// place them again against all the others held fixed, and keep the result
// when the whole plan costs less. The repair operator is the prioritized
// planner (seeders/priority_planner.hpp), the neighbourhood freed in a
// random order, with more candidates than a seed gets: two-speed profiles
// within 3-15 % of the mean speed (small timing shifts, cheap in J) and
// displacements ramped over five times their size (a cruise level costs
// little length), what dense swaps and crossings need near their bound,
// and rings round the hubs where the nominal plan's conflicts gather
// (found once per run); then, by default, PSO on the freed UAVs (`inner`,
// below).
// Neighbourhoods, of `size` UAVs among the problem's variables:
//   random   UAVs drawn uniformly;
//   worst    one of the three UAVs whose share of J exceeds its route length
//            most (late, detoured, speed changes), with its nearest UAVs;
//   spatial  a random UAV with its nearest UAVs.
// "Nearest" is the closest approach of two trajectories sampled at 16
// instants of the plan's span. The kind is drawn with probability
// proportional to a weight that follows its recent success (adaptive
// choice, as in ALNS), unless `kinds` names one of them alone. While the incumbent has conflicts, the neighbourhood
// is drawn from the UAVs in them (repair to conflict-free first); without
// an incumbent the first repair places every variable from the nominal plan.
//
// Each iteration draws `batch` disjoint neighbourhoods and repairs them at
// once (in parallel on TBB when the run may be parallel), against the same
// incumbent; the repaired plans are then judged in turn, each against the
// incumbent the earlier ones left, and kept when the whole plan costs less. With the exact detector
// the repairs look the fixed UAVs up in an index of the incumbent and are
// judged by incremental evaluation (problems/incremental.hpp), so an
// iteration costs what the freed UAVs' surroundings cost, not what the
// plan's size does.
//
// With `inner` an optimizer (not "planner"), once the incumbent is
// conflict-free and on time each repair is the planner's followed by that
// optimizer, with its default parameters, on the neighbourhood alone
// (optimizers/neighbourhood_repair.hpp), started from the planner's repair
// and from the incumbent, on `inner_evaluations` evaluations (or its share
// of what the budget has left), each repair with a seed of its own drawn
// in order.
//
// When the neighbourhood holds every variable, repairs differ only in their
// order (one per iteration), and the search ends once as many as there are
// orders (at most 24) in a row brought nothing.
//
// Evaluations: each repaired plan judged is one, and the planner's work is
// charged too, in UAV units (Run::charge_uav_work): a candidate trajectory
// of one UAV built and priced is 1/n of an evaluation of the n-UAV plan, a
// candidate tested against the UAVs it must avoid 2/n, an evaluation of
// the inner optimizer 3k/n for k freed UAVs. Under an evaluation budget
// each repair of an iteration gets an equal share of the work left and
// gives up when it is spent (the planner looks between candidates, and a
// few units past the budget are not charged), so a run ends within its
// budget and uses CPU of the order of PSO's at the same budget. Driven by its own seed, with draws, shares
// and acceptance in a fixed order: the same seed and evaluation or
// iteration budget give the same result on any number of threads.
#pragma once

#include "optimizers/registry.hpp"
#include "problems/incremental.hpp"
#include "seeders/priority_planner.hpp"

#include <optional>

namespace deconflict {

struct LnsParams {
  int size = 4;   // UAVs freed per repair
  int batch = 2;  // disjoint neighbourhoods repaired at once per iteration
  std::string kinds = "adaptive";  // or one kind alone: random, worst, spatial
  // The repair operator: the planner alone, or the planner and then this
  // optimizer on the neighbourhood (optimizers/neighbourhood_repair.hpp):
  // any registered one but lns itself (and `auto`, which runs lns),
  // plugins' and Python's included.
  std::string inner = "pso";
  long long inner_evaluations = 300;  // the inner optimizer's budget per repair

  // The names `kinds` and `inner` may take, the first the default: for
  // `inner` "pso", "planner", then every other optimizer registered now,
  // in the registry's order.
  static const std::vector<std::string>& kind_choices();
  static std::vector<std::string> inner_choices();

  static std::vector<ParamSpec> specs();
  static LnsParams from(const ParamValues& values);
};

class Lns final : public Optimizer {
 public:
  Lns(LnsParams params, std::uint64_t seed);
  std::string name() const override { return "lns"; }
  void run(Run& run, const std::vector<Seed>& seeds) const override;
  const LnsParams& params() const { return params_; }

 private:
  // Offers the incumbent with the freed UAVs flying as in `repaired`,
  // evaluated incrementally when `fast` is there (and moved along if taken).
  void accept(Run& run, std::optional<IncrementalEvaluator>& fast, const std::vector<int>& freed,
              const Solution& repaired) const;
  // The inner optimizer's repair of `freed` in `plan`, from the planner's
  // repair too when there is one; the planner's when it cannot run.
  std::optional<Solution> search_from(const Problem& problem, const Solution& plan, const std::vector<int>& freed,
                                      const std::optional<Solution>& planned, const PriorityOptions& options,
                                      std::uint64_t seed, long long& work) const;

  LnsParams params_;
  std::uint64_t seed_;
};

OptimizerEntry lns_entry();

}  // namespace deconflict
