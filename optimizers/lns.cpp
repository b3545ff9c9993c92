#include "optimizers/lns.hpp"

#include "core/cost.hpp"
#include "core/error.hpp"
#include "optimizers/neighbourhood_repair.hpp"
#include "problems/incremental.hpp"
#include "seeders/planner_candidates.hpp"
#include "seeders/priority_planner.hpp"
#include "seeders/seed_tools.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <iterator>
#include <limits>
#include <random>

namespace deconflict {

namespace {

enum Kind : std::size_t { kRandom = 0, kWorst = 1, kSpatial = 2, kKinds = 3 };

// Weights follow success: w ← (1 − r) w + r · [improved], never below the floor.
constexpr double kReaction = 0.2;
constexpr double kFloor = 0.05;
constexpr int kSamples = 16;
constexpr std::size_t kWorstPool = 3;
constexpr double kOnTime = 1e-6;  // an ETA term below this: every UAV on time

using Engine = std::mt19937_64;

std::size_t draw(Engine& rng, std::size_t n) { return static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n)) % n; }

// Closest approach of two trajectories over `times`.
double approach(const Trajectory4D& a, const Trajectory4D& b, const std::vector<double>& times) {
  double best = std::numeric_limits<double>::infinity();
  for (const double t : times) best = std::min(best, (a.position_at(t) - b.position_at(t)).norm());
  return best;
}

// `centre` and the size − 1 variables nearest to it: among those the index
// finds in the cells the centre flies through when there are enough of
// them (`near`, ascending), else among all.
std::vector<int> around(const Solution& plan, const std::vector<int>& variables, int centre, std::size_t size,
                        const std::vector<int>* near) {
  const Horizon h = horizon_of(plan);
  std::vector<double> times;
  for (int k = 0; k < kSamples; ++k) times.push_back(h.begin + (h.end - h.begin) * (k + 0.5) / kSamples);
  const Trajectory4D& c = plan.trajectories[static_cast<std::size_t>(centre)];
  std::vector<int> pool;
  if (near != nullptr)
    std::set_intersection(near->begin(), near->end(), variables.begin(), variables.end(), std::back_inserter(pool));
  const std::vector<int>& from = pool.size() + 1 >= size ? pool : variables;
  std::vector<std::pair<double, int>> by_distance;
  for (const int j : from)
    if (j != centre) by_distance.emplace_back(approach(c, plan.trajectories[static_cast<std::size_t>(j)], times), j);
  const std::size_t keep = std::min(by_distance.size(), size - 1);
  std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(keep), by_distance.end());
  std::vector<int> out{centre};
  for (std::size_t k = 0; k < keep; ++k) out.push_back(by_distance[k].second);
  return out;
}

// UAV i's share of J beyond its route length: what a repair can win back.
double excess(const Scenario& sc, int i, const Trajectory4D& traj) {
  const UavSpec& u = sc.uavs[static_cast<std::size_t>(i)];
  return trajectory_length(traj) - u.route_length() + sc.cost.k * speed_change_squared(u, traj) +
         sc.cost.eta_weight * std::abs(traj.end_time() - u.eta);
}

// What a repair is judged against: the incumbent, with its plan index and
// incremental evaluation when the problem's detector allows them.
struct Current {
  const Solution* plan;
  const IncrementalEvaluator* fast;  // null: evaluated in full
  const std::vector<Conflict>* conflicts;  // the plan's, when known

  const PlanIndex* index() const { return fast != nullptr ? &fast->index() : nullptr; }
};

std::vector<int> near_of(const Current& in, int centre, std::vector<int>& buffer) {
  if (in.index() == nullptr) return {};
  buffer = in.index()->near(centre);
  return buffer;
}

std::vector<int> neighbourhood(Kind kind, const Scenario& sc, const Current& in, const std::vector<int>& variables,
                               std::size_t size, Engine& rng) {
  const Solution& plan = *in.plan;
  if (kind == kRandom) {
    std::vector<int> pool = variables;
    std::vector<int> out;
    while (out.size() < size && !pool.empty()) {
      const std::size_t k = draw(rng, pool.size());
      out.push_back(pool[k]);
      pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(k));
    }
    return out;
  }
  int centre = variables[draw(rng, variables.size())];
  if (kind == kWorst) {
    std::vector<std::pair<double, int>> by_excess;
    for (const int i : variables) by_excess.emplace_back(-excess(sc, i, plan.trajectories[static_cast<std::size_t>(i)]), i);
    const std::size_t pool = std::min(kWorstPool, by_excess.size());
    std::partial_sort(by_excess.begin(), by_excess.begin() + static_cast<std::ptrdiff_t>(pool), by_excess.end());
    centre = by_excess[draw(rng, pool)].second;
  }
  std::vector<int> near;
  near_of(in, centre, near);
  return around(plan, variables, centre, size, in.index() != nullptr ? &near : nullptr);
}

