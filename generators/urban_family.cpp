// The `urban` family: outdoor delivery traffic over a city, the traffic a
// U-space / UTM strategic deconfliction service plans a day ahead.
//
// Model (defaults in families.cpp's catalogue and FamilyOptions):
//   area      the square [0,S]x[0,S] (S = size, 20 km: a city such as
//             Vienna, 415 km^2) from the ground (z = 0) to `ceiling`, 120 m:
//             the height limit of the EU's open category (Regulation (EU)
//             2019/947), under which urban drone traffic is planned.
//   hubs      `hubs` vertiports and depots, uniform over the inner 80 % of
//             the area and at least trip_min apart. A hub grows pads as its
//             traffic needs them, on a square spiral 1.2 separations apart.
//   flights   departures uniform over [0, window] (a Poisson process of
//             rate uavs / window, ordered by departure: F0 leaves first).
//             Each end is a hub with chance `hub_share`, else a random
//             point (a customer); an origin and destination are trip_min to
//             trip_max apart along the ground (1.5-10 km: a delivery radius).
//   route     four waypoints: the origin on the ground (its envelope resting
//             on z = 0), the top of the climb at a cruise level drawn in
//             [cruise_min, cruise_max] (45-105 m, below the ceiling with
//             room above and below for resolutions; with `layers` k > 0,
//             one of k levels evenly spread over the band, chosen by the
//             heading, so that crossing flights cruise apart), the top of the
//             descent at that level, and the destination on the ground. The
//             climb and descent slope is `climb_slope` (0.25: at a cruise
//             speed of 16 m/s a vertical rate of 3.9 m/s, a multicopter's).
//             One nominal speed a flight, drawn in [cruise_speed_min,
//             cruise_speed_max] (12-20 m/s), within bounds [speed_min,
//             speed_max] (5-25 m/s): the scenario format holds one nominal
//             speed per flight, so climb and cruise share it.
//   envelope  one box `separation` wide and `vertical_separation` tall
//             (50 m, 15 m): two flights conflict when closer than 50 m on
//             both horizontal axes and 15 m vertically, separation minima of
//             the tens of metres that U-space studies assume for drones.
//   presence  in_flight: a flight exists from its departure to its arrival.
//   pads      no two flights use one pad or point within `headway` (30 s) of
//             each other (a departure at its start time, an arrival at its
//             ETA), so every conflict can be resolved by moving flights in
//             the air: nobody must be at a spot another occupies then.
// The nominal plan need not have a conflict (at 1,000 flights it has many).
#include "generators/family_support.hpp"
#include "generators/random_stream.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace deconflict::generators {

namespace {

const std::string kFamily = "urban";

// Draws for one flight's ends, or for the hubs, before the request counts as
// impossible (too short a trip range for the area, say). A feasible request
// needs a few on average; an impossible one fails at once.
constexpr int kDrawTries = 10000;
// Pads of a hub, on the spiral, 1.2 separations apart: far enough that an
// envelope at one pad is clear of the next one's.
constexpr double kPadSpacing = 1.2;
// Hubs lie in the inner part of the area, so that their pads fit in it.
constexpr double kHubInset = 0.1;

std::string seconds(double v) { return format_number(v) + " s"; }

// (i, j) of the k-th cell of a square spiral around (0, 0): 0 is the centre,
// ring r (r >= 1) holds the 8r cells at Chebyshev distance r.
std::pair<int, int> spiral_cell(int k) {
  if (k == 0) return {0, 0};
  int r = 1;
  while ((2 * r + 1) * (2 * r + 1) <= k) ++r;
  const int m = k - (2 * r - 1) * (2 * r - 1);  // 0 .. 8r - 1 along the ring
  const int side = m / (2 * r);
  const int along = m % (2 * r);
  switch (side) {
    case 0: return {r, -r + 1 + along};
    case 1: return {r - 1 - along, r};
    case 2: return {-r, r - 1 - along};
    default: return {-r + 1 + along, -r};
  }
}

// Where and when a flight is on the ground: its departure at its start time,
// its arrival at its ETA. Two such events of different flights may not be
// within `headway` of each other at places where their envelopes meet.
class GroundEvents {
 public:
  GroundEvents(const Envelope& envelope, double margin, double headway)
      : envelope_(envelope), margin_(margin), headway_(headway),
        cell_(std::max(horizontal_reach(envelope, margin), 1e-3)) {}

