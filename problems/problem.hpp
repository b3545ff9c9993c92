// A Problem is what an optimizer minimises: a scenario, an encoding of its
// variable UAVs, and a detector, combined into the cost of docs/FORMATS.md.
// Immutable after construction and safe to share between threads (pagmo2's
// "constant" thread safety); evaluate_batch may run on TBB and gives the same
// results as a serial loop.
#pragma once

#include "core/cost.hpp"
#include "detectors/detector.hpp"
#include "problems/encoding.hpp"

#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace deconflict {

struct Evaluation {
  double cost = std::numeric_limits<double>::infinity();
  CostBreakdown breakdown;
  bool feasible = false;
};

class Problem {
 public:
  Problem(std::shared_ptr<const Scenario> scenario, std::shared_ptr<const Encoding> encoding,
          std::shared_ptr<const Detector> detector);

  const Scenario& scenario() const { return *scenario_; }
  const Encoding& encoding() const { return *encoding_; }
  const Detector& detector() const { return *detector_; }
  // The detector as shared, for problems built around this one's (a
  // sub-problem judged by the same detector).
  const std::shared_ptr<const Detector>& shared_detector() const { return detector_; }
  std::size_t dimension() const { return encoding_->dimension(); }
  const Bounds& bounds() const { return encoding_->bounds(); }

  Evaluation evaluate(const Solution& solution) const;
  // scratch holds the decoded solution; reusing it avoids allocation.
  Evaluation evaluate(std::span<const double> x, Solution& scratch) const;
  Evaluation evaluate(std::span<const double> x) const;
  // out[k] = evaluate(xs[k]) for k < out.size(); parallel on TBB when asked.
  void evaluate_batch(std::span<const std::vector<double>> xs, std::span<Evaluation> out, bool parallel) const;
  // The same for vectors stored one after another in `rows` (out.size() of
  // them, dimension() values each; a NumPy batch without a copy).
  void evaluate_rows(std::span<const double> rows, std::span<Evaluation> out, bool parallel) const;

 private:
  std::shared_ptr<const Scenario> scenario_;
  std::shared_ptr<const Encoding> encoding_;
  std::shared_ptr<const Detector> detector_;
};

}  // namespace deconflict
