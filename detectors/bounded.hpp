// A detector that stops answering once a time budget is spent or a stop is
// asked for: each call first looks at the clock and the stop predicate and
// throws BudgetSpent instead of running. Wrapped around the detector a
// seeder is given, it bounds any seeder's work by one detector call past
// the budget, without every seeder polling a clock of its own.
#pragma once

#include "detectors/detector.hpp"

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>

namespace deconflict {

// Thrown by BoundedDetector; whoever set the bound catches it.
class BudgetSpent : public std::runtime_error {
 public:
  BudgetSpent() : std::runtime_error("the time budget is spent or a stop was asked for") {}
};

class BoundedDetector final : public Detector {
 public:
  using Clock = std::chrono::steady_clock;
  // `inner` must outlive this. No deadline and no stop: never throws.
  BoundedDetector(const Detector& inner, std::optional<Clock::time_point> deadline,
                  std::function<bool()> stop_requested = {});

  std::string name() const override { return inner_->name(); }
  std::vector<Conflict> report(const Scenario& scenario, const Solution& solution) const override;
  bool any_conflict(const Scenario& scenario, const Solution& solution) const override;
  double severity(const Scenario& scenario, const Solution& solution) const override;
  std::vector<Conflict> report_for(const Scenario& scenario, const Solution& solution, int i) const override;
  std::vector<Conflict> report_active(const Scenario& scenario, const Solution& solution,
                                      const std::vector<char>& active) const override;
  bool any_conflict_active(const Scenario& scenario, const Solution& solution,
                           const std::vector<char>& active) const override;
  double severity_active(const Scenario& scenario, const Solution& solution,
                         const std::vector<char>& active) const override;

 private:
  void check() const;

  const Detector* inner_;
  std::optional<Clock::time_point> deadline_;
  std::function<bool()> stop_requested_;
};

}  // namespace deconflict
