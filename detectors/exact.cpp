#include "detectors/exact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "detectors/conflict_sinks.hpp"
#include "detectors/exact_pair.hpp"
#include "detectors/pairs.hpp"

#include <tbb/parallel_for.h>

namespace deconflict {

namespace {

using detail::AnySink;
using detail::Cursor;
using detail::PairContext;
using detail::ReportSink;
using detail::SeveritySink;
using detail::TimeSpan;

// Relative position of two boxes over a sub-interval, u in [0, 1]: the box
// centres differ by d0 + u·dd, the boxes overlap strictly on axis k while
// |d0_k + u·dd_k| < h_k. dd is the same for every box pair of the two UAVs,
// so its reciprocals are computed once per sub-interval. An axis that moves
// less than 1e-300 m is taken as constant (its reciprocal would overflow).
struct RelativeMotion {
  Vec3 dd;
  Vec3 inverse;  // 1 / dd_k, 0 where the axis is constant
  Vec3 speed;    // |dd_k|
  bool moving[3];

  explicit RelativeMotion(const Vec3& change) : dd(change), speed(change.cwiseAbs()) {
    for (int k = 0; k < 3; ++k) {
      moving[k] = speed[k] > 1e-300;
      inverse[k] = moving[k] ? 1.0 / dd[k] : 0.0;
    }
  }
};

// Comparisons only: false when on some axis the whole swept range lies
// outside (−h, h). Rejects almost every sub-interval of a far pair cheaply.
inline bool may_overlap(const Vec3& d0, const Vec3& d1, const Vec3& h) {
  for (int k = 0; k < 3; ++k)
    if (std::min(d0[k], d1[k]) >= h[k] || std::max(d0[k], d1[k]) <= -h[k]) return false;
  return true;
}

// The open range (lo, hi) of u in which all three axes overlap (each axis
// gives one open range, a constant axis all or nothing); false when it does
// not meet [0, 1].
inline bool overlap_window(const Vec3& d0, const RelativeMotion& m, const Vec3& h, double& lo, double& hi) {
  lo = -detail::kInfinity;
  hi = detail::kInfinity;
  for (int k = 0; k < 3; ++k) {
    if (!m.moving[k]) {
      if (!(std::abs(d0[k]) < h[k])) return false;
      continue;
    }
    double a = (-h[k] - d0[k]) * m.inverse[k];
    double b = (h[k] - d0[k]) * m.inverse[k];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return std::max(lo, 0.0) < std::min(hi, 1.0);
}

// max over u in [ul, uh] of f(u) = min_k (h_k − |d0_k + u·dd_k|), exactly.
// Each moving axis is the lower of an increasing line (α_k + w_k·u) and a
// decreasing one (γ_k − w_k·u), w_k = |dd_k|; a constant axis caps f. f is
// concave, so on its own it peaks where the lowest increasing line meets the
// lowest decreasing one, which is the crossing (i, j) of lowest value (in one
// dimension the optimum is fixed by one constraint of each slope); on
// [ul, uh] it peaks at that point clamped into the range.
double max_penetration(const Vec3& d0, const RelativeMotion& m, const Vec3& h, double ul, double uh) {
  Vec3 alpha;
  Vec3 gamma;
  for (int k = 0; k < 3; ++k) {
    const double signed_d0 = m.dd[k] > 0.0 ? d0[k] : -d0[k];
    alpha[k] = h[k] + signed_d0;
    gamma[k] = h[k] - signed_d0;
  }
  // Lowest crossing value (α_i·w_j + γ_j·w_i) / (w_i + w_j), compared by
  // cross-multiplication (denominators are positive): one division in all.
  int best_i = -1;
  int best_j = -1;
  double best_num = 0.0;
  double best_den = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!m.moving[i]) continue;
    for (int j = 0; j < 3; ++j) {
      if (!m.moving[j]) continue;
      const double den = m.speed[i] + m.speed[j];
      const double num = alpha[i] * m.speed[j] + gamma[j] * m.speed[i];
      if (best_i < 0 || num * best_den < best_num * den) {
        best_i = i;
        best_j = j;
        best_num = num;
        best_den = den;
      }
    }
  }
  double u = ul;
  if (best_i >= 0) {
    u = (gamma[best_j] - alpha[best_i]) / best_den;
    u = std::clamp(u, ul, uh);
  }
  double depth = h[0] - std::abs(d0[0] + u * m.dd[0]);
  depth = std::min(depth, h[1] - std::abs(d0[1] + u * m.dd[1]));
  return std::min(depth, h[2] - std::abs(d0[2] + u * m.dd[2]));
}

// The overlap of one box pair during one sub-interval, in absolute time.
// The flags say whether the end instants themselves overlap: the overlap is
// open where an axis reaches its bound, closed at a breakpoint it runs across.
// The penetration is only worked out when it can matter: bound is an upper
// bound of it, cheap to get, and a piece whose bound does not exceed the
// depth already found for its interval cannot change that interval.
struct Piece {
  double begin;
  double end;
  double penetration;  // set by IntervalUnion once needed
  double bound;
  bool begin_closed;
  bool end_closed;
  // What the penetration is computed from: box pair offset and half sizes,
  // and the range of u in the sub-interval's relative motion.
  Vec3 d0;
  Vec3 h;
  double ul;
  double uh;

