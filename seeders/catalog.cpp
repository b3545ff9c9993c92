#include "seeders/catalog.hpp"

#include "seeders/auto_seeds.hpp"
#include "seeders/identity.hpp"
#include "seeders/one_at_a_time.hpp"
#include "seeders/priority_planner.hpp"
#include "seeders/roundabout.hpp"
#include "seeders/two_velocity.hpp"
#include "seeders/vertical.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cctype>
#include <mutex>
#include <shared_mutex>

namespace deconflict {

namespace {

std::vector<ParamSpec> one_at_a_time_params() {
  const OneAtATimeOptions d;
  return {{"lift_margin", d.lift_margin, 0.0, 5.0,
           "clearance (m) kept around a parked UAV's envelope when lifting over it", false},
          {"max_repairs", static_cast<double>(d.max_repairs), 0.0, 100.0,
           "rounds of adding a lift for each conflict left", true}};
}

std::vector<ParamSpec> two_velocity_params() {
  const TwoVelocityOptions d;
  return {{"grid_s", static_cast<double>(d.grid_s), 1.0, 1000.0,
           "change points tried, evenly spread inside the route", true},
          {"grid_u", static_cast<double>(d.grid_u), 2.0, 1000.0,
           "first speeds tried, evenly spread over [speed_min, speed_max]", true},
          {"wait_step", d.wait_step, 0.01, 10.0,
           "departure delay step, as a fraction of the flight time, for a UAV no speed pair fits", false}};
}

std::vector<ParamSpec> vertical_params() {
  const VerticalOptions d;
  return {{"level_step", d.level_step, 0.05, 10.0,
           "height offsets tried, in multiples of this fraction of the tallest envelope", false},
          {"max_levels", static_cast<double>(d.max_levels), 1.0, 1000.0, "offsets tried above and below the route",
           true}};
}

std::vector<ParamSpec> roundabout_params() {
  const RoundaboutOptions d;
  return {{"cluster_radius", d.cluster_radius, 0.1, 1.0e4,
           "conflict points must lie this close (m) to their mean to share a ring", false},
          {"ring_margin", d.ring_margin, 0.0, 10.0,
           "relative extra on the smallest ring radius that separates the members", false},
          {"arc_step_deg", d.arc_step_deg, 1.0, 60.0, "largest angle (degrees) of one polyline piece of the ring",
           false}};
}

std::vector<ParamSpec> priority_params() {
  const PriorityOptions d;
  return {{"orders", static_cast<double>(d.max_orders), 1.0, 1000.0,
           "priority orders tried freely, then as many sequentially (each UAV also clear of the starts of those "
           "still to come)",
           true},
          {"cruise_step", d.level_step, 0.05, 10.0, "cruise levels in multiples of this fraction of the envelope height",
           false},
          {"cruise_levels", static_cast<double>(d.levels), 0.0, 100.0, "cruise levels tried above and below", true},
          {"offset_step", d.offset_step, 0.05, 10.0,
           "lateral offsets in multiples of this fraction of the envelope width", false},
          {"offsets", static_cast<double>(d.offsets), 0.0, 100.0, "lateral offsets tried on each side", true},
          {"delays", static_cast<double>(d.delays), 0.0, 100.0,
           "on-time departure delays and early arrivals, spread over the time to spare", true},
          {"late_steps", static_cast<double>(d.late_steps), 1.0, 1000.0,
           "late departures tried, up to after every UAV placed before has arrived", true}};
}

PriorityOptions priority_options(const ParamValues& v, std::optional<std::chrono::steady_clock::time_point> deadline) {
  PriorityOptions o;
  o.max_orders = static_cast<int>(v.get_int("orders"));
  o.level_step = v.get("cruise_step");
  o.levels = static_cast<int>(v.get_int("cruise_levels"));
  o.offset_step = v.get("offset_step");
  o.offsets = static_cast<int>(v.get_int("offsets"));
  o.delays = static_cast<int>(v.get_int("delays"));
  o.late_steps = static_cast<int>(v.get_int("late_steps"));
  o.deadline = deadline;
  return o;
}

OneAtATimeOptions one_at_a_time_options(const ParamValues& v) {
  OneAtATimeOptions o;
  o.lift_margin = v.get("lift_margin");
  o.max_repairs = static_cast<int>(v.get_int("max_repairs"));
  return o;
}

TwoVelocityOptions two_velocity_options(const ParamValues& v) {
  TwoVelocityOptions o;
  o.grid_s = static_cast<int>(v.get_int("grid_s"));
  o.grid_u = static_cast<int>(v.get_int("grid_u"));
  o.wait_step = v.get("wait_step");
  return o;
}

VerticalOptions vertical_options(const ParamValues& v) {
  VerticalOptions o;
  o.level_step = v.get("level_step");
  o.max_levels = static_cast<int>(v.get_int("max_levels"));
  return o;
}

RoundaboutOptions roundabout_options(const ParamValues& v) {
  RoundaboutOptions o;
  o.cluster_radius = v.get("cluster_radius");
  o.ring_margin = v.get("ring_margin");
  o.arc_step_deg = v.get("arc_step_deg");
  return o;
}

struct RuntimeSeeders {
  std::shared_mutex mutex;
  std::vector<SeederEntry> entries;
};

RuntimeSeeders& runtime_seeders() {
  static RuntimeSeeders r;
  return r;
}

std::vector<SeederEntry> runtime_entries() {
  RuntimeSeeders& r = runtime_seeders();
  const std::shared_lock lock(r.mutex);
  return r.entries;
}

const std::vector<ComponentInfo>& built_in_catalog();

void check_entry(const SeederEntry& entry) {
  const std::string& name = entry.info.name;
  if (name.empty()) throw InputError("register_seeder: the name is empty");
  const bool plain = std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '.' || c == '-';
  });
  if (!plain) throw InputError("register_seeder: name '" + name + "' may hold only letters, digits and _ : . -");
  if (!entry.make) throw InputError("register_seeder: '" + name + "' has no factory");
  for (const ParamSpec& p : entry.info.params)
    if (!(p.min <= p.default_value && p.default_value <= p.max))
      throw InputError("register_seeder: '" + name + "' parameter '" + p.name + "': default outside [min, max]");
  for (const ComponentInfo& info : built_in_catalog())
    if (info.name == name) throw InputError("register_seeder: '" + name + "' is a built-in seeder");
}

}  // namespace

