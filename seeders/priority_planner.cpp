#include "seeders/priority_planner.hpp"

#include "core/cost.hpp"
#include "seeders/planner_candidates.hpp"
#include "seeders/planner_orders.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace deconflict {

namespace {

using namespace planner;

constexpr const char* kName = "priority";
using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Candidates tested between two looks at the clock.
constexpr int kClockEvery = 32;
// Displacing placed UAVs: the candidates considered, the most UAVs one may
// displace, and how often one UAV may be displaced in a pass.
constexpr std::size_t kBumpCandidates = 48;
constexpr std::size_t kMaxVictims = 3;
constexpr int kMaxBumps = 3;
// A sequential pass places two UAVs that must fly together as a pair: the
// first one's clear candidates tried, at most this many, for one the
// second can avoid.
constexpr int kPairTries = 24;

const UavSpec& uav_at(const Scenario& scenario, int i) { return scenario.uavs[static_cast<std::size_t>(i)]; }

// The first and last instants at which UAV i, flying `nominal`, meets the
// UAVs of `placed` (their trajectories in plan), folded into [first, last].
void meeting_times(const Scenario& scenario, const Detector& detector, const Solution& plan,
                   const std::vector<int>& placed, int i, const Trajectory4D& nominal, double& first, double& last) {
  std::vector<int> members = placed;
  members.push_back(i);
  const Scenario sub = sub_scenario(scenario, members);
  Solution flown;
  for (const int j : placed) flown.trajectories.push_back(plan.trajectories[static_cast<std::size_t>(j)]);
  flown.trajectories.push_back(nominal);
  std::vector<char> active(members.size(), 0);
  active.back() = 1;
  for (const Conflict& c : detector.report_active(sub, flown, active)) {
    first = std::min(first, c.t_begin);
    last = std::max(last, c.t_end);
  }
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

struct Pass {
  std::optional<Solution> plan;
  int failed = -1;   // the UAV that found no clear candidate
  int blocker = -1;  // what blocked its last candidate
  bool out_of_time = false;
};

class Planner {
 public:
  Planner(const Scenario& scenario, const Detector& detector, const PriorityOptions& options)
      : sc_(scenario), detector_(detector), o_(options), nominal_(nominal_plan(scenario)), base_(nominal_) {}

  // The UAVs of `uavs` planned again in that order against every other UAV
  // of `plan`, which keep their trajectories; those looked up in `index`
  // (of `plan`) when there is one.
  std::optional<Solution> replan(const Solution& plan, const std::vector<int>& uavs, const PlanIndex* index) {
    base_ = plan;
    freed_ = sorted(uavs);
    index_ = index;
    fixed_ = fixed_uavs(sc_, freed_);
    const Pass result = run_pass(uavs, false);
    if (!result.plan) return std::nullopt;
    return improved(*result.plan, uavs);
  }

  // The work done so far (PriorityOptions::max_work): a candidate built
  // one unit, a candidate tested two.
  long long work() const { return built_ + 2 * checks_; }

  SeedResult run() {
    const std::vector<Conflict> conflicts = detector_.report(sc_, nominal_);
    if (conflicts.empty()) return finish_seed(kName, sc_, detector_, nominal_, "the nominal plan is conflict-free");
    if (o_.hubs.empty()) o_.hubs = conflict_hubs(sc_, nominal_, conflicts);
    const std::vector<int> variables = conflicting_uavs(conflicts);
    fixed_ = fixed_uavs(sc_, variables);
    far_ = 1.0;
    for (const UavSpec& u : sc_.uavs) far_ = std::max(far_, u.eta);
    for (const int i : variables) far_ += 2.0 * uav_at(sc_, i).duration();

    std::vector<int> first_order = slack_order(sc_, variables);
    std::vector<int> order = first_order;
    std::string why;
    const int passes = 2 * std::max(o_.max_orders, 1);
    for (int pass = 0; pass < passes; ++pass) {
      const bool sequential = pass >= passes / 2;
      if (pass == passes / 2) order = turn_order(sc_, first_order, group_);
      const Pass result = run_pass(order, sequential);
      if (result.plan) return finish(improved(*result.plan, order), pass, sequential);
      if (result.out_of_time) {
        std::ostringstream note;
        note << "the time budget ran out in pass " << pass + 1 << (why.empty() ? "" : " (" + why + ")");
        return seed_failure(kName, note.str());
      }
      std::ostringstream failure;
      failure << uav_at(sc_, result.failed).id << " finds no clear candidate"
              << (result.blocker >= 0 ? ", the last blocked by " + uav_at(sc_, result.blocker).id : "");
      if (why.empty() || sequential) why = failure.str();
      if (!reorder(order, first_order, result, sequential)) {
        if (sequential) break;
        pass = passes / 2 - 1;  // no free order left to try: the sequential passes
      }
    }
    return seed_failure(kName, why + " in every order tried, free and sequential");
  }

 private:
  // The order of the next pass after `failed`: a UAV not in conflict that
  // blocked it becomes a variable, placed first (it was boxing the other
  // in); in a sequential pass, a later UAV whose parked start blocked it
  // goes just before it; otherwise the UAV that failed goes first. False
  // when nothing changes (it failed while first).
  bool reorder(std::vector<int>& order, std::vector<int>& first_order, const Pass& failed, bool sequential) {
    const int b = failed.blocker;
    const auto fixed_at = std::find(fixed_.begin(), fixed_.end(), b);
    if (b >= 0 && fixed_at != fixed_.end()) {
      fixed_.erase(fixed_at);
      order.insert(order.begin(), b);
      first_order.insert(first_order.begin(), b);
      return true;
    }
    const auto f = std::find(order.begin(), order.end(), failed.failed);
    const auto at_b = std::find(order.begin(), order.end(), b);
    if (sequential && at_b != order.end() && at_b > f) {
      std::rotate(f, at_b, at_b + 1);
      return true;
    }
    if (f == order.begin()) return false;
    std::rotate(order.begin(), f, f + 1);
    return true;
  }

  // The deadline passed or the work allowed is done.
  bool past_deadline() const { return out_of_work() || (o_.deadline && Clock::now() >= *o_.deadline); }
  bool out_of_work() const { return o_.max_work && work() >= *o_.max_work; }
  // Where building candidates stops: the work left, all of it in candidates.
  long long built_stop() const {
    return o_.max_work ? *o_.max_work - 2 * checks_ : std::numeric_limits<long long>::max();
  }

  Pass run_pass(const std::vector<int>& order, bool sequential) const {
    Pass pass;
    Solution plan = base_;
    std::vector<int> placed = fixed_;
    std::vector<int> queue = order;
    std::vector<int> bumped(static_cast<std::size_t>(sc_.size()), 0);
    int bumps_left = 4 * static_cast<int>(order.size());
    double all_arrived = -kInfinity;
    for (const int f : fixed_) all_arrived = std::max(all_arrived, plan.trajectories[static_cast<std::size_t>(f)].end_time());
    for (std::size_t k = 0; k < queue.size(); ++k) {
      if (past_deadline()) {
        pass.out_of_time = true;
        return pass;
      }
      const int i = queue[k];
      if (sequential && std::find(placed.begin(), placed.end(), i) != placed.end()) continue;  // placed with its partner
      PairwiseChecker checker = checker_for(plan, i, placed);
      if (sequential) park_later(checker, queue, k, i);
      const std::optional<std::size_t> partner = sequential ? partner_after(queue, k) : std::nullopt;
      if (partner) {
        if (place_with_partner(plan, placed, queue, k, *partner, checker, all_arrived, pass)) continue;
        if (pass.out_of_time) return pass;
        pass.failed = queue[*partner];
        pass.blocker = i;
        return pass;
      }
      const Trajectory4D& nominal = nominal_.trajectories[static_cast<std::size_t>(i)];
      if (checker.clear(nominal)) {
        all_arrived = std::max(all_arrived, nominal.end_time());
        plan.trajectories[static_cast<std::size_t>(i)] = nominal;
        placed.push_back(i);
        continue;
      }
      const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, placed, i, nominal);
      std::optional<Trajectory4D> chosen = place(i, checker, conflict, all_arrived, pass);
      if (pass.out_of_time) return pass;
      if (!chosen && !sequential && bumps_left > 0) {
        // Placed anyway where it displaces the fewest UAVs placed before it
        // (each at most kMaxBumps times); they are planned again later.
        std::vector<int> victims;
        chosen = bumping(i, checker, conflict, all_arrived, bumped, victims);
        for (const int v : victims) {
          placed.erase(std::find(placed.begin(), placed.end(), v));
          ++bumped[static_cast<std::size_t>(v)];
          --bumps_left;
          queue.push_back(v);
        }
      }
      if (!chosen) {
        pass.failed = i;
        pass.blocker = checker.last_blocker();
        return pass;
      }
      all_arrived = std::max(all_arrived, chosen->end_time());
      plan.trajectories[static_cast<std::size_t>(i)] = std::move(*chosen);
      placed.push_back(i);
    }
    pass.plan = std::move(plan);
    return pass;
  }

  // The later UAVs of `queue` (after position k) parked at their starts in
  // i's checker, but those that fly with i.
  void park_later(PairwiseChecker& checker, const std::vector<int>& queue, std::size_t k, int i) const {
    for (std::size_t later = k + 1; later < queue.size(); ++later) {
      if (flies_with(queue[later], i)) continue;  // in the air with i, not waiting
      const UavSpec& u = uav_at(sc_, queue[later]);
      checker.add_other(queue[later], parked_at(u.waypoints.front(), u.start_time, far_));
    }
  }

  // The position after k of the next UAV of queue[k]'s flight group, if any.
  std::optional<std::size_t> partner_after(const std::vector<int>& queue, std::size_t k) const {
    for (std::size_t later = k + 1; later < queue.size(); ++later)
      if (flies_with(queue[later], queue[k])) return later;
    return std::nullopt;
  }

  // In a sequential pass, queue[k] and its partner queue[p] (who must be in
  // the air together) placed as a pair: the first one's clear candidates
  // in order of cost, the first for which the partner, planned against it,
  // finds a clear one. Both are then in plan and placed; false when no pair
  // is found among kPairTries candidates.
  bool place_with_partner(Solution& plan, std::vector<int>& placed, const std::vector<int>& queue, std::size_t k,
                          std::size_t p, PairwiseChecker& checker, double& all_arrived, Pass& pass) const {
    const int i = queue[k];
    const int j = queue[p];
    const auto ui = static_cast<std::size_t>(i);
    const Trajectory4D& nominal = nominal_.trajectories[ui];
    const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, placed, i, nominal);
    std::vector<Trajectory4D> firsts{nominal};
    for (Candidate& c : on_time_list(i, conflict)) firsts.push_back(std::move(c.trajectory));
    for (Candidate& c : late_list(i, conflict, all_arrived)) firsts.push_back(std::move(c.trajectory));
    const Trajectory4D before = plan.trajectories[ui];
    int tries = 0;
    for (const Trajectory4D& first : firsts) {
      if (tries >= kPairTries || past_deadline()) break;
      if (!checker.clear(first)) continue;
      ++tries;
      plan.trajectories[ui] = first;
      placed.push_back(i);
      PairwiseChecker second = checker_for(plan, j, placed);
      park_later(second, queue, p, j);
      const std::optional<std::pair<double, double>> arc =
          conflict_arc(plan, placed, j, nominal_.trajectories[static_cast<std::size_t>(j)]);
      std::optional<Trajectory4D> found = place(j, second, arc, std::max(all_arrived, first.end_time()), pass);
      if (found) {
        all_arrived = std::max({all_arrived, first.end_time(), found->end_time()});
        plan.trajectories[static_cast<std::size_t>(j)] = std::move(*found);
        placed.push_back(j);
        return true;
      }
      placed.pop_back();
      if (pass.out_of_time) break;
    }
    plan.trajectories[ui] = before;
    return false;
  }

