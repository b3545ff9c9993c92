// `deconflict view SCENARIO [SOLUTION ...] --out FILE.html`: one self-
// contained HTML page that animates a plan in 3D and plots its margins,
// speeds and altitudes (apps/view/viewer.js draws it). Everything the page
// shows that needs the library is worked out here and embedded as data: the
// exact detector's conflicts, the cost breakdown per UAV and the separation
// margins over time (detectors/separation.hpp); the page only interpolates
// positions between trajectory points for drawing.
#include "apps/cli.hpp"
#include "apps/view_assets.hpp"
#include "core/cost.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "detectors/exact.hpp"
#include "detectors/separation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::cli {

namespace {

using nlohmann::json;

// At most this many plans side by side: the page has two views.
constexpr std::size_t kMaxShown = 2;

struct ViewOptions {
  std::string scenario;
  std::vector<std::string> solutions;
  std::vector<std::string> labels;
  std::string out;
  bool nominal = false;
  int samples = 600;
  int pairs = 40;
  double reach = 0.0;
};

// Decimals kept in the page: 0.1 mm and 0.1 ms are far below what a screen
// shows, and short numbers keep a 1,000-UAV page small.
double rounded(double x, double scale = 1e4) { return std::round(x * scale) / scale; }

json vec(const Vec3& p) { return json::array({rounded(p.x()), rounded(p.y()), rounded(p.z())}); }

json flat_points(const Trajectory4D& traj) {
  json out = json::array();
  for (const Point4D& q : traj.points())
    for (const double v : {q.t, q.p.x(), q.p.y(), q.p.z()}) out.push_back(rounded(v));
  return out;
}

json uav_json(const UavSpec& u) {
  json boxes = json::array();
  for (const Box& b : u.envelope.boxes())
    boxes.push_back({rounded(b.center.x()), rounded(b.center.y()), rounded(b.center.z()), rounded(b.half_size.x()),
                     rounded(b.half_size.y()), rounded(b.half_size.z())});
  json route = json::array();
  for (const Vec3& p : u.waypoints) route.push_back(vec(p));
  return {{"id", u.id},       {"start_time", u.start_time}, {"eta", u.eta},  {"speed_min", u.speed_min},
          {"speed_max", u.speed_max}, {"nominal_speed", u.nominal_speed()}, {"boxes", boxes}, {"route", route}};
}

}  // namespace

// Margins worth plotting: within twice the largest envelope of each other.
double default_reach(const Scenario& sc) {
  double largest = 0.0;
  for (const UavSpec& u : sc.uavs) largest = std::max(largest, 2.0 * u.envelope.bounds().half_size.maxCoeff());
  return std::max(2.0 * largest, 1e-3);
}

MarginSeries plan_margins(const Scenario& sc, const Solution& plan, const std::vector<Conflict>& conflicts,
                          int samples, int pairs, double reach) {
  std::vector<std::pair<double, double>> spans;
  for (const Conflict& c : conflicts) spans.emplace_back(c.t_begin, c.t_end);
  const auto times = margin_sample_times(plan, static_cast<std::size_t>(samples), spans);
  return margin_series(sc, plan, times, reach, static_cast<std::size_t>(pairs));
}

json margins_json(const MarginSeries& m) {
  json times = json::array(), worst = json::array(), wa = json::array(), wb = json::array();
  for (std::size_t k = 0; k < m.times.size(); ++k) {
    times.push_back(rounded(m.times[k]));
    worst.push_back(rounded(m.worst[k], 1e5));
    wa.push_back(m.worst_a[k]);
    wb.push_back(m.worst_b[k]);
  }
  json pairs = json::array();
  for (const PairMargins& p : m.closest) {
    json values = json::array();
    for (const double v : p.margin) values.push_back(std::isnan(v) ? json(nullptr) : json(rounded(v, 1e5)));
    pairs.push_back({{"a", p.a}, {"b", p.b}, {"least", rounded(p.least, 1e5)}, {"margin", values}});
  }
  return {{"times", times}, {"worst", worst}, {"worst_a", wa}, {"worst_b", wb}, {"pairs", pairs}};
}