void register_seeder(SeederEntry entry) {
  check_entry(entry);
  RuntimeSeeders& r = runtime_seeders();
  const std::unique_lock lock(r.mutex);
  for (const SeederEntry& e : r.entries)
    if (e.info.name == entry.info.name)
      throw InputError("register_seeder: a seeder called '" + entry.info.name + "' is already registered");
  r.entries.push_back(std::move(entry));
}

bool unregister_seeder(const std::string& name) {
  RuntimeSeeders& r = runtime_seeders();
  const std::unique_lock lock(r.mutex);
  const auto it =
      std::find_if(r.entries.begin(), r.entries.end(), [&name](const SeederEntry& e) { return e.info.name == name; });
  if (it == r.entries.end()) return false;
  r.entries.erase(it);
  return true;
}

std::vector<ComponentInfo> seeder_catalog() {
  std::vector<ComponentInfo> catalog = built_in_catalog();
  for (const SeederEntry& e : runtime_entries()) catalog.push_back(e.info);
  return catalog;
}

namespace {

// Said from auto_order(), the order run_seeders() follows.
std::string auto_doc() {
  std::string doc = "the default: the seeders in turn, every plan found is a seed: ";
  doc += joined_names(auto_order(1));
  doc += " (priority only while no seed is on time); from ";
  doc += std::to_string(kPriorityFirstUavs);
  doc += " UAVs on ";
  doc += joined_names(auto_order(kPriorityFirstUavs));
  doc += " (two-velocity only while no seed is on time, one-at-a-time while there is none); a conflict-free "
         "nominal plan ends it; takes their parameters";
  return doc;
}

std::vector<ComponentInfo> make_built_in_catalog() {
  std::vector<ParamSpec> all;
  for (const auto& group :
       {two_velocity_params(), vertical_params(), roundabout_params(), one_at_a_time_params(), priority_params()})
    all.insert(all.end(), group.begin(), group.end());
  return {
      {"identity", "the nominal plan, offered only when it is conflict-free", {}},
      {"one-at-a-time",
       "the paper's seed: UAVs in conflict fly in turns while the others hover, ordered by who blocks whom, lifted "
       "over parked UAVs where no order works; always late",
       one_at_a_time_params()},
      {"two-velocity",
       "greedy, earliest conflict first: each UAV keeps its path and changes speed once, on time (ref. [28])",
       two_velocity_params()},
      {"vertical",
       "greedy, earliest conflict first: each UAV keeps its path's ground track and its timing and crosses its "
       "conflicts higher or lower (one waypoint per conflict leg, a waypoint-speed vector; else a cruise level over the "
       "leg's conflicts), on time",
       vertical_params()},
      {"roundabout",
       "UAVs whose conflicts cluster circle the point counter-clockwise on a slotted ring, on time where speeds "
       "allow (ref. [29]); for head-on and circle scenarios",
       roundabout_params()},
      {"priority",
       "prioritized space-time planner: UAVs one by one against those placed as moving obstacles, each taking its "
       "cheapest clear candidate (speed profiles, cruise levels, lateral offsets; late ones last); for dense traffic",
       priority_params()},
      {"auto", auto_doc(), all},
  };
}

// Built once: a solve reads it several times (each seeder `auto` runs).
const std::vector<ComponentInfo>& built_in_catalog() {
  static const std::vector<ComponentInfo> catalog = make_built_in_catalog();
  return catalog;
}

}  // namespace

ComponentInfo seeder_component(const std::string& name) {
  for (const ComponentInfo& info : built_in_catalog())
    if (info.name == name) return info;
  for (const SeederEntry& e : runtime_entries())
    if (e.info.name == name) return e.info;
  return component_of(seeder_catalog(), "seeder", name);  // throws: unknown seeder
}

std::unique_ptr<Seeder> make_seeder(const std::string& name, const ParamValues& params,
                                    std::optional<std::chrono::steady_clock::time_point> deadline) {
  // Checked against this seeder's own specs, whatever params were built against.
  const ParamValues v = checked_params(seeder_component(name), "seeder", params.values());
  const std::vector<SeederEntry> runtime = runtime_entries();
  for (const SeederEntry& e : runtime)
    if (e.info.name == name) return e.make(v, deadline);
  if (name == "identity") return std::make_unique<IdentitySeeder>();
  if (name == "one-at-a-time") return std::make_unique<OneAtATimeSeeder>(one_at_a_time_options(v));
  if (name == "two-velocity") return std::make_unique<TwoVelocitySeeder>(two_velocity_options(v));
  if (name == "vertical") return std::make_unique<VerticalSeeder>(vertical_options(v));
  if (name == "roundabout") return std::make_unique<RoundaboutSeeder>(roundabout_options(v));
  if (name == "priority") return std::make_unique<PriorityPlannerSeeder>(priority_options(v, deadline));
  // "auto": component_of() refused every other name.
  throw InputError("seeder 'auto' is every seeder in turn, keeping every plan: run_seeders() runs it "
                   "(seeders/auto_seeds.hpp)");
}

}  // namespace deconflict