  std::vector<Candidate> on_time_list(int i, const std::optional<std::pair<double, double>>& conflict) const {
    Candidates list(sc_, i, &built_, built_stop());
    on_time_candidates(sc_, i, paths_of(sc_, i, o_, conflict, o_.levels, o_.offsets), o_, list);
    return list.sorted();
  }

  std::vector<Candidate> late_list(int i, const std::optional<std::pair<double, double>>& conflict,
                                   double all_arrived) const {
    Candidates list(sc_, i, &built_, built_stop());
    late_candidates(sc_, i, paths_of(sc_, i, o_, conflict, std::min(o_.levels, 3), std::min(o_.offsets, 2)), o_,
                    all_arrived, list);
    return list.sorted();
  }

  // The cheapest clear candidate of UAV i: the nominal trajectory, then the
  // on-time ones, then the late ones.
  std::optional<Trajectory4D> place(int i, PairwiseChecker& checker,
                                    const std::optional<std::pair<double, double>>& conflict, double all_arrived,
                                    Pass& pass) const {
    const Trajectory4D& nominal = nominal_.trajectories[static_cast<std::size_t>(i)];
    if (checker.clear(nominal)) return nominal;
    if (std::optional<Trajectory4D> t = first_clear(on_time_list(i, conflict), checker, pass)) return t;
    if (pass.out_of_time) return std::nullopt;
    return first_clear(late_list(i, conflict, all_arrived), checker, pass);
  }