// A neighbourhood among the UAVs of the incumbent's conflicts: one of them
// with its nearest variables.
std::vector<int> conflict_neighbourhood(const Problem& p, const Current& in, const std::vector<int>& variables,
                                        std::size_t size, Engine& rng) {
  const std::vector<int> in_conflict = conflicting_uavs(in.conflicts != nullptr ? *in.conflicts
                                                                                 : p.detector().report(p.scenario(), *in.plan));
  std::vector<int> movable;
  for (const int i : in_conflict)
    if (std::binary_search(variables.begin(), variables.end(), i)) movable.push_back(i);
  if (movable.empty()) return {};
  const int centre = movable[draw(rng, movable.size())];
  std::vector<int> near;
  near_of(in, centre, near);
  return around(*in.plan, variables, centre, size, in.index() != nullptr ? &near : nullptr);
}

bool overlaps(const std::vector<int>& freed, const std::vector<std::vector<int>>& taken) {
  for (const std::vector<int>& t : taken)
    for (const int i : freed)
      if (std::find(t.begin(), t.end(), i) != t.end()) return true;
  return false;
}

// The planner's options for `repairs` repairs at once: the time budget's
// end, each an equal share of the work the evaluation budget has left, and
// the hubs of the nominal plan's conflicts to go round.
PriorityOptions planner_options(const Run& run, std::size_t repairs, const std::vector<Vec3>& hubs) {
  PriorityOptions o;
  o.hubs = hubs;
  o.max_orders = 1;
  o.fine_speeds = {0.03, 0.06, 0.1, 0.15};
  o.ramp = 5.0;
  if (const std::optional<long long> left = run.uav_work_left())
    o.max_work = std::max(1LL, *left / static_cast<long long>(std::max<std::size_t>(repairs, 1)));
  if (run.budget().time_s)
    o.deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(std::max(0.0, *run.budget().time_s - run.elapsed())));
  return o;
}

// The two first choices of `inner` are fixed; only another name needs the
// whole registry (NLopt's and pagmo's entries are built on demand).
std::string inner_name(std::size_t index) {
  if (index < 2) return index == 0 ? "pso" : "planner";
  return LnsParams::inner_choices().at(index);
}

}  // namespace

const std::vector<std::string>& LnsParams::kind_choices() {
  static const std::vector<std::string> names{"adaptive", "random", "worst", "spatial"};
  return names;
}

std::vector<std::string> LnsParams::inner_choices() {
  std::vector<std::string> names{"pso", "planner"};
  for (const OptimizerEntry& e : optimizer_registry())
    if (e.info.name != "pso" && e.info.name != "lns" && e.info.name != "auto") names.push_back(e.info.name);
  return names;
}

std::vector<ParamSpec> LnsParams::specs() {
  const LnsParams d;
  return {{"size", static_cast<double>(d.size), 1, 1000, "UAVs freed and placed again per repair", true},
          {"batch", static_cast<double>(d.batch), 1, 64,
           "disjoint neighbourhoods repaired at once per iteration (in parallel on TBB unless the run is serial), "
           "accepted in turn",
           true},
          choice_param("kinds", kind_choices(), 0,
                       "neighbourhoods: random, worst or spatial alone, or all three drawn by recent success"),
          open_choice_param("inner", inner_choices,
                            "repair operator: the prioritized planner then this optimizer (any registered one but lns) "
                            "on the freed UAVs alone (from the planner's repair and the incumbent), once the plan is "
                            "conflict-free and on time; or the planner alone"),
          {"inner_evaluations", static_cast<double>(d.inner_evaluations), 1, 1e6,
           "evaluations of the inner optimizer per repair (on the neighbourhood's own problem)", true}};
}

LnsParams LnsParams::from(const ParamValues& v) {
  LnsParams p;
  p.size = static_cast<int>(v.get_int("size"));
  p.batch = static_cast<int>(v.get_int("batch"));
  p.kinds = kind_choices().at(static_cast<std::size_t>(v.get_int("kinds")));
  p.inner = inner_name(static_cast<std::size_t>(v.get_int("inner")));
  p.inner_evaluations = v.get_int("inner_evaluations");
  return p;
}

namespace {

double inner_index(const std::string& name) {
  if (name == "pso" || name == "planner") return name == "pso" ? 0.0 : 1.0;
  return choice_index(LnsParams::inner_choices(), "lns.inner", name);
}

}  // namespace

