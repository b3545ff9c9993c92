#include "seeders/priority_planner.hpp"

#include "core/cost.hpp"
#include "detectors/exact.hpp"
#include "seeders/planner_board.hpp"
#include "seeders/planner_candidates.hpp"
#include "seeders/planner_orders.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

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

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

struct Pass {
  std::optional<Board> plan;
  int failed = -1;   // the UAV that found no clear candidate
  int blocker = -1;  // what blocked its last candidate
  bool out_of_time = false;
  std::vector<int> left_out;  // a partial pass: the UAVs that found no place
};

class Planner {
 public:
  Planner(const Scenario& scenario, const Detector& detector, const PriorityOptions& options)
      : sc_(scenario), detector_(detector), o_(options) {}

  // The UAVs of `uavs` planned again in that order against every other UAV
  // of `plan`, which keep their trajectories; with `index` (of `plan`) its
  // overlay holds them and the others are looked up in it.
  std::optional<Board> replan(const Solution& plan, const std::vector<int>& uavs, const PlanIndex* index) {
    start_repair(uavs, index);
    if (index == nullptr) {
      base_ = plan;
      fixed_ = fixed_uavs(sc_, freed_);
    }
    const Pass result = run_pass(uavs, false);
    if (!result.plan) return std::nullopt;
    return improved(*result.plan, uavs);
  }

  // The same against an index, in one pass that leaves out the UAVs that
  // find no place (they stay unseen) and ends at the deadline with those it
  // placed. When it places them all, and the time left allows four more
  // passes like it, the plan is improved as a repair's is (passes with the
  // late UAVs first); otherwise the late ones are planned again one by one,
  // which costs what they do, not what the part does.
  Pass place_partially(const PlanIndex& index, const std::vector<int>& uavs) {
    start_repair(uavs, &index);
    partial_ = true;
    const Clock::time_point start = Clock::now();
    Pass result = run_pass(uavs, false);
    if (!result.plan) return result;
    const Clock::duration took = Clock::now() - start;
    if (result.left_out.empty() && (!o_.deadline || Clock::now() + 4 * took < *o_.deadline)) {
      partial_ = false;
      result.plan = improved(std::move(*result.plan), uavs);
      return result;
    }
    std::vector<int> placed;
    for (const int i : uavs)
      if (result.plan->is_seen(i)) placed.push_back(i);
    improve_late(*result.plan, placed);
    return result;
  }

  // The same, all or nothing: one pass that places every UAV or gives up,
  // then improved as a repair is (replan() without a copy of the plan).
  Pass place_wholly(const PlanIndex& index, const std::vector<int>& uavs) {
    start_repair(uavs, &index);
    Pass result = run_pass(uavs, false);
    if (result.plan) result.plan = improved(std::move(*result.plan), uavs);
    return result;
  }

  // The work done so far (PriorityOptions::max_work): a candidate built
  // one unit, a candidate tested two.
  long long work() const { return built_ + 2 * checks_; }

