#include "detectors/plan_index.hpp"

#include "detectors/exact.hpp"
#include "detectors/exact_pair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace deconflict {

namespace {

using detail::Aabb;

std::vector<Vec3> velocities_of(const Trajectory4D& traj) {
  std::vector<Vec3> out;
  const std::vector<Point4D>& p = traj.points();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) out.push_back(detail::segment_velocity(p[j], p[j + 1]));
  return out;
}

// PlanIndex::judged_whole().
constexpr std::size_t kWholeReportFrom = 1000;
constexpr std::size_t kWholeReportShare = 8;

bool in(const std::vector<int>& sorted_uavs, int uav) {
  return std::binary_search(sorted_uavs.begin(), sorted_uavs.end(), uav);
}

bool report_order(const Conflict& x, const Conflict& y) {
  return std::tie(x.a, x.b, x.t_begin) < std::tie(y.a, y.b, y.t_begin);
}

void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

void erase_entry(std::vector<std::pair<double, int>>& list, double t, int uav) {
  const auto it = std::lower_bound(list.begin(), list.end(), std::make_pair(t, uav));
  if (it != list.end() && *it == std::make_pair(t, uav)) list.erase(it);
}

void insert_entry(std::vector<std::pair<double, int>>& list, double t, int uav) {
  const auto entry = std::make_pair(t, uav);
  list.insert(std::lower_bound(list.begin(), list.end(), entry), entry);
}

std::uint64_t cell_key(long long ix, long long iy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
         static_cast<std::uint64_t>(static_cast<std::uint32_t>(iy));
}

}  // namespace

template <class F>
void PlanIndex::StandGrid::for_each_cell(const Aabb& box, F&& f) const {
  const auto index = [&](double v) { return static_cast<long long>(std::floor(v / cell_)); };
  for (long long ix = index(box.lo.x()); ix <= index(box.hi.x()); ++ix)
    for (long long iy = index(box.lo.y()); iy <= index(box.hi.y()); ++iy) f(cell_key(ix, iy));
}

void PlanIndex::StandGrid::insert(int uav, const Aabb& box) {
  for_each_cell(box, [&](std::uint64_t key) { cells_[key].push_back(uav); });
}

void PlanIndex::StandGrid::erase(int uav, const Aabb& box) {
  for_each_cell(box, [&](std::uint64_t key) {
    std::vector<int>& cell = cells_[key];
    cell.erase(std::remove(cell.begin(), cell.end(), uav), cell.end());
  });
}

void PlanIndex::StandGrid::near(const Aabb& box, std::vector<int>& out) const {
  for_each_cell(box, [&](std::uint64_t key) {
    const auto it = cells_.find(key);
    if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
  });
}

PlanIndex::PlanIndex(const Scenario& scenario, Solution plan)
    : PlanIndex(scenario, plan, ExactDetector().report(scenario, plan)) {}

PlanIndex::PlanIndex(const Scenario& scenario, Solution plan, std::vector<Conflict> conflicts)
    : scenario_(&scenario), plan_(std::move(plan)), near_(scenario, plan_, 0.0) {
  const std::size_t n = scenario.uavs.size();
  if (plan_.trajectories.size() != n) throw std::invalid_argument("PlanIndex: one trajectory per UAV is needed");
  set_conflicts(std::move(conflicts));
  velocity_.resize(n);
  swept_.resize(n);
  double widest = 1e-3;
  for (const UavSpec& u : scenario.uavs)
    if (!u.envelope.empty()) widest = std::max(widest, 2.0 * u.envelope.bounds().half_size.head<2>().maxCoeff());
  start_grid_ = StandGrid(widest);
  goal_grid_ = StandGrid(widest);
  for (std::size_t i = 0; i < n; ++i) {
    velocity_[i] = velocities_of(plan_.trajectories[i]);
    index_uav(static_cast<int>(i), false);
  }
  std::sort(starts_.begin(), starts_.end());
  std::sort(ends_.begin(), ends_.end());
  horizon_ = horizon_of(plan_);
  if (scenario.presence != Presence::always) return;
  for (std::size_t i = 0; i < n; ++i)
    for (const bool goal : {false, true})
      for (const int j : standing_partners(static_cast<int>(i), goal))
        if (j > static_cast<int>(i)) (goal ? goal_clashes_ : start_clashes_).emplace_back(static_cast<int>(i), j);
  std::sort(start_clashes_.begin(), start_clashes_.end());
  std::sort(goal_clashes_.begin(), goal_clashes_.end());
}

