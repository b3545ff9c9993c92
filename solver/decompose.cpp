#include "solver/decompose.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "detectors/exact.hpp"
#include "detectors/near_index.hpp"
#include "detectors/plan_index.hpp"
#include "optimizers/registry.hpp"
#include "seeders/priority_planner.hpp"
#include "solver/part_problem.hpp"
#include "solver/pass_budget.hpp"
#include "solver/result.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

namespace deconflict {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A UAV whose current trajectory comes this close (m, horizontally) to a
// part's, in the same time slice or the next one either side, is one of its
// obstacles: room for the detours and delays a seed or an optimizer makes.
// Anything beyond is caught when the plan is checked against the whole.
constexpr double kObstacleMargin = 3.0;
constexpr int kObstacleSlop = 1;
// A part of this many UAVs or more is placed by the planner in one pass
// that leaves out the UAVs without a place (place_on_whole_plan()): there
// a pass that must place every UAV, and the seeders after it, cost minutes.
constexpr std::size_t kOnePassFrom = 1000;
// Seeding rounds before parts that keep failing to fit are given up on.
constexpr int kMaxSeedRounds = 64;
// Union checks that found a conflict the parts did not see (a safety net:
// with the exact detector it does not happen), each followed by re-seeding.
constexpr int kMaxUnionRepairs = 3;
// Optimisation passes: all parts, then those whose plan did not fit and
// those still late (their late UAVs one by one), while the whole plan
// changes.
constexpr int kMaxOptimizePasses = 8;

double seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

std::vector<int> sorted_unique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

bool contains(const std::vector<int>& sorted, int i) { return std::binary_search(sorted.begin(), sorted.end(), i); }

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    int& up = parent[static_cast<std::size_t>(i)];
    up = parent[static_cast<std::size_t>(up)];
    i = up;
  }
  return i;
}

// Ends a part's run at the solve's deadline or when the user asked to stop
// (the user's own observer is only ever called from the solve's thread).
class StopObserver final : public Observer {
 public:
  StopObserver(const std::atomic<bool>& stop, std::optional<Clock::time_point> deadline, const Observer* user)
      : stop_(stop), deadline_(deadline), user_(user) {}
  bool on_iteration(const IterationInfo&) override {
    return !stop_.load(std::memory_order_relaxed) && (!deadline_ || Clock::now() < *deadline_) &&
           (user_ == nullptr || !user_->stop_requested());
  }

 private:
  const std::atomic<bool>& stop_;
  std::optional<Clock::time_point> deadline_;
  const Observer* user_;
};

using OwnPlan = std::vector<Trajectory4D>;

// What one run of a part gave.
struct PartRun {
  std::vector<int> members;     // the part's UAVs when it ran
  std::optional<OwnPlan> plan;  // its UAVs' trajectories, feasible among its obstacles
  double cost = kInfinity;
  std::string origin;
  long long evaluations = 0;
  long long iterations = 0;
  std::vector<std::pair<std::string, OwnPlan>> seeds;  // every feasible seed, for the optimizer later
  std::vector<int> blockers;  // no plan: the obstacles its plan alone meets
  std::vector<int> left_out;  // placed on the whole plan: members the planner found no place for, ascending
  bool out_of_time = false;   // the deadline ended that placement
  bool one_pass = false;      // placed against the whole plan in one pass that leaves out
  std::vector<int> obstacles;
  std::string note;
  double start_s = 0.0;
  double end_s = 0.0;
  bool skipped = false;  // not run: the time budget was spent before its turn
  std::optional<StopReason> stop;  // why its optimizer's run ended
};

