// Tests of detectors/: hand-computed conflict intervals for the exact
// detector, the sampled baseline against it, the broad phase against all
// pairs, and the catalog.
//
// Unless said otherwise both UAVs carry the quadrotor envelope
//   airframe F: c = (0, 0, 0),    h = (0.5, 0.5, 0.05)
//   arm      R: c = (0, 0, -0.2), h = (0.15, 0.15, 0.2)
// so for a relative position d = p_a − p_b of the two reference points the box
// pairs overlap strictly while, per axis, |d + c_a − c_b| < h_a + h_b:
//   F–F: H = (1, 1, 0.1),     offset z 0
//   R–R: H = (0.3, 0.3, 0.4), offset z 0
//   F–R: H = (0.65, 0.65, 0.25), offset z +0.2 (a's F over b's R)
//   R–F: H = (0.65, 0.65, 0.25), offset z −0.2
// Penetration = max over box pairs of min over axes of (H − |d + offset|).
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <iterator>
#include <cstdlib>
#include <new>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include "core/conflict.hpp"
#include "core/cost.hpp"
#include "core/error.hpp"
#include "detectors/broad_phase.hpp"
#include "detectors/catalog.hpp"
#include "detectors/exact.hpp"
#include "detectors/sampled.hpp"
#include "tests/conflict_checks.hpp"

#include <tbb/global_control.h>

// Counts heap allocations while g_count_allocations is set, to check that the
// optimizer's hot loop (severity, any_conflict on a few UAVs) never
// allocates. Replacing the global operators affects this test binary only.
namespace {
bool g_count_allocations = false;
long g_allocations = 0;
}  // namespace

// GCC 12 takes malloc/free inside replacement operators for a mismatch once
// they are inlined; they are the canonical pair here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (g_count_allocations) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace deconflict {
namespace {

using test::expect_same_conflicts;

constexpr double kTol = 1e-9;

Trajectory4D path(std::vector<Point4D> points) { return Trajectory4D(std::move(points)); }

// A scenario whose UAVs fly the given trajectories (routes = trajectory
// points, which the detectors never read) with one envelope each.
struct Case {
  Scenario scenario;
  Solution solution;
};

Case make_case(std::vector<Trajectory4D> trajectories, Presence presence = Presence::always,
               const Envelope& envelope = quadrotor_envelope()) {
  Case c;
  c.scenario.name = "test";
  c.scenario.presence = presence;
  c.scenario.workspace = {Vec3(-100, -100, -100), Vec3(100, 100, 100)};
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    UavSpec uav;
    uav.id = std::to_string(i);  // (not "U" + ...: GCC 12 -Wrestrict false positive)
    uav.start_time = trajectories[i].start_time();
    uav.eta = trajectories[i].end_time();
    for (const Point4D& q : trajectories[i].points()) uav.waypoints.push_back(q.p);
    uav.envelope = envelope;
    c.scenario.uavs.push_back(uav);
  }
  c.solution.trajectories = std::move(trajectories);
  return c;
}

void expect_conflict(const Conflict& c, int a, int b, double begin, double end, double penetration) {
  EXPECT_EQ(c.a, a);
  EXPECT_EQ(c.b, b);
  EXPECT_NEAR(c.t_begin, begin, kTol);
  EXPECT_NEAR(c.t_end, end, kTol);
  EXPECT_NEAR(c.penetration, penetration, kTol);
}

const ExactDetector kExact;
const SampledDetector kSampled(0.1);

// ---------------------------------------------------------------- exact --

