// The anytime optimizer interface. An optimizer proposes vectors to a Run,
// which evaluates them, keeps the incumbent and decides when the budget is
// spent; run() returns when run.done() or when the optimizer has nothing
// more to try. Each optimizer owns its parameters (checked at construction)
// and its random generator, seeded from the seed given at construction, so
// the same seed and evaluation budget give the same result.
#pragma once

#include "optimizers/run.hpp"

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace deconflict {

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;
  // Seeds have already been offered to run; those with a vector may be used
  // as starting points.
  virtual void run(Run& run, const std::vector<Seed>& seeds) const = 0;
};

// SplitMix64: turns one user seed into independent, well-mixed streams.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Uniform in [0, 1) from 53 random bits: the same on every platform, unlike
// std::uniform_real_distribution.
template <class Engine>
double uniform01(Engine& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// An optimizer's generator for the seed it was given: seeded with the
// seed's first SplitMix64 draw.
inline std::mt19937_64 seeded_engine(std::uint64_t seed) { return std::mt19937_64(splitmix64(seed)); }

// x (of the bounds' size) uniform within the bounds: one uniform01 draw per
// component, in order.
template <class Engine>
void fill_uniform(const Bounds& b, Engine& engine, std::span<double> x) {
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = b.lower[d] + uniform01(engine) * (b.upper[d] - b.lower[d]);
}

template <class Engine>
std::vector<double> uniform_point(const Bounds& b, Engine& engine) {
  std::vector<double> x(b.size());
  fill_uniform(b, engine, x);
  return x;
}

}  // namespace deconflict
