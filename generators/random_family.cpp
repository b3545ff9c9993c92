// The `random` family: the paper's test set (Alejo et al. 2014, §5), each UAV
// crossing a square from one side to another; or, with route_length > 0, a
// swarm of local missions spread over the whole square.
#include "generators/family_support.hpp"
#include "generators/random_stream.hpp"

#include "core/error.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>

namespace deconflict::generators {

namespace {

// Draws at one start or goal before the square counts as full. Far more than
// a feasible density needs (the free fraction would have to drop below a few
// in ten thousand), few enough that an impossible request fails at once.
constexpr int kPlacementTries = 2000;

// Sides of the square, counter-clockwise from the south.
constexpr int kSides = 4;

Vec3 point_on_side(const Placement& square, int side, double along, double altitude) {
  const double x = square.lo.x() + along * square.width();
  const double y = square.lo.y() + along * square.depth();
  switch (side) {
    case 0: return {x, square.lo.y(), altitude};
    case 1: return {square.hi.x(), y, altitude};
    case 2: return {x, square.hi.y(), altitude};
    default: return {square.lo.x(), y, altitude};
  }
}

// One attempt at a batch member; every draw comes from `rng`, in a fixed order.
class RandomDraw {
 public:
  RandomDraw(const FamilyOptions& options, const Placement& square, RandomStream& rng)
      : options_(options), square_(square), rng_(rng), clearance_(options.envelope, options.margin) {}

  void add_uavs(Scenario& scenario) {
    for (int i = 0; i < options_.uavs; ++i) {
      Vec3 start;
      Vec3 goal;
      if (options_.route_length > 0.0) {
        std::tie(start, goal) = place_mission(i);
      } else {
        const Placed from = place(i, -1, "start");
        start = from.p;
        goal = place(i, from.side, "goal").p;
      }
      const double speed = rng_.uniform(options_.nominal_speed_min, options_.nominal_speed_max);
      const double eta = (goal - start).norm() / speed;
      scenario.uavs.push_back(straight_uav(i, start, goal, eta, options_.envelope));
    }
  }

 private:
  struct Placed {
    Vec3 p;
    int side;
  };

  // A point on a side other than `other_side`, clear of every other UAV's.
  Placed place(int owner, int other_side, const char* what) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      const int side = other_side < 0 ? rng_.below(kSides) : (other_side + 1 + rng_.below(kSides - 1)) % kSides;
      const double along = rng_.uniform01();
      const double altitude = rng_.uniform(options_.altitude_min, options_.altitude_max);
      const Vec3 p = point_on_side(square_, side, along, altitude);
      if (!clearance_.is_clear(p, owner)) continue;
      clearance_.add(p, owner);
      return {p, side};
    }
    throw InputError("random: cannot place the " + std::string(what) + " of UAV" + std::to_string(owner) +
                     " clear of the others after " + std::to_string(kPlacementTries) + " tries: " +
                     std::to_string(options_.uavs) + " UAVs are too many for a " + metres(options_.size) +
                     " square; use a larger size, fewer UAVs or a wider altitude range");
  }

  // A local mission: a start anywhere in the square and a goal route_length
  // away horizontally at a random heading, both at random altitudes, both
  // inside and clear of every other UAV's points. Drawn together, so a start
  // from which no goal fits (the middle of a small square) is drawn again.
  std::pair<Vec3, Vec3> place_mission(int owner) {
    for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
      const Vec3 start(rng_.uniform(square_.lo.x(), square_.hi.x()), rng_.uniform(square_.lo.y(), square_.hi.y()),
                       rng_.uniform(options_.altitude_min, options_.altitude_max));
      const double heading = rng_.uniform(0.0, 2.0 * std::numbers::pi);
      const Vec3 goal(start.x() + options_.route_length * std::cos(heading),
                      start.y() + options_.route_length * std::sin(heading),
                      rng_.uniform(options_.altitude_min, options_.altitude_max));
      const bool inside = goal.x() >= square_.lo.x() && goal.x() <= square_.hi.x() && goal.y() >= square_.lo.y() &&
                          goal.y() <= square_.hi.y();
      if (!inside || !clearance_.is_clear(start, owner) || !clearance_.is_clear(goal, owner)) continue;
      clearance_.add(start, owner);
      clearance_.add(goal, owner);
      return {start, goal};
    }
    throw crowded("route", owner);
  }

  InputError crowded(const char* what, int owner) const {
    return InputError("random: cannot place the " + std::string(what) + " of UAV" + std::to_string(owner) +
                      " clear of the others after " + std::to_string(kPlacementTries) + " tries: " +
                      std::to_string(options_.uavs) + " UAVs are too many for a " + metres(options_.size) +
                      " square; use a larger size, fewer UAVs or a wider altitude range");
  }

  const FamilyOptions& options_;
  const Placement& square_;
  RandomStream& rng_;
  ClearanceGrid clearance_;
};

}  // namespace

Scenario build_random(const FamilyOptions& options, int index) {
  const std::string family = "random";
  const Placement square = drawn_placement(family, options);
  if (options.route_length > 0.0 && options.route_length > std::hypot(square.width(), square.depth()))
    throw InputError("random: route_length " + metres(options.route_length) + " does not fit in a " +
                     metres(options.size) + " square; use a larger size or a shorter route");
  check_altitude(family, square, options.altitude_min, "altitude_min");
  check_altitude(family, square, options.altitude_max, "altitude_max");

  return first_draw_with_conflict(family, options, index, [&](Scenario& scenario, RandomStream& rng) {
    RandomDraw(options, square, rng).add_uavs(scenario);
  });
}

}  // namespace deconflict::generators