PlanIndex::Flying PlanIndex::flying(int uav) const {
  const auto u = static_cast<std::size_t>(uav);
  return Flying{&plan_.trajectories[u], velocity_[u].data(), swept_[u]};
}

Aabb PlanIndex::stand_box(int uav, const Vec3& at) const {
  const Box& b = scenario_->uavs[static_cast<std::size_t>(uav)].envelope.bounds();
  const Vec3 slack = Vec3::Constant(detail::kPrefilterSlack);
  return Aabb{at + b.lo() - slack, at + b.hi() + slack};
}

std::vector<int> PlanIndex::standing_partners(int uav, bool goal) const {
  std::vector<int> out;
  const Trajectory4D& t = plan_.trajectories[static_cast<std::size_t>(uav)];
  if (t.empty() || scenario_->uavs[static_cast<std::size_t>(uav)].envelope.empty()) return out;
  const Aabb mine = stand_box(uav, goal ? t.end() : t.start());
  std::vector<int> near;
  (goal ? goal_grid_ : start_grid_).near(mine, near);
  sort_unique(near);
  for (const int j : near) {
    if (j == uav) continue;
    const Trajectory4D& o = plan_.trajectories[static_cast<std::size_t>(j)];
    if (mine.overlaps(stand_box(j, goal ? o.end() : o.start()))) out.push_back(j);
  }
  return out;
}

void PlanIndex::index_uav(int uav, bool in_order) {
  const auto u = static_cast<std::size_t>(uav);
  const Trajectory4D& t = plan_.trajectories[u];
  const Envelope& e = scenario_->uavs[u].envelope;
  if (t.empty()) return;
  if (in_order) {
    insert_entry(starts_, t.start_time(), uav);
    insert_entry(ends_, t.end_time(), uav);
  } else {
    starts_.emplace_back(t.start_time(), uav);
    ends_.emplace_back(t.end_time(), uav);
  }
  if (e.empty()) return;
  swept_[u] = detail::swept_bounds(t, e);
  start_grid_.insert(uav, stand_box(uav, t.start()));
  goal_grid_.insert(uav, stand_box(uav, t.end()));
}

void PlanIndex::unindex_uav(int uav) {
  const auto u = static_cast<std::size_t>(uav);
  const Trajectory4D& t = plan_.trajectories[u];
  if (t.empty()) return;
  erase_entry(starts_, t.start_time(), uav);
  erase_entry(ends_, t.end_time(), uav);
  if (scenario_->uavs[u].envelope.empty()) return;
  start_grid_.erase(uav, stand_box(uav, t.start()));
  goal_grid_.erase(uav, stand_box(uav, t.end()));
}

Horizon PlanIndex::horizon_with(std::span<const TrajectoryChange> changes, const std::vector<int>& changed) const {
  Horizon h{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& [t, u] : starts_)
    if (!in(changed, u)) {
      h.begin = t;
      break;
    }
  for (auto it = ends_.rbegin(); it != ends_.rend(); ++it)
    if (!in(changed, it->second)) {
      h.end = it->first;
      break;
    }
  for (const TrajectoryChange& c : changes) {
    if (c.trajectory->empty()) continue;
    h.begin = std::min(h.begin, c.trajectory->start_time());
    h.end = std::max(h.end, c.trajectory->end_time());
  }
  return h;
}

