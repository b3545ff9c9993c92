#include "optimizers/lns.hpp"

#include "core/cost.hpp"
#include "seeders/priority_planner.hpp"
#include "seeders/seed_tools.hpp"

#include <algorithm>
#include <array>
#include <chrono>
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

using Engine = std::mt19937_64;

std::size_t draw(Engine& rng, std::size_t n) { return static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n)) % n; }

// Closest approach of two trajectories over `times`.
double approach(const Trajectory4D& a, const Trajectory4D& b, const std::vector<double>& times) {
  double best = std::numeric_limits<double>::infinity();
  for (const double t : times) best = std::min(best, (a.position_at(t) - b.position_at(t)).norm());
  return best;
}

// `centre` and the size − 1 variables nearest to it.
std::vector<int> around(const Solution& plan, const std::vector<int>& variables, int centre, std::size_t size) {
  const Horizon h = horizon_of(plan);
  std::vector<double> times;
  for (int k = 0; k < kSamples; ++k) times.push_back(h.begin + (h.end - h.begin) * (k + 0.5) / kSamples);
  const Trajectory4D& c = plan.trajectories[static_cast<std::size_t>(centre)];
  std::vector<std::pair<double, int>> by_distance;
  for (const int j : variables)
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

std::vector<int> neighbourhood(Kind kind, const Scenario& sc, const Solution& plan, const std::vector<int>& variables,
                               std::size_t size, Engine& rng) {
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
  return around(plan, variables, centre, size);
}

// A neighbourhood among the UAVs of the incumbent's conflicts: one of them
// with its nearest variables.
std::vector<int> conflict_neighbourhood(const Run& run, const std::vector<int>& variables, std::size_t size,
                                        Engine& rng) {
  const Problem& p = run.problem();
  const std::vector<int> in_conflict = conflicting_uavs(p.detector().report(p.scenario(), run.best().solution));
  std::vector<int> movable;
  for (const int i : in_conflict)
    if (std::binary_search(variables.begin(), variables.end(), i)) movable.push_back(i);
  if (movable.empty()) return {};
  return around(run.best().solution, variables, movable[draw(rng, movable.size())], size);
}

PriorityOptions planner_options(const Run& run) {
  PriorityOptions o;
  o.max_orders = 1;
  if (run.budget().time_s)
    o.deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(std::max(0.0, *run.budget().time_s - run.elapsed())));
  return o;
}

}  // namespace

std::vector<ParamSpec> LnsParams::specs() {
  const LnsParams d;
  return {{"size", static_cast<double>(d.size), 1, 1000, "UAVs freed and placed again per repair", true}};
}

LnsParams LnsParams::from(const ParamValues& v) {
  LnsParams p;
  p.size = static_cast<int>(v.get_int("size"));
  return p;
}

Lns::Lns(LnsParams params, std::uint64_t seed) : params_(params), seed_(seed) {
  const ParamValues checked(LnsParams::specs(), {{"size", params_.size}}, "lns");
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

  if (!run.has_best()) {
    // No seed: every variable placed from the nominal plan.
    if (std::optional<Solution> plan = replan_uavs(sc, problem.detector(), nominal_plan(sc), variables, planner_options(run)))
      run.offer(Seed{name(), std::move(*plan), std::nullopt, std::nullopt});
    run.end_iteration();
  }
  // When every variable is freed each time, repairs differ only in their
  // order: once as many as there are orders (at most 24) in a row brought
  // nothing, there is nothing more to try.
  long long stalled = 0;
  long long orders = 1;
  for (std::size_t k = 2; k <= size && orders < 24; ++k) orders *= static_cast<long long>(k);
  const bool whole = size == variables.size();
  while (!run.done() && run.has_best() && !(whole && stalled >= std::min<long long>(orders, 24))) {
    const double before = run.best().evaluation.cost;
    std::vector<int> freed;
    Kind kind = kRandom;
    if (!run.best().evaluation.feasible) freed = conflict_neighbourhood(run, variables, size, rng);
    if (freed.empty()) {
      const double total = weight[kRandom] + weight[kWorst] + weight[kSpatial];
      double pick = uniform01(rng) * total;
      for (std::size_t k = 0; k < kKinds; ++k) {
        kind = static_cast<Kind>(k);
        if (pick < weight[k]) break;
        pick -= weight[k];
      }
      freed = neighbourhood(kind, sc, run.best().solution, variables, size, rng);
    }
    std::shuffle(freed.begin(), freed.end(), rng);
    std::optional<Solution> plan = replan_uavs(sc, problem.detector(), run.best().solution, freed, planner_options(run));
    if (plan) run.offer(Seed{name(), std::move(*plan), std::nullopt, std::nullopt});
    const bool improved = run.best().evaluation.cost < before;
    stalled = improved ? 0 : stalled + 1;
    weight[kind] = std::max(kFloor, (1.0 - kReaction) * weight[kind] + kReaction * (improved ? 1.0 : 0.0));
    run.end_iteration();
  }
}

OptimizerEntry lns_entry() {
  return {{"lns",
           "large-neighbourhood search: frees a few UAVs (random, worst, spatial; chosen adaptively) and places "
           "them again with the prioritized planner against the rest, keeping what lowers the cost",
           LnsParams::specs()},
          [](const ParamValues& v, std::uint64_t seed) { return std::make_unique<Lns>(LnsParams::from(v), seed); }};
}

}  // namespace deconflict
