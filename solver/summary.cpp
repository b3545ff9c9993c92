#include "solver/summary.hpp"

#include "core/number_text.hpp"

#include <cmath>
#include <sstream>

namespace deconflict {

namespace {

using nlohmann::json;

json optional_number(const std::optional<double>& value) { return value ? json(*value) : json(); }

// Per stage its name, evaluations, iterations, wall time (s) and the best
// cost once it had ended (null before any solution).
json stages_json(const std::vector<StageUse>& stages) {
  json out = json::array();
  for (const StageUse& u : stages)
    out.push_back({{"name", u.name},
                   {"evaluations", u.evaluations},
                   {"iterations", u.iterations},
                   {"wall_s", u.wall_s},
                   {"best_cost", std::isfinite(u.best_cost) ? json(u.best_cost) : json()}});
  return out;
}

std::string cost_or_dash(double cost) { return std::isfinite(cost) ? fixed(cost, 4) : std::string("-"); }

}  // namespace

json summary_json(const SolveResult& result, const std::optional<std::string>& out) {
  const SolveSummary& s = result.summary;
  const SolutionRecord& r = result.record;
  json j = {{"scenario", s.scenario},
            {"out", out ? json(*out) : json()},
            {"optimizer", r.optimizer},
            {"seeder", r.seeder},
            {"cost", r.cost.total()},
            {"breakdown", cost_to_json(r.cost)},
            {"feasible", r.feasible},
            {"on_time", r.on_time},
            {"uavs", s.uavs},
            {"variables", s.variables},
            {"conflicts_before", s.conflicts_before},
            {"conflicts_after", s.conflicts_after},
            {"components", s.components},
            {"seeds", s.seeds},
            {"seed_cost", optional_number(s.seed_cost)},
            {"seed_origin", s.seed_origin},
            {"seeder_note", s.seed_note},
            {"seed_s", s.seed_s},
            {"evaluations", s.evaluations},
            {"iterations", s.iterations},
            {"improvements", r.trace.size()},
            {"first_feasible_s", optional_number(s.first_feasible_s)},
            {"wall_s", s.wall_s},
            {"stop", {{"reason", stop_reason_name(s.stop)}, {"message", s.stop_message}}}};
  if (!s.stages.empty()) j["stages"] = stages_json(s.stages);
  return j;
}

std::string summary_text(const SolveResult& result, const std::optional<std::string>& written) {
  const SolveSummary& s = result.summary;
  const SolutionRecord& r = result.record;
  std::ostringstream out;
  out << s.scenario << ": " << s.uavs << " UAVs (" << s.variables << " variable), conflicting pairs "
      << s.conflicts_before << " -> " << s.conflicts_after << "\n";
  out << "  seed    " << (r.seeder.empty() ? "none" : r.seeder) << "  cost "
      << (s.seed_cost ? fixed(*s.seed_cost, 4) : std::string("-")) << "  (" << fixed(s.seed_s * 1e3, 2) << " ms)"
      << (s.seed_note.empty() ? "" : "  " + s.seed_note) << "\n";
  out << "  result  " << r.optimizer << "  cost " << fixed(r.cost.total(), 4) << "  (length "
      << fixed(r.cost.length, 3) << ", speed " << fixed(r.cost.speed, 3) << ", eta " << fixed(r.cost.eta, 3)
      << ", collision " << fixed(r.cost.collision, 3) << ")\n";
  out << "  " << (r.feasible ? "feasible" : "NOT feasible") << ", " << (r.on_time ? "on time" : "late") << ", "
      << s.evaluations << " evaluations, " << s.iterations << " iterations, " << fixed(s.wall_s, 3) << " s\n";
  for (const StageUse& u : s.stages)
    out << "  stage   " << u.name << "  " << u.evaluations << " evaluations, " << u.iterations << " iterations, "
        << fixed(u.wall_s, 3) << " s, best " << cost_or_dash(u.best_cost) << "\n";
  out << "  stop    " << stop_reason_name(s.stop) << ": " << s.stop_message << "\n";
  if (written) out << "  wrote " << *written << "\n";
  return out.str();
}

json solution_fields(const SolveResult& result) {
  const json summary = summary_json(result);
  json fields = json::object();
  for (const char* key : {"variables", "evaluations", "iterations", "seed_origin", "stop", "wall_s"})
    fields[key] = summary.at(key);
  if (!result.summary.seed_note.empty()) fields["seeder_note"] = summary.at("seeder_note");
  if (summary.contains("stages")) fields["stages"] = summary.at("stages");
  return fields;
}

}  // namespace deconflict
