#include "detectors/bounded.hpp"

#include <utility>

namespace deconflict {

BoundedDetector::BoundedDetector(const Detector& inner, std::optional<Clock::time_point> deadline,
                                 std::function<bool()> stop_requested)
    : inner_(&inner), deadline_(deadline), stop_requested_(std::move(stop_requested)) {}

void BoundedDetector::check() const {
  if (deadline_ && Clock::now() >= *deadline_) throw BudgetSpent();
  if (stop_requested_ && stop_requested_()) throw BudgetSpent();
}

std::vector<Conflict> BoundedDetector::report(const Scenario& scenario, const Solution& solution) const {
  check();
  return inner_->report(scenario, solution);
}

bool BoundedDetector::any_conflict(const Scenario& scenario, const Solution& solution) const {
  check();
  return inner_->any_conflict(scenario, solution);
}

double BoundedDetector::severity(const Scenario& scenario, const Solution& solution) const {
  check();
  return inner_->severity(scenario, solution);
}

std::vector<Conflict> BoundedDetector::report_for(const Scenario& scenario, const Solution& solution, int i) const {
  check();
  return inner_->report_for(scenario, solution, i);
}

std::vector<Conflict> BoundedDetector::report_active(const Scenario& scenario, const Solution& solution,
                                                     const std::vector<char>& active) const {
  check();
  return inner_->report_active(scenario, solution, active);
}

bool BoundedDetector::any_conflict_active(const Scenario& scenario, const Solution& solution,
                                          const std::vector<char>& active) const {
  check();
  return inner_->any_conflict_active(scenario, solution, active);
}

double BoundedDetector::severity_active(const Scenario& scenario, const Solution& solution,
                                        const std::vector<char>& active) const {
  check();
  return inner_->severity_active(scenario, solution, active);
}

}  // namespace deconflict
