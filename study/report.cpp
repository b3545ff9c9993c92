#include "study/report.hpp"

#include "core/error.hpp"
#include "core/json_io.hpp"
#include "study/csv.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>

namespace deconflict {

namespace {

namespace fs = std::filesystem;

// The IOHexperimenter version whose meta file layout this follows.
// IOHanalyzer reads the "evaluations raw_y" data files only for meta files of
// version 0.3.3 or later (compareVersion(version, "0.3.3") >= 0 in its
// check_format and DataSetList, then read_IOH_v1plus); an older or missing
// version sends it to the five-column "function evaluation" reader, which
// rejects these files.
constexpr const char* kIohFormatVersion = "0.3.3";
constexpr const char* kBlockHeader = "evaluations raw_y wall_s\n";
// Relative gaps below this are rounding, not worse plans.
constexpr double kRounding = 1e-12;

struct RunInfo {
  long long id = 0;
  std::string problem;
  std::string config;
  int set = 0;
  std::string set_name;
  int uavs = 0;
  int instance = 0;  // runs.csv's, then IOH's (number_instances)
  long long evaluations = 0;
  double cost = 0.0;
  double wall_s = 0.0;
};

struct Point {
  long long evaluations;
  double cost;
  double wall_s;
};

// Each run's improvements by run id.
using Traces = std::unordered_map<long long, std::vector<Point>>;

// raw_y of a run's cost: the cost itself, or its gap to the problem's f*.
using RawY = std::function<double(const RunInfo&, double)>;

std::string safe_name(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '-' || c == '+' || c == '=';
    out += ok ? c : '_';
  }
  return out.empty() ? "_" : out;
}

std::vector<std::string> fields_of(const Table& t, std::size_t k) {
  auto f = csv::split(t.rows[k]);
  if (!f) throw InputError("results: row of run " + std::to_string(t.ids[k]) + " is not valid CSV");
  return std::move(*f);
}

long long integer_of(std::string_view text, long long id) {
  const auto v = csv::to_integer(text);
  if (!v) throw InputError("results: run " + std::to_string(id) + ": '" + std::string(text) + "' is not a whole number");
  return *v;
}

double number_of(std::string_view text, long long id) {
  const auto v = csv::to_double(text);
  if (!v) throw InputError("results: run " + std::to_string(id) + ": '" + std::string(text) + "' is not a number");
  return *v;
}

std::vector<RunInfo> read_runs(const Table& runs) {
  const std::size_t problem = runs.column("problem"), config = runs.column("config"), set = runs.column("set"),
                    set_name = runs.column("set_name"), uavs = runs.column("uavs"), instance = runs.column("instance"),
                    evaluations = runs.column("evaluations"), cost = runs.column("cost"),
                    wall_s = runs.column("wall_s");
  std::vector<RunInfo> out;
  out.reserve(runs.rows.size());
  for (std::size_t k = 0; k < runs.rows.size(); ++k) {
    const std::vector<std::string> f = fields_of(runs, k);
    const long long id = runs.ids[k];
    out.push_back(RunInfo{id, f[problem], f[config], static_cast<int>(integer_of(f[set], id)), f[set_name],
                          static_cast<int>(integer_of(f[uavs], id)), static_cast<int>(integer_of(f[instance], id)),
                          integer_of(f[evaluations], id), number_of(f[cost], id), number_of(f[wall_s], id)});
  }
  return out;
}

// IOH's instance numbers, from 1 within a set and UAV count, in the order of
// runs.csv's instance index then name: a suite's index counts within a family
// and UAV count, so that two families' first instances would otherwise share
// one number in the suite's function.
void number_instances(std::vector<RunInfo>& runs) {
  std::map<std::pair<int, int>, std::map<std::pair<int, std::string>, int>> numbers;
  for (const RunInfo& r : runs) numbers[{r.set, r.uavs}][{r.instance, r.problem}] = 0;
  for (auto& [cell, problems] : numbers) {
    int next = 0;
    for (auto& [problem, number] : problems) number = ++next;
  }
  for (RunInfo& r : runs) r.instance = numbers[{r.set, r.uavs}][{r.instance, r.problem}];
}

Traces read_traces(const Table& traces) {
  const std::size_t evaluations = traces.column("evaluations"), cost = traces.column("cost"),
                    wall_s = traces.column("wall_s");
  Traces out;
  std::vector<std::string_view> f;  // numbers are never quoted: views are their values
  for (std::size_t k = 0; k < traces.rows.size(); ++k) {
    const long long id = traces.ids[k];
    if (!csv::scan(traces.rows[k], f) || f.size() != traces.header.size())
      throw InputError("results: a trace row of run " + std::to_string(id) + " is not valid CSV");
    std::vector<Point>& points = out[id];
    // IOH counts evaluations from 1 (IOHanalyzer drops running times below 1:
    // a best found before the first evaluation, as by a decomposition with
    // nothing to solve, is the first evaluation's).
    const Point p{std::max(integer_of(f[evaluations], id), 1LL), number_of(f[cost], id), number_of(f[wall_s], id)};
    // Two improvements at one evaluation count: IOH keeps one line per count
    // (IOHanalyzer's dcast of evaluations by run needs them unique).
    if (!points.empty() && points.back().evaluations == p.evaluations) points.back() = p;
    else points.push_back(p);
  }
  return out;
}

// One run's block of a .dat file, with what the meta file says of the run.
struct Block {
  std::string text;
  long long evals = 0;  // its last line's count: the run's final evaluation count
  Point best{};         // the last improvement (its raw_y), or that of the final cost of a run with no trace
};

std::string block_line(long long evaluations, double raw_y, double wall_s) {
  return csv::number(evaluations) + " " + csv::number(raw_y) + " " + csv::number(wall_s) + "\n";
}

Block run_block(const RunInfo& run, const std::vector<Point>* points, const RawY& raw_y) {
  Block b;
  b.text = kBlockHeader;
  long long last = 0;
  double best = raw_y(run, run.cost);
  if (points != nullptr)
    for (const Point& p : *points) {
      best = raw_y(run, p.cost);
      b.text += block_line(p.evaluations, best, p.wall_s);
      last = p.evaluations;
    }
  // IOHanalyzer takes a run's budget from the last line of its block: one at
  // the final count when the last improvement came earlier (or there was none).
  b.evals = std::max({run.evaluations, last, 1LL});
  if (last < b.evals) b.text += block_line(b.evals, best, run.wall_s);
  b.best = {last > 0 ? last : b.evals, best, run.wall_s};
  return b;
}

double relative_gap(double cost, double best) {
  const double gap = std::max(cost - best, 0.0) / (best != 0.0 ? std::abs(best) : 1.0);
  return gap < kRounding ? 0.0 : gap;
}

// Replaces root with the export of `infos` (their traces in `points`), raw_y
// as raw_y() makes it; `info` is each algorithm's description.
void write_export(const std::vector<const RunInfo*>& infos, const Traces& points, const fs::path& root,
                  const RawY& raw_y, const std::string& info) {
  // configuration -> set -> UAV count -> runs, each in run-id order.
  std::map<std::string, std::map<int, std::map<int, std::vector<const RunInfo*>>>> groups;
  for (const RunInfo* r : infos) groups[r->config][r->set][r->uavs].push_back(r);

  std::error_code ec;
  fs::remove_all(root, ec);
  if (ec) throw InputError(root.string() + ": cannot remove the old export: " + ec.message());
  std::set<std::string> folders;
  for (auto& [config, sets] : groups) {
    std::string folder = safe_name(config);
    for (int k = 2; !folders.insert(folder).second; ++k) folder = safe_name(config) + "-" + std::to_string(k);
    for (auto& [set, dims] : sets) {
      const std::string set_name = safe_name(dims.begin()->second.front()->set_name);
      const std::string fid = std::to_string(set + 1);
      const std::string data_dir = "data_f" + fid + "_" + set_name;
      nlohmann::json meta = {{"version", kIohFormatVersion},
                             {"suite", "deconflict"},
                             {"function_id", set + 1},
                             {"function_name", set_name},
                             {"maximization", false},
                             {"algorithm", {{"name", config}, {"info", info}}},
                             {"attributes", {"evaluations", "raw_y", "wall_s"}},
                             {"scenarios", nlohmann::json::array()}};
      for (auto& [uavs, list] : dims) {
        std::sort(list.begin(), list.end(), [](const RunInfo* a, const RunInfo* b) { return a->id < b->id; });
        const std::string dat = data_dir + "/IOHprofiler_f" + fid + "_DIM" + std::to_string(uavs) + ".dat";
        nlohmann::json scenario = {{"dimension", uavs}, {"path", dat}, {"runs", nlohmann::json::array()}};
        std::string text;
        for (const RunInfo* r : list) {
          const auto it = points.find(r->id);
          const Block b = run_block(*r, it == points.end() ? nullptr : &it->second, raw_y);
          text += b.text;
          scenario["runs"].push_back(
              {{"instance", r->instance},
               {"evals", b.evals},
               {"best", {{"evals", b.best.evaluations}, {"y", b.best.cost}, {"x", nlohmann::json::array()}}}});
        }
        fs::create_directories(root / folder / data_dir);
        write_file_atomically((root / folder / dat).string(), text);
        meta["scenarios"].push_back(std::move(scenario));
      }
      write_file_atomically((root / folder / ("IOHprofiler_f" + fid + "_" + set_name + ".json")).string(),
                            meta.dump(1) + "\n");
    }
  }
}

}  // namespace

