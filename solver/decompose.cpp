// The course of a resolution by parts (solver/decompose.hpp): seeding rounds
// of waves until every part has a plan, optimisation passes under shares of
// the budget, and what is recorded on the way (the trace, each part's runs,
// the summary, why it ended). The whole plan is solver/whole_plan.hpp, the
// parts and their merges and splits solver/parts.hpp, one part's run
// solver/part_runs.hpp.
#include "solver/decompose.hpp"

#include "core/cost.hpp"
#include "solver/part_runs.hpp"
#include "solver/parts.hpp"
#include "solver/pass_budget.hpp"
#include "solver/result.hpp"
#include "solver/uav_sets.hpp"
#include "solver/whole_plan.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace deconflict {

namespace {

using namespace decompose_detail;

// Seeding rounds before parts that keep failing to fit are given up on.
constexpr int kMaxSeedRounds = 64;
// Union checks that found a conflict the parts did not see (a safety net:
// with the exact detector it does not happen), each followed by re-seeding.
constexpr int kMaxUnionRepairs = 3;
// Optimisation passes: all parts, then those whose plan did not fit and
// those still late (their late UAVs one by one), while the whole plan
// changes.
constexpr int kMaxOptimizePasses = 8;

class Decomposition {
 public:
  Decomposition(const Scenario& scenario, const SolveOptions& options, const Optimizer* shared)
      : o_(options),
        clock_(options.budget),
        base_(chosen_detector(o_)),
        whole_(scenario),
        parts_(whole_),
        runner_(whole_, o_, shared, clock_, base_, stop_) {}

  SolveResult run() {
    const int components = parts_.size();
    for (int repair = 0; repair <= kMaxUnionRepairs; ++repair) {
      seed_all();
      if (stopped() || !parts_.repair(whole_.conflicts())) break;
    }
    const double seed_s = clock_.elapsed();
    record_global(true);
    optimize_all();
    return finish(components, seed_s);
  }

 private:
  // What a pass leaves for the next one.
  struct PassOutcome {
    std::vector<int> again;
    std::vector<int> stuck;  // late UAVs alone that found nothing better
    bool changed = false;    // a plan was accepted
    bool regrouped = false;  // a part was split or grouped
    bool target_reached = false;
    std::vector<StopReason> stops;  // why each part's run ended
  };

  const Scenario& scenario() const { return whole_.scenario(); }
  bool stopped() const {
    return stop_.load() || clock_.out_of_time() || (o_.observer != nullptr && o_.observer->stop_requested());
  }

  // Runs `work` on every part of the wave in parallel: each part on one
  // thread, results in wave order.
  template <class Work>
  std::vector<PartRun> run_wave(const std::vector<int>& wave, Work&& work) {
    const Parts& parts = parts_;
    std::vector<PartRun> runs(wave.size());
    tbb::parallel_for(std::size_t{0}, wave.size(), [&](std::size_t k) { runs[k] = work(k, parts[wave[k]]); });
    ++waves_;
    return runs;
  }

  // Part p's plan into the whole plan; with a plan index, returns the
  // conflicts its UAVs now have there (WholePlan::misfits(), whose
  // judgement of the change `judged` is when there is one).
  std::vector<Conflict> accept(Part& part, const OwnPlan& plan, double cost,
                               std::optional<PlanIndex::Judged> judged = std::nullopt) {
    std::vector<Conflict> met = whole_.accept(part.members, plan, std::move(judged));
    part.accepted = true;
    part.accepted_wave = waves_;
    part.cost = cost;
    return met;
  }

  // ---- seeding ----

