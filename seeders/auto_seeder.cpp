#include "seeders/auto_seeder.hpp"

#include "core/cost.hpp"
#include "seeders/identity.hpp"
#include "seeders/one_at_a_time.hpp"
#include "seeders/priority_planner.hpp"
#include "seeders/roundabout.hpp"
#include "seeders/two_velocity.hpp"
#include "seeders/vertical.hpp"

#include <limits>
#include <sstream>

namespace deconflict {

namespace {

std::vector<std::unique_ptr<Seeder>> default_candidates() {
  std::vector<std::unique_ptr<Seeder>> c;
  c.push_back(std::make_unique<IdentitySeeder>());
  c.push_back(std::make_unique<TwoVelocitySeeder>());
  c.push_back(std::make_unique<VerticalSeeder>());
  c.push_back(std::make_unique<RoundaboutSeeder>());
  c.push_back(std::make_unique<OneAtATimeSeeder>());
  c.push_back(std::make_unique<PriorityPlannerSeeder>());
  return c;
}

}  // namespace

AutoSeeder::AutoSeeder(std::vector<std::unique_ptr<Seeder>> candidates) : candidates_(std::move(candidates)) {}

AutoSeeder::AutoSeeder() : AutoSeeder(default_candidates()) {}

SeedResult AutoSeeder::seed(const Scenario& scenario, const Detector& detector) const {
  // The nominal plan's cost is a lower bound of every plan's: routes are
  // shortest, no speed changes, no lateness. A seed that reaches it ends the search.
  const double floor = evaluate_cost(scenario, nominal_plan(scenario), 0.0).total();
  std::optional<Solution> best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::string best_name;
  std::ostringstream tried;
  for (const auto& candidate : candidates_) {
    SeedResult r = candidate->seed(scenario, detector);
    tried << (tried.tellp() > 0 ? "; " : "");
    if (!r.solution) {
      tried << r.note;
      continue;
    }
    const double cost = evaluate_cost(scenario, *r.solution, detector.severity(scenario, *r.solution)).total();
    tried << candidate->name() << " " << cost;
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(r.solution);
      best_name = candidate->name();
    }
    if (best_cost <= floor) break;
  }
  if (!best) return SeedResult{std::nullopt, "auto: every seeder failed (" + tried.str() + ")"};
  std::ostringstream note;
  note << "auto: " << best_name << " (cost " << best_cost << "; tried " << tried.str() << ")";
  return SeedResult{std::move(best), note.str()};
}

}  // namespace deconflict