  bool is_clear(const Vec3& p, double t) const {
    const std::int64_t ix = cell_of(p.x());
    const std::int64_t iy = cell_of(p.y());
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(key(ix + dx, iy + dy));
        if (it == cells_.end()) continue;
        for (const Event& e : it->second)
          if (std::abs(e.t - t) < headway_ && !envelopes_clear(p, e.p, envelope_, margin_)) return false;
      }
    return true;
  }

  // Events are added for flights in order of departure, so nothing later
  // can come within the headway of an event before the latest departure
  // less the headway: a cell forgets those as it grows, which keeps a busy
  // pad's list to the events of a few headways.
  void add(const Vec3& p, double t, double departure) {
    std::vector<Event>& cell = cells_[key(cell_of(p.x()), cell_of(p.y()))];
    std::erase_if(cell, [&](const Event& e) { return e.t < departure - headway_; });
    cell.push_back({p, t});
  }

 private:
  struct Event {
    Vec3 p;
    double t;
  };
  std::int64_t cell_of(double x) const { return static_cast<std::int64_t>(std::floor(x / cell_)); }
  static std::uint64_t key(std::int64_t ix, std::int64_t iy) {
    return (static_cast<std::uint64_t>(ix) << 32) ^ (static_cast<std::uint64_t>(iy) & 0xffffffffULL);
  }

  Envelope envelope_;
  double margin_;
  double headway_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Event>> cells_;
};

struct Hub {
  double x = 0.0;
  double y = 0.0;
};

// One end of a flight as drawn: a hub (its pad chosen later, when the time
// there is known) or a point of the area.
struct End {
  std::optional<int> hub;
  double x = 0.0;
  double y = 0.0;
};

class UrbanDraw {
 public:
  UrbanDraw(const FamilyOptions& options, RandomStream& rng)
      : o_(options), rng_(rng), envelope_(envelope_of(options)),
        ground_z_(0.5 * options.vertical_separation), lo_(0.5 * options.separation),
        hi_(options.size - 0.5 * options.separation),
        events_(envelope_, options.margin, options.headway) {}

  static Envelope envelope_of(const FamilyOptions& o) {
    return Envelope({Box{Vec3::Zero(), Vec3(0.5 * o.separation, 0.5 * o.separation, 0.5 * o.vertical_separation)}});
  }

  void add_flights(Scenario& scenario) {
    place_hubs();
    std::vector<double> departures(static_cast<std::size_t>(o_.uavs));
    for (double& t : departures) t = rng_.uniform(0.0, o_.window);
    std::sort(departures.begin(), departures.end());
    for (int i = 0; i < o_.uavs; ++i) scenario.uavs.push_back(flight(i, departures[static_cast<std::size_t>(i)]));
  }

 private:
  void place_hubs() {
    const double lo = kHubInset * o_.size;
    const double hi = (1.0 - kHubInset) * o_.size;
    for (int h = 0; h < o_.hubs; ++h) {
      for (int attempt = 0;; ++attempt) {
        if (attempt == kDrawTries)
          throw InputError(kFamily + ": cannot place " + std::to_string(o_.hubs) + " hubs " + metres(o_.trip_min) +
                           " (trip_min) apart in a " + metres(o_.size) + " area; use fewer hubs or a larger size");
        const Hub hub{rng_.uniform(lo, hi), rng_.uniform(lo, hi)};
        const bool apart = std::all_of(hubs_.begin(), hubs_.end(), [&](const Hub& other) {
          return std::hypot(hub.x - other.x, hub.y - other.y) >= o_.trip_min;
        });
        if (!apart) continue;
        hubs_.push_back(hub);
        pads_.emplace_back();
        break;
      }
    }
  }

