// One part's seeding and optimisation runs (solver/part_runs.hpp), and the
// random seed of each (part_seed(), solver/decompose.hpp).
#include "solver/part_runs.hpp"

#include "optimizers/registry.hpp"
#include "seeders/priority_planner.hpp"
#include "solver/decompose.hpp"
#include "solver/part_problem.hpp"
#include "solver/uav_sets.hpp"

#include <algorithm>
#include <cstddef>
#include <unordered_map>

namespace deconflict {

std::uint64_t part_seed(std::uint64_t seed, int first, int attempt) {
  std::uint64_t state = seed ^ (static_cast<std::uint64_t>(first) * 0xD1B54A32D192ED03ULL) ^
                        (static_cast<std::uint64_t>(attempt) * 0x9E3779B97F4A7C15ULL);
  splitmix64(state);
  return splitmix64(state);
}

namespace decompose_detail {

namespace {

// A part of this many UAVs or more is placed by the planner in one pass
// that leaves out the UAVs without a place (place_on_whole_plan()): there
// a pass that must place every UAV, and the seeders after it, cost minutes.
constexpr std::size_t kOnePassFrom = 1000;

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

// The order the planner places a part's UAVs in: its lead, then the others
// by index (in the generated families, by departure).
std::vector<int> placing_order(const Part& part) {
  std::vector<int> order = part.lead;
  for (const int i : part.members)
    if (std::find(part.lead.begin(), part.lead.end(), i) == part.lead.end()) order.push_back(i);
  return order;
}

}  // namespace

SolveClock::SolveClock(const Budget& budget) : t0(Clock::now()) {
  if (budget.time_s)
    deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*budget.time_s));
}

double SolveClock::elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool plans_on_whole_plan(const SolveOptions& options) {
  return options.seeder == "auto" || options.seeder == "priority";
}

PartRunner::PartRunner(const WholePlan& whole, const SolveOptions& options, const Optimizer* shared,
                       const SolveClock& clock, std::shared_ptr<const Detector> base, const std::atomic<bool>& stop)
    : whole_(whole),
      sc_(whole.scenario()),
      o_(options),
      shared_(shared),
      clock_(clock),
      base_(std::move(base)),
      stop_(stop) {}

// A part's seeds by itself, without obstacles, and what the seeders said.
struct PartRunner::Alone {
  std::vector<Seed> seeds;
  std::string note;
};

PartRun PartRunner::seed(const Part& part, std::optional<long long> quota) const {
  PartRun out;
  out.members = part.members;
  out.start_s = clock_.elapsed();
  if (clock_.out_of_time()) {
    out.skipped = true;
    return out;
  }
  if (plans_on_whole_plan(o_) && place_on_whole_plan(part, out)) return out;
  // Seeded alone first, which is cheap: a part no seeder places by itself
  // has no place among obstacles either, and needs no problem among them.
  const Workspace region = part_region(sc_, whole_.plan(), part.members);
  Alone alone;
  alone.seeds = find_seeds(alone_scenario(part.members, region), *base_, o_, clock_.t0, alone.note);
  if (alone.seeds.empty()) {
    out.note = "alone: " + alone.note;
    out.end_s = clock_.elapsed();
    return out;
  }
  const std::vector<int> obstacles = whole_.obstacles_of(part.members, part.extra);
  out.obstacles = obstacles;
  const PlanPart sub = make_plan_part(sc_, whole_.plan(), part.members, obstacles, base_, region);
  const Problem problem = make_part_problem(sub, o_);
  const std::vector<Seed> seeds = find_seeds(*sub.scenario, *sub.detector, o_, clock_.t0, out.note);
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
  out.end_s = clock_.elapsed();
  return out;
}

// The part's UAVs alone in `region`: the sub-problem's scenario without its
// obstacles.
Scenario PartRunner::alone_scenario(const std::vector<int>& members, const Workspace& region) const {
  Scenario alone;
  alone.name = sc_.name;
  alone.presence = sc_.presence;
  alone.cost = sc_.cost;
  alone.workspace = region;
  for (const int i : members) alone.uavs.push_back(sc_.uavs[static_cast<std::size_t>(i)]);
  return alone;
}

// The part placed by the planner against the whole plan as it is (parts
// still waiting on their trajectories of now). A part of kOnePassFrom UAVs
// or more is placed in one pass: members it finds no place for keep their
// trajectories and are left out (a part of their own next), and so are
// those not placed when the deadline comes. A smaller one is placed whole or
// not at all, and then goes to the seeders (whose orders and sequential
// passes find more): for it they cost little. False when it places none.
bool PartRunner::place_on_whole_plan(const Part& part, PartRun& out) const {
  PriorityOptions options;
  options.deadline = clock_.deadline;
  out.one_pass = part.members.size() >= kOnePassFrom;
  const Placement placed = place_uavs(whole_.plan_index(), placing_order(part), out.one_pass, options);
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
    own.push_back(at != where.end() ? placed.trajectories[at->second] : whole_.trajectory(i));
    cost += whole_.own_cost(i, own.back());
  }
  out.left_out = sorted_unique(placed.left_out);
  out.out_of_time = placed.out_of_time;
  if (out.left_out.empty()) out.seeds.emplace_back("priority (whole plan)", own);
  out.plan = std::move(own);
  out.cost = cost;
  out.origin = "priority (whole plan)";
  out.end_s = clock_.elapsed();
  return true;
}

// No seeder could fit the part among its obstacles: its seeds alone. A plan
// that happens to clear them too is taken; otherwise the obstacles the
// fewest-blocked plan meets are the part's blocking neighbours.
template <class Consider>
void PartRunner::blocked(const PlanPart& sub, const Alone& alone, PartRun& out, Consider&& consider) const {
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

// A part of lns_parts_from UAVs or more goes to large-neighbourhood search:
// one optimizer over all its variables does not move there.
std::string PartRunner::optimizer_for(const Part& part) const {
  // `auto` (the default pipeline) chooses lns for a large part itself.
  const bool big = o_.lns_parts_from > 0 && o_.optimizer != "auto" &&
                   part.members.size() >= static_cast<std::size_t>(o_.lns_parts_from);
  return big && o_.optimizer != "none" ? "lns" : o_.optimizer;
}

PartRun PartRunner::optimize(const Part& part, const std::vector<int>& obstacles, const Budget& budget,
                             int attempt) const {
  PartRun out;
  out.members = part.members;
  out.obstacles = obstacles;
  const PlanPart sub = make_plan_part(sc_, whole_.plan(), part.members, obstacles, base_);
  const Problem problem = make_part_problem(sub, o_);
  OwnPlan current;
  for (const int i : part.members) current.push_back(whole_.trajectory(i));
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
  StopObserver stop(stop_, clock_.deadline, o_.observer);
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
  out.end_s = clock_.elapsed();
  return out;
}

}  // namespace decompose_detail

}  // namespace deconflict