  // Phase 1: every part gets a plan that fits, in rounds of waves, within
  // the budget: past the time budget the parts still waiting keep their
  // nominal plans (the whole plan is then not feasible and says how many
  // parts were seeded), and a stop ends it early too.
  void seed_all() {
    for (int round = 0; round < kMaxSeedRounds; ++round) {
      const std::vector<int> todo = parts_.pending();
      if (todo.empty()) return;
      ++rounds_;
      for (std::size_t w = 0; w < todo.size(); w += kPartsPerWave) {
        if (stopped()) return;
        if (!whole_.has_plan_index() && plans_on_whole_plan(o_)) whole_.index_plan();
        std::vector<int> wave;
        for (std::size_t k = w; k < std::min(todo.size(), w + kPartsPerWave); ++k) {
          const Part& part = parts_[todo[k]];
          if (part.alive && !part.accepted && !part.failed) wave.push_back(todo[k]);
        }
        if (wave.empty()) continue;
        const std::vector<PartRun> runs =
            run_wave(wave, [&](std::size_t, const Part& part) { return runner_.seed(part, seed_quota(part)); });
        for (std::size_t k = 0; k < wave.size(); ++k) apply_seed(wave[k], runs[k]);
        tell_observer();
      }
    }
  }

  // A part's share of the evaluations left, by its UAVs; none without an
  // evaluation budget.
  std::optional<long long> seed_quota(const Part& part) const {
    if (!o_.budget.evaluations) return std::nullopt;
    const double left = static_cast<double>(std::max(0LL, *o_.budget.evaluations - evaluations_));
    return static_cast<long long>(left * static_cast<double>(part.members.size()) /
                                  static_cast<double>(scenario().size()));
  }

  void apply_seed(int p, const PartRun& r) {
    if (r.skipped) return;
    evaluations_ += r.evaluations;
    Part& part = parts_[p];
    // Merged, or merged into, by a part handled earlier in this wave: the
    // run is stale and the part is seeded again in the next round.
    if (!part.alive || part.accepted || part.members != r.members) return;
    const std::vector<int>& members = r.members;
    if (r.plan) {
      // Parts still waiting for their plan fit around this one in their
      // turn, and so do the members the planner left out.
      const auto fits_later = [&](const Conflict& c) {
        return contains(r.left_out, c.a) || contains(r.left_out, c.b) ||
               parts_.waiting(contains(members, c.a) ? c.b : c.a);
      };
      if (r.one_pass) {
        // Made against the whole plan, it can only meet parts placed
        // beside it in this wave: it is taken, and the UAVs that met them
        // are placed again like those left out (refitting the whole part
        // would cost what placing it did).
        std::vector<int> again = r.left_out;
        for (const Conflict& c : accept(part, *r.plan, r.cost))
          if (!fits_later(c)) again.push_back(contains(members, c.a) ? c.a : c.b);
        again = sorted_unique(std::move(again));
        part.seeds = r.seeds;
        part.seed_s = r.end_s - r.start_s;
        trace_part(members, "seed", r, true,
                   again.empty() ? "" : std::to_string(again.size()) + " UAVs to place again, a part of their own");
        if (!again.empty()) parts_.split_left_out(p, again, r.out_of_time);
        return;
      }
      std::optional<PlanIndex::Judged> judged;
      std::vector<Conflict> misfit = whole_.misfits(members, *r.plan, &judged);
      misfit.erase(std::remove_if(misfit.begin(), misfit.end(), fits_later), misfit.end());
      if (misfit.empty()) {
        accept(part, *r.plan, r.cost, std::move(judged));
        part.seeds = r.seeds;
        part.seed_s = r.end_s - r.start_s;
        trace_part(members, "seed", r, true, "");
        return;
      }
      std::string note;
      parts_.refit(p, *r.plan, misfit, r.obstacles, waves_, note);
      trace_part(members, "seed", r, false, note);
      return;
    }
    if (r.blockers.empty()) {
      part.failed = true;
      trace_part(members, "seed", r, false, "no plan, even alone: " + r.note);
      return;
    }
    int into = p;
    for (const int b : r.blockers) into = parts_.join(into, b);
    trace_part(members, "seed", r, false, "blocked: merged with " + uav_ids(scenario(), r.blockers));
  }

  // ---- optimisation ----

