// Tests of detectors/separation.hpp: margins by hand for the quadrotor
// envelope, their sign against the exact detector, and the series' pairs
// against all pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "detectors/exact.hpp"
#include "detectors/separation.hpp"
#include "generators/families.hpp"

namespace deconflict {
namespace {

Trajectory4D line(double t0, const Vec3& a, double t1, const Vec3& b) {
  Trajectory4D t;
  t.push_back(t0, a);
  t.push_back(t1, b);
  return t;
}

Scenario scenario_of(const Solution& plan, Presence presence = Presence::always) {
  Scenario s;
  s.name = "test";
  s.presence = presence;
  s.workspace = {Vec3(-100, -100, -100), Vec3(100, 100, 100)};
  for (std::size_t i = 0; i < plan.trajectories.size(); ++i) {
    UavSpec u;
    u.id = std::to_string(i);
    u.start_time = plan.trajectories[i].start_time();
    u.eta = plan.trajectories[i].end_time();
    for (const Point4D& q : plan.trajectories[i].points()) u.waypoints.push_back(q.p);
    u.envelope = quadrotor_envelope();
    s.uavs.push_back(u);
  }
  return s;
}

TEST(EnvelopeMargin, SideBySideIsTheHorizontalGap) {
  const Envelope q = quadrotor_envelope();
  // Airframes 1 m wide: 3 m apart in x leaves 2 m; the arms are farther apart.
  EXPECT_NEAR(envelope_margin(Vec3(0, 0, 0), q, Vec3(3, 0, 0), q), 2.0, 1e-12);
  // Stacked 0.3 m apart: a's airframe and b's arm are 0.1 m apart in z against H_z = 0.25, and x, y
  // coincide (H = 0.65), so that pair overlaps by 0.15 m; the airframe pair is clear by 0.2 m in z.
  EXPECT_NEAR(envelope_margin(Vec3(0, 0, 0), q, Vec3(0, 0, 0.3), q), -0.15, 1e-12);
}

TEST(EnvelopeMargin, OverlapIsMinusThePenetrationTheDetectorReports) {
  // Two hovering UAVs 0.4 m apart in x: one conflict over the whole horizon.
  Solution plan;
  plan.trajectories = {line(0, Vec3(0, 0, 5), 10, Vec3(0, 0, 5)), line(0, Vec3(0.4, 0.1, 5), 10, Vec3(0.4, 0.1, 5))};
  const Scenario s = scenario_of(plan);
  const auto conflicts = ExactDetector().report(s, plan);
  ASSERT_EQ(conflicts.size(), 1u);
  const double m = envelope_margin(Vec3(0, 0, 5), s.uavs[0].envelope, Vec3(0.4, 0.1, 5), s.uavs[1].envelope);
  EXPECT_NEAR(m, -conflicts[0].penetration, 1e-12);
}

TEST(MarginSeries, NegativeInsideEveryConflictAndNotOutside) {
  const Scenario s = generate_scenario("random", family_options("random", {{"uavs", 8}, {"seed", 3}}), 0);
  const Solution plan = nominal_plan(s);
  const auto conflicts = ExactDetector().report(s, plan);
  ASSERT_FALSE(conflicts.empty());
  std::vector<std::pair<double, double>> spans;
  for (const Conflict& c : conflicts) spans.emplace_back(c.t_begin, c.t_end);
  const auto times = margin_sample_times(plan, 400, spans);
  const MarginSeries m = margin_series(s, plan, times, 2.0, 1000);
  ASSERT_EQ(m.worst.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    bool inside = false;
    for (const Conflict& c : conflicts) inside = inside || (times[k] > c.t_begin && times[k] < c.t_end);
    if (inside) EXPECT_LT(m.worst[k], 0.0) << "t = " << times[k];
    else EXPECT_GE(m.worst[k], -1e-9) << "t = " << times[k];
  }
  // Every conflicting pair comes within reach, and its own series dips
  // below zero at its conflict's middle.
  for (const Conflict& c : conflicts) {
    const auto it = std::find_if(m.closest.begin(), m.closest.end(),
                                 [&](const PairMargins& p) { return p.a == c.a && p.b == c.b; });
    ASSERT_NE(it, m.closest.end());
    const auto mid = std::lower_bound(times.begin(), times.end(), 0.5 * (c.t_begin + c.t_end)) - times.begin();
    EXPECT_LT(it->margin[static_cast<std::size_t>(mid)], 0.0);
  }
}

TEST(MarginSeries, WorstIsTheLeastOverAllPairsWithinReach) {
  const Scenario s = generate_scenario("random", family_options("random", {{"uavs", 12}, {"seed", 5}}), 1);
  const Solution plan = nominal_plan(s);
  const auto times = margin_sample_times(plan, 50, {});
  const double reach = 1.5;
  const MarginSeries m = margin_series(s, plan, times, reach, 3);
  EXPECT_LE(m.closest.size(), 3u);
  for (std::size_t k = 0; k < times.size(); ++k) {
    double least = reach;
    for (int a = 0; a < s.size(); ++a)
      for (int b = a + 1; b < s.size(); ++b)
        least = std::min(least, envelope_margin(plan.trajectories[a].position_at(times[k]), s.uavs[a].envelope,
                                                plan.trajectories[b].position_at(times[k]), s.uavs[b].envelope));
    EXPECT_NEAR(m.worst[k], least, 1e-12) << "t = " << times[k];
  }
  for (std::size_t p = 1; p < m.closest.size(); ++p) EXPECT_LE(m.closest[p - 1].least, m.closest[p].least);
}

TEST(MarginSeries, AnAbsentUavHasNoMargin) {
  Solution plan;
  plan.trajectories = {line(0, Vec3(0, 0, 5), 10, Vec3(5, 0, 5)), line(5, Vec3(0, 0.2, 5), 10, Vec3(5, 0.2, 5))};
  const Scenario s = scenario_of(plan, Presence::in_flight);
  const MarginSeries m = margin_series(s, plan, {1.0, 7.0}, 5.0, 10);
  ASSERT_EQ(m.closest.size(), 1u);
  EXPECT_TRUE(std::isnan(m.closest[0].margin[0]));
  EXPECT_FALSE(std::isnan(m.closest[0].margin[1]));
  EXPECT_EQ(m.worst_a[0], -1);
  EXPECT_EQ(m.worst[0], 5.0);
}

}  // namespace
}  // namespace deconflict