  // Among the cheapest on-time candidates, then the cheapest late ones, the
  // one that conflicts with the fewest others, all of them variables that
  // may still be displaced (fewest first, then cheapest); those in `victims`.
  std::optional<Trajectory4D> bumping(int i, PairwiseChecker& checker,
                                      const std::optional<std::pair<double, double>>& conflict, double all_arrived,
                                      const std::vector<int>& bumped, std::vector<int>& victims,
                                      bool on_time_only = false) const {
    std::optional<Trajectory4D> best;
    std::size_t fewest = kMaxVictims + 1;
    std::vector<std::vector<Candidate>> lists{on_time_list(i, conflict)};
    if (!on_time_only) lists.push_back(late_list(i, conflict, all_arrived));
    for (std::vector<Candidate>& list : lists) {
      const std::size_t tried = std::min(list.size(), kBumpCandidates);
      for (std::size_t k = 0; k < tried && fewest > 1 && !out_of_work(); ++k) {
        std::vector<int> met = checker.blockers(list[k].trajectory, fewest - 1);
        if (met.size() >= fewest) continue;
        const bool movable = std::all_of(met.begin(), met.end(), [&](int j) {
          return std::find(fixed_.begin(), fixed_.end(), j) == fixed_.end() &&
                 bumped[static_cast<std::size_t>(j)] < kMaxBumps;
        });
        if (!movable) continue;
        fewest = met.size();
        victims = std::move(met);
        best = std::move(list[k].trajectory);
      }
      if (best) break;
    }
    if (!best) victims.clear();
    return best;
  }