  // Phase 2: the optimizer on every part, under shares of what is left.
  void optimize_all() {
    if (o_.optimizer == "none") return;
    std::vector<int> todo = parts_.accepted();
    for (int pass = 0; pass < kMaxOptimizePasses && !todo.empty() && !stopped(); ++pass) {
      const bool last = pass + 1 == kMaxOptimizePasses;
      double weight = 0.0;
      for (const int p : todo) weight += static_cast<double>(parts_[p].members.size());
      const std::optional<PassShare> share = pass_share(o_.budget, evaluations_, clock_.deadline, weight, last);
      if (!share) return;
      PassOutcome out = optimize_pass(todo, pass, last, *share);
      last_pass_stops_ = out.stops;
      if (out.target_reached) return;
      regroup_stuck(out);
      // Without a change to the whole plan or to the parts another pass
      // would see the same.
      if (!out.changed && !out.regrouped) return;
      todo.clear();
      for (const int p : out.again)
        if (parts_[p].alive) todo.push_back(p);
      todo = parts_.by_first_uav(std::move(todo));
    }
  }

  // The parts of todo in waves, each part under its share of the pass
  // (solver/pass_budget.hpp).
  PassOutcome optimize_pass(const std::vector<int>& todo, int pass, bool last, const PassShare& share) {
    PassOutcome out;
    double done_weight = 0.0;
    for (std::size_t w = 0; w < todo.size(); w += kPartsPerWave) {
      if (stopped()) break;
      std::vector<int> wave;
      double wave_weight = 0.0;
      for (std::size_t k = w; k < std::min(todo.size(), w + kPartsPerWave); ++k) {
        const Part& part = parts_[todo[k]];
        if (!part.alive || !part.accepted) continue;
        wave.push_back(todo[k]);
        wave_weight += static_cast<double>(part.members.size());
      }
      done_weight += wave_weight;
      if (wave.empty()) continue;
      const std::optional<Clock::time_point> end = wave_end(share, done_weight);
      const double threads =
          std::min<double>(static_cast<double>(wave.size()), tbb::this_task_arena::max_concurrency());
      const std::vector<PartRun> runs = run_wave(wave, [&](std::size_t, const Part& part) {
        const std::optional<Budget> b = part_budget(o_.budget, share, end, threads, wave_weight, part.members.size());
        // A run shorter than the part's seeding would end past its share
        // (one repair of a large part takes about that long): it waits.
        if (!b || (b->time_s && *b->time_s < part.seed_s)) {
          PartRun none;
          none.members = part.members;
          none.skipped = true;
          return none;
        }
        return runner_.optimize(part, whole_.obstacles_of(part.members, part.extra), *b, pass);
      });
      for (std::size_t k = 0; k < wave.size(); ++k) after_run(wave[k], runs[k], last, out);
      tell_observer();
      if (o_.budget.target_cost && !trace_.empty() && trace_.back().feasible &&
          trace_.back().cost <= *o_.budget.target_cost) {
        out.target_reached = true;
        return out;
      }
    }
    return out;
  }

  // Applies part p's run; a part still late after it has each late UAV on
  // its own next (a late UAV alone, or a group, with the UAVs in its way).
  void after_run(int p, const PartRun& run, bool last, PassOutcome& out) {
    starved_ = starved_ || run.skipped;
    if (run.stop) out.stops.push_back(*run.stop);
    const int before = static_cast<int>(trace_.size());
    const int again = apply_optimized(p, run);
    out.changed = out.changed || static_cast<int>(trace_.size()) > before;
    if (again >= 0) {
      out.again.push_back(again);
    } else if (!last && parts_.has_late(p)) {
      const bool grouped = parts_[p].grouped;
      const std::vector<int> singles = grouped ? std::vector<int>{} : parts_.split_late(p);
      out.again.insert(out.again.end(), singles.begin(), singles.end());
      out.regrouped = out.regrouped || !singles.empty();
      if (singles.empty()) out.stuck.push_back(p);
    }
  }

  // Late UAVs alone that found nothing better are grouped with what blocks
  // them, or, with nobody new in their way, tried alone again among what
  // changed around them.
  void regroup_stuck(PassOutcome& out) {
    for (const int p : out.stuck) {
      const int g = parts_.group_with_blockers(p, waves_);
      if (g >= 0) {
        out.again.push_back(g);
        out.regrouped = true;
        continue;
      }
      const std::vector<int> singles = parts_.split_late(p);
      out.again.insert(out.again.end(), singles.begin(), singles.end());
      out.regrouped = out.regrouped || !singles.empty();
      if (singles.empty()) out.again.push_back(p);
    }
  }

