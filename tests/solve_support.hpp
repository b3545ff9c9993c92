// What several optimizer test programs share: a solve's options by its
// optimizer, evaluation budget and seed, and the determinism check (the same
// seed gives the same run, serially and with parallel batch evaluation).
// The assertions are inside the helper: a failure is reported at a line of
// this file, under the name of the test that called it. Header only, like
// support.hpp.
#pragma once

#include "solver/solve.hpp"
#include "tests/support.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace deconflict::test {

inline SolveOptions solve_options(const std::string& optimizer, long long evaluations, std::uint64_t seed) {
  SolveOptions o;
  o.optimizer = optimizer;
  o.budget.evaluations = evaluations;
  o.seed = seed;
  return o;
}

// Solves twice serially and once in parallel with options o (o.parallel is
// set for each) and expects the three runs identical: trajectories to the
// bit, cost, iterations, and the evaluation count of every trace entry.
// Returns the first serial result, for further checks.
inline SolveResult expect_same_serially_and_in_parallel(const Scenario& scenario, SolveOptions o) {
  o.parallel = false;
  const SolveResult a = solve(scenario, o);
  const SolveResult b = solve(scenario, o);
  o.parallel = true;
  const SolveResult c = solve(scenario, o);
  for (const SolveResult* other : {&b, &c}) {
    EXPECT_TRUE(same_trajectories(a.record.solution, other->record.solution));
    EXPECT_EQ(a.record.cost.total(), other->record.cost.total());
    EXPECT_EQ(a.summary.iterations, other->summary.iterations);
    EXPECT_EQ(a.summary.evaluations, other->summary.evaluations);
    if (a.record.trace.size() != other->record.trace.size()) {
      ADD_FAILURE() << "traces differ in length: " << a.record.trace.size() << " and " << other->record.trace.size();
      continue;
    }
    for (std::size_t k = 0; k < a.record.trace.size(); ++k)
      EXPECT_EQ(a.record.trace[k].evaluations, other->record.trace[k].evaluations) << "trace entry " << k;
  }
  return a;
}

}  // namespace deconflict::test
