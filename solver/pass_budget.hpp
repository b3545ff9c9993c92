// How resolution by parts (solver/decompose.hpp) shares its budget among
// the optimisation passes, their waves and their parts. A pass that another
// may follow takes kPassShare of the evaluations and of the time left, the
// last pass all of it; a wave of the pass ends when its parts' share of the
// pass's time (by their UAVs) is used; a part gets its UAVs' share of the
// pass's evaluations and of its wave's time left on the threads the wave
// runs on (never more than the wave's time left), and the whole budget's
// iteration limit.
#pragma once

#include "core/anytime.hpp"

#include <chrono>
#include <cstddef>
#include <optional>

namespace deconflict {

using PassClock = std::chrono::steady_clock;

// What one optimisation pass may spend.
struct PassShare {
  std::optional<double> evaluations;
  PassClock::time_point start;
  std::optional<PassClock::time_point> end;
  double weight = 0.0;  // the UAVs of the pass's parts
};

// The share of a pass starting now, over parts of `weight` UAVs in all,
// when `spent` evaluations of `whole` are used; nothing when its
// evaluations are spent.
std::optional<PassShare> pass_share(const Budget& whole, long long spent, std::optional<PassClock::time_point> deadline,
                                    double weight, bool last);

// The end of the wave that brings the pass's parts done to `done_weight`
// UAVs; nothing without a time limit.
std::optional<PassClock::time_point> wave_end(const PassShare& share, double done_weight);

// The budget of a part of `uavs` UAVs in a wave of `wave_weight` UAVs run
// on `threads` threads; nothing when its share is under one evaluation (its
// Run would take a first one all the same).
std::optional<Budget> part_budget(const Budget& whole, const PassShare& share,
                                  std::optional<PassClock::time_point> wave_end, double threads, double wave_weight,
                                  std::size_t uavs);

}  // namespace deconflict