PlanIndex::Delta PlanIndex::delta(std::span<const TrajectoryChange> changes) const {
  const Scenario& sc = *scenario_;
  std::vector<int> changed;
  for (const TrajectoryChange& c : changes) changed.push_back(c.uav);
  std::sort(changed.begin(), changed.end());
  if (std::adjacent_find(changed.begin(), changed.end()) != changed.end())
    throw std::invalid_argument("PlanIndex: a UAV changed twice");
  const Horizon h = horizon_with(changes, changed);

  // The changed UAVs as pair tests see them.
  std::vector<std::vector<Vec3>> velocity(changes.size());
  std::vector<Flying> moved(changes.size());
  for (std::size_t k = 0; k < changes.size(); ++k) {
    const Trajectory4D& t = *changes[k].trajectory;
    velocity[k] = velocities_of(t);
    const Envelope& e = sc.uavs[static_cast<std::size_t>(changes[k].uav)].envelope;
    moved[k] = Flying{&t, velocity[k].data(), t.empty() || e.empty() ? Aabb{} : detail::swept_bounds(t, e)};
  }

  Delta out;
  const auto test = [&](int a, const Flying& fa, int b, const Flying& fb) {
    if (a > b) return;  // each pair once, as (a < b)
    const Envelope& ea = sc.uavs[static_cast<std::size_t>(a)].envelope;
    const Envelope& eb = sc.uavs[static_cast<std::size_t>(b)].envelope;
    if (fa.trajectory->empty() || fb.trajectory->empty() || ea.empty() || eb.empty()) return;
    if (!fa.swept.overlaps(fb.swept)) return;
    const detail::TimeSpan span = detail::pair_span(*fa.trajectory, *fb.trajectory, sc.presence, h);
    if (span.empty()) return;
    detail::exact_pair_report({a, fa.trajectory, fa.velocity, &ea}, {b, fb.trajectory, fb.velocity, &eb}, span,
                              out.tested);
  };

  // Fixed pairs standing overlapping at their starts (goals) have
  // conflicts that follow the horizon's start (end).
  std::vector<std::pair<int, int>> again;
  const auto retest = [&](const std::vector<std::pair<int, int>>& clashes) {
    for (const auto& [a, b] : clashes)
      if (!in(changed, a) && !in(changed, b)) again.emplace_back(a, b);
  };
  if (sc.presence == Presence::always) {
    if (h.begin != horizon_.begin) retest(start_clashes_);
    if (h.end != horizon_.end) retest(goal_clashes_);
    std::sort(again.begin(), again.end());
    again.erase(std::unique(again.begin(), again.end()), again.end());
  }
  for (const int i : changed) {
    const std::vector<std::size_t>& mine = conflicts_of_[static_cast<std::size_t>(i)];
    out.dropped.insert(out.dropped.end(), mine.begin(), mine.end());
  }
  for (const auto& [a, b] : again) {
    for (const std::size_t c : conflicts_of_[static_cast<std::size_t>(a)])
      if (conflicts_[c].a == a && conflicts_[c].b == b) out.dropped.push_back(c);
    test(a, flying(a), b, flying(b));
  }
  std::sort(out.dropped.begin(), out.dropped.end());
  out.dropped.erase(std::unique(out.dropped.begin(), out.dropped.end()), out.dropped.end());

  std::vector<int> near;
  for (std::size_t k = 0; k < changes.size(); ++k) {
    const int i = changes[k].uav;
    for (std::size_t m = k + 1; m < changes.size(); ++m) {
      const int j = changes[m].uav;
      if (i < j) test(i, moved[k], j, moved[m]);
      else test(j, moved[m], i, moved[k]);
    }
    if (changes[k].trajectory->empty()) continue;
    near.clear();
    near_.near(*changes[k].trajectory, sc.uavs[static_cast<std::size_t>(i)].envelope, 0.0, 0, near);
    sort_unique(near);
    for (const int j : near) {
      if (in(changed, j)) continue;
      if (i < j) test(i, moved[k], j, flying(j));
      else test(j, flying(j), i, moved[k]);
    }
  }
  return out;
}