TEST(ExactDetector, CrossingAtRightAngles) {
  // a: x = t, y = 5 over [0, 10].  b: x = 5, y = 2(t − 2.5) over [2.5, 7.5],
  // hovering at (5, 0) before and (5, 10) after (presence always).
  // d = (t − 5, 10 − 2t, 0).
  //   F–F: |t − 5| < 1 → (4, 6); |10 − 2t| < 1 → (4.5, 5.5); z 0 < 0.1.
  //   F–R, R–F: |.| < 0.65 → (4.35, 5.65) ∩ (4.675, 5.325); z 0.2 < 0.25.
  //   R–R: (4.7, 5.3) ∩ (4.85, 5.15).  Union: (4.5, 5.5).
  // Depth: R–R at t = 5 is min(0.3, 0.3, 0.4) = 0.3; F–F gives at most 0.1
  // (z), F–R 0.05 (z).  Penetration 0.3.
  const Case c = make_case(
      {path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{2.5, Vec3(5, 0, 1)}, {7.5, Vec3(5, 10, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.5, 5.5, 0.3);
}

TEST(ExactDetector, HeadOn) {
  // a: x = t, b: x = 10 − t, same y and z, both over [0, 10].
  // d = (2t − 10, 0, 0): F–F |2t − 10| < 1 → (4.5, 5.5); the other pairs
  // give sub-intervals of it.  Depth at t = 5: R–R min(0.3, 0.3, 0.4) = 0.3.
  const Case c =
      make_case({path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{0, Vec3(10, 5, 1)}, {10, Vec3(0, 5, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.5, 5.5, 0.3);
}

TEST(ExactDetector, ParallelTracksJustInsideHorizontalSeparation) {
  // Same motion 0.999 m apart in y: d = (0, −0.999, 0) all the time.
  // F–F: 0.999 < 1, so the whole horizon [0, 10], depth min(1, 0.001, 0.1)
  // = 0.001; every pair with the arm needs |d_y| < 0.65: none.
  const Case c = make_case(
      {path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{0, Vec3(0, 5.999, 1)}, {10, Vec3(10, 5.999, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].penetration, 0.001, 1e-9);
  EXPECT_EQ(r[0].t_begin, 0.0);
  EXPECT_EQ(r[0].t_end, 10.0);
}

TEST(ExactDetector, ParallelTracksJustOutsideHorizontalSeparation) {
  // 1.001 m apart: |d_y| = 1.001 >= 1 for every box pair.
  const Case c = make_case(
      {path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{0, Vec3(0, 6.001, 1)}, {10, Vec3(10, 6.001, 1)}})});
  EXPECT_TRUE(kExact.report(c.scenario, c.solution).empty());
  EXPECT_FALSE(kExact.any_conflict(c.scenario, c.solution));
  EXPECT_EQ(kExact.severity(c.scenario, c.solution), 0.0);
}

TEST(ExactDetector, StackedVerticallyInsideTheArmSeparation) {
  // a hovers at z = 1, b at z = 1.44 straight above it. d_z = −0.44.
  //   F–F: |−0.44| < 0.1? no.   R–R: |−0.44| < 0.4? no.
  //   a's F over b's R:  |−0.44 + 0.2| = 0.24 < 0.25 yes (x, y: 0 < 0.65).
  //   a's R over b's F:  |−0.44 − 0.2| = 0.64 no.
  // So 0.45 m = 0.05 (F half) + 0.2 (R half) + 0.2 (R below centre) is the
  // vertical separation; depth min(0.65, 0.65, 0.25 − 0.24) = 0.01.
  const Case c = make_case(
      {path({{0, Vec3(5, 5, 1)}, {10, Vec3(5, 5, 1)}}), path({{0, Vec3(5, 5, 1.44)}, {10, Vec3(5, 5, 1.44)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 0.0, 10.0, 0.01);
}

TEST(ExactDetector, StackedVerticallyOutsideTheArmSeparation) {
  // 0.46 m: |−0.46 + 0.2| = 0.26 >= 0.25, and every other pair is further.
  const Case c = make_case(
      {path({{0, Vec3(5, 5, 1)}, {10, Vec3(5, 5, 1)}}), path({{0, Vec3(5, 5, 1.46)}, {10, Vec3(5, 5, 1.46)}})});
  EXPECT_TRUE(kExact.report(c.scenario, c.solution).empty());
}

TEST(ExactDetector, BoxesThatOnlyTouchAreNoConflict) {
  // Parallel at exactly 1 m: |d_y| = 1 = H_y for F–F, not < 1.
  const Case side =
      make_case({path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{0, Vec3(0, 6, 1)}, {10, Vec3(10, 6, 1)}})});
  EXPECT_TRUE(kExact.report(side.scenario, side.solution).empty());
  EXPECT_FALSE(kExact.any_conflict(side.scenario, side.solution));
  // a flies x = t to x = 4 (t = 4) and parks; b hovers at x = 5. d_x = t − 5
  // reaches −1 at t = 4 and stays there: the airframes touch from t = 4 on,
  // never overlap.
  const Case stop =
      make_case({path({{0, Vec3(0, 5, 1)}, {4, Vec3(4, 5, 1)}}), path({{0, Vec3(5, 5, 1)}, {10, Vec3(5, 5, 1)}})});
  EXPECT_TRUE(kExact.report(stop.scenario, stop.solution).empty());
  EXPECT_FALSE(kExact.any_conflict(stop.scenario, stop.solution));
}

TEST(ExactDetector, ShortConflictTheSampledDetectorMisses) {
  // a: x = 10 + 2(t − 4.98), y = 5; b: x = 10, y = 5 + 2(t − 5.92).
  // d = (2(t − 4.98), −2(t − 5.92), 0).
  //   F–F: |d_x| < 1 → (4.48, 5.48); |d_y| < 1 → (5.42, 6.42) → (5.42, 5.48).
  //   F–R, R–F (0.65): (4.655, 5.305) ∩ (5.595, 6.245) = ∅;  R–R narrower: ∅.
  // Depth on (5.42, 5.48): min(1 − d_x, 1 + d_y, 0.1) peaks where the two
  // lines cross, 1 − 2(t − 4.98) = 1 + 2(t − 5.92) → t = 5.45, depth 0.06.
  // It lasts 0.06 s between the samples 5.4 and 5.5.
  const Case c = make_case({path({{0, Vec3(0.04, 5, 1)}, {10, Vec3(20.04, 5, 1)}}),
                            path({{0, Vec3(10, -6.84, 1)}, {10, Vec3(10, 13.16, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 5.42, 5.48, 0.06);
  EXPECT_TRUE(kSampled.report(c.scenario, c.solution).empty());
  EXPECT_FALSE(kSampled.any_conflict(c.scenario, c.solution));
  // A step that lands inside it sees it: 5.45 = 109 · 0.05.
  const SampledDetector fine(0.05);
  const std::vector<Conflict> s = fine.report(c.scenario, c.solution);
  ASSERT_EQ(s.size(), 1u);
  expect_conflict(s[0], 0, 1, 5.45, 5.45, 0.06);
}

TEST(ExactDetector, HoveringUav) {
  // b hovers at (5, 5, 1) (two points at the same place); a flies x = t.
  // d = (t − 5, 0, 0): F–F (4, 6); depth at t = 5: R–R min(0.3, 0.3, 0.4).
  const Case c =
      make_case({path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{0, Vec3(5, 5, 1)}, {10, Vec3(5, 5, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.0, 6.0, 0.3);
}

TEST(ExactDetector, PresenceAlwaysSeesAParkedUavInFlightDoesNot) {
  // a flies to (5, 5, 1), arriving at t = 5. b flies y = t − 5, x = 5 over
  // [5, 15], crossing y = 5 at t = 10.
  // always: a is parked at (5, 5, 1) after t = 5, d = (0, 10 − t, 0):
  //   F–F |10 − t| < 1 → (9, 11), depth R–R at t = 10: 0.3. (Before t = 5 b
  //   hovers at (5, 0): |d_y| = 5, no conflict.)
  // in_flight: the pair's span is [max(0, 5), min(5, 15)] = [5, 5]: empty.
  std::vector<Trajectory4D> trajectories{path({{0, Vec3(0, 5, 1)}, {5, Vec3(5, 5, 1)}}),
                                         path({{5, Vec3(5, 0, 1)}, {15, Vec3(5, 10, 1)}})};
  const Case always = make_case(trajectories, Presence::always);
  const std::vector<Conflict> r = kExact.report(always.scenario, always.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 9.0, 11.0, 0.3);
  const Case flying = make_case(trajectories, Presence::in_flight);
  EXPECT_TRUE(kExact.report(flying.scenario, flying.solution).empty());
  EXPECT_FALSE(kExact.any_conflict(flying.scenario, flying.solution));
  EXPECT_TRUE(kSampled.report(flying.scenario, flying.solution).empty());
}

TEST(ExactDetector, InFlightChecksOnlyWhileBothFly) {
  // a: x = t over [0, 10]; b hovers at (5, 5, 1) over [4.5, 20] under
  // in_flight: span [4.5, 10]; d_x = t − 5 gives (4, 6) ∩ [4.5, 10] = [4.5, 6).
  // Depth R–R at t = 5: 0.3.
  const Case c =
      make_case({path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{4.5, Vec3(5, 5, 1)}, {20, Vec3(5, 5, 1)}})},
                Presence::in_flight);
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.5, 6.0, 0.3);
}

TEST(ExactDetector, OverlapContinuingAcrossABreakpointIsOneInterval) {
  // a: x = t up to (5, 5, 1) at t = 5, then 2 m/s to (10, 5, 1) at t = 7.5.
  // b hovers at (5, 5, 1). d_x = t − 5 on [0, 5], 2(t − 5) on [5, 7.5]:
  // F–F (4, 5] then [5, 5.5): one interval (4, 5.5), not two.
  // Depth at t = 5 (d = 0): R–R 0.3.
  const Case c = make_case({path({{0, Vec3(0, 5, 1)}, {5, Vec3(5, 5, 1)}, {7.5, Vec3(10, 5, 1)}}),
                            path({{0, Vec3(5, 5, 1)}, {10, Vec3(5, 5, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.0, 5.5, 0.3);
}

TEST(ExactDetector, TwoPassesAreTwoIntervalsInTimeOrder) {
  // a: x = t to (10, 5, 1) at t = 10, back to (0, 5, 1) at t = 20; b hovers at
  // x = 5: d_x = t − 5, then 15 − t: F–F (4, 6) and (14, 16).
  const Case c = make_case({path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}, {20, Vec3(0, 5, 1)}}),
                            path({{0, Vec3(5, 5, 1)}, {20, Vec3(5, 5, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 2u);
  expect_conflict(r[0], 0, 1, 4.0, 6.0, 0.3);
  expect_conflict(r[1], 0, 1, 14.0, 16.0, 0.3);
  // severity = Σ penetration · (1 + duration) = 0.3·3 + 0.3·3 = 1.8.
  EXPECT_NEAR(kExact.severity(c.scenario, c.solution), 1.8, 1e-9);
}

TEST(ExactDetector, TurningBackAtABreakpointStaysOneInterval) {
  // One box each: a tall thin one (h = (0.1, 0.1, 1)) and a flat wide one
  // (h = (1, 1, 0.1)), both centred: H = (1.1, 1.1, 1.1). a climbs z = t to
  // z = 2 at t = 2 and comes back down, z = 4 − t; b hovers at z = 1.5.
  // d_z = t − 1.5 on [0, 2]: |.| < 1.1 → (0.4, 2];
  // d_z = 2.5 − t on [2, 4]: → [2, 3.6). One interval (0.4, 3.6).
  // Depth min(1.1, 1.1, 1.1 − |d_z|): 1.1 where d_z = 0 (t = 1.5, 2.5).
  const Envelope tall({Box{Vec3(0, 0, 0), Vec3(0.1, 0.1, 1.0)}});
  const Envelope flat({Box{Vec3(0, 0, 0), Vec3(1.0, 1.0, 0.1)}});
  Case c = make_case({path({{0, Vec3(5, 5, 0)}, {2, Vec3(5, 5, 2)}, {4, Vec3(5, 5, 0)}}),
                      path({{0, Vec3(5, 5, 1.5)}, {4, Vec3(5, 5, 1.5)}})});
  c.scenario.uavs[0].envelope = tall;
  c.scenario.uavs[1].envelope = flat;
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 0.4, 3.6, 1.1);
}

TEST(ExactDetector, PenetrationIsTheExactMaximumNotASample) {
  // Cubes of half size 0.5: H = (1, 1, 1). a hovers at (0, 0, 1); b flies
  // (3 − t, 2t − 8, 1) over [0, 8], so d = a − b = (t − 3, 8 − 2t, 0).
  //   |t − 3| < 1 → (2, 4);  |8 − 2t| < 1 → (3.5, 4.5);  overlap (3.5, 4).
  // Depth min(1 − (t − 3), 1 − (8 − 2t), 1) = min(4 − t, 2t − 7): the lines
  // cross at t = 11/3, depth 1/3. (The midpoint 3.75 would give only 0.25.)
  const Envelope cube({Box{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5)}});
  const Case c =
      make_case({path({{0, Vec3(0, 0, 1)}, {8, Vec3(0, 0, 1)}}), path({{0, Vec3(3, -8, 1)}, {8, Vec3(-5, 8, 1)}})},
                Presence::always, cube);
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 3.5, 4.0, 1.0 / 3.0);
}

TEST(ExactDetector, PresenceAlwaysHoversBeforeTheStart) {
  // b starts at t = 8 from (5, 5, 1) and leaves along +y at 1 m/s; before it
  // hovers there. a flies x = t over [0, 10]. d = (t − 5, 0, 0) until t = 8:
  // F–F (4, 6), depth 0.3; after t = 8 b is far in y only from t = 9.
  const Case c =
      make_case({path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{8, Vec3(5, 5, 1)}, {18, Vec3(5, 15, 1)}})});
  const std::vector<Conflict> r = kExact.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.0, 6.0, 0.3);
}

// ---------------------------------------------------------- sampled --

TEST(SampledDetector, ReportsSampleTimesOfTheRun) {
  // The right-angle crossing overlaps on (4.5, 5.5): samples 4.6 … 5.4
  // (4.5 and 5.5 touch only). At t = 5 the R–R depth is 0.3.
  const Case c = make_case(
      {path({{0, Vec3(0, 5, 1)}, {10, Vec3(10, 5, 1)}}), path({{2.5, Vec3(5, 0, 1)}, {7.5, Vec3(5, 10, 1)}})});
  const std::vector<Conflict> r = kSampled.report(c.scenario, c.solution);
  ASSERT_EQ(r.size(), 1u);
  expect_conflict(r[0], 0, 1, 4.6, 5.4, 0.3);
  // severity = 0.3 · (1 + 0.8) = 0.54
  EXPECT_NEAR(kSampled.severity(c.scenario, c.solution), 0.54, 1e-9);
}

TEST(SampledDetector, RejectsANonPositiveStep) {
  EXPECT_THROW(SampledDetector(0.0), std::invalid_argument);
  EXPECT_THROW(SampledDetector(-1.0), std::invalid_argument);
}

// ------------------------------------------------- random comparisons --

// Generated-like inputs: routes across a square with an intermediate
// waypoint, random speeds and start times, nominal timing, every fourth UAV
// with a single-box envelope and every fifth with a hover at its waypoint.
Case random_case(unsigned seed, int n, double size, Presence presence) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(0.0, size);
  std::uniform_real_distribution<double> height(1.0, 1.6);
  std::uniform_real_distribution<double> speed(0.5, 2.0);
  std::uniform_real_distribution<double> start(0.0, 0.3 * size);
  std::uniform_real_distribution<double> pause(0.5, 3.0);
  const Envelope single({Box{Vec3(0, 0, -0.1), Vec3(0.4, 0.4, 0.25)}});
  std::vector<Trajectory4D> trajectories;
  std::vector<Envelope> envelopes;
  for (int i = 0; i < n; ++i) {
    const Vec3 from(coord(rng), coord(rng), height(rng));
    const Vec3 to(coord(rng), coord(rng), height(rng));
    const Vec3 via = 0.5 * (from + to) + Vec3(0.2 * (coord(rng) - 0.5 * size), 0.2 * (coord(rng) - 0.5 * size), 0);
    const double v = speed(rng);
    double t = start(rng);
    Trajectory4D traj;
    traj.push_back(t, from);
    t += (via - from).norm() / v;
    traj.push_back(t, via);
    if (i % 5 == 0) {
      t += pause(rng);
      traj.push_back(t, via);
    }
    t += (to - via).norm() / v;
    traj.push_back(t, to);
    trajectories.push_back(traj);
    envelopes.push_back(i % 4 == 0 ? single : quadrotor_envelope());
  }
  Case c = make_case(std::move(trajectories), presence);
  for (int i = 0; i < n; ++i)
    c.scenario.uavs[static_cast<std::size_t>(i)].envelope = envelopes[static_cast<std::size_t>(i)];
  return c;
}

bool contained(double t, int a, int b, const std::vector<Conflict>& exact) {
  return std::any_of(exact.begin(), exact.end(), [&](const Conflict& c) {
    return c.a == a && c.b == b && c.t_begin - kTol < t && t < c.t_end + kTol;
  });
}

TEST(Detectors, SampledAgreesWithExactWhereSamplingCanSee) {
  const double step = 0.1;
  const SampledDetector sampled(step);
  int long_conflicts = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    for (const Presence presence : {Presence::always, Presence::in_flight}) {
      const Case c = random_case(seed, 12, 20.0, presence);
      const std::vector<Conflict> exact = kExact.report(c.scenario, c.solution);
      const std::vector<Conflict> seen = sampled.report(c.scenario, c.solution);
      // Every sampled conflict is real: its samples lie in exact intervals,
      // no deeper than the exact maximum.
      for (const Conflict& s : seen) {
        EXPECT_TRUE(contained(s.t_begin, s.a, s.b, exact)) << "seed " << seed;
        EXPECT_TRUE(contained(s.t_end, s.a, s.b, exact)) << "seed " << seed;
        double deepest = 0.0;
        for (const Conflict& e : exact)
          if (e.a == s.a && e.b == s.b) deepest = std::max(deepest, e.penetration);
        EXPECT_LE(s.penetration, deepest + kTol);
      }
      // Every conflict lasting three steps or more is seen, within a step of
      // its ends.
      for (const Conflict& e : exact) {
        if (e.duration() < 3 * step) continue;
        ++long_conflicts;
        const bool found = std::any_of(seen.begin(), seen.end(), [&](const Conflict& s) {
          return s.a == e.a && s.b == e.b && s.t_begin <= e.t_begin + step + kTol && s.t_end >= e.t_end - step - kTol;
        });
        EXPECT_TRUE(found) << "seed " << seed << " pair " << e.a << "," << e.b << " at " << e.t_begin;
      }
    }
  }
  EXPECT_GT(long_conflicts, 20);  // the inputs do exercise the comparison
}

TEST(Detectors, AnyConflictSeverityAndReportAgree) {
  int with = 0;
  int without = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    for (const Presence presence : {Presence::always, Presence::in_flight}) {
      // Few UAVs in a large square: about half the cases have no conflict.
      const Case c = random_case(seed, 4, 40.0, presence);
      for (const Detector* d : {static_cast<const Detector*>(&kExact), static_cast<const Detector*>(&kSampled)}) {
        const std::vector<Conflict> r = d->report(c.scenario, c.solution);
        EXPECT_EQ(d->any_conflict(c.scenario, c.solution), !r.empty()) << d->name() << " seed " << seed;
        const double severity = d->severity(c.scenario, c.solution);
        EXPECT_DOUBLE_EQ(severity, conflict_severity(r)) << d->name() << " seed " << seed;
        EXPECT_EQ(severity > 0.0, !r.empty());
        (r.empty() ? without : with) += 1;
      }
    }
  }
  EXPECT_GT(with, 20);
  EXPECT_GT(without, 20);
}

TEST(Detectors, ReportIsSortedAndReportForFiltersIt) {
  const Case c = random_case(7, 30, 20.0, Presence::always);
  for (const Detector* d : {static_cast<const Detector*>(&kExact), static_cast<const Detector*>(&kSampled)}) {
    const std::vector<Conflict> r = d->report(c.scenario, c.solution);
    ASSERT_GT(r.size(), 5u);
    for (std::size_t k = 0; k < r.size(); ++k) {
      EXPECT_LT(r[k].a, r[k].b);
      EXPECT_LT(r[k].t_begin, r[k].t_end + kTol);
      EXPECT_GT(r[k].penetration, 0.0);
      if (k > 0) {
        const auto key = [](const Conflict& x) { return std::make_tuple(x.a, x.b, x.t_begin); };
        EXPECT_LT(key(r[k - 1]), key(r[k]));
        // Maximal intervals (runs) of one pair never overlap.
        if (r[k - 1].a == r[k].a && r[k - 1].b == r[k].b) {
          EXPECT_LE(r[k - 1].t_end, r[k].t_begin);
        }
      }
    }
    for (int i = 0; i < c.scenario.size(); ++i) {
      std::vector<Conflict> expected;
      for (const Conflict& x : r)
        if (x.a == i || x.b == i) expected.push_back(x);
      SCOPED_TRACE(d->name() + " uav " + std::to_string(i));
      expect_same_conflicts(d->report_for(c.scenario, c.solution, i), expected);
    }
  }
}

TEST(BroadPhase, OneThreadAndTwoGiveTheSameCandidatesAndReport) {
  // The slices and the report's chunks of pairs run in parallel; what each
  // worker finds is joined in a fixed order.
  const Case c = random_case(4, 400, 120.0, Presence::always);
  const ExactDetector grid(0);
  std::vector<std::pair<int, int>> pairs_one;
  std::vector<Conflict> report_one;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    pairs_one = broad_phase_pairs(c.scenario, c.solution);
    report_one = grid.report(c.scenario, c.solution);
  }
  const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  EXPECT_EQ(broad_phase_pairs(c.scenario, c.solution), pairs_one);
  EXPECT_GT(pairs_one.size(), 4u * 64u);  // several chunks of 64 pairs for the report
  EXPECT_FALSE(report_one.empty());
  expect_same_conflicts(grid.report(c.scenario, c.solution), report_one);
}

TEST(BroadPhase, GivesTheSameConflictsAsAllPairs) {
  const ExactDetector all_pairs(INT_MAX);
  const ExactDetector grid(0);
  for (const Presence presence : {Presence::always, Presence::in_flight}) {
    for (unsigned seed = 1; seed <= 2; ++seed) {
      // 320 UAVs over 120 m: a few hundred conflicting pairs.
      const Case c = random_case(seed, 320, 120.0, presence);
      const std::vector<Conflict> expected = all_pairs.report(c.scenario, c.solution);
      EXPECT_GT(expected.size(), 50u);
      expect_same_conflicts(grid.report(c.scenario, c.solution), expected);
      EXPECT_EQ(grid.severity(c.scenario, c.solution), all_pairs.severity(c.scenario, c.solution));
      EXPECT_EQ(grid.any_conflict(c.scenario, c.solution), !expected.empty());

      // The candidates hold every conflicting pair and far fewer than all.
      BroadPhaseStats stats;
      const std::vector<std::pair<int, int>> pairs = broad_phase_pairs(c.scenario, c.solution, &stats);
      const std::set<std::pair<int, int>> candidates(pairs.begin(), pairs.end());
      EXPECT_EQ(candidates.size(), pairs.size());
      EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
      for (const Conflict& x : expected) EXPECT_EQ(candidates.count({x.a, x.b}), 1u);
      EXPECT_LT(pairs.size(), 320u * 319u / 2u / 5u);

      // The sampled detector takes its pairs from the same broad phase (once:
      // sampling every pair of 320 UAVs is slow).
      if (seed == 1 && presence == Presence::in_flight) {
        const SampledDetector sampled_all(0.1, INT_MAX);
        const SampledDetector sampled_grid(0.1, 0);
        expect_same_conflicts(sampled_grid.report(c.scenario, c.solution), sampled_all.report(c.scenario, c.solution));
      }
    }
  }
}

TEST(BroadPhase, MalformedInputsGiveTheSameConflictsAsAllPairs) {
  // What an optimizer may hand over mid-search: times that go back, a
  // single point, an empty trajectory, an empty envelope, a missing
  // trajectory. Nothing may crash, and the grid must still miss nothing.
  for (const Presence presence : {Presence::always, Presence::in_flight}) {
    Case c = random_case(5, 90, 40.0, presence);
    std::vector<Point4D>& back = c.solution.trajectories[3].points();
    std::swap(back[1].t, back[2].t);
    c.solution.trajectories[7] = path({{4.0, c.solution.trajectories[7].start()}});
    c.solution.trajectories[9] = Trajectory4D();
    c.scenario.uavs[11].envelope = Envelope();
    c.solution.trajectories.pop_back();
    const std::vector<Conflict> expected = ExactDetector(INT_MAX).report(c.scenario, c.solution);
    EXPECT_GT(expected.size(), 10u);
    expect_same_conflicts(ExactDetector(0).report(c.scenario, c.solution), expected);
    for (const Conflict& x : expected) {
      EXPECT_NE(x.a, 9);
      EXPECT_NE(x.b, 9);
      EXPECT_NE(x.a, 11);
      EXPECT_NE(x.b, 11);
      EXPECT_LT(x.b, 89);
    }
    const auto involving = [&](int i) {
      return std::count_if(expected.begin(), expected.end(), [i](const Conflict& x) { return x.a == i || x.b == i; });
    };
    EXPECT_GT(involving(3), 0);  // the inputs do exercise the broken times
    // A single point exists at one instant only when in flight, always when
    // presence is always (it waits there).
    if (presence == Presence::always) {
      EXPECT_GT(involving(7), 0);
    } else {
      EXPECT_EQ(involving(7), 0);
    }
  }
}

// The paper's traffic on a large square: every UAV crosses from one side
// to another at its own speed, all starting at once, waiting at its start
// and goal on the sides (dense rows of still boxes along them) under
// Presence::always. UAV 0 has an envelope far wider than a cell of the
// broad phase.
Case crossing_case(unsigned seed, int n, double size) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(0.0, size);
  std::uniform_real_distribution<double> height(0.5, 2.5);
  std::uniform_real_distribution<double> speed(0.5, 1.5);
  std::uniform_int_distribution<int> side(0, 3);
  const auto on_side = [&](int s) {
    const double f = along(rng);
    const Vec3 points[4] = {{f, 0.0, 0.0}, {size, f, 0.0}, {f, size, 0.0}, {0.0, f, 0.0}};
    Vec3 p = points[s];
    p.z() = height(rng);
    return p;
  };
  std::vector<Trajectory4D> trajectories;
  for (int i = 0; i < n; ++i) {
    const int from_side = side(rng);
    const Vec3 from = on_side(from_side);
    const Vec3 to = on_side((from_side + 1 + side(rng) % 3) % 4);
    Trajectory4D traj;
    traj.push_back(0.0, from);
    traj.push_back((to - from).norm() / speed(rng), to);
    trajectories.push_back(traj);
  }
  Case c = make_case(std::move(trajectories), Presence::always);
  c.scenario.uavs[0].envelope = Envelope({Box{Vec3::Zero(), Vec3(0.06 * size, 0.06 * size, 0.5)}});
  return c;
}

TEST(BroadPhase, LargeCrossingTrafficGivesTheSameConflictsAsAllPairsOnASample) {
  // 8,000 UAVs, as dense as the paper's 100,000-UAV scenario: the broad
  // phase's report, restricted to the pairs of a sample of UAVs, pair for
  // pair and interval for interval what testing those UAVs against every
  // other gives.
  const int n = 8000;
  const Case c = crossing_case(21, n, 8000.0);
  const std::vector<Conflict> report = ExactDetector().report(c.scenario, c.solution);
  EXPECT_GT(report.size(), 2000u);
  std::vector<int> sample = {0};
  for (int i = 1; i < n; i += 23) sample.push_back(i);
  std::size_t compared = 0;
  for (const int i : sample) {
    std::vector<Conflict> mine;
    std::copy_if(report.begin(), report.end(), std::back_inserter(mine),
                 [i](const Conflict& x) { return x.a == i || x.b == i; });
    std::vector<Conflict> expected = ExactDetector(INT_MAX).report_for(c.scenario, c.solution, i);
    std::sort(expected.begin(), expected.end(), [](const Conflict& x, const Conflict& y) {
      return std::tie(x.a, x.b, x.t_begin) < std::tie(y.a, y.b, y.t_begin);
    });
    expect_same_conflicts(mine, expected);
    compared += expected.size();
  }
  EXPECT_GT(compared, 200u);  // the sample meets the wide UAV and the rows at the sides
}

TEST(BroadPhase, DefaultThresholdSwitchesItOn) {
  // Above the default threshold ExactDetector() must still equal all pairs.
  const Case c = random_case(3, kDefaultBroadPhaseMinUavs + 20, 50.0, Presence::always);
  expect_same_conflicts(ExactDetector().report(c.scenario, c.solution),
                      ExactDetector(INT_MAX).report(c.scenario, c.solution));
}

TEST(Detectors, HotLoopDoesNotAllocateForFewUavs) {
  // The paper's size: 5 UAVs, two segments each, some in conflict.
  const Case c = random_case(11, 5, 10.0, Presence::always);
  ASSERT_FALSE(kExact.report(c.scenario, c.solution).empty());
  g_allocations = 0;
  g_count_allocations = true;
  const double severity = kExact.severity(c.scenario, c.solution);
  const bool any = kExact.any_conflict(c.scenario, c.solution);
  g_count_allocations = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_GT(severity, 0.0);
  EXPECT_TRUE(any);
  // The count does see allocations: the report is a vector.
  g_count_allocations = true;
  const std::vector<Conflict> report = kExact.report(c.scenario, c.solution);
  g_count_allocations = false;
  EXPECT_GT(g_allocations, 0);
}

// ------------------------------------------------------ base & catalog --

// Returns a fixed report, to test the Detector defaults.
class FixedDetector final : public Detector {
 public:
  explicit FixedDetector(std::vector<Conflict> conflicts) : conflicts_(std::move(conflicts)) {}
  std::string name() const override { return "fixed"; }
  std::vector<Conflict> report(const Scenario&, const Solution&) const override { return conflicts_; }
  bool any_conflict(const Scenario&, const Solution&) const override { return !conflicts_.empty(); }

 private:
  std::vector<Conflict> conflicts_;
};

TEST(Detector, DefaultsDeriveFromTheReport) {
  const FixedDetector d({{0, 1, 1.0, 2.0, 0.5}, {0, 2, 0.0, 4.0, 0.25}, {1, 2, 3.0, 3.5, 0.1}});
  const Scenario scenario;
  const Solution solution;
  // conflict_severity: 0.5·2 + 0.25·5 + 0.1·1.5 = 1 + 1.25 + 0.15 = 2.4
  EXPECT_NEAR(d.severity(scenario, solution), 2.4, 1e-12);
  const std::vector<Conflict> of2 = d.report_for(scenario, solution, 2);
  ASSERT_EQ(of2.size(), 2u);
  EXPECT_EQ(of2[0].a, 0);
  EXPECT_EQ(of2[1].a, 1);
  EXPECT_TRUE(d.report_for(scenario, solution, 3).empty());
}

TEST(DetectorCatalog, ListsBothWithTheirParameters) {
  const std::vector<ComponentInfo> catalog = detector_catalog();
  ASSERT_EQ(catalog.size(), 2u);
  EXPECT_EQ(catalog[0].name, "exact");
  EXPECT_EQ(catalog[1].name, "sampled");
  ASSERT_EQ(catalog[0].params.size(), 1u);
  EXPECT_EQ(catalog[0].params[0].name, "broad_phase_min_uavs");
  EXPECT_TRUE(catalog[0].params[0].integer);
  EXPECT_EQ(catalog[0].params[0].default_value, static_cast<double>(kDefaultBroadPhaseMinUavs));
  ASSERT_EQ(catalog[1].params.size(), 1u);
  EXPECT_EQ(catalog[1].params[0].name, "step");
  EXPECT_EQ(catalog[1].params[0].default_value, 0.1);
  EXPECT_EQ(catalog[1].params[0].min, 1e-4);
  EXPECT_EQ(catalog[1].params[0].max, 10.0);
  for (const ComponentInfo& info : catalog) EXPECT_FALSE(info.doc.empty());
}

ParamValues detector_params(const std::string& name, const std::map<std::string, double>& values) {
  return params_of(detector_catalog(), "detector", name, values);
}

TEST(DetectorCatalog, MakesDetectorsWithTheirParameters) {
  EXPECT_EQ(make_detector("exact", {})->name(), "exact");
  const std::unique_ptr<Detector> coarse = make_detector("sampled", detector_params("sampled", {{"step", 0.5}}));
  ASSERT_EQ(coarse->name(), "sampled");
  EXPECT_EQ(dynamic_cast<const SampledDetector&>(*coarse).step(), 0.5);
  EXPECT_EQ(dynamic_cast<const SampledDetector&>(*make_detector("sampled", {})).step(), 0.1);
  const std::unique_ptr<Detector> grid =
      make_detector("exact", detector_params("exact", {{"broad_phase_min_uavs", 7}}));
  EXPECT_EQ(dynamic_cast<const ExactDetector&>(*grid).broad_phase_min_uavs(), 7);
  EXPECT_EQ(dynamic_cast<const ExactDetector&>(*make_detector("exact", {})).broad_phase_min_uavs(),
            kDefaultBroadPhaseMinUavs);
}

TEST(DetectorCatalog, RefusesUnknownNamesAndBadParameters) {
  try {
    make_detector("fuzzy", {});
    FAIL() << "unknown name accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fuzzy"), std::string::npos);
    EXPECT_NE(what.find("exact"), std::string::npos);
    EXPECT_NE(what.find("sampled"), std::string::npos);
  }
  // make_detector checks values against its own specs even when the caller
  // built them against looser ones (or another component's).
  const std::vector<ParamSpec> loose{{"step", 0.1, -100.0, 100.0, "", false},
                                     {"broad_phase_min_uavs", 1.0, -100.0, 100.0, "", false}};
  EXPECT_THROW(make_detector("sampled", ParamValues(loose, {{"step", 0.0}})), InputError);
  EXPECT_THROW(make_detector("sampled", ParamValues(loose, {{"step", 11.0}})), InputError);
  EXPECT_THROW(make_detector("exact", ParamValues(loose, {{"broad_phase_min_uavs", 2.5}})), InputError);
  EXPECT_THROW(make_detector("exact", ParamValues(loose, {{"broad_phase_min_uavs", -1}})), InputError);
  EXPECT_THROW(make_detector("exact", ParamValues(loose, {{"step", 0.2}})), InputError);
  EXPECT_NO_THROW(make_detector("sampled", ParamValues(loose, {{"step", 1e-4}})));
}

}  // namespace
}  // namespace deconflict