  double exact_penetration(const RelativeMotion& m) const {
    // Strictly positive even if rounding ate a sliver's depth, so that a
    // reported conflict always has a positive severity.
    return std::max(max_penetration(d0, m, h, ul, uh), std::numeric_limits<double>::min());
  }
};

// Folds pieces, given in order of begin, into maximal intervals: two pieces
// that meet at an instant are one interval when that instant overlaps too.
class IntervalUnion {
 public:
  // m: the relative motion of the sub-interval p comes from.
  template <class Emit>
  void add(const Piece& p, const RelativeMotion& m, Emit&& emit) {
    if (open_ && (p.begin < current_.end || (p.begin == current_.end && (current_.end_closed || p.begin_closed)))) {
      if (p.end > current_.end) {
        current_.end = p.end;
        current_.end_closed = p.end_closed;
      } else if (p.end == current_.end) {
        current_.end_closed = current_.end_closed || p.end_closed;
      }
      if (p.bound > current_.penetration) current_.penetration = std::max(current_.penetration, p.exact_penetration(m));
      return;
    }
    if (open_) emit(current_);
    current_ = p;
    current_.penetration = p.exact_penetration(m);
    open_ = true;
  }

  template <class Emit>
  void finish(Emit&& emit) {
    if (open_) emit(current_);
    open_ = false;
  }

