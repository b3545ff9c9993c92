#include "study/results.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "study/csv.hpp"

#include <algorithm>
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

}  // namespace

std::vector<std::string> runs_header(const Checkpoints& checkpoints) {
  std::vector<std::string> h = {"run_id",     "problem",  "uavs",           "optimizer",       "config",
                                "seed",       "cost",     "feasible",       "on_time",         "evaluations",
                                "wall_s",     "first_feasible_s", "cpu_s", "repetition", "set",         "set_name",
                                "instance",   "iterations", "improvements", "seed_cost",       "seed_origin",
                                "seed_s",     "variables", "conflicts_before", "conflicts_after", "length",
                                "speed",      "eta",      "collision"};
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

std::string run_row(const Study& study, const RunSpec& spec, const SolveResult& result, double cpu_s) {
  const StudyProblem& p = study.problems[static_cast<std::size_t>(spec.problem)];
  const StudyConfig& c = study.configs[static_cast<std::size_t>(spec.config)];
  const SolutionRecord& rec = result.record;
  const SolveSummary& s = result.summary;
  std::vector<std::string> f = {
      csv::number(spec.id),
      csv::field(p.name),
      csv::number(static_cast<long long>(p.uavs)),
      csv::field(c.options.optimizer),
      csv::field(c.label),
      csv::number(static_cast<long long>(spec.seed)),
      csv::number(rec.cost.total()),
      flag(rec.feasible),
      flag(rec.on_time),
      csv::number(s.evaluations),
      csv::number(s.total_s),
      csv::number(s.first_feasible_s),
      csv::number(cpu_s),
      csv::number(static_cast<long long>(spec.repetition)),
      csv::number(static_cast<long long>(p.set)),
      csv::field(study.problem_sets[static_cast<std::size_t>(p.set)].name),
      csv::number(static_cast<long long>(p.instance)),
      csv::number(s.iterations),
      csv::number(static_cast<long long>(rec.trace.size())),
      csv::number(s.seed_cost),
      csv::field(s.seed_origin),
      csv::number(s.seed_s),
      csv::number(static_cast<long long>(s.variables)),
      csv::number(static_cast<long long>(s.conflicts_before)),
      csv::number(static_cast<long long>(s.conflicts_after)),
      csv::number(rec.cost.length),
      csv::number(rec.cost.speed),
      csv::number(rec.cost.eta),
      csv::number(rec.cost.collision)};
  for (const long long e : study.checkpoints.evaluations)
    f.push_back(cost_at(rec.trace, [e](const TraceEntry& t) { return t.evaluations <= e; }));
  for (const double t : study.checkpoints.time_s)
    f.push_back(cost_at(rec.trace, [t](const TraceEntry& x) { return x.wall_s <= t; }));
  return csv::join(f);
}

std::string trace_rows(const Study& study, const RunSpec& spec, const SolveResult& result) {
  const StudyProblem& p = study.problems[static_cast<std::size_t>(spec.problem)];
  const StudyConfig& c = study.configs[static_cast<std::size_t>(spec.config)];
  // The fields every row of this run shares, formatted once.
  const std::string head = csv::number(spec.id) + "," + csv::field(p.name) + "," + csv::field(c.options.optimizer) +
                           "," + csv::field(c.label) + "," + csv::number(static_cast<long long>(spec.seed)) + ",";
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

}  // namespace deconflict
