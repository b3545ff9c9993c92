// The exact continuous-time detector of docs/FORMATS.md. Between consecutive
// breakpoints of two trajectories the relative motion is linear, so for each
// box pair and axis the strict overlap |d_i(t)| < H_i holds on one open time
// interval; intersecting the three axes gives the overlap of that box pair,
// and the union over box pairs and sub-intervals the maximal conflict
// intervals. Penetration is the exact maximum over each interval of
// min over axes of (H_i − |d_i(t)|): that function is concave and piecewise
// linear, so its maximum is where its lowest rising and falling lines cross
// (clamped into the interval), found without sampling.
//
// Above a UAV count it first asks the broad phase (detectors/broad_phase.hpp)
// for candidate pairs; the result is identical, only faster.
#pragma once

#include "detectors/detector.hpp"

namespace deconflict {

// From this many UAVs on the broad phase pays for itself on
// bench/bench_detectors.cpp's inputs (see docs/benchmarks/detection.md,
// "Detection").
inline constexpr int kDefaultBroadPhaseMinUavs = 56;

class ExactDetector final : public Detector {
 public:
  // broad_phase_min_uavs: use the broad phase for solutions of at least this
  // many UAVs (0: always; a huge value: never).
  explicit ExactDetector(int broad_phase_min_uavs = kDefaultBroadPhaseMinUavs);

  std::string name() const override { return "exact"; }
  std::vector<Conflict> report(const Scenario& scenario, const Solution& solution) const override;
  bool any_conflict(const Scenario& scenario, const Solution& solution) const override;
  // Summed as the report would be, without building it: equal to
  // conflict_severity(report(...)).
  double severity(const Scenario& scenario, const Solution& solution) const override;
  std::vector<Conflict> report_for(const Scenario& scenario, const Solution& solution, int i) const override;
  // Pairs of two inactive UAVs are skipped before any test.
  std::vector<Conflict> report_active(const Scenario& scenario, const Solution& solution,
                                      const std::vector<char>& active) const override;
  bool any_conflict_active(const Scenario& scenario, const Solution& solution,
                           const std::vector<char>& active) const override;
  double severity_active(const Scenario& scenario, const Solution& solution,
                         const std::vector<char>& active) const override;

  int broad_phase_min_uavs() const { return broad_phase_min_uavs_; }

 private:
  int broad_phase_min_uavs_;
};

}  // namespace deconflict