 private:
  Piece current_{};
  bool open_ = false;
};

// Records in pieces[count] the overlap of one box pair over [s, e] (sorted
// into place by begin); false when there is none.
template <class Sink>
bool box_pair_piece(const Vec3& d0, const RelativeMotion& m, const Vec3& h, double s, double e, Piece* pieces,
                    std::size_t& count) {
  double lo = 0.0;
  double hi = 0.0;
  if (!overlap_window(d0, m, h, lo, hi)) return false;
  if constexpr (Sink::kStopAtFirst) return true;
  const double dt = e - s;
  Piece p;
  p.ul = std::max(lo, 0.0);
  p.uh = std::min(hi, 1.0);
  p.begin = lo <= 0.0 ? s : std::min(s + lo * dt, e);
  p.end = hi >= 1.0 ? e : std::max(std::min(s + hi * dt, e), p.begin);
  p.begin_closed = lo < 0.0;
  p.end_closed = hi > 1.0;
  p.d0 = d0;
  p.h = h;
  p.penetration = 0.0;
  // Each axis can give at most h_k − min |d_k| over the range (0 where d_k
  // changes sign).
  p.bound = detail::kInfinity;
  for (int k = 0; k < 3; ++k) {
    const double e0 = d0[k] + p.ul * m.dd[k];
    const double e1 = d0[k] + p.uh * m.dd[k];
    const double nearest = (e0 > 0.0) == (e1 > 0.0) && e0 != 0.0 ? std::min(std::abs(e0), std::abs(e1)) : 0.0;
    p.bound = std::min(p.bound, h[k] - nearest);
  }
  // Insertion by (begin, open before closed last) keeps the union exact when
  // pieces start at the same instant.
  std::size_t j = count++;
  pieces[j] = p;
  for (; j > 0; --j) {
    const Piece& prev = pieces[j - 1];
    if (prev.begin < p.begin || (prev.begin == p.begin && (prev.begin_closed || !p.begin_closed))) break;
    std::swap(pieces[j - 1], pieces[j]);
  }
  return true;
}

// Walks the merged breakpoints of a and b over span (two cursors, no
// search); on each sub-interval tests the envelopes' bounding boxes, then
// every box pair. Returns true when Sink stops at a first conflict found.
template <class Sink>
bool walk_flights(const detail::Flight& fa, const detail::Flight& fb, TimeSpan span, Piece* pieces, Sink& sink) {
  const int a = fa.index;
  const int b = fb.index;
  const Envelope& ea = *fa.envelope;
  const Envelope& eb = *fb.envelope;
  // With one box each the bounds test is the box test; the boxes are used
  // as given (bounds() is recomputed and may differ from them by rounding).
  const bool single = ea.boxes().size() == 1 && eb.boxes().size() == 1;
  const Box& outer_a = single ? ea.boxes().front() : ea.bounds();
  const Box& outer_b = single ? eb.boxes().front() : eb.bounds();
  const Vec3 bounds_offset = outer_a.center - outer_b.center;
  // The bounds, a prefilter only, get slack: they are centred elsewhere than
  // the boxes they hold, so the offsets round differently, by a few ulps of
  // the largest magnitude involved (1e-10 m within core/limits.hpp; a box far
  // off the UAV makes that magnitude, and the slack, large).
  const double magnitude = std::max((outer_a.center.cwiseAbs() + outer_a.half_size).maxCoeff(),
                                    (outer_b.center.cwiseAbs() + outer_b.half_size).maxCoeff());
  const double slack = 2.0 * detail::kPrefilterSlack + 16.0 * std::numeric_limits<double>::epsilon() * magnitude;
  const Vec3 bounds_half = outer_a.half_size + outer_b.half_size + Vec3::Constant(single ? 0.0 : slack);

  Cursor ca(*fa.trajectory, fa.velocity);
  Cursor cb(*fb.trajectory, fb.velocity);
  IntervalUnion merged;
  const auto emit = [&](const Piece& m) { sink.conflict(a, b, m); };

  double s = span.begin;
  Vec3 r0 = ca.at(s) - cb.at(s);
  while (s < span.end) {
    const double e = std::min({ca.next_time(), cb.next_time(), span.end});
    const Vec3 r1 = ca.at(e) - cb.at(e);
    if (may_overlap(r0 + bounds_offset, r1 + bounds_offset, bounds_half)) {
      const RelativeMotion motion(r1 - r0);
      std::size_t count = 0;
      if (single) {
        if (box_pair_piece<Sink>(r0 + bounds_offset, motion, bounds_half, s, e, pieces, count) && Sink::kStopAtFirst)
          return true;
      } else {
        for (const Box& ba : ea.boxes()) {
          for (const Box& bb : eb.boxes()) {
            const Vec3 offset = ba.center - bb.center;
            const Vec3 half = ba.half_size + bb.half_size;
            const Vec3 d0 = r0 + offset;
            if (!may_overlap(d0, r1 + offset, half)) continue;
            if (box_pair_piece<Sink>(d0, motion, half, s, e, pieces, count) && Sink::kStopAtFirst) return true;
          }
        }
      }
      for (std::size_t k = 0; k < count; ++k) merged.add(pieces[k], motion, emit);
    }
    s = e;
    r0 = r1;
  }
  merged.finish(emit);
  return false;
}

template <class Sink>
bool walk_pair(const PairContext& context, int a, int b, TimeSpan span, Piece* pieces, Sink& sink) {
  const auto flight = [&](int i) {
    const auto u = static_cast<std::size_t>(i);
    return detail::Flight{i, &context.solution.trajectories[u], context.velocities.of(u), &context.scenario.uavs[u].envelope};
  };
  return walk_flights(flight(a), flight(b), span, pieces, sink);
}

// Pieces of one sub-interval: at most one per box pair. Sixteen on the stack
// cover every envelope of up to four boxes.
using PieceBuffer = detail::InlineBuffer<Piece, 16>;

std::size_t piece_capacity(const Scenario& scenario) {
  const std::size_t most = detail::most_boxes(scenario);
  return most * most;
}

template <class Sink>
bool run_all(const Scenario& scenario, const Solution& solution, int broad_phase_min_uavs, Sink& sink) {
  PieceBuffer pieces(piece_capacity(scenario));
  return detail::for_each_candidate_pair(scenario, solution, broad_phase_min_uavs,
                                         [&](const PairContext& context, int a, int b, TimeSpan span) {
                                           return walk_pair(context, a, b, span, pieces.begin(), sink);
                                         });
}

// Above this many active UAVs the broad phase over all UAVs beats testing
// every pair with an active one (about 2 m n prefilter tests for m active).
constexpr std::size_t kActivePairsMaxActive = 32;

// run_all over the pairs with an active UAV; a flag missing from `active`
// counts as inactive.
template <class Sink>
bool run_active(const Scenario& scenario, const Solution& solution, int broad_phase_min_uavs,
                const std::vector<char>& active, Sink& sink) {
  PieceBuffer pieces(piece_capacity(scenario));
  const auto on = [&](std::size_t i) { return i < active.size() && active[i] != 0; };
  const auto walk = [&](const PairContext& context, int a, int b, TimeSpan span) {
    return walk_pair(context, a, b, span, pieces.begin(), sink);
  };
  const auto count = static_cast<std::size_t>(std::count_if(active.begin(), active.end(), [](char c) { return c != 0; }));
  if (count <= kActivePairsMaxActive) return detail::for_each_active_pair(scenario, solution, active, walk);
  return detail::for_each_candidate_pair_if(
      scenario, solution, broad_phase_min_uavs, [&](std::size_t a, std::size_t b) { return on(a) || on(b); }, walk);
}

// The full report over the broad phase's pairs, chunks of pairs in parallel,
// joined in pair order: element by element the sequential report.
std::vector<Conflict> parallel_report(const Scenario& scenario, const Solution& solution, std::size_t n) {
  constexpr std::size_t kPairsPerChunk = 64;
  const detail::Velocities velocities(solution, n);
  const PairContext context{scenario, solution, horizon_of(solution), velocities};
  const std::vector<detail::SpannedPair> pairs = detail::broad_phase_spanned_pairs(context);
  const std::size_t chunks = (pairs.size() + kPairsPerChunk - 1) / kPairsPerChunk;
  std::vector<std::vector<Conflict>> found(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    PieceBuffer pieces(piece_capacity(scenario));
    ReportSink sink{&found[c]};
    const std::size_t end = std::min(pairs.size(), (c + 1) * kPairsPerChunk);
    for (std::size_t k = c * kPairsPerChunk; k < end; ++k)
      walk_pair(context, pairs[k].a, pairs[k].b, pairs[k].span, pieces.begin(), sink);
  });
  std::vector<Conflict> out;
  for (const std::vector<Conflict>& part : found) out.insert(out.end(), part.begin(), part.end());
  return out;
}

}  // namespace