  // Returns the part to optimise again (its plan did not fit), or -1.
  int apply_optimized(int p, const PartRun& r) {
    if (r.skipped) return -1;
    evaluations_ += r.evaluations;
    iterations_ += r.iterations;
    Part& part = parts_[p];
    if (!part.alive) return -1;
    const std::vector<int>& members = r.members;
    if (part.members != members) return p;  // merged during the wave: optimise the merged part next
    if (!r.plan || !(r.cost < part.cost)) {
      trace_part(members, "optimize", r, false, r.plan ? "no improvement" : "");
      return -1;
    }
    std::optional<PlanIndex::Judged> judged;
    const std::vector<Conflict> misfit = whole_.misfits(members, *r.plan, &judged);
    if (misfit.empty()) {
      accept(part, *r.plan, r.cost, std::move(judged));
      trace_part(members, "optimize", r, true, "");
      record_global(false);
      return -1;
    }
    std::string note;
    const int into = parts_.refit(p, *r.plan, misfit, r.obstacles, waves_, note);
    trace_part(members, "optimize", r, false, note);
    return into;
  }

  // ---- what is recorded ----

  // One trace entry for the whole plan. After seeding the full cost (with
  // any penalty left); afterwards every accepted plan is conflict-free, so
  // the sum of the UAVs' own costs.
  void record_global(bool full) {
    TraceEntry e;
    e.wall_s = clock_.elapsed();
    e.evaluations = evaluations_;
    e.iteration = waves_;
    if (full) {
      const CostBreakdown cost = evaluate_cost(scenario(), whole_.plan(), whole_.severity());
      e.cost = cost.total();
      e.feasible = cost.collision == 0.0;
      feasible_ = e.feasible;
    } else {
      e.cost = whole_.own_costs();
      e.feasible = feasible_;
    }
    if (!trace_.empty() && !(e.cost < trace_.back().cost)) return;
    if (e.feasible && !first_feasible_s_) first_feasible_s_ = e.wall_s;
    if (e.feasible && whole_.late_count() == 0 && !first_on_time_s_) first_on_time_s_ = e.wall_s;
    trace_.push_back(e);
    if (o_.observer != nullptr) o_.observer->on_improvement(e);
  }

  void tell_observer() {
    if (o_.observer == nullptr) return;
    IterationInfo info;
    info.iteration = waves_;
    info.evaluations = evaluations_;
    info.wall_s = clock_.elapsed();
    info.best_cost = trace_.empty() ? std::numeric_limits<double>::infinity() : trace_.back().cost;
    info.best_feasible = !trace_.empty() && trace_.back().feasible;
    if (!o_.observer->on_iteration(info)) stop_.store(true);
  }

  void trace_part(const std::vector<int>& members, const char* phase, const PartRun& r, bool accepted,
                  const std::string& note) {
    nlohmann::json uavs = nlohmann::json::array();
    for (const int i : members) uavs.push_back(scenario().uavs[static_cast<std::size_t>(i)].id);
    nlohmann::json entry = {{"uavs", uavs},
                            {"phase", phase},
                            {"wave", waves_},
                            {"wall_s", r.end_s},
                            {"evaluations", r.evaluations},
                            {"obstacles", r.obstacles.size()},
                            {"feasible", r.plan.has_value()},
                            {"accepted", accepted}};
    if (r.plan) entry["cost"] = r.cost;
    if (!r.origin.empty()) entry["origin"] = r.origin;
    if (!note.empty()) entry["note"] = note;
    components_.push_back(std::move(entry));
  }

