#include "study/rows.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "solver/summary.hpp"
#include "study/csv.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <numeric>

namespace deconflict {

namespace {

std::string flag(bool b) { return b ? "1" : "0"; }

// The best cost at a checkpoint: that of the last trace entry `within` it,
// or nothing before the first solution.
template <class Within>
std::string cost_at(const Trace& trace, Within within) {
  std::optional<double> cost;
  for (const TraceEntry& e : trace) {
    if (!within(e)) break;
    cost = e.cost;
  }
  return csv::number(cost);
}

// The columns runs.csv takes from the run's summary (solver/summary.hpp),
// under the summary's names, in two groups around the run's own columns.
constexpr std::array<std::string_view, 6> kOutcomeColumns = {"cost",   "feasible", "on_time", "evaluations",
                                                               "wall_s", "first_feasible_s"};
constexpr std::array<std::string_view, 13> kEffortColumns = {
    "iterations", "improvements",    "seed_cost", "seed_origin", "seed_s", "variables", "conflicts_before",
    "conflicts_after", "length", "speed", "eta", "collision", "stop"};

// The summary's value of a column: the cost terms are its breakdown's and
// `stop` is its reason.
const nlohmann::json& summary_value(const nlohmann::json& summary, const std::string& column) {
  if (column == "stop") return summary.at("stop").at("reason");
  if (summary.contains(column)) return summary.at(column);
  return summary.at("breakdown").at(column);
}

// As a CSV field: booleans are 1/0, null (no seed, never feasible) is empty.
std::string summary_field(const nlohmann::json& summary, std::string_view column) {
  const nlohmann::json& value = summary_value(summary, std::string(column));
  if (value.is_null()) return "";
  if (value.is_boolean()) return flag(value.get<bool>());
  if (value.is_string()) return csv::field(value.get_ref<const std::string&>());
  if (value.is_number_integer()) return csv::number(value.get<long long>());
  return csv::number(value.get<double>());
}

// The runs.csv row of a finished run, without its '\n'.
std::string run_row(const PlannedRun& run, const SolveResult& result, double cpu_s) {
  const StudyProblem& p = *run.problem;
  const StudyConfig& c = *run.config;
  const nlohmann::json summary = summary_json(result);
  std::vector<std::string> f = {csv::number(run.id),
                                csv::field(p.name),
                                csv::number(static_cast<long long>(p.uavs)),
                                csv::field(c.options.optimizer),
                                csv::field(c.label),
                                csv::number(static_cast<long long>(run.seed))};
  for (const std::string_view name : kOutcomeColumns) f.push_back(summary_field(summary, name));
  f.insert(f.end(), {csv::number(cpu_s), csv::number(static_cast<long long>(run.repetition)),
                     csv::number(static_cast<long long>(p.set)), csv::field(run.set->name),
                     csv::number(static_cast<long long>(p.instance))});
  for (const std::string_view name : kEffortColumns) f.push_back(summary_field(summary, name));
  const Trace& trace = result.record.trace;
  for (const long long e : run.checkpoints->evaluations)
    f.push_back(cost_at(trace, [e](const TraceEntry& t) { return t.evaluations <= e; }));
  for (const double t : run.checkpoints->time_s)
    f.push_back(cost_at(trace, [t](const TraceEntry& x) { return x.wall_s <= t; }));
  return csv::join(f);
}

// Its traces.csv rows, each ending with '\n'.
std::string trace_rows(const PlannedRun& run, const SolveResult& result) {
  const StudyProblem& p = *run.problem;
  const StudyConfig& c = *run.config;
  // The fields every row of this run shares, formatted once.
  const std::string head = csv::number(run.id) + "," + csv::field(p.name) + "," + csv::field(c.options.optimizer) +
                           "," + csv::field(c.label) + "," + csv::number(static_cast<long long>(run.seed)) + ",";
  std::string tail = ",";  // built by += : GCC 12 warns wrongly (-Wrestrict) about "," + string
  tail += csv::number(static_cast<long long>(p.uavs));
  tail += '\n';
  std::string out;
  out.reserve(result.record.trace.size() * (head.size() + tail.size() + 48));
  for (const TraceEntry& e : result.record.trace) {
    out += head;
    out += csv::number(e.evaluations);
    out += ',';
    out += csv::number(e.wall_s);
    out += ',';
    out += csv::number(e.cost);
    out += ',';
    out += flag(e.feasible);
    out += ',';
    out += csv::number(e.iteration);
    out += tail;
  }
  return out;
}

}  // namespace

std::vector<std::string> runs_header(const Checkpoints& checkpoints) {
  std::vector<std::string> h = {"run_id", "problem", "uavs", "optimizer", "config", "seed"};
  h.insert(h.end(), kOutcomeColumns.begin(), kOutcomeColumns.end());
  h.insert(h.end(), {"cpu_s", "repetition", "set", "set_name", "instance"});
  h.insert(h.end(), kEffortColumns.begin(), kEffortColumns.end());
  for (const long long e : checkpoints.evaluations) h.push_back("cost_e" + std::to_string(e));
  for (const double t : checkpoints.time_s) h.push_back("cost_t" + csv::number(t));
  return h;
}

std::vector<std::string> traces_header() {
  return {"run_id", "problem", "optimizer", "config", "seed", "evaluations", "wall_s", "cost", "feasible",
          "iteration", "uavs"};
}

bool timing_column(const std::string& name) {
  return name == "wall_s" || name == "first_feasible_s" || name == "cpu_s" || name == "seed_s" ||
         name.rfind("cost_t", 0) == 0;
}

RunRows rows_of(const PlannedRun& run, const SolveResult& result, double cpu_s) {
  return {run_row(run, result, cpu_s) + "\n", trace_rows(run, result)};
}

std::size_t Table::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw InputError("results have no column '" + name + "'");
  return static_cast<std::size_t>(it - header.begin());
}

