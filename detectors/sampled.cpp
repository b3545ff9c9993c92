#include "detectors/sampled.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "detectors/conflict_sinks.hpp"
#include "detectors/pairs.hpp"

namespace deconflict {

namespace {

using detail::Cursor;
using detail::PairContext;
using detail::TimeSpan;

// A run of consecutive conflicting samples.
struct Run {
  double begin;
  double end;
  double penetration;
};

// min over axes of (h − |d|): positive exactly when the boxes overlap strictly.
inline double depth(const Vec3& d, const Vec3& h) {
  return std::min({h[0] - std::abs(d[0]), h[1] - std::abs(d[1]), h[2] - std::abs(d[2])});
}

// Deepest overlap of any box pair when a's reference point is at r from b's;
// <= 0 when no pair overlaps.
double deepest_overlap(const Envelope& ea, const Envelope& eb, const Vec3& r) {
  if (ea.boxes().size() == 1 && eb.boxes().size() == 1) {
    const Box& ba = ea.boxes().front();
    const Box& bb = eb.boxes().front();
    return depth(r + ba.center - bb.center, ba.half_size + bb.half_size);
  }
  // Bounds first, not strictly: they may be an ulp tighter than the boxes.
  if (depth(r + ea.bounds().center - eb.bounds().center, ea.bounds().half_size + eb.bounds().half_size) < 0.0)
    return -1.0;
  double best = -1.0;
  for (const Box& ba : ea.boxes())
    for (const Box& bb : eb.boxes())
      best = std::max(best, depth(r + ba.center - bb.center, ba.half_size + bb.half_size));
  return best;
}

// Indices k of the samples h0 + k·step inside span (with a slack of a
// billionth of a step for rounding at the ends).
struct SampleRange {
  long long first = 0;
  long long last = -1;
};

constexpr long long kMaxSamplesPerPair = 1'000'000;

SampleRange samples_in(TimeSpan span, double h0, double step) {
  const double slack = 1e-9 * step;
  const auto time = [&](long long k) { return h0 + static_cast<double>(k) * step; };
  SampleRange r;
  if (!std::isfinite(span.begin - h0) || !std::isfinite(span.end - h0)) return r;
  r.first = std::max(0LL, static_cast<long long>(std::ceil((span.begin - h0) / step)));
  while (r.first > 0 && time(r.first - 1) >= span.begin - slack) --r.first;
  while (time(r.first) < span.begin - slack) ++r.first;
  r.last = static_cast<long long>(std::floor((span.end - h0) / step));
  while (time(r.last + 1) <= span.end + slack) ++r.last;
  while (r.last >= r.first && time(r.last) > span.end + slack) --r.last;
  return r;
}

template <class Sink>
bool sample_pair(const PairContext& context, int a, int b, TimeSpan span, double step, Sink& sink) {
  const auto ua = static_cast<std::size_t>(a);
  const auto ub = static_cast<std::size_t>(b);
  const Envelope& ea = context.scenario.uavs[ua].envelope;
  const Envelope& eb = context.scenario.uavs[ub].envelope;
  Cursor ca(context.solution.trajectories[ua], context.velocities.of(ua));
  Cursor cb(context.solution.trajectories[ub], context.velocities.of(ub));
  const double h0 = context.horizon.begin;
  const SampleRange range = samples_in(span, h0, step);
  // A baseline, not worth unbounded time: a horizon of 10^7 s at 0.1 s would
  // be 10^8 samples a pair, beyond any budget's reach (the exact detector has
  // no such limit).
  if (range.last - range.first > kMaxSamplesPerPair)
    throw InputError("sampled detector: " + std::to_string(range.last - range.first + 1) + " samples of " +
                     std::to_string(step) + " s a pair over this horizon; at most " +
                     std::to_string(kMaxSamplesPerPair) + ": raise its step or use the exact detector");
  Run run{0.0, 0.0, 0.0};
  bool in_run = false;
  for (long long k = range.first; k <= range.last; ++k) {
    const double t = h0 + static_cast<double>(k) * step;
    const double deepest = deepest_overlap(ea, eb, ca.at(t) - cb.at(t));
    if (deepest > 0.0) {
      if constexpr (Sink::kStopAtFirst) return true;
      if (in_run) {
        run.end = t;
        run.penetration = std::max(run.penetration, deepest);
      } else {
        run = Run{t, t, deepest};
        in_run = true;
      }
    } else if (in_run) {
      sink.conflict(a, b, run);
      in_run = false;
    }
  }
  if (in_run) sink.conflict(a, b, run);
  return false;
}

// sample_pair() over every candidate pair, until the sink stops at a first
// conflict; returns whether it did.
template <class Sink>
bool sample_all(const Scenario& scenario, const Solution& solution, int broad_phase_min_uavs, double step,
                Sink& sink) {
  return detail::for_each_candidate_pair(scenario, solution, broad_phase_min_uavs,
                                         [&](const PairContext& context, int a, int b, TimeSpan span) {
                                           return sample_pair(context, a, b, span, step, sink);
                                         });
}

}  // namespace

SampledDetector::SampledDetector(double step, int broad_phase_min_uavs)
    : step_(step), broad_phase_min_uavs_(broad_phase_min_uavs) {
  if (!(step > 0.0) || !std::isfinite(step))
    throw std::invalid_argument("SampledDetector: step must be a finite number > 0");
}

std::vector<Conflict> SampledDetector::report(const Scenario& scenario, const Solution& solution) const {
  std::vector<Conflict> out;
  detail::ReportSink sink{&out};
  sample_all(scenario, solution, broad_phase_min_uavs_, step_, sink);
  return out;
}

bool SampledDetector::any_conflict(const Scenario& scenario, const Solution& solution) const {
  detail::AnySink sink;
  return sample_all(scenario, solution, broad_phase_min_uavs_, step_, sink);
}

double SampledDetector::severity(const Scenario& scenario, const Solution& solution) const {
  detail::SeveritySink sink;
  sample_all(scenario, solution, broad_phase_min_uavs_, step_, sink);
  return sink.total;
}

std::vector<Conflict> SampledDetector::report_for(const Scenario& scenario, const Solution& solution, int i) const {
  std::vector<Conflict> out;
  detail::ReportSink sink{&out};
  detail::for_each_candidate_partner(scenario, solution, i,
                                     [&](const PairContext& context, int a, int b, TimeSpan span) {
                                       return sample_pair(context, a, b, span, step_, sink);
                                     });
  return out;
}

}  // namespace deconflict
