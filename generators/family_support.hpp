// What the family builders share and nothing else needs: the inner square
// where a UAV's position keeps its envelope inside the workspace, the
// box-overlap clearance test between two parked UAVs, a spatial hash that
// makes that test cheap for thousands of points, the draws kept only when
// their nominal plan has a conflict, and the builders themselves
// (families.cpp validates options against the catalog, then dispatches).
#pragma once

#include "generators/families.hpp"
#include "generators/random_stream.hpp"

#include "core/geometry.hpp"
#include "core/number_text.hpp"
#include "core/scenario.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

namespace deconflict::generators {

// "12.5 m": a length in an error message.
std::string metres(double v);

// Where a UAV's reference point may be so that its envelope stays inside the
// workspace [0,S]x[0,S]x[0,ceiling]: a box [lo, hi] per axis.
struct Placement {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();

  double width() const { return hi.x() - lo.x(); }
  double depth() const { return hi.y() - lo.y(); }
  Vec3 centre() const { return 0.5 * (lo + hi); }
};

// InputError naming `family` when the square is too small for the envelope
// or `altitude` (a z the family uses) would put it through floor or ceiling.
Placement placement_for(const std::string& family, const FamilyOptions& options);
void check_altitude(const std::string& family, const Placement& placement, double altitude, const char* what);
// placement_for() of a family that draws each UAV's nominal speed and
// altitude from [min, max]: InputError naming `family` when a range is
// upside down.
Placement drawn_placement(const std::string& family, const FamilyOptions& options);

// True when the envelopes at p and q, each grown by margin/2, do not overlap:
// for every pair of boxes some axis has |centre difference| >= sum of half
// sizes + margin.
bool envelopes_clear(const Vec3& p, const Vec3& q, const Envelope& envelope, double margin);

// Horizontal distance beyond which two envelopes are clear whatever their
// altitudes: the largest x or y reach of a box pair, plus margin.
double horizontal_reach(const Envelope& envelope, double margin);

// Points owned by UAVs, hashed by horizontal cell of side horizontal_reach(),
// so a clearance query looks at the 3x3 cells around the point only.
class ClearanceGrid {
 public:
  ClearanceGrid(const Envelope& envelope, double margin);

  // True when p is clear of every stored point owned by another UAV.
  bool is_clear(const Vec3& p, int owner) const;
  void add(const Vec3& p, int owner);

 private:
  struct Entry {
    Vec3 p;
    int owner;
  };
  std::int64_t cell_of(double x) const;
  static std::uint64_t key(std::int64_t ix, std::int64_t iy);

  Envelope envelope_;
  double margin_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Entry>> cells_;
};

// A UAV flying straight from start to goal, leaving at 0 and arriving at eta.
UavSpec straight_uav(int i, const Vec3& start, const Vec3& goal, double eta, const Envelope& envelope);

// The scenario shell: name, square workspace, presence "always", no UAVs yet.
Scenario empty_scenario(const std::string& family, const FamilyOptions& options, int index);

// The first of options.max_attempts draws whose nominal plan has a conflict,
// each add_uavs() on a fresh empty_scenario() from scenario `index`'s random
// stream; InputError naming `family` when none has.
Scenario first_draw_with_conflict(const std::string& family, const FamilyOptions& options, int index,
                                  const std::function<void(Scenario&, RandomStream&)>& add_uavs);

Scenario build_random(const FamilyOptions& options, int index);
Scenario build_circle(const FamilyOptions& options, int index);
Scenario build_head_on(const FamilyOptions& options, int index);
Scenario build_crossing(const FamilyOptions& options, int index);
Scenario build_grid(const FamilyOptions& options, int index);
Scenario build_sphere(const FamilyOptions& options, int index);
Scenario build_loops(const FamilyOptions& options, int index);
Scenario build_urban(const FamilyOptions& options, int index);

}  // namespace deconflict::generators