  End draw_end() {
    if (!hubs_.empty() && rng_.uniform01() < o_.hub_share) {
      const int h = rng_.below(static_cast<int>(hubs_.size()));
      return End{h, hubs_[static_cast<std::size_t>(h)].x, hubs_[static_cast<std::size_t>(h)].y};
    }
    return End{std::nullopt, rng_.uniform(lo_, hi_), rng_.uniform(lo_, hi_)};
  }

  // Pad k of hub h, grown on demand.
  Vec3 pad(int h, int k) {
    std::vector<Vec3>& pads = pads_[static_cast<std::size_t>(h)];
    while (static_cast<int>(pads.size()) <= k) {
      const auto [i, j] = spiral_cell(static_cast<int>(pads.size()));
      const double step = kPadSpacing * o_.separation;
      const Hub& hub = hubs_[static_cast<std::size_t>(h)];
      const Vec3 p(hub.x + i * step, hub.y + j * step, ground_z_);
      if (p.x() < lo_ || p.x() > hi_ || p.y() < lo_ || p.y() > hi_)
        throw InputError(kFamily + ": hub " + std::to_string(h) + " needs more pads than its area holds (" +
                         std::to_string(pads.size()) + " in use); use a longer window, more hubs or a shorter headway");
      pads.push_back(p);
    }
    return pads[static_cast<std::size_t>(k)];
  }

  // The first of the end's places (a hub's pads in spiral order, or its
  // point) free at time t, or none.
  std::optional<Vec3> free_place(const End& end, double t) {
    if (!end.hub) {
      const Vec3 p(end.x, end.y, ground_z_);
      return events_.is_clear(p, t) ? std::optional<Vec3>(p) : std::nullopt;
    }
    for (int k = 0;; ++k) {
      const Vec3 p = pad(*end.hub, k);
      if (events_.is_clear(p, t)) return p;
    }
  }

  // Ground track from `from` to `to`: climb, cruise at `level`, descent.
  std::vector<Vec3> route(const Vec3& from, const Vec3& to, double level) const {
    const Vec3 ground = Vec3(to.x() - from.x(), to.y() - from.y(), 0.0);
    const Vec3 along = ground.normalized() * ((level - ground_z_) / o_.climb_slope);
    return {from, Vec3(from.x() + along.x(), from.y() + along.y(), level),
            Vec3(to.x() - along.x(), to.y() - along.y(), level), to};
  }

  // Without layers, any level of the band; with k layers, level j of k
  // evenly spread over it for headings in sector j.
  double cruise_level(double drawn, const Vec3& from, const Vec3& to) const {
    if (o_.layers == 0) return drawn;
    const double heading = std::atan2(to.y() - from.y(), to.x() - from.x());  // (-pi, pi], from east
    const double turn = heading < 0.0 ? heading + 2.0 * std::numbers::pi : heading;
    const int sector = std::min(o_.layers - 1, static_cast<int>(turn / (2.0 * std::numbers::pi) * o_.layers));
    if (o_.layers == 1) return 0.5 * (o_.cruise_min + o_.cruise_max);
    return o_.cruise_min + sector * (o_.cruise_max - o_.cruise_min) / (o_.layers - 1);
  }

  UavSpec flight(int i, double departure) {
    const double drawn = rng_.uniform(o_.cruise_min, o_.cruise_max);
    const double speed = rng_.uniform(o_.cruise_speed_min, o_.cruise_speed_max);
    for (int attempt = 0; attempt < kDrawTries; ++attempt) {
      const End a = draw_end();
      const End b = draw_end();
      const double trip = std::hypot(b.x - a.x, b.y - a.y);
      if ((a.hub && a.hub == b.hub) || trip < o_.trip_min || trip > o_.trip_max) continue;
      const std::optional<Vec3> from = free_place(a, departure);
      if (!from) continue;
      // The pad's offset from the hub's centre changes the trip a little:
      // the arrival time is that of the route to the pad actually taken.
      for (int k = 0;; ++k) {
        const Vec3 to = b.hub ? pad(*b.hub, k) : Vec3(b.x, b.y, ground_z_);
        const double level = cruise_level(drawn, *from, to);
        // A pad far from its hub's centre could leave no room for the cruise.
        if (std::hypot(to.x() - from->x(), to.y() - from->y()) <= 2.0 * (level - ground_z_) / o_.climb_slope) break;
        UavSpec uav = spec(i, departure, route(*from, to, level), speed);
        if (events_.is_clear(to, uav.eta)) {
          events_.add(*from, departure, departure);
          events_.add(to, uav.eta, departure);
          return uav;
        }
        if (!b.hub) break;
      }
    }
    throw InputError(kFamily + ": cannot draw flight F" + std::to_string(i) + " (a trip of " + metres(o_.trip_min) +
                     " to " + metres(o_.trip_max) + " with its ends free of others within " + seconds(o_.headway) +
                     ") after " + std::to_string(kDrawTries) + " tries; use a larger size, a wider trip range or " +
                     "a longer window");
  }

