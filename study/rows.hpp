// The fourth step of a study: a finished run (a run of study/plan.hpp and
// the SolveResult study/execution.hpp got for it) as rows of its folder's
// result files, runs.csv (one row per run) and traces.csv (one row per
// improvement), both with a leading run_id column; and those files read
// back. Rows are appended as runs finish, one run at a time, so a file cut
// short by a kill loses at most the last, torn, line; a run counts as done
// only once its runs.csv row is complete (its traces.csv rows are written
// first).
//
// runs.csv: run_id, then docs/FORMATS.md's problem, uavs, optimizer, config, seed,
// cost, feasible, on_time, evaluations, wall_s, first_feasible_s, then
// cpu_s (the run's thread CPU time: comparable even on a busy machine),
// repetition, set, set_name, instance, iterations, improvements, seed_cost,
// seed_origin, seed_s, variables, conflicts_before, conflicts_after, length,
// speed, eta, collision, stop (the stop reason), and one cost_eN / cost_tS
// column per checkpoint (the best cost after N evaluations / S seconds; the
// final one for a run that ended before; empty before the first solution).
// The result columns are the run's summary fields (solver/summary.hpp).
// traces.csv: run_id, docs/FORMATS.md's problem, optimizer, config, seed,
// evaluations, wall_s, cost, feasible, then iteration, uavs.
#pragma once

#include "solver/solve.hpp"
#include "study/plan.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict {

// The result files' names in a study folder.
inline constexpr const char* kRunsFile = "runs.csv";
inline constexpr const char* kTracesFile = "traces.csv";

std::vector<std::string> runs_header(const Checkpoints& checkpoints);
std::vector<std::string> traces_header();
// Columns that depend on the machine's speed (wall and CPU times, time checkpoints):
// all others are the same for the same study, however it was run.
bool timing_column(const std::string& name);

// A finished run's rows, each ending with '\n'.
struct RunRows {
  std::string run;     // its runs.csv row
  std::string traces;  // its traces.csv rows, one per improvement
};

// The rows of `run`, which came to `result` in cpu_s of CPU time.
RunRows rows_of(const PlannedRun& run, const SolveResult& result, double cpu_s);

// A results file in memory: its header and its complete rows with their
// ids. Rows are views into the text of the files read (a big study's
// traces.csv is over a hundred megabytes: it is held once, never copied row
// by row); copies of a table share that text.
struct Table {
  std::vector<std::string> header;
  std::vector<long long> ids;
  std::vector<std::string_view> rows;                   // each without '\n'
  std::vector<std::shared_ptr<const std::string>> text;  // what the rows point into

  // Index of a column; InputError naming it when there is none.
  std::size_t column(const std::string& name) const;
  void sort_by_id();  // stable: a run's traces keep their order
  // An empty table with the same header, sharing the text (to pick rows into).
  Table empty_like() const { return Table{header, {}, {}, text}; }
};

// Writes header and rows to path atomically (all of it or the old file),
// streaming rather than building the whole file in memory.
void write_table(const std::string& path, const Table& table);

struct TableNotes {
  int torn = 0;     // a last line without '\n' (a write cut short), dropped
  int invalid = 0;  // lines that are not a row of this header, dropped
  bool without_stop = false;  // a runs.csv of before its stop column, read with it empty: rewrite it
};

// Reads path, whose header must be `header` (InputError otherwise). A missing
// or empty file is an empty table. With an empty `header`, takes the file's.
Table read_table(const std::string& path, const std::vector<std::string>& header, TableNotes& notes);

// A study's runs.csv, as read_table() with runs_header(checkpoints); one
// written before runs.csv had its stop column is read too, each row with an
// empty stop (the reason was not recorded then), so that its folder resumes.
Table read_runs_table(const std::string& path, const Checkpoints& checkpoints, TableNotes& notes);

}  // namespace deconflict