namespace {

json plan_json(const Scenario& sc, const Solution& plan, const std::string& label, const ViewOptions& o,
               double reach) {
  const std::vector<Conflict> conflicts = ExactDetector().report(sc, plan);
  const CostBreakdown cost = evaluate_cost(sc, plan, conflict_severity(conflicts));
  json cj = json::array();
  for (const Conflict& c : conflicts)
    cj.push_back({c.a, c.b, rounded(c.t_begin), rounded(c.t_end), rounded(c.penetration, 1e5)});
  json trajectories = json::array(), length = json::array(), speed = json::array(), late = json::array();
  for (int i = 0; i < sc.size(); ++i) {
    const Trajectory4D& t = plan.trajectories[i];
    trajectories.push_back(flat_points(t));
    length.push_back(rounded(trajectory_length(t)));
    speed.push_back(rounded(sc.cost.k * speed_change_squared(sc.uavs[i], t)));
    late.push_back(rounded(t.end_time() - sc.uavs[i].eta));
  }
  const MarginSeries margins = plan_margins(sc, plan, conflicts, o.samples, o.pairs, reach);
  return {{"label", label},
          {"feasible", cost.collision == 0.0},
          {"on_time", on_time(sc, plan)},
          {"cost", {{"length", cost.length}, {"speed", cost.speed}, {"eta", cost.eta},
                    {"collision", cost.collision}, {"total", cost.total()}}},
          {"conflicts", cj},
          {"trajectories", trajectories},
          {"uav_length", length},
          {"uav_speed", speed},
          {"uav_late", late},
          {"margins", margins_json(margins)}};
}

// The template with each @NAME@ slot replaced by its text, in one pass over
// the template, so a slot's text (a UAV id, say) is never read as a slot.
std::string assemble(std::string_view page, const std::vector<std::pair<std::string, std::string_view>>& slots) {
  std::string out;
  std::size_t from = 0;
  for (std::size_t at = page.find('@'); at != std::string_view::npos; at = page.find('@', at + 1)) {
    for (const auto& [name, text] : slots) {
      if (page.compare(at + 1, name.size() + 1, name + "@") != 0) continue;
      out.append(page.substr(from, at - from));
      out.append(text);
      from = at + name.size() + 2;
      at = from - 1;
      break;
    }
  }
  out.append(page.substr(from));
  return out;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// JSON inside <script>: "</" would end the element early.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
}

int run_view(ViewOptions o) {
  if (view_assets::three.empty() || view_assets::dygraphs_js.empty())
    throw InputError(
        "view needs three.js and dygraphs, embedded when the build is configured: apt-get install libjs-three "
        "libjs-dygraphs, then configure and build again");
  const bool with_nominal = o.nominal || o.solutions.empty();
  const std::size_t shown_count = o.solutions.size() + (with_nominal ? 1 : 0);
  if (shown_count > kMaxShown) throw InputError("view: at most two plans (side by side), the nominal one included");
  if (!o.labels.empty() && o.labels.size() != shown_count)
    throw InputError("view: --label: one per plan shown (the nominal plan first)");
  if (o.samples < 2 || o.samples > 100000) throw InputError("view: --samples: from 2 to 100000");
  if (o.pairs < 0 || o.pairs > 100000) throw InputError("view: --pairs: from 0 to 100000");
  if (!(o.reach >= 0.0) || o.reach > 1e6) throw InputError("view: --reach: from 0 to 1e6 m");
  const Scenario sc = read_scenario(o.scenario);
  std::vector<std::pair<std::string, Solution>> plans;
  if (with_nominal) plans.emplace_back("nominal plan", nominal_plan(sc));
  for (const std::string& path : o.solutions)
    plans.emplace_back(std::filesystem::path(path).filename().string(), read_solution(path, sc));
  for (std::size_t k = 0; k < o.labels.size(); ++k) plans[k].first = o.labels[k];
  if (o.out.empty()) o.out = std::filesystem::path(o.scenario).stem().string() + ".view.html";

  const double reach = o.reach > 0.0 ? o.reach : default_reach(sc);
  json uavs = json::array();
  for (const UavSpec& u : sc.uavs) uavs.push_back(uav_json(u));
  json shown = json::array();
  for (const auto& [label, plan] : plans) shown.push_back(plan_json(sc, plan, label, o, reach));
  const json data = {{"scenario",
                      {{"name", sc.name},
                       {"presence", sc.presence == Presence::always ? "always" : "in_flight"},
                       {"workspace", {vec(sc.workspace.min), vec(sc.workspace.max)}},
                       {"uavs", uavs}}},
                     {"reach", reach},
                     {"plans", shown}};

  const std::string title = html_escaped(sc.name);
  // Names that are not UTF-8 are shown with replacement characters, not refused.
  const std::string embedded = script_safe(data.dump(-1, ' ', false, json::error_handler_t::replace));
  const std::string page = assemble(view_assets::page, {{"TITLE", title},
                                                        {"LICENCES", view_assets::licences},
                                                        {"DYGRAPHS_CSS", view_assets::dygraphs_css},
                                                        {"VIEWER_CSS", view_assets::viewer_css},
                                                        {"THREE", view_assets::three},
                                                        {"ORBIT_CONTROLS", view_assets::orbit_controls},
                                                        {"DYGRAPHS", view_assets::dygraphs_js},
                                                        {"DATA", embedded},
                                                        {"VIEWER", view_assets::viewer_js}});
  write_file_atomically(o.out, page);
  std::cout << o.out << "\n";
  return kExitOk;
}

}  // namespace

void add_view(CLI::App& app, Action& action) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view", "one self-contained HTML page: the plan animated in 3D, its conflicts, margins, speeds and altitudes");
  cmd->add_option("SCENARIO", o->scenario, "scenario file (docs/FORMATS.md)")->required();
  cmd->add_option("SOLUTION", o->solutions, "up to two solution files, side by side (none: the nominal plan)");
  cmd->add_option("--out", o->out, "the HTML file (default: SCENARIO's stem + .view.html)");
  cmd->add_flag("--nominal", o->nominal, "also show the nominal plan, first");
  cmd->add_option("--label", o->labels, "a name for each plan shown (default: its file name)");
  cmd->add_option("--samples", o->samples, "instants at which the margins are evaluated")->capture_default_str();
  cmd->add_option("--pairs", o->pairs, "closest pairs whose margins the page can plot")->capture_default_str();
  cmd->add_option("--reach", o->reach,
                  "margins above this are not examined (m; default: twice the largest envelope)");
  cmd->callback([o, &action] { action = [o] { return run_view(*o); }; });
}

}  // namespace deconflict::cli