std::vector<Conflict> PlanIndex::conflicts_with(std::span<const TrajectoryChange> changes) const {
  return merged(delta(changes));
}

std::vector<Conflict> PlanIndex::merged(Delta d) const {
  std::vector<Conflict> out = std::move(d.tested);
  std::size_t next = 0;  // into d.dropped
  for (std::size_t c = 0; c < conflicts_.size(); ++c) {
    if (next < d.dropped.size() && d.dropped[next] == c) {
      ++next;
      continue;
    }
    out.push_back(conflicts_[c]);
  }
  std::sort(out.begin(), out.end(), report_order);
  return out;
}

double PlanIndex::severity_with(std::span<const TrajectoryChange> changes) const {
  const Delta d = delta(changes);
  double kept = 0.0;
  if (d.dropped.size() < conflicts_.size()) {
    double dropped = 0.0;
    for (const std::size_t c : d.dropped) dropped += conflicts_[c].severity();
    kept = severity_ - dropped;
    // Cancellation can leave the difference at or below zero, or far off,
    // when what stays is tiny beside what went: sum it then.
    if (!(kept > 1e-9 * severity_)) {
      kept = 0.0;
      std::size_t next = 0;
      for (std::size_t c = 0; c < conflicts_.size(); ++c) {
        if (next < d.dropped.size() && d.dropped[next] == c) ++next;
        else kept += conflicts_[c].severity();
      }
    }
  }
  return kept + conflict_severity(d.tested);
}

std::vector<Conflict> PlanIndex::changed_conflicts(std::span<const TrajectoryChange> changes) const {
  return changed_only(delta(changes).tested, changes);
}

std::vector<Conflict> PlanIndex::changed_only(std::vector<Conflict> out, std::span<const TrajectoryChange> changes) {
  std::vector<int> changed;
  for (const TrajectoryChange& ch : changes) changed.push_back(ch.uav);
  std::sort(changed.begin(), changed.end());
  std::erase_if(out, [&](const Conflict& c) { return !in(changed, c.a) && !in(changed, c.b); });
  std::sort(out.begin(), out.end(), report_order);
  return out;
}

void PlanIndex::set_conflicts(std::vector<Conflict> conflicts) {
  conflicts_ = std::move(conflicts);
  severity_ = conflict_severity(conflicts_);
  conflicts_of_.assign(plan_.trajectories.size(), {});
  for (std::size_t c = 0; c < conflicts_.size(); ++c) {
    conflicts_of_[static_cast<std::size_t>(conflicts_[c].a)].push_back(c);
    conflicts_of_[static_cast<std::size_t>(conflicts_[c].b)].push_back(c);
  }
}

std::vector<int> PlanIndex::partners(int uav) const {
  std::vector<int> out;
  for (const std::size_t c : conflicts_of_[static_cast<std::size_t>(uav)])
    out.push_back(conflicts_[c].a == uav ? conflicts_[c].b : conflicts_[c].a);
  sort_unique(out);
  return out;
}

double PlanIndex::latest_end_without(const std::vector<int>& except) const {
  for (auto it = ends_.rbegin(); it != ends_.rend(); ++it)
    if (!in(except, it->second)) return it->first;
  return -std::numeric_limits<double>::infinity();
}

detail::SweptFlight PlanIndex::swept_flight(int uav) const {
  const auto u = static_cast<std::size_t>(uav);
  return {{uav, &plan_.trajectories[u], velocity_[u].data(), &scenario_->uavs[u].envelope}, swept_[u]};
}

std::vector<int> PlanIndex::blockers(int uav, const Trajectory4D& trajectory, std::span<const int> ignored,
                                     std::size_t limit) const {
  const Scenario& sc = *scenario_;
  std::vector<int> out;
  const Envelope& e = sc.uavs[static_cast<std::size_t>(uav)].envelope;
  if (trajectory.empty() || e.empty()) return out;
  const std::vector<Vec3> velocity = velocities_of(trajectory);
  const detail::SweptFlight mine{{uav, &trajectory, velocity.data(), &e}, detail::swept_bounds(trajectory, e)};
  std::vector<int> near;
  near_.near(trajectory, e, 0.0, 0, near);
  sort_unique(near);
  for (const int j : near) {
    if (j == uav || std::find(ignored.begin(), ignored.end(), j) != ignored.end()) continue;
    if (!detail::own_pair_conflicts(swept_flight(j), mine, sc.presence)) continue;
    out.push_back(j);
    if (out.size() > limit) break;
  }
  return out;
}