  std::optional<Trajectory4D> first_clear(std::vector<Candidate> candidates, PairwiseChecker& checker,
                                          Pass& pass) const {
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (out_of_work() || (k % kClockEvery == kClockEvery - 1 && past_deadline())) {
        pass.out_of_time = true;
        return std::nullopt;
      }
      if (checker.clear(candidates[k].trajectory)) return std::move(candidates[k].trajectory);
    }
    return std::nullopt;
  }

  // The variables' share of J.
  double plan_cost(const Solution& plan, const std::vector<int>& variables) const {
    double total = 0.0;
    for (const int i : variables) total += own_cost(sc_, i, plan.trajectories[static_cast<std::size_t>(i)]);
    return total;
  }

  std::vector<int> late_in(const Solution& plan, const std::vector<int>& order) const {
    std::vector<int> late;
    for (const int i : order)
      if (plan.trajectories[static_cast<std::size_t>(i)].end_time() - uav_at(sc_, i).eta > kOnTimeTolerance)
        late.push_back(i);
    return late;
  }

  // A complete plan with late UAVs made better, as far as the deadline
  // allows: free passes with the late UAVs first (kept when cheaper), then
  // each late UAV planned again against all the others as they are (kept
  // when cheaper: the trajectory it has is clear of them, so a plan is
  // never lost), then on time where it displaces a few others.
  Solution improved(Solution best, std::vector<int> order) const {
    double best_cost = plan_cost(best, order);
    for (int round = 0; round < o_.max_orders && !past_deadline(); ++round) {
      const std::vector<int> late = late_in(best, order);
      if (late.empty()) break;
      std::stable_partition(order.begin(), order.end(),
                            [&](int i) { return std::find(late.begin(), late.end(), i) != late.end(); });
      const Pass result = run_pass(order, false);
      if (!result.plan) break;
      const double cost = plan_cost(*result.plan, order);
      if (cost >= best_cost) break;
      best = *result.plan;
      best_cost = cost;
    }
    for (const int i : late_in(best, order)) {
      if (past_deadline()) break;
      replan_alone(best, i);
    }
    for (const int i : late_in(best, order)) {
      if (past_deadline()) break;
      repair_late(best, i);
    }
    return best;
  }

  // A checker for UAV i against every other UAV of plan (their indices in `others`).
  PairwiseChecker checker_against_all(const Solution& plan, int i, std::vector<int>& others) const {
    for (int j = 0; j < sc_.size(); ++j)
      if (j != i) others.push_back(j);
    return checker_for(plan, i, others);
  }

  bool is_freed(int j) const { return std::binary_search(freed_.begin(), freed_.end(), j); }

  // Whether UAVs a and b take their sequential turn together (one flight group).
  bool flies_with(int a, int b) const {
    if (group_.empty()) return false;
    const int g = group_[static_cast<std::size_t>(a)];
    return g >= 0 && g == group_[static_cast<std::size_t>(b)];
  }

  // A checker for UAV i against the UAVs of `placed` (their trajectories in
  // plan): with an index, the UAVs not freed are its plan's, looked up
  // there, and only the freed ones are held one by one.
  PairwiseChecker checker_for(const Solution& plan, int i, const std::vector<int>& placed) const {
    PairwiseChecker checker = index_ != nullptr ? PairwiseChecker(sc_, detector_, i, index_, &freed_)
                                                : PairwiseChecker(sc_, detector_, i);
    checker.tally_into(&checks_);
    for (const int j : placed)
      if (j != i && (index_ == nullptr || is_freed(j))) checker.add_other(j, plan.trajectories[static_cast<std::size_t>(j)]);
    return checker;
  }

  // The arc-length interval of UAV i's route, flown nominally, in which it
  // meets the UAVs of `placed` (their trajectories in plan), if it does.
  std::optional<std::pair<double, double>> conflict_arc(const Solution& plan, const std::vector<int>& placed, int i,
                                                        const Trajectory4D& nominal) const {
    double first = kInfinity;
    double last = -kInfinity;
    ++checks_;  // the nominal trajectory tested against the placed UAVs
    if (index_ == nullptr) {
      meeting_times(sc_, detector_, plan, placed, i, nominal, first, last);
      return arc_between(uav_at(sc_, i), first, last);
    }
    std::vector<int> freed_placed;
    for (const int j : placed)
      if (j != i && is_freed(j)) freed_placed.push_back(j);
    if (!freed_placed.empty()) meeting_times(sc_, detector_, plan, freed_placed, i, nominal, first, last);
    const TrajectoryChange change{i, &nominal};
    for (const Conflict& c : index_->changed_conflicts({&change, 1})) {
      if ((c.a != i && c.b != i) || is_freed(c.a == i ? c.b : c.a)) continue;
      first = std::min(first, c.t_begin);
      last = std::max(last, c.t_end);
    }
    return arc_between(uav_at(sc_, i), first, last);
  }

  // Late UAV i on time where it displaces a few others, which are planned
  // again around it; kept when the UAVs involved cost less in all.
  void repair_late(Solution& plan, int i) const {
    const auto ui = static_cast<std::size_t>(i);
    std::vector<int> others;
    PairwiseChecker checker = checker_against_all(plan, i, others);
    const std::optional<std::pair<double, double>> conflict =
        conflict_arc(plan, others, i, nominal_.trajectories[ui]);
    std::vector<int> victims;
    const std::vector<int> none(static_cast<std::size_t>(sc_.size()), 0);
    std::optional<Trajectory4D> on_time = bumping(i, checker, conflict, -kInfinity, none, victims, true);
    if (!on_time || victims.empty()) return;
    Solution trial = plan;
    trial.trajectories[ui] = std::move(*on_time);
    double before = own_cost(sc_, i, plan.trajectories[ui]);
    double after = own_cost(sc_, i, trial.trajectories[ui]);
    for (const int v : victims) {
      const auto uv = static_cast<std::size_t>(v);
      before += own_cost(sc_, v, plan.trajectories[uv]);
      std::optional<Trajectory4D> t = place_among_all(trial, v);
      if (!t) return;
      after += own_cost(sc_, v, *t);
      trial.trajectories[uv] = std::move(*t);
    }
    if (after < before) plan = std::move(trial);
  }

  // UAV i placed anew against every other UAV's trajectory in plan.
  std::optional<Trajectory4D> place_among_all(const Solution& plan, int i) const {
    std::vector<int> others;
    PairwiseChecker checker = checker_against_all(plan, i, others);
    double all_arrived = -kInfinity;
    for (const int j : others) all_arrived = std::max(all_arrived, plan.trajectories[static_cast<std::size_t>(j)].end_time());
    Pass pass;
    const std::optional<std::pair<double, double>> conflict =
        conflict_arc(plan, others, i, nominal_.trajectories[static_cast<std::size_t>(i)]);
    return place(i, checker, conflict, all_arrived, pass);
  }

  // UAV i planned again against every other UAV's trajectory in plan, kept
  // when it costs less.
  void replan_alone(Solution& plan, int i) const {
    const auto ui = static_cast<std::size_t>(i);
    std::optional<Trajectory4D> t = place_among_all(plan, i);
    if (t && own_cost(sc_, i, *t) < own_cost(sc_, i, plan.trajectories[ui])) plan.trajectories[ui] = std::move(*t);
  }

  SeedResult finish(Solution plan, int pass, bool sequential) const {
    int changed = 0;
    int late = 0;
    double latest = 0.0;
    for (int i = 0; i < sc_.size(); ++i) {
      const Trajectory4D& t = plan.trajectories[static_cast<std::size_t>(i)];
      const Trajectory4D& n = nominal_.trajectories[static_cast<std::size_t>(i)];
      if (!same_points(t, n)) ++changed;
      const double lateness = t.end_time() - uav_at(sc_, i).eta;
      if (lateness > kOnTimeTolerance) {
        ++late;
        latest = std::max(latest, lateness);
      }
    }
    std::ostringstream note;
    note << "pass " << pass + 1 << (sequential ? " (sequential)" : "") << "; " << changed << " UAV(s) re-planned, "
         << late << " late";
    if (late > 0) note << " (latest " << latest << " s after its eta)";
    return finish_seed(kName, sc_, detector_, std::move(plan), note.str());
  }

  const Scenario& sc_;
  const Detector& detector_;
  PriorityOptions o_;  // a copy: the seed finds its hubs
  const Solution nominal_;
  Solution base_;  // what the UAVs not being placed fly
  std::vector<int> fixed_;
  std::vector<int> freed_;             // a repair's UAVs, ascending
  std::vector<int> group_;             // flight group by UAV index (sequential passes), -1 for none
  const PlanIndex* index_ = nullptr;  // a repair's index of base_
  double far_ = 1.0;  // after every plan this seeder can make: the end of a parked start
  mutable long long built_ = 0;   // candidates built and priced
  mutable long long checks_ = 0;  // candidates tested against the UAVs they must avoid
};

}  // namespace

PriorityPlannerSeeder::PriorityPlannerSeeder(PriorityOptions options) : options_(options) {}

std::optional<Solution> replan_uavs(const Scenario& scenario, const Detector& detector, const Solution& plan,
                                    const std::vector<int>& uavs, const PriorityOptions& options,
                                    const PlanIndex* index, long long* work) {
  Planner planner(scenario, detector, options);
  std::optional<Solution> out = planner.replan(plan, uavs, index);
  if (work != nullptr) *work += planner.work();
  return out;
}

SeedResult PriorityPlannerSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  return Planner(scenario, detector, options_).run();
}

}  // namespace deconflict