Lns::Lns(LnsParams params, std::uint64_t seed) : params_(std::move(params)), seed_(seed) {
  const ParamValues checked(LnsParams::specs(),
                            {{"size", params_.size},
                             {"batch", params_.batch},
                             {"kinds", choice_index(LnsParams::kind_choices(), "lns.kinds", params_.kinds)},
                             {"inner", inner_index(params_.inner)},
                             {"inner_evaluations", static_cast<double>(params_.inner_evaluations)}},
                            "lns");
}

namespace {

// One iteration's repairs: disjoint neighbourhoods, each with the kind it
// was drawn by.
struct Repairs {
  std::vector<std::vector<int>> freed;
  std::vector<Kind> kinds;
};

Kind draw_kind(const std::array<double, kKinds>& weight, Engine& rng) {
  const double total = weight[kRandom] + weight[kWorst] + weight[kSpatial];
  double pick = uniform01(rng) * total;
  for (std::size_t k = 0; k < kKinds; ++k) {
    if (pick < weight[k]) return static_cast<Kind>(k);
    pick -= weight[k];
  }
  return kSpatial;
}

// Up to `batch` disjoint neighbourhoods (a few draws each to miss the
// others), each in a random order; `kinds` is the index among
// LnsParams::kind_choices() (0: adaptive, then the kinds in Kind's order).
Repairs draw_repairs(const Problem& problem, const Current& in, const std::vector<int>& variables, std::size_t size,
                     std::size_t batch, const std::array<double, kKinds>& weight, std::size_t kinds, bool feasible,
                     Engine& rng) {
  constexpr int kAttempts = 4;
  Repairs r;
  for (std::size_t b = 0; b < batch; ++b) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      std::vector<int> freed;
      Kind kind = kRandom;
      if (!feasible) freed = conflict_neighbourhood(problem, in, variables, size, rng);
      if (freed.empty()) {
        kind = kinds == 0 ? draw_kind(weight, rng) : static_cast<Kind>(kinds - 1);
        freed = neighbourhood(kind, problem.scenario(), in, variables, size, rng);
      }
      if (overlaps(freed, r.freed)) continue;
      std::shuffle(freed.begin(), freed.end(), rng);
      r.freed.push_back(std::move(freed));
      r.kinds.push_back(kind);
      break;
    }
  }
  return r;
}

}  // namespace

std::optional<Solution> Lns::search_from(const Problem& problem, const Solution& plan, const std::vector<int>& freed,
                                         const std::optional<Solution>& planned, const PriorityOptions& options,
                                         std::uint64_t seed, long long& work) const {
  NeighbourhoodSearch search{params_.inner, params_.inner_evaluations, options.deadline, seed};
  // Under an evaluation budget: what is left of the repair's share.
  if (options.max_work) {
    const long long units = *options.max_work - work;
    const long long per_evaluation = 3 * static_cast<long long>(freed.size());
    if (units < per_evaluation) return planned;
    search.evaluations = std::min(search.evaluations, units / per_evaluation);
  }
  std::vector<const Solution*> starts{&plan};
  if (planned) starts.push_back(&*planned);
  std::optional<Solution> found = search_neighbourhood(problem, plan, freed, starts, search, work);
  return found ? found : planned;
}