class Decomposition {
 public:
  Decomposition(const Scenario& scenario, const SolveOptions& options, const Optimizer* shared)
      : sc_(scenario),
        o_(options),
        shared_(shared),
        t0_(Clock::now()),
        base_(chosen_detector(o_)),
        plan_(nominal_plan(sc_)) {
    if (o_.budget.time_s) deadline_ = t0_ + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(*o_.budget.time_s));
    owner_.assign(static_cast<std::size_t>(sc_.size()), -1);
    terms_.resize(static_cast<std::size_t>(sc_.size()));
    late_.assign(static_cast<std::size_t>(sc_.size()), 0);  // the nominal plan is on time
    for (int i = 0; i < sc_.size(); ++i)
      terms_[static_cast<std::size_t>(i)] = own_cost(i, plan_.trajectories[static_cast<std::size_t>(i)]);
  }

  SolveResult run() {
    nominal_conflicts_ = exact_.report(sc_, plan_);
    const std::vector<Conflict>& nominal_conflicts = nominal_conflicts_;
    for (const std::vector<int>& members : conflict_components(sc_.size(), nominal_conflicts)) {
      for (const int i : members) owner_[static_cast<std::size_t>(i)] = static_cast<int>(parts_.size());
      Part part;
      part.members = members;
      parts_.push_back(std::move(part));
    }
    const int components = static_cast<int>(parts_.size());
    for (int repair = 0; repair <= kMaxUnionRepairs; ++repair) {
      seed_all();
      if (stopped() || !repair_union()) break;
    }
    const double seed_s = elapsed();
    record_global(true);
    optimize_all();
    return finish(nominal_conflicts, components, seed_s);
  }

 private:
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
    double cost = kInfinity;  // its UAVs' share of J, accepted plan
    std::vector<std::pair<std::string, OwnPlan>> seeds;
    double seed_s = 0.0;  // how long its accepted seeding run took
  };

  double elapsed() const { return seconds(t0_, Clock::now()); }
  bool out_of_time() const { return deadline_ && Clock::now() >= *deadline_; }
  bool stopped() const {
    return stop_.load() || out_of_time() || (o_.observer != nullptr && o_.observer->stop_requested());
  }

  // UAV i's share of J apart from the penalty: L_i + k Δv_i² + w_eta |t_n − e_i|.
  double own_cost(int i, const Trajectory4D& traj) const {
    const UavSpec& uav = sc_.uavs[static_cast<std::size_t>(i)];
    return trajectory_length(traj) + sc_.cost.k * speed_change_squared(uav, traj) +
           sc_.cost.eta_weight * std::abs(traj.end_time() - uav.eta);
  }

  // The parts still waiting for a plan, smallest first (ties by first
  // UAV): the order that makes the most UAVs conflict-free soonest.
  std::vector<int> pending() const {
    std::vector<int> list;
    for (std::size_t p = 0; p < parts_.size(); ++p)
      if (parts_[p].alive && !parts_[p].accepted && !parts_[p].failed) list.push_back(static_cast<int>(p));
    list = by_first_uav(std::move(list));
    std::stable_sort(list.begin(), list.end(), [&](int a, int b) {
      return parts_[static_cast<std::size_t>(a)].members.size() < parts_[static_cast<std::size_t>(b)].members.size();
    });
    return list;
  }

  std::vector<int> by_first_uav(std::vector<int> list) const {
    std::sort(list.begin(), list.end(), [&](int a, int b) {
      return parts_[static_cast<std::size_t>(a)].members.front() < parts_[static_cast<std::size_t>(b)].members.front();
    });
    list.erase(std::unique(list.begin(), list.end()), list.end());
    return list;
  }

  // The plan index's grid when there is one (plans_on_whole_plan()), so
  // that the whole plan is indexed once; otherwise a grid of its own, built
  // at its first use from the whole plan as it is then (parts of a wave may
  // ask at once) and kept in step with it from then on: a run whose parts
  // all fail alone never builds it.
  const NearIndex& index() const {
    if (plan_index_) return plan_index_->near_index();
    std::call_once(index_built_, [this] { index_.emplace(sc_, plan_, kObstacleMargin); });
    return *index_;
  }

  // The obstacles of part p: UAVs near its current trajectories, and those
  // earlier plans met.
  std::vector<int> obstacles_of(const Part& part) const {
    std::vector<int> near = part.extra;
    for (const int i : part.members)
      index().near(plan_.trajectories[static_cast<std::size_t>(i)], sc_.uavs[static_cast<std::size_t>(i)].envelope,
                  kObstacleMargin, kObstacleSlop, near);
    near = sorted_unique(std::move(near));
    near.erase(std::remove_if(near.begin(), near.end(), [&](int j) { return contains(part.members, j); }), near.end());
    return near;
  }

  // UAVs near a plan of part p (for obstacles to add when it did not fit).
  std::vector<int> near_plan(const Part& part, const OwnPlan& plan) const {
    std::vector<int> near;
    for (std::size_t k = 0; k < plan.size(); ++k)
      index().near(plan[k], sc_.uavs[static_cast<std::size_t>(part.members[k])].envelope, kObstacleMargin,
                  kObstacleSlop, near);
    return sorted_unique(std::move(near));
  }

  // Conflicts (scenario indices, a < b) of p's UAVs flying `plan` with every
  // other UAV of the whole plan: the exact verdict, over the UAVs the index
  // puts near the plan (no conflict is missed). Conflicts among the part's
  // own UAVs are its sub-problem's business (judged by the chosen detector).
  // With a plan index, *judged (when given) keeps its judgement of the
  // change, for accept() to apply without judging it again.
  std::vector<Conflict> misfits(const std::vector<int>& members, const OwnPlan& plan,
                                std::optional<PlanIndex::Judged>* judged = nullptr) const {
    if (plan_index_) return misfits_by_plan_index(members, plan, judged);
    std::vector<int> others;
    for (std::size_t k = 0; k < plan.size(); ++k)
      index().near(plan[k], sc_.uavs[static_cast<std::size_t>(members[k])].envelope, 0.0, 0, others);
    others = sorted_unique(std::move(others));
    others.erase(std::remove_if(others.begin(), others.end(), [&](int j) { return contains(members, j); }),
                 others.end());
    Scenario local;
    local.name = sc_.name;
    local.presence = sc_.presence;
    local.workspace = sc_.workspace;
    Solution flown;
    std::vector<int> global;
    for (std::size_t k = 0; k < members.size(); ++k) {
      local.uavs.push_back(sc_.uavs[static_cast<std::size_t>(members[k])]);
      flown.trajectories.push_back(plan[k]);
      global.push_back(members[k]);
    }
    for (const int j : others) {
      local.uavs.push_back(sc_.uavs[static_cast<std::size_t>(j)]);
      flown.trajectories.push_back(plan_.trajectories[static_cast<std::size_t>(j)]);
      global.push_back(j);
    }
    std::vector<char> mine(local.uavs.size(), 0);
    std::fill(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(members.size()), 1);
    std::vector<Conflict> found = exact_.report_active(local, flown, mine);
    const auto own = [&](int k) { return static_cast<std::size_t>(k) < members.size(); };
    found.erase(std::remove_if(found.begin(), found.end(), [&](const Conflict& c) { return own(c.a) && own(c.b); }),
                found.end());
    for (Conflict& c : found) {
      c.a = global[static_cast<std::size_t>(c.a)];
      c.b = global[static_cast<std::size_t>(c.b)];
      if (c.a > c.b) std::swap(c.a, c.b);
    }
    return found;
  }

  // The members flying `plan`, as a change of the plan index's plan.
  static std::vector<TrajectoryChange> changes_of(const std::vector<int>& members, const OwnPlan& plan) {
    std::vector<TrajectoryChange> changes;
    for (std::size_t k = 0; k < plan.size(); ++k) changes.push_back(TrajectoryChange{members[k], &plan[k]});
    return changes;
  }

  // misfits() as the plan index gives them: its conflicts of the changed
  // plan that a member takes part in, without those among members.
  std::vector<Conflict> misfits_by_plan_index(const std::vector<int>& members, const OwnPlan& plan,
                                              std::optional<PlanIndex::Judged>* judged) const {
    PlanIndex::Judged judgement = plan_index_->judge(changes_of(members, plan));
    std::vector<Conflict> found = judgement.changed_conflicts();
    if (judged != nullptr) *judged = std::move(judgement);
    found.erase(std::remove_if(found.begin(), found.end(),
                               [&](const Conflict& c) { return contains(members, c.a) && contains(members, c.b); }),
                found.end());
    return found;
  }

  // ---- running parts ----

  // Seeds the part among its obstacles. With an evaluation budget it
  // evaluates at most `quota` seeds, and past it only until one fits (the
  // first plan of a part, like a monolithic run's first seed, is always
  // taken); past the time budget it does not run.
  PartRun seed_part(const Part& part, std::optional<long long> quota) const {
    PartRun out;
    out.members = part.members;
    out.start_s = elapsed();
    if (out_of_time()) {
      out.skipped = true;
      return out;
    }
    if (plans_on_whole_plan() && place_on_whole_plan(part, out)) return out;
    // Seeded alone first, which is cheap: a part no seeder places by itself
    // has no place among obstacles either, and needs no problem among them.
    const Workspace region = part_region(sc_, plan_, part.members);
    Alone alone;
    alone.seeds = find_seeds(alone_scenario(part.members, region), *base_, o_, t0_, alone.note);
    if (alone.seeds.empty()) {
      out.note = "alone: " + alone.note;
      out.end_s = elapsed();
      return out;
    }
    const std::vector<int> obstacles = obstacles_of(part);
    out.obstacles = obstacles;
    const PlanPart sub = make_plan_part(sc_, plan_, part.members, obstacles, base_, region);
    const Problem problem = make_part_problem(sub, o_);
    const std::vector<Seed> seeds = find_seeds(*sub.scenario, *sub.detector, o_, t0_, out.note);
    const auto consider = [&](const std::string& origin, const Solution& seed) {
      if (quota && out.evaluations >= *quota && out.plan) return true;
      const OwnPlan own = sub.own(seed);
      const Evaluation e = problem.evaluate(sub.with(own));
      ++out.evaluations;
      if (!e.feasible) return false;
      out.seeds.emplace_back(origin, own);
      if (e.cost < out.cost) {
        out.plan = own;
        out.cost = e.cost;
        out.origin = origin;
      }
      return true;
    };
    for (const Seed& s : seeds) consider(s.origin, s.solution);
    if (!out.plan) blocked(sub, alone, out, consider);
    out.end_s = elapsed();
    return out;
  }

  // A part's seeds by itself, without obstacles, and what the seeders said.
  struct Alone {
    std::vector<Seed> seeds;
    std::string note;
  };

  // The part's UAVs alone in `region`: the sub-problem's scenario without
  // its obstacles.
  Scenario alone_scenario(const std::vector<int>& members, const Workspace& region) const {
    Scenario alone;
    alone.name = sc_.name;
    alone.presence = sc_.presence;
    alone.cost = sc_.cost;
    alone.workspace = region;
    for (const int i : members) alone.uavs.push_back(sc_.uavs[static_cast<std::size_t>(i)]);
    return alone;
  }

  // The planner seeds parts against the whole plan itself, every other UAV
  // on its current trajectory: its candidates are tested against the UAVs
  // the plan index finds near them, and no sub-problem is built.
  bool plans_on_whole_plan() const { return o_.seeder == "auto" || o_.seeder == "priority"; }

  // The order the planner places a part's UAVs in: its lead, then the
  // others by index (in the generated families, by departure).
  static std::vector<int> placing_order(const Part& part) {
    std::vector<int> order = part.lead;
    for (const int i : part.members)
      if (std::find(part.lead.begin(), part.lead.end(), i) == part.lead.end()) order.push_back(i);
    return order;
  }

  // The part placed by the planner against the whole plan as it is (parts
  // still waiting on their trajectories of now). A part of kOnePassFrom
  // UAVs or more is placed in one pass: members it finds no place for keep
  // their trajectories and are left out (a part of their own next), and so
  // are those not placed when the deadline comes. A smaller one is placed
  // whole or not at all, and then goes to the seeders (whose orders and
  // sequential passes find more): for it they cost little. False when it
  // places none.
  bool place_on_whole_plan(const Part& part, PartRun& out) const {
    PriorityOptions options;
    options.deadline = deadline_;
    out.one_pass = part.members.size() >= kOnePassFrom;
    const Placement placed = place_uavs(*plan_index_, placing_order(part), out.one_pass, options);
    ++out.evaluations;
    if (placed.placed.empty()) {
      out.note = "priority (whole plan): no place found";
      return false;
    }
    std::unordered_map<int, std::size_t> where;
    for (std::size_t k = 0; k < placed.placed.size(); ++k) where.emplace(placed.placed[k], k);
    OwnPlan own;
    double cost = 0.0;
    for (const int i : part.members) {
      const auto at = where.find(i);
      own.push_back(at != where.end() ? placed.trajectories[at->second]
                                      : plan_.trajectories[static_cast<std::size_t>(i)]);
      cost += own_cost(i, own.back());
    }
    out.left_out = sorted_unique(placed.left_out);
    out.out_of_time = placed.out_of_time;
    if (out.left_out.empty()) out.seeds.emplace_back("priority (whole plan)", own);
    out.plan = std::move(own);
    out.cost = cost;
    out.origin = "priority (whole plan)";
    out.end_s = elapsed();
    return true;
  }

  // No seeder could fit the part among its obstacles: its seeds alone. A
  // plan that happens to clear them too is taken; otherwise the obstacles
  // the fewest-blocked plan meets are the part's blocking neighbours.
  template <class Consider>
  void blocked(const PlanPart& sub, const Alone& alone, PartRun& out, Consider&& consider) const {
    for (const Seed& s : alone.seeds) {
      Solution mine = sub.parked;
      std::copy(s.solution.trajectories.begin(), s.solution.trajectories.end(), mine.trajectories.begin());
      if (consider(s.origin + " (alone)", mine)) continue;
      std::vector<int> blockers;
      for (const Conflict& c : sub.detector->report(*sub.scenario, mine))
        for (const int k : {c.a, c.b})
          if (static_cast<std::size_t>(k) >= sub.members)
            blockers.push_back(sub.obstacles[static_cast<std::size_t>(k) - sub.members]);
      blockers = sorted_unique(std::move(blockers));
      if (!blockers.empty() && (out.blockers.empty() || blockers.size() < out.blockers.size()))
        out.blockers = std::move(blockers);
    }
    if (out.plan) out.blockers.clear();
    out.note += "; alone: " + alone.note;
  }

  // A part of lns_parts_from UAVs or more goes to large-neighbourhood
  // search: one optimizer over all its variables does not move there.
  std::string optimizer_for(const Part& part) const {
    // `auto` (the default pipeline) chooses lns for a large part itself.
    const bool big = o_.lns_parts_from > 0 && o_.optimizer != "auto" &&
                     part.members.size() >= static_cast<std::size_t>(o_.lns_parts_from);
    return big && o_.optimizer != "none" ? "lns" : o_.optimizer;
  }

  PartRun optimize_part(const Part& part, const std::vector<int>& obstacles, const Budget& budget,
                        int attempt) const {
    PartRun out;
    out.members = part.members;
    out.obstacles = obstacles;
    const PlanPart sub = make_plan_part(sc_, plan_, part.members, obstacles, base_);
    const Problem problem = make_part_problem(sub, o_);
    OwnPlan current;
    for (const int i : part.members) current.push_back(plan_.trajectories[static_cast<std::size_t>(i)]);
    std::vector<Seed> seeds;
    seeds.push_back(Seed{"incumbent", sub.with(current), std::nullopt, std::nullopt});
    for (const auto& [origin, own] : part.seeds) seeds.push_back(Seed{origin, sub.with(own), std::nullopt, std::nullopt});
    for (Seed& s : seeds) s.x = problem.encoding().encode(s.solution);
    // Starting points for the optimizer only (they need not be feasible).
    std::vector<Seed> starts = seeds;
    for (const Seed& s : seeds) {
      if (s.x) continue;
      std::optional<std::vector<double>> x = nearest_vector(sub, problem.encoding(), s.solution, sectors_per_leg(o_));
      if (x) starts.push_back(Seed{s.origin + " (nearest)", problem.encoding().decode(*x), std::move(x), std::nullopt});
    }

    std::unique_ptr<Optimizer> built;
    if (shared_ == nullptr)
      built = make_optimizer(optimizer_for(part), optimizer_params(o_), part_seed(o_.seed, part.members.front(), attempt));
    const Optimizer& optimizer = shared_ != nullptr ? *shared_ : *built;
    StopObserver stop(stop_, deadline_, o_.observer);
    Run run(problem, budget, &stop, false);
    for (const Seed& s : seeds) run.offer(s);
    optimizer.run(run, starts);

    out.evaluations = run.evaluations();
    out.iterations = run.iterations();
    out.stop = run.stop_reason();
    if (run.has_best() && run.best().evaluation.feasible) {
      out.plan = sub.own(run.best().solution);
      out.cost = run.best().evaluation.cost;
      out.origin = run.best().origin;
    }
    out.end_s = elapsed();
    return out;
  }

  // Runs `work` on every part of the wave in parallel: each part on one
  // thread, results in wave order.
  template <class Work>
  std::vector<PartRun> run_wave(const std::vector<int>& wave, Work&& work) {
    std::vector<PartRun> runs(wave.size());
    tbb::parallel_for(std::size_t{0}, wave.size(),
                      [&](std::size_t k) { runs[k] = work(k, parts_[static_cast<std::size_t>(wave[k])]); });
    ++waves_;
    return runs;
  }

  // ---- the whole plan ----

  // Part's plan into the whole plan; with a plan index, returns the
  // conflicts its UAVs now have there (misfits(), whose judgement of the
  // change `judged` is when there is one).
  std::vector<Conflict> accept(Part& part, const OwnPlan& plan, double cost,
                               std::optional<PlanIndex::Judged> judged = std::nullopt) {
    std::vector<Conflict> met;
    if (plan_index_) {
      const std::vector<TrajectoryChange> changes = changes_of(part.members, plan);
      met = judged ? plan_index_->apply(changes, std::move(*judged)) : plan_index_->apply(changes);
    }
    for (std::size_t k = 0; k < plan.size(); ++k) {
      const int i = part.members[k];
      plan_.trajectories[static_cast<std::size_t>(i)] = plan[k];
      ++changes_;
      if (index_) index_->replace(i, plan[k]);
      terms_[static_cast<std::size_t>(i)] = own_cost(i, plan[k]);
      const char late = std::abs(plan[k].end_time() - sc_.uavs[static_cast<std::size_t>(i)].eta) > kOnTimeTolerance;
      late_count_ += late - late_[static_cast<std::size_t>(i)];
      late_[static_cast<std::size_t>(i)] = late;
    }
    part.accepted = true;
    part.accepted_wave = waves_;
    part.cost = cost;
    return met;
  }

  // Merges parts a and b into the one with the smaller first UAV; returns it.
  int merge(int a, int b) {
    if (a == b) return a;
    if (parts_[static_cast<std::size_t>(b)].members.front() < parts_[static_cast<std::size_t>(a)].members.front())
      std::swap(a, b);
    Part& into = parts_[static_cast<std::size_t>(a)];
    Part& from = parts_[static_cast<std::size_t>(b)];
    into.members.insert(into.members.end(), from.members.begin(), from.members.end());
    into.members = sorted_unique(std::move(into.members));
    into.extra.insert(into.extra.end(), from.extra.begin(), from.extra.end());
    into.extra = sorted_unique(std::move(into.extra));
    into.clashed.insert(into.clashed.end(), from.clashed.begin(), from.clashed.end());
    into.clashed = sorted_unique(std::move(into.clashed));
    // Both plans are in the whole plan, or one is not and the merged part
    // needs seeding again.
    into.accepted = into.accepted && from.accepted;
    into.cost = into.cost + from.cost;
    into.failed = false;
    into.seeds.clear();
    from.alive = false;
    for (const int i : from.members) owner_[static_cast<std::size_t>(i)] = a;
    ++merges_;
    return a;
  }

  // UAV i, in no part, joins part p.
  void absorb(int p, int i) {
    Part& part = parts_[static_cast<std::size_t>(p)];
    part.members.push_back(i);
    part.members = sorted_unique(std::move(part.members));
    part.cost += terms_[static_cast<std::size_t>(i)];
    part.seeds.clear();
    owner_[static_cast<std::size_t>(i)] = p;
    ++merges_;
  }

  int join(int p, int i) {
    const int q = owner_[static_cast<std::size_t>(i)];
    if (q < 0) {
      absorb(p, i);
      return p;
    }
    return merge(p, q);
  }

  // A plan of part p did not fit the whole plan (`misfits`, nothing in them
  // from a part still waiting for its plan). A UAV whose part changed in this
  // wave is an obstacle of p's next run, on its new plan; if p's plan had met
  // it that way before, or it was an obstacle already (the detectors
  // disagree), the two parts are merged. For the other UAVs met, those near
  // the plan become obstacles. Returns p's part after merges.
  int refit(int p, const OwnPlan& plan, const std::vector<Conflict>& misfits, const std::vector<int>& obstacles,
            std::string& note) {
    const std::vector<int> near = near_plan(parts_[static_cast<std::size_t>(p)], plan);
    std::vector<int> partners;
    for (const Conflict& c : misfits)
      for (const int i : {c.a, c.b})
        if (!contains(parts_[static_cast<std::size_t>(p)].members, i)) partners.push_back(i);
    partners = sorted_unique(std::move(partners));
    std::vector<int> merged;
    std::vector<int> added;
    std::vector<int> clashed;
    for (const int j : partners) {
      const int q = owner_[static_cast<std::size_t>(j)];
      const bool changed = q >= 0 && parts_[static_cast<std::size_t>(q)].accepted &&
                           parts_[static_cast<std::size_t>(q)].accepted_wave == waves_;
      if (contains(parts_[static_cast<std::size_t>(p)].members, j)) continue;  // merged in already
      if ((changed && contains(parts_[static_cast<std::size_t>(p)].clashed, j)) || (!changed && contains(obstacles, j))) {
        p = join(p, j);
        merged.push_back(j);
      } else if (changed) {
        clashed.push_back(j);
      } else {
        added.push_back(j);
      }
    }
    Part& part = parts_[static_cast<std::size_t>(p)];
    part.clashed.insert(part.clashed.end(), clashed.begin(), clashed.end());
    part.clashed = sorted_unique(std::move(part.clashed));
    added.insert(added.end(), clashed.begin(), clashed.end());
    if (!added.empty()) {
      part.extra.insert(part.extra.end(), near.begin(), near.end());
      part.extra.insert(part.extra.end(), added.begin(), added.end());
      part.extra = sorted_unique(std::move(part.extra));
      part.extra.erase(std::remove_if(part.extra.begin(), part.extra.end(),
                                      [&](int j) { return contains(part.members, j); }),
                       part.extra.end());
    }
    note = "did not fit: " + (merged.empty() ? "" : "merged with " + ids(merged)) +
           (merged.empty() || added.empty() ? "" : "; ") +
           (added.empty() ? "" : "again among new obstacles near " + ids(sorted_unique(added)));
    return p;
  }

  std::string ids(const std::vector<int>& uavs) const {
    std::string s;
    for (const int i : uavs) s += (s.empty() ? "" : " ") + sc_.uavs[static_cast<std::size_t>(i)].id;
    return s;
  }

  void trace_part(const std::vector<int>& members, const char* phase, const PartRun& r, bool accepted,
                  const std::string& note) {
    nlohmann::json uavs = nlohmann::json::array();
    for (const int i : members) uavs.push_back(sc_.uavs[static_cast<std::size_t>(i)].id);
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

  // Phase 1: every part gets a plan that fits, in rounds of waves, within
  // the budget: past the time budget the parts still waiting keep their
  // nominal plans (the whole plan is then not feasible and says how many
  // parts were seeded), and a stop ends it early too.
  void seed_all() {
    for (int round = 0; round < kMaxSeedRounds; ++round) {
      const std::vector<int> todo = pending();
      if (todo.empty()) return;
      ++rounds_;
      for (std::size_t w = 0; w < todo.size(); w += kPartsPerWave) {
        if (stopped()) return;
        if (!plan_index_ && plans_on_whole_plan())
          plan_index_.emplace(sc_, plan_, changes_ == 0 ? nominal_conflicts_ : exact_.report(sc_, plan_));
        std::vector<int> wave;
        for (std::size_t k = w; k < std::min(todo.size(), w + kPartsPerWave); ++k) {
          const Part& part = parts_[static_cast<std::size_t>(todo[k])];
          if (part.alive && !part.accepted && !part.failed) wave.push_back(todo[k]);
        }
        if (wave.empty()) continue;
        const std::vector<PartRun> runs =
            run_wave(wave, [&](std::size_t, const Part& part) { return seed_part(part, seed_quota(part)); });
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
    return static_cast<long long>(left * static_cast<double>(part.members.size()) / static_cast<double>(sc_.size()));
  }

  void apply_seed(int p, const PartRun& r) {
    if (r.skipped) return;
    evaluations_ += r.evaluations;
    Part& part = parts_[static_cast<std::size_t>(p)];
    // Merged, or merged into, by a part handled earlier in this wave: the
    // run is stale and the part is seeded again in the next round.
    if (!part.alive || part.accepted || part.members != r.members) return;
    const std::vector<int>& members = r.members;
    if (r.plan) {
      // Parts still waiting for their plan fit around this one in their
      // turn, and so do the members the planner left out.
      const auto fits_later = [&](const Conflict& c) {
        return contains(r.left_out, c.a) || contains(r.left_out, c.b) || waiting(contains(members, c.a) ? c.b : c.a);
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
        if (!again.empty()) split_left_out(p, again, r.out_of_time);
        return;
      }
      std::optional<PlanIndex::Judged> judged;
      std::vector<Conflict> misfit = misfits(members, *r.plan, &judged);
      misfit.erase(std::remove_if(misfit.begin(), misfit.end(), fits_later), misfit.end());
      if (misfit.empty()) {
        accept(part, *r.plan, r.cost, std::move(judged));
        part.seeds = r.seeds;
        part.seed_s = r.end_s - r.start_s;
        trace_part(members, "seed", r, true, "");
        return;
      }
      std::string note;
      refit(p, *r.plan, misfit, r.obstacles, note);
      trace_part(members, "seed", r, false, note);
      return;
    }
    if (r.blockers.empty()) {
      part.failed = true;
      trace_part(members, "seed", r, false, "no plan, even alone: " + r.note);
      return;
    }
    int into = p;
    for (const int b : r.blockers) into = join(into, b);
    trace_part(members, "seed", r, false, "blocked: merged with " + ids(r.blockers));
  }

  // Part p's plan is in the whole plan but for the UAVs the planner left
  // out, which are in conflict there. Each goes first in a part of its own
  // with the UAVs in its way, to be placed again (the pass that failed
  // starts again with it first, locally): those it conflicts with and,
  // when it was left out before, those near it too. Parts that share a UAV
  // are one. Left out because the deadline came, they wait together.
  void split_left_out(int p, const std::vector<int>& left_out, bool out_of_time) {
    const int attempts = parts_[static_cast<std::size_t>(p)].attempts;
    std::vector<std::vector<int>> groups;
    std::unordered_map<int, std::size_t> group_of;
    for (const int u : left_out) {
      std::vector<int> members{u};
      if (!out_of_time) {
        const std::vector<int> partners = plan_index_->partners(u);
        members.insert(members.end(), partners.begin(), partners.end());
        if (attempts > 0) {
          const std::vector<int> near = plan_index_->near(u);
          members.insert(members.end(), near.begin(), near.end());
        }
      }
      std::size_t g = groups.size();
      if (out_of_time && !groups.empty()) g = 0;
      for (const int j : members)
        if (const auto it = group_of.find(j); it != group_of.end()) g = std::min(g, it->second);
      if (g == groups.size()) groups.emplace_back();
      for (const int j : members) {
        const auto it = group_of.find(j);
        if (it != group_of.end() && it->second != g) {  // two groups meet: one
          std::vector<int>& from = groups[it->second];
          for (const int m : from) group_of[m] = g;
          groups[g].insert(groups[g].end(), from.begin(), from.end());
          from.clear();
        }
        if (group_of.emplace(j, g).second) groups[g].push_back(j);
      }
    }
    for (std::vector<int>& members : groups) {
      if (members.empty()) continue;
      std::vector<int> lead;
      for (const int u : left_out)
        if (std::find(members.begin(), members.end(), u) != members.end()) lead.push_back(u);
      take_into_new_part(sorted_unique(std::move(members)), std::move(lead), attempts + 1);
    }
  }

  // A new part waiting for its plan, of `members` (ascending) taken from
  // their parts, which keep the rest, their plans still in the whole plan.
  void take_into_new_part(std::vector<int> members, std::vector<int> lead, int attempts) {
    const int g = static_cast<int>(parts_.size());
    std::vector<int> sources;
    for (const int j : members) {
      int& q = owner_[static_cast<std::size_t>(j)];
      if (q >= 0) {
        sources.push_back(q);
        if (parts_[static_cast<std::size_t>(q)].accepted)
          parts_[static_cast<std::size_t>(q)].cost -= terms_[static_cast<std::size_t>(j)];
      }
      q = g;
    }
    for (const int q : sorted_unique(std::move(sources))) {
      Part& from = parts_[static_cast<std::size_t>(q)];
      std::erase_if(from.members, [&](int j) { return contains(members, j); });
      from.seeds.clear();
      if (from.members.empty()) from.alive = false;
    }
    Part part;
    part.members = std::move(members);
    part.lead = std::move(lead);
    part.attempts = attempts;
    parts_.push_back(std::move(part));
    ++splits_;
  }

  // UAV i belongs to a part that has no plan yet (it adapts to others).
  bool waiting(int i) const {
    const int q = owner_[static_cast<std::size_t>(i)];
    if (q < 0) return false;
    const Part& part = parts_[static_cast<std::size_t>(q)];
    return !part.accepted && !part.failed;
  }

  // The whole plan, checked by the exact detector (the broad phase makes it
  // cheap). A conflict between UAVs whose parts all have plans is one no part
  // saw: their parts are merged to be seeded again. True when that happened.
  bool repair_union() {
    bool repaired = false;
    for (const Conflict& c : changes_ == 0 ? nominal_conflicts_ : exact_.report(sc_, plan_)) {
      const int qa = owner_[static_cast<std::size_t>(c.a)];
      const int qb = owner_[static_cast<std::size_t>(c.b)];
      const bool failed = (qa >= 0 && parts_[static_cast<std::size_t>(qa)].failed) ||
                          (qb >= 0 && parts_[static_cast<std::size_t>(qb)].failed);
      // Two UAVs in no part keep their nominal plan, which had no conflict;
      // within one part the conflict is its own detector's verdict.
      if (failed || (qa < 0 && qb < 0) || qa == qb) continue;
      const int p = qa >= 0 ? join(qa, c.b) : join(qb, c.a);
      parts_[static_cast<std::size_t>(p)].accepted = false;
      repaired = true;
    }
    return repaired;
  }

  // What a pass leaves for the next one.
  struct PassOutcome {
    std::vector<int> again;
    std::vector<int> stuck;  // late UAVs alone that found nothing better
    bool changed = false;    // a plan was accepted
    bool regrouped = false;  // a part was split or grouped
    bool target_reached = false;
    std::vector<StopReason> stops;  // why each part's run ended
  };

  // Phase 2: the optimizer on every part, under shares of what is left.
  void optimize_all() {
    if (o_.optimizer == "none") return;
    std::vector<int> todo;
    for (std::size_t p = 0; p < parts_.size(); ++p)
      if (parts_[p].alive && parts_[p].accepted) todo.push_back(static_cast<int>(p));
    todo = by_first_uav(std::move(todo));
    for (int pass = 0; pass < kMaxOptimizePasses && !todo.empty() && !stopped(); ++pass) {
      const bool last = pass + 1 == kMaxOptimizePasses;
      double weight = 0.0;
      for (const int p : todo) weight += static_cast<double>(parts_[static_cast<std::size_t>(p)].members.size());
      const std::optional<PassShare> share = pass_share(o_.budget, evaluations_, deadline_, weight, last);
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
        if (parts_[static_cast<std::size_t>(p)].alive) todo.push_back(p);
      todo = by_first_uav(std::move(todo));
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
        const Part& part = parts_[static_cast<std::size_t>(todo[k])];
        if (!part.alive || !part.accepted) continue;
        wave.push_back(todo[k]);
        wave_weight += static_cast<double>(part.members.size());
      }
      done_weight += wave_weight;
      if (wave.empty()) continue;
      const std::optional<Clock::time_point> end = wave_end(share, done_weight);
      const double threads =
          std::min<double>(static_cast<double>(wave.size()), tbb::this_task_arena::max_concurrency());
      const std::vector<PartRun> runs =
          run_wave(wave, [&](std::size_t, const Part& part) {
            const std::optional<Budget> b =
                part_budget(o_.budget, share, end, threads, wave_weight, part.members.size());
            // A run shorter than the part's seeding would end past its share
            // (one repair of a large part takes about that long): it waits.
            if (!b || (b->time_s && *b->time_s < part.seed_s)) {
              PartRun none;
              none.members = part.members;
              none.skipped = true;
              return none;
            }
            return optimize_part(part, obstacles_of(part), *b, pass);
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
    } else if (!last && has_late(p)) {
      const bool grouped = parts_[static_cast<std::size_t>(p)].grouped;
      const std::vector<int> singles = grouped ? std::vector<int>{} : split_late(p);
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
      const int g = group_with_blockers(p);
      if (g >= 0) {
        out.again.push_back(g);
        out.regrouped = true;
        continue;
      }
      const std::vector<int> singles = split_late(p);
      out.again.insert(out.again.end(), singles.begin(), singles.end());
      out.regrouped = out.regrouped || !singles.empty();
      if (singles.empty()) out.again.push_back(p);
    }
  }

  // A part whose late UAVs could not improve (alone, or together with
  // blockers already) meets, on time, UAVs only they can clear: others pass
  // over a late UAV's parked goal, say. It takes those UAVs from their parts
  // into a new part with its own, to be optimised together. Returns the new
  // part, or -1 when the late UAVs' on-time routes meet nobody new.
  int group_with_blockers(int p) {
    const Part& part = parts_[static_cast<std::size_t>(p)];
    if (!part.alive) return -1;
    std::vector<int> members = part.members;
    for (const int i : part.members) {
      if (!late_[static_cast<std::size_t>(i)]) continue;
      for (const Conflict& c : misfits({i}, {nominal_trajectory(sc_.uavs[static_cast<std::size_t>(i)])}))
        members.push_back(c.a == i ? c.b : c.a);
    }
    members = sorted_unique(std::move(members));
    if (members.size() == part.members.size()) return -1;
    Part group;
    group.members = members;
    group.accepted = true;
    group.grouped = true;
    group.accepted_wave = waves_;
    group.cost = 0.0;
    for (const int j : members) {
      group.cost += terms_[static_cast<std::size_t>(j)];
      const int q = owner_[static_cast<std::size_t>(j)];
      if (q < 0) continue;
      Part& from = parts_[static_cast<std::size_t>(q)];
      from.members.erase(std::remove(from.members.begin(), from.members.end(), j), from.members.end());
      from.cost -= terms_[static_cast<std::size_t>(j)];
      from.seeds.clear();
      if (from.members.empty()) from.alive = false;
    }
    const int g = static_cast<int>(parts_.size());
    for (const int j : members) owner_[static_cast<std::size_t>(j)] = g;
    parts_.push_back(std::move(group));
    ++merges_;
    return g;
  }

  bool has_late(int p) const {
    const Part& part = parts_[static_cast<std::size_t>(p)];
    if (!part.alive || !part.accepted) return false;
    return std::any_of(part.members.begin(), part.members.end(),
                       [&](int i) { return late_[static_cast<std::size_t>(i)] != 0; });
  }

  // A part of several UAVs some of which are still late after its joint
  // run (one-at-a-time's turns, say, that the optimizer could not undo):
  // each late UAV becomes a part of its own, a small problem among the
  // others' plans, to be optimised in the next pass. Returns the new parts.
  std::vector<int> split_late(int p) {
    std::vector<int> late;
    const Part& part = parts_[static_cast<std::size_t>(p)];
    if (part.members.size() < 2) return late;
    for (const int i : part.members)
      if (late_[static_cast<std::size_t>(i)]) late.push_back(i);
    if (late.empty()) return late;
    std::vector<int> singles;
    for (const int i : late) {
      Part single;
      single.members = {i};
      single.extra = parts_[static_cast<std::size_t>(p)].extra;
      single.accepted = true;
      single.accepted_wave = parts_[static_cast<std::size_t>(p)].accepted_wave;
      single.cost = terms_[static_cast<std::size_t>(i)];
      Part& from = parts_[static_cast<std::size_t>(p)];
      from.members.erase(std::remove(from.members.begin(), from.members.end(), i), from.members.end());
      from.cost -= single.cost;
      from.seeds.clear();
      owner_[static_cast<std::size_t>(i)] = static_cast<int>(parts_.size());
      singles.push_back(static_cast<int>(parts_.size()));
      parts_.push_back(std::move(single));
    }
    Part& from = parts_[static_cast<std::size_t>(p)];
    if (from.members.empty()) from.alive = false;
    ++splits_;
    return singles;
  }

  // Returns the part to optimise again (its plan did not fit), or -1.
  int apply_optimized(int p, const PartRun& r) {
    if (r.skipped) return -1;
    evaluations_ += r.evaluations;
    iterations_ += r.iterations;
    Part& part = parts_[static_cast<std::size_t>(p)];
    if (!part.alive) return -1;
    const std::vector<int>& members = r.members;
    if (part.members != members) return p;  // merged during the wave: optimise the merged part next
    if (!r.plan || !(r.cost < part.cost)) {
      trace_part(members, "optimize", r, false, r.plan ? "no improvement" : "");
      return -1;
    }
    std::optional<PlanIndex::Judged> judged;
    const std::vector<Conflict> misfit = misfits(members, *r.plan, &judged);
    if (misfit.empty()) {
      accept(part, *r.plan, r.cost, std::move(judged));
      trace_part(members, "optimize", r, true, "");
      record_global(false);
      return -1;
    }
    std::string note;
    const int into = refit(p, *r.plan, misfit, r.obstacles, note);
    trace_part(members, "optimize", r, false, note);
    return into;
  }

  // One trace entry for the whole plan. After seeding the full cost (with
  // any penalty left); afterwards every accepted plan is conflict-free, so
  // the sum of the UAVs' own costs.
  void record_global(bool full) {
    TraceEntry e;
    e.wall_s = elapsed();
    e.evaluations = evaluations_;
    e.iteration = waves_;
    if (full) {
      const double severity = changes_ == 0 ? conflict_severity(nominal_conflicts_) : exact_.severity(sc_, plan_);
      const CostBreakdown cost = evaluate_cost(sc_, plan_, severity);
      e.cost = cost.total();
      e.feasible = cost.collision == 0.0;
      feasible_ = e.feasible;
    } else {
      e.cost = std::accumulate(terms_.begin(), terms_.end(), 0.0);
      e.feasible = feasible_;
    }
    if (!trace_.empty() && !(e.cost < trace_.back().cost)) return;
    if (e.feasible && !first_feasible_s_) first_feasible_s_ = e.wall_s;
    if (e.feasible && late_count_ == 0 && !first_on_time_s_) first_on_time_s_ = e.wall_s;
    trace_.push_back(e);
    if (o_.observer != nullptr) o_.observer->on_improvement(e);
  }

  void tell_observer() {
    if (o_.observer == nullptr) return;
    IterationInfo info;
    info.iteration = waves_;
    info.evaluations = evaluations_;
    info.wall_s = elapsed();
    info.best_cost = trace_.empty() ? kInfinity : trace_.back().cost;
    info.best_feasible = !trace_.empty() && trace_.back().feasible;
    if (!o_.observer->on_iteration(info)) stop_.store(true);
  }

  SolveResult finish(const std::vector<Conflict>& nominal_conflicts, int components, double seed_s) {
    SolveSummary summary;
    int parts = 0;
    int largest = 0;
    int failed = 0;
    int unseeded = 0;  // left waiting when the budget ended the seeding
    for (const Part& part : parts_) {
      if (!part.alive) continue;
      ++parts;
      largest = std::max(largest, static_cast<int>(part.members.size()));
      summary.variables += static_cast<int>(part.members.size());
      failed += part.failed ? 1 : 0;
      unseeded += !part.failed && !part.accepted ? 1 : 0;
    }
    summary.uavs = sc_.size();
    summary.components = parts;
    summary.conflicts_before = conflicting_pairs(nominal_conflicts);
    summary.seeds = parts - failed;
    summary.seed_origin = "parts";
    summary.seed_note = std::to_string(components) + " conflict components, " + std::to_string(parts) +
                        " parts after " + std::to_string(merges_) + " merges and " + std::to_string(splits_) +
                        " splits (largest " + std::to_string(largest) + " UAVs), " + std::to_string(rounds_) +
                        " seeding rounds" +
                        (failed > 0 ? ", " + std::to_string(failed) + " parts without a plan" : "");
    if (unseeded > 0) {
      summary.seed_note += ", ";
      summary.seed_note += std::to_string(unseeded);
      summary.seed_note += " parts not seeded before the budget ended (a longer --time gives them plans)";
    }
    if (!trace_.empty()) summary.seed_cost = trace_.front().cost;
    summary.seed_s = seed_s;

    RunOutcome outcome;
    outcome.plan = plan_;
    outcome.trace = trace_;
    outcome.evaluations = evaluations_;
    outcome.iterations = iterations_;
    outcome.first_feasible_s = first_feasible_s_;
    outcome.stop = stop_reason(parts);
    outcome.seeder = o_.seeder;
    if (changes_ == 0) outcome.conflicts = nominal_conflicts;
    SolveResult result = assemble_result(sc_, o_, std::move(summary), std::move(outcome), t0_);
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
    if (out_of_time()) return StopReason::time;
    const auto any = [&](StopReason r) {
      return std::find(last_pass_stops_.begin(), last_pass_stops_.end(), r) != last_pass_stops_.end();
    };
    for (const StopReason r : {StopReason::evaluations, StopReason::iterations, StopReason::time})
      if (any(r)) return r;
    if (any(StopReason::stopped)) return StopReason::time;  // a part's run cut at the deadline
    return StopReason::finished;
  }

  const Scenario& sc_;
  const SolveOptions& o_;
  const Optimizer* shared_;
  Clock::time_point t0_;
  std::optional<Clock::time_point> deadline_;
  std::shared_ptr<const Detector> base_;
  ExactDetector exact_;
  Solution plan_;
  // See index(); a budget spent by the nominal detection never pays for it.
  mutable std::optional<NearIndex> index_;
  mutable std::once_flag index_built_;
  // The whole plan's conflicts and trajectories as the planner looks them
  // up when it seeds a part against the whole plan (plans_on_whole_plan()),
  // built with the near-index and kept in step with plan_.
  std::optional<PlanIndex> plan_index_;
  // The exact report of the nominal plan, which is the whole plan's as long
  // as no part's plan was accepted (changes_ == 0): a dense input whose
  // budget ends before any part is seeded is detected once, not three times.
  std::vector<Conflict> nominal_conflicts_;
  long long changes_ = 0;  // trajectories of plan_ replaced
  std::vector<Part> parts_;
  std::vector<int> owner_;    // part of each UAV, -1 for none
  std::vector<double> terms_;  // each UAV's own cost in plan_
  std::vector<char> late_;     // each UAV's arrival in plan_ is off its eta
  int late_count_ = 0;
  std::atomic<bool> stop_{false};
  long long evaluations_ = 0;
  long long iterations_ = 0;
  int waves_ = 0;
  int rounds_ = 0;
  int merges_ = 0;
  int splits_ = 0;
  bool feasible_ = false;
  bool starved_ = false;  // a part did not run: its share of the evaluations was under one
  std::vector<StopReason> last_pass_stops_;  // why each part's run of the last pass ended
  Trace trace_;
  std::optional<double> first_feasible_s_;
  std::optional<double> first_on_time_s_;  // feasible and on time
  nlohmann::json components_ = nlohmann::json::array();
};

}  // namespace

std::vector<std::vector<int>> conflict_components(int uavs, const std::vector<Conflict>& conflicts) {
  std::vector<int> parent(static_cast<std::size_t>(std::max(uavs, 0)));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> in_conflict(parent.size(), 0);
  for (const Conflict& c : conflicts) {
    if (c.a < 0 || c.b < 0 || c.a >= uavs || c.b >= uavs)
      throw InputError("conflict between UAV indices " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                       " outside the " + std::to_string(uavs) + " UAVs");
    in_conflict[static_cast<std::size_t>(c.a)] = in_conflict[static_cast<std::size_t>(c.b)] = 1;
    const int ra = find_root(parent, c.a);
    const int rb = find_root(parent, c.b);
    // The smaller index is the root, so a component is found by its first UAV.
    parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<std::vector<int>> components;
  std::vector<int> slot(parent.size(), -1);
  for (int i = 0; i < uavs; ++i) {
    if (!in_conflict[static_cast<std::size_t>(i)]) continue;
    const int root = find_root(parent, i);
    int& s = slot[static_cast<std::size_t>(root)];
    if (s < 0) {
      s = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[static_cast<std::size_t>(s)].push_back(i);
  }
  return components;
}

std::uint64_t part_seed(std::uint64_t seed, int first, int attempt) {
  std::uint64_t state = seed ^ (static_cast<std::uint64_t>(first) * 0xD1B54A32D192ED03ULL) ^
                        (static_cast<std::uint64_t>(attempt) * 0x9E3779B97F4A7C15ULL);
  splitmix64(state);
  return splitmix64(state);
}

SolveResult solve_decomposed(const Scenario& scenario, const SolveOptions& options, const Optimizer* optimizer) {
  return Decomposition(scenario, options, optimizer).run();
}

}  // namespace deconflict
