#include "generators/family_support.hpp"

#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/solution.hpp"
#include "detectors/exact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace deconflict::generators {

std::string metres(double v) { return format_number(v) + " m"; }

Placement placement_for(const std::string& family, const FamilyOptions& options) {
  const Box& bounds = options.envelope.bounds();
  const Vec3 ceiling(options.size, options.size, kGeneratedCeiling);
  Placement placement{-bounds.lo(), ceiling - bounds.hi()};
  if (placement.width() < 0.0 || placement.depth() < 0.0)
    throw InputError(family + ": size " + metres(options.size) + " is smaller than the UAV envelope (" +
                     metres(2.0 * bounds.half_size.x()) + " wide)");
  return placement;
}

Placement drawn_placement(const std::string& family, const FamilyOptions& options) {
  if (options.nominal_speed_min > options.nominal_speed_max)
    throw InputError(family + ": nominal_speed_min is above nominal_speed_max");
  if (options.altitude_min > options.altitude_max) throw InputError(family + ": altitude_min is above altitude_max");
  return placement_for(family, options);
}

void check_altitude(const std::string& family, const Placement& placement, double altitude, const char* what) {
  if (altitude < placement.lo.z() || altitude > placement.hi.z())
    throw InputError(family + ": " + what + " " + metres(altitude) + " puts the envelope outside the workspace's [0, " +
                     metres(kGeneratedCeiling) + "] heights; use one in [" + metres(placement.lo.z()) + ", " +
                     metres(placement.hi.z()) + "]");
}

bool envelopes_clear(const Vec3& p, const Vec3& q, const Envelope& envelope, double margin) {
  for (const Box& a : envelope.boxes()) {
    for (const Box& b : envelope.boxes()) {
      const Vec3 gap = ((p + a.center) - (q + b.center)).cwiseAbs() - (a.half_size + b.half_size);
      if ((gap.array() < margin).all()) return false;
    }
  }
  return true;
}

double horizontal_reach(const Envelope& envelope, double margin) {
  double reach = 0.0;
  for (const Box& a : envelope.boxes()) {
    for (const Box& b : envelope.boxes()) {
      const Vec3 extent = (a.center - b.center).cwiseAbs() + a.half_size + b.half_size;
      reach = std::max({reach, extent.x(), extent.y()});
    }
  }
  return reach + margin;
}

ClearanceGrid::ClearanceGrid(const Envelope& envelope, double margin)
    : envelope_(envelope), margin_(margin), cell_(std::max(horizontal_reach(envelope, margin), 1e-3)) {}

std::int64_t ClearanceGrid::cell_of(double x) const { return static_cast<std::int64_t>(std::floor(x / cell_)); }

std::uint64_t ClearanceGrid::key(std::int64_t ix, std::int64_t iy) {
  return (static_cast<std::uint64_t>(ix) << 32) ^ (static_cast<std::uint64_t>(iy) & 0xffffffffULL);
}

bool ClearanceGrid::is_clear(const Vec3& p, int owner) const {
  const std::int64_t ix = cell_of(p.x());
  const std::int64_t iy = cell_of(p.y());
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const auto it = cells_.find(key(ix + dx, iy + dy));
      if (it == cells_.end()) continue;
      for (const Entry& e : it->second)
        if (e.owner != owner && !envelopes_clear(p, e.p, envelope_, margin_)) return false;
    }
  }
  return true;
}

void ClearanceGrid::add(const Vec3& p, int owner) { cells_[key(cell_of(p.x()), cell_of(p.y()))].push_back({p, owner}); }

UavSpec straight_uav(int i, const Vec3& start, const Vec3& goal, double eta, const Envelope& envelope) {
  UavSpec uav;
  uav.id = "UAV" + std::to_string(i);
  uav.start_time = 0.0;
  uav.waypoints = {start, goal};
  uav.eta = eta;
  uav.speed_min = kGeneratedSpeedMin;
  uav.speed_max = kGeneratedSpeedMax;
  uav.envelope = envelope;
  return uav;
}

Scenario empty_scenario(const std::string& family, const FamilyOptions& options, int index) {
  char number[16];
  std::snprintf(number, sizeof number, "%03d", index);
  Scenario scenario;
  scenario.name = family + "-" + std::to_string(options.uavs) + "u-s" + std::to_string(options.seed) + "-" + number;
  scenario.workspace = Workspace{Vec3::Zero(), Vec3(options.size, options.size, kGeneratedCeiling)};
  scenario.presence = Presence::always;
  scenario.uavs.reserve(static_cast<std::size_t>(options.uavs));
  return scenario;
}

Scenario first_draw_with_conflict(const std::string& family, const FamilyOptions& options, int index,
                                  const std::function<void(Scenario&, RandomStream&)>& add_uavs) {
  const ExactDetector detector;
  RandomStream rng = RandomStream::for_scenario(options.seed, index);
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    Scenario scenario = empty_scenario(family, options, index);
    add_uavs(scenario, rng);
    if (detector.any_conflict(scenario, nominal_plan(scenario))) return scenario;
  }
  throw InputError(family + ": no draw of " + std::to_string(options.uavs) + " UAVs on a " + metres(options.size) +
                   " square had a conflict in its nominal plan after " + std::to_string(options.max_attempts) +
                   " attempts (max_attempts); use more UAVs or a smaller size");
}

}  // namespace deconflict::generators
