// Helpers that several test programs share (each tests/test_*.cpp is an
// executable of its own): plans compared to the bit, a quadrotor by its
// route, the small random scenarios the optimizer tests solve, what a
// refused generation says, and an observer that stops a run. Header only: it
// adds nothing to link.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/scenario.hpp"
#include "core/solution.hpp"
#include "core/trajectory.hpp"
#include "generators/families.hpp"
#include "optimizers/run.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::test {

// The same points, to the bit: the same times and places, no tolerance.
inline bool same_trajectory(const Trajectory4D& a, const Trajectory4D& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t j = 0; j < a.size(); ++j)
    if (a.points()[j].t != b.points()[j].t || a.points()[j].p != b.points()[j].p) return false;
  return true;
}

// Every trajectory the same to the bit (same_plan() allows a tolerance).
inline bool same_trajectories(const Solution& a, const Solution& b) {
  if (a.trajectories.size() != b.trajectories.size()) return false;
  for (std::size_t i = 0; i < a.trajectories.size(); ++i)
    if (!same_trajectory(a.trajectories[i], b.trajectories[i])) return false;
  return true;
}

// A quadrotor (boxes that overlap horizontally within 1.0 m, vertically
// within 0.45 m: docs/FORMATS.md) flying `waypoints` from t = 0, due at `eta`.
inline UavSpec quadrotor(const std::string& id, std::vector<Vec3> waypoints, double eta) {
  UavSpec u;
  u.id = id;
  u.waypoints = std::move(waypoints);
  u.eta = eta;
  u.envelope = quadrotor_envelope();
  return u;
}

// Scenario `index` of the random family with `uavs` UAVs, generator seed 11.
inline Scenario random_scenario(int uavs, int index) {
  return generate_scenario("random", family_options("random", {{"uavs", uavs}, {"seed", 11}}), index);
}

// The message generate_scenario refuses these options with; "" when it does not.
inline std::string input_error(const std::string& family, const FamilyOptions& options, int index = 0) {
  try {
    generate_scenario(family, options, index);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Ends the run once `iteration` iterations are completed.
class StopAt final : public Observer {
 public:
  explicit StopAt(long long iteration) : iteration_(iteration) {}
  bool on_iteration(const IterationInfo& info) override { return info.iteration < iteration_; }

 private:
  long long iteration_;
};

}  // namespace deconflict::test
