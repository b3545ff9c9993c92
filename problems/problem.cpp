#include "problems/problem.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace deconflict {

Problem::Problem(std::shared_ptr<const Scenario> scenario, std::shared_ptr<const Encoding> encoding,
                 std::shared_ptr<const Detector> detector)
    : scenario_(std::move(scenario)), encoding_(std::move(encoding)), detector_(std::move(detector)) {}

Evaluation Problem::evaluate(const Solution& solution) const {
  Violations v = kinematic_violations(*scenario_, solution);
  // A malformed plan has no meaningful geometry to check for conflicts.
  if (v.malformed == 0.0) v.conflict_severity = detector_->severity(*scenario_, solution);
  Evaluation e;
  e.breakdown = evaluate_cost(*scenario_, solution, v);
  e.cost = e.breakdown.total();
  e.feasible = e.breakdown.collision == 0.0;
  return e;
}

Evaluation Problem::evaluate(std::span<const double> x, Solution& scratch) const {
  encoding_->decode_into(x, scratch);
  return evaluate(scratch);
}

Evaluation Problem::evaluate(std::span<const double> x) const {
  Solution scratch;
  return evaluate(x, scratch);
}

namespace {

// out[k] = problem.evaluate(row(k)) for k < n, serially or on TBB.
template <class Row>
void evaluate_each(const Problem& problem, std::size_t n, const Row& row, std::span<Evaluation> out, bool parallel) {
  if (!parallel) {
    Solution scratch;
    for (std::size_t k = 0; k < n; ++k) out[k] = problem.evaluate(row(k), scratch);
    return;
  }
  // Each result depends only on its own x, so the order of work is irrelevant.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
    Solution scratch;
    for (std::size_t k = r.begin(); k != r.end(); ++k) out[k] = problem.evaluate(row(k), scratch);
  });
}

}  // namespace

void Problem::evaluate_batch(std::span<const std::vector<double>> xs, std::span<Evaluation> out,
                             bool parallel) const {
  const auto row = [xs](std::size_t k) { return std::span<const double>(xs[k]); };
  evaluate_each(*this, std::min(xs.size(), out.size()), row, out, parallel);
}

void Problem::evaluate_rows(std::span<const double> rows, std::span<Evaluation> out, bool parallel) const {
  const std::size_t d = dimension();
  const auto row = [rows, d](std::size_t k) { return rows.subspan(k * d, d); };
  evaluate_each(*this, d == 0 ? out.size() : std::min(out.size(), rows.size() / d), row, out, parallel);
}

}  // namespace deconflict