namespace detail {

void exact_pair_report(const Flight& a, const Flight& b, TimeSpan span, std::vector<Conflict>& out) {
  PieceBuffer pieces(a.envelope->boxes().size() * b.envelope->boxes().size());
  ReportSink sink{&out};
  walk_flights(a, b, span, pieces.begin(), sink);
}

bool exact_pair_conflicts(const Flight& a, const Flight& b, TimeSpan span) {
  PieceBuffer pieces(a.envelope->boxes().size() * b.envelope->boxes().size());
  AnySink sink;
  return walk_flights(a, b, span, pieces.begin(), sink);
}

namespace {

// The pair's span when both can meet at all (non-empty trajectories and
// envelopes, overlapping swept boxes), else an empty one.
TimeSpan meeting_span(const SweptFlight& a, const SweptFlight& b, Presence presence) {
  const Trajectory4D& ta = *a.flight.trajectory;
  const Trajectory4D& tb = *b.flight.trajectory;
  if (ta.empty() || tb.empty() || a.flight.envelope->empty() || b.flight.envelope->empty() ||
      !a.swept.overlaps(b.swept))
    return {};
  return own_pair_span(ta, tb, presence);
}

}  // namespace

bool own_pair_conflicts(const SweptFlight& a, const SweptFlight& b, Presence presence) {
  const TimeSpan span = meeting_span(a, b, presence);
  if (span.empty()) return false;
  return a.flight.index < b.flight.index ? exact_pair_conflicts(a.flight, b.flight, span)
                                         : exact_pair_conflicts(b.flight, a.flight, span);
}

void own_pair_report(const SweptFlight& a, const SweptFlight& b, Presence presence, std::vector<Conflict>& out) {
  const TimeSpan span = meeting_span(a, b, presence);
  if (span.empty()) return;
  if (a.flight.index < b.flight.index)
    exact_pair_report(a.flight, b.flight, span, out);
  else
    exact_pair_report(b.flight, a.flight, span, out);
}

}  // namespace detail