void Table::sort_by_id() {
  if (std::is_sorted(ids.begin(), ids.end())) return;
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  std::vector<long long> sorted_ids;
  std::vector<std::string_view> sorted_rows;
  sorted_ids.reserve(rows.size());
  sorted_rows.reserve(rows.size());
  for (const std::size_t k : order) {
    sorted_ids.push_back(ids[k]);
    sorted_rows.push_back(rows[k]);
  }
  ids = std::move(sorted_ids);
  rows = std::move(sorted_rows);
}

void write_table(const std::string& path, const Table& table) {
  AtomicFile file(path);
  std::string chunk = csv::join(table.header) + "\n";
  constexpr std::size_t kChunk = 1 << 20;
  for (const std::string_view row : table.rows) {
    chunk += row;
    chunk += '\n';
    if (chunk.size() >= kChunk) {
      file.write(chunk);
      chunk.clear();
    }
  }
  file.write(chunk);
  file.commit();
}

Table read_table(const std::string& path, const std::vector<std::string>& header, TableNotes& notes) {
  Table t;
  t.header = header;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return t;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  auto buffer = std::make_shared<std::string>(static_cast<std::size_t>(std::filesystem::file_size(path, ec)), '\0');
  in.read(buffer->data(), static_cast<std::streamsize>(buffer->size()));
  buffer->resize(static_cast<std::size_t>(in.gcount()));
  t.text.push_back(buffer);
  const std::string_view text = *buffer;
  if (text.empty()) return t;
  const std::size_t header_end = text.find('\n');
  const std::string expected = csv::join(header);
  if (header_end == std::string_view::npos) {  // cut short while writing the header
    if (!header.empty() && std::string_view(expected).substr(0, text.size()) == text) {
      ++notes.torn;
      return t;
    }
    throw InputError(path + ": no header line");
  }
  const std::string first(text.substr(0, header_end));
  if (header.empty()) {
    const auto fields = csv::split(first);
    if (!fields || fields->empty() || fields->front() != "run_id")
      throw InputError(path + ": not a study results file (its first column is not run_id)");
    t.header = *fields;
  } else if (first != expected) {
    throw InputError(path + ": its columns are not this study's (expected " + expected + ")");
  }
  std::size_t begin = header_end + 1;
  std::vector<std::string_view> fields;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) {
      ++notes.torn;
      break;
    }
    const std::string_view row = text.substr(begin, end - begin);
    begin = end + 1;
    const bool valid = csv::scan(row, fields) && fields.size() == t.header.size();
    const auto id = valid ? csv::to_integer(fields.front()) : std::optional<long long>();
    if (!id || *id < 0) {
      ++notes.invalid;
      continue;
    }
    t.ids.push_back(*id);
    t.rows.push_back(row);
  }
  return t;
}

namespace {

std::string first_line(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  return line;
}

// `old`'s rows with an empty field put in at column `at`, in a text of their own.
Table with_empty_column(const Table& old, std::vector<std::string> header, std::size_t at) {
  auto text = std::make_shared<std::string>();
  std::vector<std::size_t> ends;
  std::vector<std::string_view> fields;
  for (const std::string_view row : old.rows) {
    csv::scan(row, fields);  // valid: read_table() kept only rows of the old header's width
    if (at < fields.size()) {
      const auto split = static_cast<std::size_t>(fields[at].data() - row.data());
      *text += row.substr(0, split);
      *text += ',';
      *text += row.substr(split);
    } else {
      *text += row;
      *text += ',';
    }
    ends.push_back(text->size());
  }
  Table t{std::move(header), old.ids, {}, {text}};
  std::size_t begin = 0;
  for (const std::size_t end : ends) {
    t.rows.emplace_back(text->data() + begin, end - begin);
    begin = end;
  }
  return t;
}

}  // namespace

Table read_runs_table(const std::string& path, const Checkpoints& checkpoints, TableNotes& notes) {
  std::vector<std::string> header = runs_header(checkpoints);
  const auto stop = static_cast<std::size_t>(std::find(header.begin(), header.end(), "stop") - header.begin());
  std::vector<std::string> before = header;
  before.erase(before.begin() + static_cast<std::ptrdiff_t>(stop));
  if (first_line(path) != csv::join(before)) return read_table(path, header, notes);
  notes.without_stop = true;
  return with_empty_column(read_table(path, before, notes), std::move(header), stop);
}

}  // namespace deconflict
