// The third step of a study: a plan's runs (study/plan.hpp) executed into
// its output folder, resumably, and the folders of a study's shards merged.
//
// The folder holds study.json (a copy of the study file), run.json (which
// shard, how many runs), runs.csv and traces.csv (study/rows.hpp) and,
// once every run of the folder's shard is done, the report
// (study/report.hpp): the rows sorted by run id and ioh/. A study with
// "solutions": true also gets solutions/RUN_ID.json (docs/FORMATS.md, plus
// run_id, problem and config) and scenarios/PROBLEM.json. Runs go in
// parallel on TBB, each single-threaded so their wall times are comparable;
// each finished run's rows are appended with one write per file under a
// lock, so a kill loses only the runs in flight. Running again skips the
// runs already in runs.csv; a folder made from another study file, or
// another shard, is refused. Under MPI (`study run`, apps/cmd_study.cpp)
// each rank executes one shard and rank 0 merges the folders the others
// send it packed as bytes.
#pragma once

#include "study/plan.hpp"

#include <functional>
#include <string>
#include <vector>

namespace deconflict {

struct StudyProgress {
  long long done = 0;      // runs of the shard done, including those found done
  long long total = 0;     // runs in the shard
  long long resumed = 0;   // found done when the run started
  double elapsed_s = 0.0;  // since this run_study began running
};

struct StudyRunOptions {
  std::string out;          // the output folder (created when missing)
  int jobs = 0;             // runs at once; 0 = one per core
  // Told after every finished run (under the results lock: keep it short).
  std::function<void(const StudyProgress&)> on_progress;
  // Polled between runs and inside them; true ends the study early. Runs
  // it cuts short are not recorded.
  std::function<bool()> stop_requested;
};

struct StudyRunSummary {
  long long total = 0;      // runs in the shard
  long long resumed = 0;    // already done in the folder
  long long ran = 0;        // done by this call
  bool complete = false;    // every run of the shard is in runs.csv
  int jobs = 1;
  double wall_s = 0.0;      // this whole call: checking the folder, the runs, sorting and the IOH export
  double runs_s = 0.0;      // from the first run started to the last finished
  double run_s_sum = 0.0;   // sum of the wall times of the solve() calls done here
  double run_cpu_s_sum = 0.0;  // and of their CPU times
  int dropped_lines = 0;    // torn or invalid lines removed on resume
};

// Executes the runs of the plan that the folder options.out does not hold yet.
StudyRunSummary run_study(const StudyPlan& plan, const StudyRunOptions& options);

struct MergeSummary {
  long long total = 0;    // runs of the whole study
  long long merged = 0;   // distinct runs found
  long long duplicates = 0;  // rows of a run already taken from an earlier folder
  int dropped_lines = 0;
};

// Combines study folders of one study (shards, partial runs) into `out`,
// which must not exist or be empty. The result is a whole-study folder: rows
// sorted by run id, the IOH export, and resumable by `study run` when runs
// are missing.
MergeSummary merge_study_folders(const std::vector<std::string>& inputs, const std::string& out);

// The same merge into `out` when it need not be empty: a folder of this
// study (its results are replaced) or holding other things (an MPI run's
// .ranks/, which stays). The merge is written into `scratch` (new or
// removed first; inside `out`, so that the moves are renames), then moved
// in. Refuses an `out` of another study, as `study run` does.
MergeSummary merge_study_folders_over(const std::vector<std::string>& inputs, const std::string& out,
                                      const std::string& scratch);

// Throws InputError when `dir` holds another study's folder, or results
// without a study.json: the folders `study run` refuses to go on with.
void check_study_folder(const StudySpec& study, const std::string& dir);

// The files of a study folder that merging it needs (study.json, run.json,
// runs.csv, traces.csv, solutions/ and scenarios/; not ioh/, which a merge
// writes anew) as one string of bytes, and such a string written back as a
// new folder `dir` (whatever was there is removed): how `study run` under
// MPI brings every rank's folder to rank 0 without a shared file system.
std::string pack_study_folder(const std::string& dir);
void unpack_study_folder(const std::string& packed, const std::string& dir);

}  // namespace deconflict
