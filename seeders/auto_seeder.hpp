// The default seeder: runs identity, two-velocity, vertical, roundabout,
// one-at-a-time and priority, in that order, and returns the cheapest conflict-free seed
// (cost of SPEC §1, core/cost.hpp) with a note naming it.
//
// The order goes from the seed that changes least to the one that always
// works: identity is the nominal plan, the cheapest plan there is, and when
// it is conflict-free nothing else is run (no plan costs less); two-velocity keeps every path and
// the ETAs; vertical keeps the ground tracks and the timing; roundabout changes paths but keeps the ETAs; one-at-a-time
// succeeds where the others fail but is late; priority plans each UAV
// against the others' moving trajectories, for dense traffic. On equal cost the earlier one
// wins, so the choice is deterministic.
#pragma once

#include "seeders/seeder.hpp"

#include <memory>
#include <vector>

namespace deconflict {

class AutoSeeder : public Seeder {
 public:
  // The candidates, tried in the order given.
  explicit AutoSeeder(std::vector<std::unique_ptr<Seeder>> candidates);
  // identity, two-velocity, vertical, roundabout, one-at-a-time, priority with their defaults.
  AutoSeeder();

  std::string name() const override { return "auto"; }
  SeedResult seed(const Scenario& scenario, const Detector& detector) const override;

 private:
  std::vector<std::unique_ptr<Seeder>> candidates_;
};

}  // namespace deconflict
