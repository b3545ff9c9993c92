// The last step of a study: once every run of a folder is in
// (study/execution.hpp), its result files (study/rows.hpp) written sorted
// by run id, and its traces exported in the IOHprofiler format, so
// IOHanalyzer reads them as it reads IOHexperimenter's output (its analyzer
// logger, improvement triggered, JSON meta files):
//
//   DIR/ioh/<configuration>/IOHprofiler_f<F>_<set>.json
//   DIR/ioh/<configuration>/data_f<F>_<set>/IOHprofiler_f<F>_DIM<uavs>.dat
//
// One folder per optimizer configuration (IOHanalyzer's algorithm); one
// "function" per problem set (F = its index + 1, named by its family,
// folder or suite); the dimension is the UAV count (so that every
// configuration's runs on a problem share one dimension, whatever it
// changes); a scenario is an instance, numbered from 1 within its set and
// UAV count (in the order of its index, then its name: a suite's indices
// count within each family); every repetition on it is one more run. A .dat
// file holds one block per run, in the meta file's order: the header line
// "evaluations raw_y wall_s", then one line per improvement of the best
// cost (minimised) with the wall time it came at, and a last line at the
// run's final evaluation count and wall time when the last improvement came
// earlier, as IOHanalyzer needs for expected running times (it takes the
// budget from the data file's largest count; the meta file's "evals" is that
// last line's). Evaluation counts start at 1, as IOH's do.
//
// raw_y is the cost, or in relative precision the gap (cost - f*) / |f*| to
// a best-known cost f* per problem, so that IOHanalyzer's targets are
// precisions that mean the same on every instance. Both are of the
// penalised cost while the plan is infeasible: what the optimizer minimises.
//
// Give IOHanalyzer DIR/ioh (or a zip of it), not DIR: it takes every .json
// file below the folder it is given for a meta file, and DIR's study.json and
// run.json are not.
#pragma once

#include "study/rows.hpp"

#include <map>
#include <string>

namespace deconflict {

// A finished folder's report: runs.csv and traces.csv of DIR replaced by
// these rows sorted by run id (a run's traces keep their order), and DIR/ioh
// by their export in raw costs.
void write_report(const std::string& dir, Table runs, Table traces);

// Replaces DIR/ioh with the export of these runs and their traces (files in
// study/rows.hpp's columns), raw_y the cost.
void write_ioh_export(const Table& runs, const Table& traces, const std::string& dir);

// Replaces `folder` with the export in relative precision to `best` (f* by
// problem name): raw_y = max(cost - f*, 0) / |f*| (/ 1 when f* is 0), 0
// below 1e-12 (the same plan read back may cost a few ulps more). The runs
// of a problem without an f* are left out; returns how many.
long long write_ioh_precision(const Table& runs, const Table& traces, const std::map<std::string, double>& best,
                              const std::string& folder);

// Every cost of a best-known table's "instances" (bench/suite/SUITE-best.json,
// or any file of that shape) by instance name; InputError for another file.
std::map<std::string, double> read_best_costs(const std::string& path);

}  // namespace deconflict
