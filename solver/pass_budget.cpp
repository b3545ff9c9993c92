#include "solver/pass_budget.hpp"

#include <algorithm>

namespace deconflict {

namespace {

// Share of the time and evaluations left a pass may use when another pass
// may follow.
constexpr double kPassShare = 0.9;
// A part's iterations when the budget has no limit a part can share (only
// a target cost, or nothing): the paper's run.
constexpr long long kUnlimitedPartIterations = 100;

}  // namespace

std::optional<PassShare> pass_share(const Budget& whole, long long spent, std::optional<PassClock::time_point> deadline,
                                    double weight, bool last) {
  PassShare share;
  if (whole.evaluations) {
    const long long left = *whole.evaluations - spent;
    if (left <= 0) return std::nullopt;
    share.evaluations = static_cast<double>(left) * (last ? 1.0 : kPassShare);
  }
  share.start = PassClock::now();
  if (deadline)
    share.end = share.start + std::chrono::duration_cast<PassClock::duration>((*deadline - share.start) *
                                                                              (last ? 1.0 : kPassShare));
  share.weight = weight;
  return share;
}

std::optional<PassClock::time_point> wave_end(const PassShare& share, double done_weight) {
  if (!share.end) return std::nullopt;
  return share.start +
         std::chrono::duration_cast<PassClock::duration>((*share.end - share.start) * (done_weight / share.weight));
}

std::optional<Budget> part_budget(const Budget& whole, const PassShare& share,
                                  std::optional<PassClock::time_point> wave_end, double threads, double wave_weight,
                                  std::size_t uavs) {
  Budget b;
  b.iterations = whole.iterations;
  if (share.evaluations) {
    const double fraction = static_cast<double>(uavs) / share.weight;
    b.evaluations = static_cast<long long>(*share.evaluations * fraction);
    if (*b.evaluations < 1) return std::nullopt;
  }
  if (wave_end) {
    // Never past the wave's end: a part runs on one thread, however much
    // of the wave's time on its threads its UAVs' share comes to (a part
    // of most of a wave's UAVs would otherwise get twice the time left).
    const double left = std::max(0.0, std::chrono::duration<double>(*wave_end - PassClock::now()).count());
    b.time_s = std::min(left, left * threads * static_cast<double>(uavs) / wave_weight);
  }
  // A target cost is the whole plan's: a part's run needs a budget of its own.
  if (b.unlimited()) b.iterations = kUnlimitedPartIterations;
  return b;
}

}  // namespace deconflict
