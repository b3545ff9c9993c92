// A detector for one sub-problem of a decomposed resolution
// (solver/decompose.hpp): the sub-problem's own UAVs share the sky with
// others that fly fixed trajectories whatever a solution says, moving
// obstacles. Whenever a queried scenario holds an obstacle (recognised by
// its id, so every sub-scenario a seeder cuts out of the sub-problem's,
// pairs included, is answered right), the obstacle's fixed trajectory
// replaces the solution's, and a pair of two obstacles is never tested: its
// conflicts belong to another sub-problem. A conflict with an obstacle is
// reported with the obstacle's index in the queried scenario, as any other.
// Immutable after construction, so one instance may be shared by threads.
#pragma once

#include "detectors/detector.hpp"

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace deconflict {

struct FixedTrajectory {
  std::string id;  // the UAV's id
  Trajectory4D trajectory;
};

class ObstacleDetector final : public Detector {
 public:
  // base does the geometry (any detector; the exact one skips obstacle
  // pairs before testing them). Ids must be unique.
  ObstacleDetector(std::shared_ptr<const Detector> base, std::vector<FixedTrajectory> obstacles);

  std::string name() const override { return base_->name(); }
  std::vector<Conflict> report(const Scenario& scenario, const Solution& solution) const override;
  bool any_conflict(const Scenario& scenario, const Solution& solution) const override;
  double severity(const Scenario& scenario, const Solution& solution) const override;
  std::vector<Conflict> report_for(const Scenario& scenario, const Solution& solution, int i) const override;
  // The given flags, and never an obstacle.
  std::vector<Conflict> report_active(const Scenario& scenario, const Solution& solution,
                                      const std::vector<char>& active) const override;
  bool any_conflict_active(const Scenario& scenario, const Solution& solution,
                           const std::vector<char>& active) const override;
  double severity_active(const Scenario& scenario, const Solution& solution,
                         const std::vector<char>& active) const override;

  const Detector& base() const { return *base_; }
  // Whether the UAV with this id is an obstacle.
  bool is_obstacle(const std::string& id) const { return index_.count(id) != 0; }

 private:
  // The solution as the detector sees it (obstacles on their fixed
  // trajectories) and which UAVs are not obstacles; `any` is false when the
  // scenario holds no obstacle at all (then `seen` is left empty).
  struct View {
    bool any = false;
    Solution seen;
    std::vector<char> own;
  };
  View view(const Scenario& scenario, const Solution& solution) const;

  std::shared_ptr<const Detector> base_;
  std::vector<FixedTrajectory> obstacles_;
  std::unordered_map<std::string, std::size_t> index_;
};

}  // namespace deconflict
