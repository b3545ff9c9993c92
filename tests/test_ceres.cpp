// The Ceres polishing stage: the encodings' decode run on its Jets gives
// their double decode within rounding,
// it keeps pso's results feasible and usually improves them, it improves a
// seed on its own, and it honours every budget and is deterministic.
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "detectors/exact.hpp"
#include "generators/families.hpp"
#include "optimizers/ceres/adapter.hpp"
#include "optimizers/ceres/internal.hpp"
#include "optimizers/optimizer.hpp"
#include "problems/catalog.hpp"
#include "solver/solve.hpp"
#include "tests/solve_support.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace deconflict {
namespace {

using test::random_scenario;

Scenario routes_scenario() { return read_scenario(DECONFLICT_SOURCE_DIR "/examples/scenarios/routes-2.json"); }

Problem problem_for(const Scenario& sc, const std::string& encoding, std::map<std::string, double> params) {
  ProblemSpec spec;
  spec.encoding = encoding;
  spec.params = std::move(params);
  spec.all_uavs = true;
  return make_problem(std::make_shared<const Scenario>(sc), std::make_shared<const ExactDetector>(), spec);
}

// x uniform within the bounds, each component on its lower or upper bound
// with probability 1/8 each (a waypoint on a wall, a speed at its limit).
std::vector<double> random_x(const Bounds& b, std::uint64_t& state) {
  std::vector<double> x(b.size());
  for (std::size_t d = 0; d < x.size(); ++d) {
    const double r = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
    const std::uint64_t pick = splitmix64(state) % 8;
    x[d] = pick == 0 ? b.lower[d] : pick == 1 ? b.upper[d] : b.lower[d] + r * (b.upper[d] - b.lower[d]);
  }
  return x;
}

void expect_same_decode(const Problem& problem, int draws, std::uint64_t seed) {
  ASSERT_GT(problem.dimension(), 0u);
  std::uint64_t state = seed;
  int late = 0;
  for (int k = 0; k < draws; ++k) {
    const std::vector<double> x = random_x(problem.bounds(), state);
    const Solution expected = problem.encoding().decode(x);
    const std::optional<Solution> got = detail::ceres_decode(problem, x);
    ASSERT_TRUE(got.has_value());
    EXPECT_TRUE(same_plan(*got, expected, 1e-9)) << problem.encoding().name() << " draw " << k;
    if (!on_time(problem.scenario(), expected)) ++late;
  }
  // Random speeds often leave a leg no time, so the late branch is covered.
  if (problem.encoding().name() == "waypoint-speed") {
    EXPECT_GT(late, 0);
  }
}

TEST(CeresDecode, EqualsWaypointSpeedDecodeForAnyMAndLegs) {
  for (const Scenario& sc : {random_scenario(4, 0), random_scenario(5, 3), routes_scenario()})
    for (const double m : {1.0, 2.0, 3.0})
      for (const double legs : {0.0, 1.0})
        expect_same_decode(problem_for(sc, "waypoint-speed", {{"waypoints", m}, {"legs", legs}}), 200,
                           static_cast<std::uint64_t>(m * 10 + legs));
}

TEST(CeresDecode, EqualsSpeedOnlyDecode) {
  // One sector per leg leaves a straight route nothing to choose, so the
  // random scenario is cut into 2 and 5.
  for (const double sectors : {2.0, 5.0})
    expect_same_decode(problem_for(random_scenario(3, 1), "speed-only", {{"sectors", sectors}}), 200,
                       static_cast<std::uint64_t>(sectors));
  for (const double sectors : {1.0, 3.0})
    expect_same_decode(problem_for(routes_scenario(), "speed-only", {{"sectors", sectors}}), 200,
                       static_cast<std::uint64_t>(sectors));
}

TEST(CeresDecode, ASkippedFreeWaypointIsSkippedToo) {
  // The crossing-2 example: the free waypoint of UAV0 put on its route's
  // start makes an empty sector, which the encoding drops.
  const Scenario sc = read_scenario(DECONFLICT_SOURCE_DIR "/examples/scenarios/crossing-2.json");
  const Problem problem = problem_for(sc, "waypoint-speed", {});
  std::vector<double> x(problem.dimension());
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = 0.5 * (problem.bounds().lower[d] + problem.bounds().upper[d]);
  const Vec3& start = sc.uavs[0].waypoints.front();
  x[0] = start.x();
  x[1] = start.y();
  x[2] = start.z();
  const Solution expected = problem.encoding().decode(x);
  ASSERT_EQ(expected.trajectories[0].size(), 2u);  // start and end only
  const std::optional<Solution> got = detail::ceres_decode(problem, x);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_plan(*got, expected, 1e-9));
}

// Decodes as its inner encoding does but offers no templated decoder.
class OpaqueEncoding final : public Encoding {
 public:
  explicit OpaqueEncoding(const Encoding& inner) : inner_(inner) {}
  std::string name() const override { return "opaque"; }
  const Bounds& bounds() const override { return inner_.bounds(); }
  const std::vector<int>& variables() const override { return inner_.variables(); }
  void decode_into(std::span<const double> x, Solution& out) const override { inner_.decode_into(x, out); }
  std::optional<std::vector<double>> encode(const Solution& s) const override { return inner_.encode(s); }

 private:
  const Encoding& inner_;
};

TEST(CeresDecode, NothingForAnEncodingWithoutATemplatedDecoder) {
  const Problem open = problem_for(random_scenario(3, 1), "waypoint-speed", {});
  const Problem opaque(std::make_shared<const Scenario>(open.scenario()),
                       std::make_shared<const OpaqueEncoding>(open.encoding()),
                       std::make_shared<const ExactDetector>());
  const std::vector<double> x = open.bounds().lower;
  EXPECT_TRUE(detail::ceres_decode(open, x).has_value());
  EXPECT_FALSE(detail::ceres_decode(opaque, x).has_value());
}