void write_report(const std::string& dir, Table runs, Table traces) {
  runs.sort_by_id();
  traces.sort_by_id();
  write_table((fs::path(dir) / kRunsFile).string(), runs);
  write_table((fs::path(dir) / kTracesFile).string(), traces);
  write_ioh_export(runs, traces, dir);
}

void write_ioh_export(const Table& runs, const Table& traces, const std::string& dir) {
  std::vector<RunInfo> infos = read_runs(runs);
  number_instances(infos);
  std::vector<const RunInfo*> all;
  for (const RunInfo& r : infos) all.push_back(&r);
  write_export(all, read_traces(traces), fs::path(dir) / "ioh", [](const RunInfo&, double cost) { return cost; },
               "deconflict study");
}

long long write_ioh_precision(const Table& runs, const Table& traces, const std::map<std::string, double>& best,
                              const std::string& folder) {
  std::vector<RunInfo> infos = read_runs(runs);
  number_instances(infos);
  std::vector<const RunInfo*> known;
  for (const RunInfo& r : infos)
    if (best.contains(r.problem)) known.push_back(&r);
  write_export(known, read_traces(traces), folder,
               [&best](const RunInfo& run, double cost) { return relative_gap(cost, best.at(run.problem)); },
               "deconflict study, relative precision");
  return static_cast<long long>(infos.size() - known.size());
}

std::map<std::string, double> read_best_costs(const std::string& path) {
  const nlohmann::json table = read_json_file(path);
  if (!table.is_object() || !table.contains("instances") || !table["instances"].is_object())
    throw InputError(path + ": not a best-known table (needs \"instances\")");
  std::map<std::string, double> costs;
  for (const auto& [name, entry] : table["instances"].items()) {
    if (!entry.is_object() || !entry.contains("cost")) continue;
    if (!entry["cost"].is_number()) throw InputError(path + ": " + name + ".cost: not a number");
    costs[name] = entry["cost"].get<double>();
  }
  return costs;
}

}  // namespace deconflict