  UavSpec spec(int i, double departure, std::vector<Vec3> waypoints, double speed) const {
    UavSpec uav;
    uav.id = "F";  // appended: GCC 12 sees a false -Wrestrict in "F" + std::to_string(i)
    uav.id += std::to_string(i);
    uav.start_time = departure;
    uav.waypoints = std::move(waypoints);
    uav.eta = departure + uav.route_length() / speed;
    uav.speed_min = o_.speed_min;
    uav.speed_max = o_.speed_max;
    uav.envelope = envelope_;
    return uav;
  }

  const FamilyOptions& o_;
  RandomStream& rng_;
  Envelope envelope_;
  double ground_z_;  // a point on the ground: its envelope rests on z = 0
  double lo_;        // the horizontal range of points whose envelope is inside the area
  double hi_;
  GroundEvents events_;
  std::vector<Hub> hubs_;
  std::vector<std::vector<Vec3>> pads_;  // per hub
};

void check_options(const FamilyOptions& o) {
  const auto refuse = [](const std::string& what) { throw InputError(kFamily + ": " + what); };
  if (o.trip_min > o.trip_max) refuse("trip_min is above trip_max");
  if (o.cruise_min > o.cruise_max) refuse("cruise_min is above cruise_max");
  if (o.cruise_speed_min > o.cruise_speed_max) refuse("cruise_speed_min is above cruise_speed_max");
  if (o.speed_min > o.speed_max) refuse("speed_min is above speed_max");
  if (o.cruise_speed_min < o.speed_min || o.cruise_speed_max > o.speed_max)
    refuse("the cruise speeds [" + format_number(o.cruise_speed_min) + ", " + format_number(o.cruise_speed_max) +
           "] m/s must lie within the speed bounds [" + format_number(o.speed_min) + ", " +
           format_number(o.speed_max) + "]");
  const double ground = 0.5 * o.vertical_separation;
  if (o.cruise_min < ground || o.cruise_max + ground > o.ceiling)
    refuse("the cruise band [" + metres(o.cruise_min) + ", " + metres(o.cruise_max) + "] must keep the " +
           metres(o.vertical_separation) + " tall envelope between the ground and the ceiling " + metres(o.ceiling));
  if (o.separation >= o.size) refuse("the area (" + metres(o.size) + ") is not wider than the separation");
  // Climb and descent must fit in the shortest trip.
  const double climb = (o.cruise_max - ground) / o.climb_slope;
  if (2.0 * climb > o.trip_min)
    refuse("trip_min " + metres(o.trip_min) + " is shorter than a climb and a descent to cruise_max (" +
           metres(2.0 * climb) + " along the ground at climb_slope " + format_number(o.climb_slope) +
           "); use a longer trip_min or a steeper climb");
  if (o.trip_min > std::sqrt(2.0) * o.size) refuse("trip_min " + metres(o.trip_min) + " is longer than the area");
}

}  // namespace

Scenario build_urban(const FamilyOptions& options, int index) {
  check_options(options);
  Scenario scenario = empty_scenario(kFamily, options, index);
  scenario.workspace = Workspace{Vec3::Zero(), Vec3(options.size, options.size, options.ceiling)};
  scenario.presence = Presence::in_flight;
  RandomStream rng = RandomStream::for_scenario(options.seed, index);
  UrbanDraw(options, rng).add_flights(scenario);
  return scenario;
}

}  // namespace deconflict::generators