ExactDetector::ExactDetector(int broad_phase_min_uavs) : broad_phase_min_uavs_(broad_phase_min_uavs) {}

std::vector<Conflict> ExactDetector::report(const Scenario& scenario, const Solution& solution) const {
  std::vector<Conflict> out;
  const std::size_t n = detail::checked_count(scenario, solution);
  if (broad_phase_min_uavs_ >= 0 && n >= 2 && n >= static_cast<std::size_t>(broad_phase_min_uavs_))
    return parallel_report(scenario, solution, n);
  ReportSink sink{&out};
  run_all(scenario, solution, broad_phase_min_uavs_, sink);
  return out;
}

bool ExactDetector::any_conflict(const Scenario& scenario, const Solution& solution) const {
  AnySink sink;
  return run_all(scenario, solution, broad_phase_min_uavs_, sink);
}

double ExactDetector::severity(const Scenario& scenario, const Solution& solution) const {
  SeveritySink sink;
  run_all(scenario, solution, broad_phase_min_uavs_, sink);
  return sink.total;
}

std::vector<Conflict> ExactDetector::report_for(const Scenario& scenario, const Solution& solution, int i) const {
  std::vector<Conflict> out;
  ReportSink sink{&out};
  PieceBuffer pieces(piece_capacity(scenario));
  detail::for_each_candidate_partner(scenario, solution, i,
                                     [&](const PairContext& context, int a, int b, TimeSpan span) {
                                       return walk_pair(context, a, b, span, pieces.begin(), sink);
                                     });
  return out;
}

std::vector<Conflict> ExactDetector::report_active(const Scenario& scenario, const Solution& solution,
                                                   const std::vector<char>& active) const {
  std::vector<Conflict> out;
  ReportSink sink{&out};
  run_active(scenario, solution, broad_phase_min_uavs_, active, sink);
  return out;
}

bool ExactDetector::any_conflict_active(const Scenario& scenario, const Solution& solution,
                                        const std::vector<char>& active) const {
  AnySink sink;
  return run_active(scenario, solution, broad_phase_min_uavs_, active, sink);
}

double ExactDetector::severity_active(const Scenario& scenario, const Solution& solution,
                                      const std::vector<char>& active) const {
  SeveritySink sink;
  run_active(scenario, solution, broad_phase_min_uavs_, active, sink);
  return sink.total;
}

}  // namespace deconflict