  SeedResult run() {
    base_ = nominal_plan(sc_);
    const std::vector<Conflict> conflicts = detector_.report(sc_, base_);
    if (conflicts.empty()) return finish_seed(kName, sc_, detector_, base_, "the nominal plan is conflict-free");
    if (o_.hubs.empty()) o_.hubs = conflict_hubs(sc_, base_, conflicts);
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
  void start_repair(const std::vector<int>& uavs, const PlanIndex* index) {
    freed_ = sorted(uavs);
    index_ = index;
  }

  // UAV i's trajectory as the scenario gives it (built once).
  const Trajectory4D& nominal(int i) const {
    auto it = nominal_.find(i);
    if (it == nominal_.end()) it = nominal_.emplace(i, nominal_trajectory(uav_at(sc_, i))).first;
    return it->second;
  }

  // A pass's board before it places anybody.
  Board fresh_board() const { return index_ != nullptr ? Board(*index_, freed_) : Board(sc_, base_, fixed_); }

  // Whether UAV j may be displaced (it is being placed, not fixed).
  bool movable(int j) const {
    if (index_ != nullptr) return is_freed(j);
    return std::find(fixed_.begin(), fixed_.end(), j) == fixed_.end();
  }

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
    Board plan = fresh_board();
    std::vector<int> queue = order;
    std::unordered_map<int, int> bumped;
    int bumps_left = 4 * static_cast<int>(order.size());
    double all_arrived = plan.fixed_arrival();
    for (std::size_t k = 0; k < queue.size(); ++k) {
      if (past_deadline()) {
        pass.out_of_time = true;
        if (partial_) {
          leave_out_rest(plan, queue, k, pass);
          pass.plan = std::move(plan);
        }
        return pass;
      }
      const int i = queue[k];
      if (sequential && plan.is_seen(i)) continue;  // placed with its partner
      PairwiseChecker checker = plan.checker(detector_, i, &checks_);
      if (sequential) park_later(checker, queue, k, i);
      const std::optional<std::size_t> partner = sequential ? partner_after(queue, k) : std::nullopt;
      if (partner) {
        if (place_with_partner(plan, queue, k, *partner, checker, all_arrived, pass)) continue;
        if (pass.out_of_time) return pass;
        pass.failed = queue[*partner];
        pass.blocker = i;
        return pass;
      }
      const Trajectory4D& nominal_i = nominal(i);
      if (checker.clear(nominal_i)) {
        all_arrived = std::max(all_arrived, nominal_i.end_time());
        plan.place(i, nominal_i);
        continue;
      }
      const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, i, nominal_i);
      std::optional<Trajectory4D> chosen = place(i, checker, conflict, all_arrived, pass);
      if (pass.out_of_time && !partial_) return pass;
      if (!chosen && !sequential && bumps_left > 0 && !pass.out_of_time) {
        // Placed anyway where it displaces the fewest UAVs placed before it
        // (each at most kMaxBumps times); they are planned again later.
        std::vector<int> victims;
        chosen = bumping(i, checker, conflict, all_arrived, bumped, victims);
        for (const int v : victims) {
          plan.lift(v);
          ++bumped[v];
          --bumps_left;
          queue.push_back(v);
        }
      }
      if (!chosen && partial_) {
        if (pass.out_of_time) {
          leave_out_rest(plan, queue, k, pass);
          pass.plan = std::move(plan);
          return pass;
        }
        pass.left_out.push_back(i);
        continue;
      }
      if (!chosen) {
        pass.failed = i;
        pass.blocker = checker.last_blocker();
        return pass;
      }
      all_arrived = std::max(all_arrived, chosen->end_time());
      plan.place(i, *chosen);
    }
    pass.plan = std::move(plan);
    return pass;
  }

  // A partial pass out of time: queue[k] and every later UAV not placed
  // (a displaced UAV may come again later in the queue) are left out.
  void leave_out_rest(const Board& plan, const std::vector<int>& queue, std::size_t k, Pass& pass) const {
    for (std::size_t j = k; j < queue.size(); ++j)
      if (!plan.is_seen(queue[j]) &&
          std::find(pass.left_out.begin(), pass.left_out.end(), queue[j]) == pass.left_out.end())
        pass.left_out.push_back(queue[j]);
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
  bool place_with_partner(Board& plan, const std::vector<int>& queue, std::size_t k, std::size_t p,
                          PairwiseChecker& checker, double& all_arrived, Pass& pass) const {
    const int i = queue[k];
    const int j = queue[p];
    const Trajectory4D& nominal_i = nominal(i);
    const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, i, nominal_i);
    std::vector<Trajectory4D> firsts{nominal_i};
    for (Candidate& c : on_time_list(i, conflict)) firsts.push_back(std::move(c.trajectory));
    for (Candidate& c : late_list(i, conflict, all_arrived)) firsts.push_back(std::move(c.trajectory));
    int tries = 0;
    for (const Trajectory4D& first : firsts) {
      if (tries >= kPairTries || past_deadline()) break;
      if (!checker.clear(first)) continue;
      ++tries;
      plan.place(i, first);
      PairwiseChecker second = plan.checker(detector_, j, &checks_);
      park_later(second, queue, p, j);
      const std::optional<std::pair<double, double>> arc = conflict_arc(plan, j, nominal(j));
      std::optional<Trajectory4D> found = place(j, second, arc, std::max(all_arrived, first.end_time()), pass);
      if (found) {
        all_arrived = std::max({all_arrived, first.end_time(), found->end_time()});
        plan.place(j, *found);
        return true;
      }
      plan.lift(i);
      if (pass.out_of_time) break;
    }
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
    const Trajectory4D& nominal_i = nominal(i);
    if (checker.clear(nominal_i)) return nominal_i;
    if (std::optional<Trajectory4D> t = first_clear(on_time_list(i, conflict), checker, pass)) return t;
    if (pass.out_of_time) return std::nullopt;
    return first_clear(late_list(i, conflict, all_arrived), checker, pass);
  }

  // Among the cheapest on-time candidates, then the cheapest late ones, the
  // one that conflicts with the fewest others, all of them variables that
  // may still be displaced (fewest first, then cheapest); those in
  // `victims`, in the order the checker met them.
  std::optional<Trajectory4D> bumping(int i, PairwiseChecker& checker,
                                      const std::optional<std::pair<double, double>>& conflict, double all_arrived,
                                      const std::unordered_map<int, int>& bumped, std::vector<int>& victims,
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
        const bool displaceable = std::all_of(met.begin(), met.end(), [&](int j) {
          const auto b = bumped.find(j);
          return movable(j) && (b == bumped.end() || b->second < kMaxBumps);
        });
        if (!displaceable) continue;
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
  double plan_cost(const Board& plan, const std::vector<int>& variables) const {
    double total = 0.0;
    for (const int i : variables) total += own_cost(sc_, i, plan.at(i));
    return total;
  }

  std::vector<int> late_in(const Board& plan, const std::vector<int>& order) const {
    std::vector<int> late;
    for (const int i : order)
      if (plan.at(i).end_time() - uav_at(sc_, i).eta > kOnTimeTolerance) late.push_back(i);
    return late;
  }

  // A complete plan with late UAVs made better, as far as the deadline
  // allows: free passes with the late UAVs first (kept when cheaper), then
  // the late UAVs one by one (improve_late()).
  Board improved(Board best, std::vector<int> order) const {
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
    improve_late(best, order);
    return best;
  }

  // Each late UAV of `order` planned again against all the others as they
  // are (kept when cheaper: the trajectory it has is clear of them, so a
  // plan is never lost), then on time where it displaces a few others.
  void improve_late(Board& best, const std::vector<int>& order) const {
    for (const int i : late_in(best, order)) {
      if (past_deadline()) break;
      replan_alone(best, i);
    }
    for (const int i : late_in(best, order)) {
      if (past_deadline()) break;
      repair_late(best, i);
    }
  }

  bool is_freed(int j) const { return std::binary_search(freed_.begin(), freed_.end(), j); }

  // Whether UAVs a and b take their sequential turn together (one flight group).
  bool flies_with(int a, int b) const {
    if (group_.empty()) return false;
    const int g = group_[static_cast<std::size_t>(a)];
    return g >= 0 && g == group_[static_cast<std::size_t>(b)];
  }

  // The arc-length interval of UAV i's route, flown nominally, in which it
  // meets the UAVs the board sees, if it does.
  std::optional<std::pair<double, double>> conflict_arc(const Board& plan, int i, const Trajectory4D& nominal_i) const {
    double first = kInfinity;
    double last = -kInfinity;
    ++checks_;  // the nominal trajectory tested against the placed UAVs
    plan.meeting_times(detector_, i, nominal_i, first, last);
    return arc_between(uav_at(sc_, i), first, last);
  }

  // Late UAV i on time where it displaces a few others, which are planned
  // again around it; kept when the UAVs involved cost less in all.
  void repair_late(Board& plan, int i) const {
    PairwiseChecker checker = plan.checker_by_index(detector_, i, &checks_);
    const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, i, nominal(i));
    std::vector<int> victims;
    const std::unordered_map<int, int> none;
    std::optional<Trajectory4D> on_time = bumping(i, checker, conflict, -kInfinity, none, victims, true);
    if (!on_time || victims.empty()) return;
    // Tried on the plan itself and undone unless cheaper: a copy of an
    // indexed board costs what the part's size does.
    std::vector<std::pair<int, Trajectory4D>> was{{i, plan.at(i)}};
    for (const int v : victims) was.emplace_back(v, plan.at(v));
    const auto undo = [&] {
      for (const auto& [uav, trajectory] : was) plan.place(uav, trajectory);
    };
    double before = own_cost(sc_, i, plan.at(i));
    plan.place(i, *on_time);
    double after = own_cost(sc_, i, plan.at(i));
    for (const int v : victims) {
      before += own_cost(sc_, v, plan.at(v));
      std::optional<Trajectory4D> t = place_among_all(plan, v);
      if (!t) return undo();
      after += own_cost(sc_, v, *t);
      plan.place(v, *t);
    }
    if (after >= before) undo();
  }

  // UAV i placed anew against every other UAV's trajectory in plan.
  std::optional<Trajectory4D> place_among_all(const Board& plan, int i) const {
    PairwiseChecker checker = plan.checker_by_index(detector_, i, &checks_);
    Pass pass;
    const std::optional<std::pair<double, double>> conflict = conflict_arc(plan, i, nominal(i));
    return place(i, checker, conflict, plan.latest_arrival_but(i), pass);
  }

  // UAV i planned again against every other UAV's trajectory in plan, kept
  // when it costs less.
  void replan_alone(Board& plan, int i) const {
    std::optional<Trajectory4D> t = place_among_all(plan, i);
    if (t && own_cost(sc_, i, *t) < own_cost(sc_, i, plan.at(i))) plan.place(i, *t);
  }

  SeedResult finish(const Board& board, int pass, bool sequential) const {
    Solution plan = board.whole();
    int changed = 0;
    int late = 0;
    double latest = 0.0;
    for (int i = 0; i < sc_.size(); ++i) {
      const Trajectory4D& t = plan.trajectories[static_cast<std::size_t>(i)];
      if (!same_points(t, nominal(i))) ++changed;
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
  mutable std::unordered_map<int, Trajectory4D> nominal_;  // by UAV, as asked for
  Solution base_;  // without an index, what the UAVs not being placed fly
  std::vector<int> fixed_;  // without an index, the UAVs not being placed
  std::vector<int> freed_;             // a repair's UAVs, ascending
  std::vector<int> group_;             // flight group by UAV index (sequential passes), -1 for none
  const PlanIndex* index_ = nullptr;  // a repair's index of its plan
  bool partial_ = false;              // a UAV without a place is left out, not the end of the pass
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
  std::optional<Board> out = planner.replan(plan, uavs, index);
  if (work != nullptr) *work += planner.work();
  if (!out) return std::nullopt;
  return out->whole();
}

Placement place_uavs(const PlanIndex& index, const std::vector<int>& uavs, bool leave_out,
                     const PriorityOptions& options, long long* work) {
  const ExactDetector exact;
  Planner planner(index.scenario(), exact, options);
  Pass pass = leave_out ? planner.place_partially(index, uavs) : planner.place_wholly(index, uavs);
  if (work != nullptr) *work += planner.work();
  Placement out;
  out.out_of_time = pass.out_of_time;
  if (!pass.plan) {
    out.left_out = uavs;
    return out;
  }
  for (const int i : uavs) {
    if (!pass.plan->is_seen(i)) continue;
    out.placed.push_back(i);
    out.trajectories.push_back(pass.plan->at(i));
  }
  out.left_out = std::move(pass.left_out);
  return out;
}

SeedResult PriorityPlannerSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  return Planner(scenario, detector, options_).run();
}

}  // namespace deconflict