  SolveResult finish(int components, double seed_s) {
    SolveSummary summary;
    int parts = 0;
    int largest = 0;
    int failed = 0;
    int unseeded = 0;  // left waiting when the budget ended the seeding
    for (const Part& part : parts_.all()) {
      if (!part.alive) continue;
      ++parts;
      largest = std::max(largest, static_cast<int>(part.members.size()));
      summary.variables += static_cast<int>(part.members.size());
      failed += part.failed ? 1 : 0;
      unseeded += !part.failed && !part.accepted ? 1 : 0;
    }
    const std::vector<Conflict>& nominal_conflicts = whole_.nominal_conflicts();
    summary.uavs = scenario().size();
    summary.components = parts;
    summary.conflicts_before = conflicting_pairs(nominal_conflicts);
    summary.seeds = parts - failed;
    summary.seed_origin = "parts";
    summary.seed_note = std::to_string(components) + " conflict components, " + std::to_string(parts) +
                        " parts after " + std::to_string(parts_.merges()) + " merges and " +
                        std::to_string(parts_.splits()) + " splits (largest " + std::to_string(largest) +
                        " UAVs), " + std::to_string(rounds_) + " seeding rounds" +
                        (failed > 0 ? ", " + std::to_string(failed) + " parts without a plan" : "");
    if (unseeded > 0) {
      summary.seed_note += ", ";
      summary.seed_note += std::to_string(unseeded);
      summary.seed_note += " parts not seeded before the budget ended (a longer --time gives them plans)";
    }
    if (!trace_.empty()) summary.seed_cost = trace_.front().cost;
    summary.seed_s = seed_s;

    RunOutcome outcome;
    outcome.plan = whole_.plan();
    outcome.trace = trace_;
    outcome.evaluations = evaluations_;
    outcome.iterations = iterations_;
    outcome.first_feasible_s = first_feasible_s_;
    outcome.stop = stop_reason(parts);
    outcome.seeder = o_.seeder;
    if (whole_.nominal()) outcome.conflicts = nominal_conflicts;
    SolveResult result = assemble_result(scenario(), o_, std::move(summary), std::move(outcome), clock_.t0);
    nlohmann::json& extra = result.record.extra;
    extra["decompose"] = true;
    if (first_on_time_s_) extra["first_on_time_s"] = *first_on_time_s_;
    extra["components"] = components_;
    return result;
  }

  // Why the resolution by parts ended: the whole plan's own limits first
  // (a stop, the target, the evaluations spent or too few left for a part
  // to run, the time), then what ended the parts' runs in the last pass
  // (their shares of the evaluations, their iterations, their time), else
  // the passes ended with nothing left to change.
  StopReason stop_reason(int parts) const {
    if (parts == 0) return StopReason::nothing_to_optimize;
    if (stop_.load() || (o_.observer != nullptr && o_.observer->stop_requested())) return StopReason::stopped;
    const Budget& b = o_.budget;
    if (b.target_cost && !trace_.empty() && trace_.back().feasible && trace_.back().cost <= *b.target_cost)
      return StopReason::target;
    if (b.evaluations && (evaluations_ >= *b.evaluations || starved_)) return StopReason::evaluations;
    if (clock_.out_of_time()) return StopReason::time;
    const auto any = [&](StopReason r) {
      return std::find(last_pass_stops_.begin(), last_pass_stops_.end(), r) != last_pass_stops_.end();
    };
    for (const StopReason r : {StopReason::evaluations, StopReason::iterations, StopReason::time})
      if (any(r)) return r;
    if (any(StopReason::stopped)) return StopReason::time;  // a part's run cut at the deadline
    return StopReason::finished;
  }

  const SolveOptions& o_;
  const SolveClock clock_;
  std::shared_ptr<const Detector> base_;
  WholePlan whole_;
  Parts parts_;
  std::atomic<bool> stop_{false};
  PartRunner runner_;
  long long evaluations_ = 0;
  long long iterations_ = 0;
  int waves_ = 0;
  int rounds_ = 0;
  bool feasible_ = false;
  bool starved_ = false;  // a part did not run: its share of the evaluations was under one
  std::vector<StopReason> last_pass_stops_;  // why each part's run of the last pass ended
  Trace trace_;
  std::optional<double> first_feasible_s_;
  std::optional<double> first_on_time_s_;  // feasible and on time
  nlohmann::json components_ = nlohmann::json::array();
};

}  // namespace

SolveResult solve_decomposed(const Scenario& scenario, const SolveOptions& options, const Optimizer* optimizer) {
  return Decomposition(scenario, options, optimizer).run();
}

}  // namespace deconflict