std::vector<int> PlanIndex::near(int uav) const {
  std::vector<int> out;
  const auto u = static_cast<std::size_t>(uav);
  if (plan_.trajectories[u].empty()) return out;
  near_.near(plan_.trajectories[u], scenario_->uavs[u].envelope, 0.0, 0, out);
  sort_unique(out);
  std::erase(out, uav);
  return out;
}

PlanIndex::Judged PlanIndex::judge(std::span<const TrajectoryChange> changes) const {
  Judged out;
  out.delta_ = delta(changes);
  out.changed_ = changed_only(out.delta_.tested, changes);
  out.version_ = version_;
  return out;
}

bool PlanIndex::judged_whole(std::span<const TrajectoryChange> changes) const {
  // Its broad phase sweeps every UAV at once, where the delta looks each
  // changed UAV up on its own and tests the changed ones pair by pair.
  return changes.size() >= kWholeReportFrom && changes.size() * kWholeReportShare >= plan_.trajectories.size();
}

std::vector<Conflict> PlanIndex::apply(std::span<const TrajectoryChange> changes) {
  if (!judged_whole(changes)) return apply(changes, judge(changes));
  Judged by_report;  // nothing to judge beforehand
  by_report.version_ = version_;
  return apply(changes, std::move(by_report));
}

std::vector<Conflict> PlanIndex::apply(std::span<const TrajectoryChange> changes, Judged judged) {
  if (judged.version_ != version_) throw std::logic_error("PlanIndex: a change judged before the plan changed");
  ++version_;
  const bool whole = judged_whole(changes);
  std::vector<Conflict> changed_now;
  std::vector<Conflict> next;
  if (!whole) {
    changed_now = std::move(judged.changed_);
    next = merged(std::move(judged.delta_));
  }
  std::vector<int> changed;
  for (const TrajectoryChange& c : changes) {
    changed.push_back(c.uav);
    unindex_uav(c.uav);
  }
  std::sort(changed.begin(), changed.end());
  for (const TrajectoryChange& c : changes) {
    const auto u = static_cast<std::size_t>(c.uav);
    plan_.trajectories[u] = *c.trajectory;
    velocity_[u] = velocities_of(plan_.trajectories[u]);
    if (!whole) near_.replace(c.uav, plan_.trajectories[u]);
    index_uav(c.uav, true);
  }
  if (whole) {
    near_.rebuild(plan_);
    if (std::adjacent_find(changed.begin(), changed.end()) != changed.end())
      throw std::invalid_argument("PlanIndex: a UAV changed twice");
    next = ExactDetector().report(*scenario_, plan_);
    changed_now = changed_only(next, changes);
  }
  set_conflicts(std::move(next));
  horizon_ = starts_.empty() ? Horizon{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}
                            : Horizon{starts_.front().first, ends_.back().first};
  if (scenario_->presence != Presence::always) return changed_now;
  for (const bool goal : {false, true}) {
    std::vector<std::pair<int, int>>& clashes = goal ? goal_clashes_ : start_clashes_;
    std::erase_if(clashes, [&](const std::pair<int, int>& p) { return in(changed, p.first) || in(changed, p.second); });
    for (const int i : changed)
      for (const int j : standing_partners(i, goal)) clashes.emplace_back(std::min(i, j), std::max(i, j));
    std::sort(clashes.begin(), clashes.end());
    clashes.erase(std::unique(clashes.begin(), clashes.end()), clashes.end());
  }
  return changed_now;
}

}  // namespace deconflict