SolveOptions options(const std::string& optimizer, long long evaluations) {
  return test::solve_options(optimizer, evaluations, 7);
}

TEST(Ceres, AfterPsoIsFeasibleAndUsuallyNoWorseThanPsoAlone) {
  int no_worse = 0;
  int total = 0;
  for (int uavs = 3; uavs <= 5; ++uavs)
    for (int k = 0; k < (uavs == 5 ? 4 : 3); ++k) {
      const Scenario sc = random_scenario(uavs, k);
      const SolveResult pso = solve(sc, options("pso", 3000));
      const SolveResult polished = solve(sc, options("pso+ceres", 3000));
      EXPECT_TRUE(polished.record.feasible) << sc.name;
      EXPECT_TRUE(ExactDetector().report(sc, polished.record.solution).empty()) << sc.name;
      EXPECT_LE(polished.summary.evaluations, 3000) << sc.name;
      if (polished.record.cost.total() <= pso.record.cost.total()) ++no_worse;
      ++total;
    }
  ASSERT_EQ(total, 10);
  EXPECT_GE(no_worse, 7);
}

TEST(Ceres, ImprovesATwoVelocitySeedOnItsOwn) {
  for (const Presence presence : {Presence::always, Presence::in_flight}) {
    int improved = 0;
    for (int k = 1; k <= 3; ++k) {
      Scenario sc = random_scenario(3, k);
      sc.presence = presence;
      SolveOptions o = options("seed+ceres", 500);
      o.seeder = "two-velocity";
      const SolveResult r = solve(sc, o);
      ASSERT_TRUE(r.summary.seed_cost.has_value()) << sc.name;
      EXPECT_TRUE(r.record.feasible) << sc.name;
      EXPECT_LE(r.record.cost.total(), *r.summary.seed_cost) << sc.name;
      if (r.record.cost.total() < *r.summary.seed_cost - 1e-6) {
        ++improved;
        EXPECT_EQ(r.record.extra["improved_by"], "ceres") << sc.name;
        EXPECT_DOUBLE_EQ(r.record.trace.back().cost, r.record.cost.total()) << sc.name;
      }
    }
    // Two of the three seeds are ones the encoding can hold; both improve.
    EXPECT_GE(improved, 2) << (presence == Presence::always ? "always" : "in_flight");
  }
}

TEST(Ceres, NeverExceedsTheEvaluationBudget) {
  const Scenario sc = random_scenario(4, 1);
  for (const std::string name : {"seed+ceres", "pso+ceres"})
    for (const long long budget : {1LL, 2LL, 3LL, 5LL, 20LL, 200LL}) {
      const SolveResult r = solve(sc, options(name, budget));
      EXPECT_LE(r.summary.evaluations, budget) << name << " " << budget;
      EXPECT_TRUE(r.record.feasible) << name << " " << budget;
    }
}

TEST(Ceres, OneIterationIsOneSolve) {
  SolveOptions o;
  o.optimizer = "seed+ceres";
  o.seeder = "two-velocity";  // a seed the waypoint-speed encoding can hold: a start point
  o.budget.iterations = 1;
  o.params["ceres"]["iterations"] = 10;
  const SolveResult r = solve(random_scenario(3, 1), o);
  EXPECT_EQ(r.summary.iterations, 1);
  // The seed, then at most one evaluation per L-BFGS iteration.
  EXPECT_GT(r.summary.evaluations, 1);
  EXPECT_LE(r.summary.evaluations, 1 + 10);
}

TEST(Ceres, WithoutAStartPointDoesNothing) {
  // A seed the encoding cannot hold has no x: there is nothing to polish,
  // so the stage returns at once (the seed's offer was the one evaluation).
  const Scenario sc = random_scenario(3, 0);
  const Problem problem = problem_for(sc, "waypoint-speed", {});
  Budget budget;
  budget.evaluations = 100;
  deconflict::Run run(problem, budget);
  const Seed seed{"nominal", nominal_plan(sc), std::nullopt, std::nullopt};
  run.offer(seed);
  CeresPolish(CeresParams{}).run(run, {seed});
  EXPECT_EQ(run.evaluations(), 1);
  EXPECT_EQ(run.iterations(), 0);
}

TEST(Ceres, StopsOnTime) {
  // Settings that would polish for a long time without the time budget.
  SolveOptions o;
  o.optimizer = "pso+ceres";
  o.budget.time_s = 0.05;
  o.params["ceres"] = {{"patience", 1000}, {"shrink", 0.95}, {"min_margin", 1e-5}, {"iterations", 100000}};
  const SolveResult r = solve(random_scenario(5, 0), o);
  EXPECT_TRUE(r.record.feasible);
  EXPECT_LT(r.summary.wall_s, 0.5);
}

TEST(Ceres, SameInputSameResult) {
  const Scenario sc = random_scenario(5, 1);
  const SolveResult a = solve(sc, options("pso+ceres", 2000));
  const SolveResult b = solve(sc, options("pso+ceres", 2000));
  EXPECT_TRUE(same_plan(a.record.solution, b.record.solution, 0.0));
  EXPECT_EQ(a.record.trace.size(), b.record.trace.size());
  EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
}

TEST(Ceres, RefusesAMinimumMarginAboveTheMargin) {
  SolveOptions o = options("pso+ceres", 100);
  o.params["ceres"] = {{"margin", 0.01}, {"min_margin", 0.1}};
  EXPECT_THROW(solve(random_scenario(3, 0), o), InputError);
}

}  // namespace
}  // namespace deconflict