void Lns::run(Run& run, const std::vector<Seed>& /*seeds: already offered to the run*/) const {
  run.set_optimizer_name(name());
  const Problem& problem = run.problem();
  const Scenario& sc = problem.scenario();
  const std::vector<int>& variables = problem.encoding().variables();
  if (variables.empty()) return;
  std::uint64_t state = seed_;
  Engine rng(splitmix64(state));
  const std::size_t size = std::min(static_cast<std::size_t>(params_.size), variables.size());
  std::array<double, kKinds> weight{1.0, 1.0, 1.0};

  // Where the nominal plan's conflicts gather: repairs may go round them.
  const Solution nominal = nominal_plan(sc);
  const std::vector<Vec3> hubs = planner::conflict_hubs(sc, nominal, problem.detector().report(sc, nominal));
  if (!run.has_best()) {
    // No seed: every variable placed from the nominal plan.
    long long work = 0;
    std::optional<Solution> plan =
        replan_uavs(sc, problem.detector(), nominal, variables, planner_options(run, 1, hubs), nullptr, &work);
    if (plan) run.offer(Seed{name(), std::move(*plan), std::nullopt, std::nullopt});
    run.charge_uav_work(work);
    run.end_iteration();
  }
  // When every variable is freed each time, repairs differ only in their
  // order: once as many as there are orders (at most 24) in a row brought
  // nothing, there is nothing more to try.
  long long stalled = 0;
  long long orders = 1;
  for (std::size_t k = 2; k <= size && orders < 24; ++k) orders *= static_cast<long long>(k);
  const bool whole = size == variables.size();
  const bool numeric = params_.inner != "planner";
  const auto kinds = static_cast<std::size_t>(choice_index(LnsParams::kind_choices(), "lns.kinds", params_.kinds));
  const std::size_t batch = whole ? 1 : static_cast<std::size_t>(params_.batch);
  // The incremental evaluation follows the incumbent: built from the first
  // one, moved by every repair accepted.
  std::optional<IncrementalEvaluator> fast;
  if (run.has_best() && IncrementalEvaluator::supports(problem)) fast.emplace(problem, run.best().solution);
  while (!run.done() && run.has_best() && !(whole && stalled >= std::min<long long>(orders, 24))) {
    const double before = run.best().evaluation.cost;
    const Current in{fast ? &fast->plan() : &run.best().solution, fast ? &*fast : nullptr,
                       fast ? &fast->index().conflicts() : nullptr};
    const Repairs repairs =
        draw_repairs(problem, in, variables, size, batch, weight, kinds, run.best().evaluation.feasible, rng);
    const PriorityOptions options = planner_options(run, repairs.freed.size(), hubs);
    std::vector<std::optional<Solution>> plans(repairs.freed.size());
    std::vector<long long> work(repairs.freed.size(), 0);
    // The inner optimizer polishes a plan that is conflict-free and on
    // time; until then every repair is the planner's, whose candidates
    // reach what the encoding cannot (late, waiting, detoured UAVs).
    const Evaluation& now = run.best().evaluation;
    const bool polish = numeric && now.feasible && now.breakdown.eta < kOnTime;
    std::vector<std::uint64_t> inner_seeds;
    if (polish)
      for (std::size_t b = 0; b < plans.size(); ++b) inner_seeds.push_back(rng());
    const auto repair = [&](std::size_t b) {
      plans[b] = replan_uavs(sc, problem.detector(), *in.plan, repairs.freed[b], options, in.index(), &work[b]);
      if (polish) plans[b] = search_from(problem, *in.plan, repairs.freed[b], plans[b], options, inner_seeds[b], work[b]);
    };
    // In parallel only when the run may use more than one core (a study's
    // run does not: its wall time and CPU stay its own).
    if (plans.size() == 1 || !run.parallel())
      for (std::size_t b = 0; b < plans.size(); ++b) repair(b);
    else
      tbb::parallel_for(std::size_t{0}, plans.size(), repair);
    // Accepted in turn, each judged against the incumbent the earlier ones
    // left (they were planned around the others' old trajectories).
    for (std::size_t b = 0; b < plans.size(); ++b) {
      const double was = run.best().evaluation.cost;
      if (plans[b]) accept(run, fast, repairs.freed[b], *plans[b]);
      const bool improved = run.best().evaluation.cost < was;
      weight[repairs.kinds[b]] =
          std::max(kFloor, (1.0 - kReaction) * weight[repairs.kinds[b]] + kReaction * (improved ? 1.0 : 0.0));
    }
    // Charged once judged, so that the last repairs the budget allowed are
    // kept. The planner looks at its share between candidates, so its last
    // ones may pass it by a few units: what passes the budget is not
    // charged, and the run ends within it.
    for (const long long w : work) {
      const std::optional<long long> left = run.uav_work_left();
      run.charge_uav_work(left ? std::min(w, *left) : w);
    }
    stalled = run.best().evaluation.cost < before ? 0 : stalled + 1;
    run.end_iteration();
  }
}

void Lns::accept(Run& run, std::optional<IncrementalEvaluator>& fast, const std::vector<int>& freed,
                 const Solution& repaired) const {
  if (!fast) {
    Solution next = run.best().solution;
    for (const int i : freed)
      next.trajectories[static_cast<std::size_t>(i)] = repaired.trajectories[static_cast<std::size_t>(i)];
    run.offer(Seed{name(), std::move(next), std::nullopt, std::nullopt});
    return;
  }
  std::vector<TrajectoryChange> changes;
  for (const int i : freed) changes.push_back({i, &repaired.trajectories[static_cast<std::size_t>(i)]});
  const Evaluation e = fast->evaluate(changes);
  const bool taken = run.offer_evaluated(e, [&] {
    Solution next = fast->plan();
    for (const TrajectoryChange& c : changes) next.trajectories[static_cast<std::size_t>(c.uav)] = *c.trajectory;
    return Seed{name(), std::move(next), std::nullopt, std::nullopt};
  });
  if (taken) fast->apply(changes);
}

OptimizerEntry lns_entry() {
  return {{"lns",
           "large-neighbourhood search: frees a few UAVs (random, worst, spatial; chosen adaptively) and places "
           "them again with the prioritized planner (then lns.inner's optimizer) against the rest, keeping what "
           "lowers the cost",
           LnsParams::specs()},
          [](const ParamValues& v, std::uint64_t seed) { return std::make_unique<Lns>(LnsParams::from(v), seed); }};
}

}  // namespace deconflict
