// The second step of a study: its spec (study/spec.hpp) unrolled into the
// list of its runs, every (problem x configuration x repetition), numbered
// problem-major, then configuration, then repetition, so that run i is the
// same (problem, configuration, seed) for the same study file: shards,
// resuming and merging all rest on that order. A plan holds the spec and
// one shard of its runs; each run is made when asked for (a study may hold
// ten million) and carries all that executing it (study/execution.hpp) and
// writing its rows (study/rows.hpp) need.
#pragma once

#include "study/spec.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace deconflict {

// Run i belongs to shard `index` (1..count) when i % count == index - 1.
struct Shard {
  int index = 1;
  int count = 1;
  bool whole() const { return count == 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "K/N" with 1 <= K <= N; InputError otherwise.
Shard parse_shard(const std::string& text);

// One run: where it stands in the study and what it solves, under what
// options and with which names its rows are written. The pointers are into
// the spec its plan holds.
struct PlannedRun {
  long long id = 0;
  int repetition = 0;
  std::uint64_t seed = 0;                    // the study's first seed + the repetition
  const StudyProblem* problem = nullptr;     // its scenario, name, UAV count and instance
  const ProblemSet* set = nullptr;           // the entry of "problems" it comes from
  const StudyConfig* config = nullptr;       // its label and options
  const Budget* budget = nullptr;            // the study's
  const Checkpoints* checkpoints = nullptr;  // the study's: where runs.csv reads the best cost

  // The configuration's options with the study's budget and this run's
  // seed, on one core so that the wall times of runs made side by side compare.
  SolveOptions solve_options() const;
};

// The runs of one shard of a study, in id order, with the spec they come
// from. Copies share the spec: a run's pointers hold while any copy lives.
class StudyPlan {
 public:
  const StudySpec& spec() const { return *spec_; }
  const Shard& shard() const { return shard_; }
  long long total() const { return total_; }  // runs of the whole study
  long long size() const;                     // runs of the shard
  // The shard's k-th run's id (0 <= k < size()).
  long long id(long long k) const { return shard_.index - 1 + k * shard_.count; }
  // Whether run `id` of the study is one of the shard's.
  bool holds(long long id) const { return id >= 0 && id < total_ && id % shard_.count == shard_.index - 1; }
  // Run `id` of the study (0 <= id < total()), of this shard or not.
  PlannedRun run(long long id) const;

 private:
  friend StudyPlan plan_study(StudySpec spec, Shard shard);
  StudyPlan(std::shared_ptr<const StudySpec> spec, Shard shard);

  std::shared_ptr<const StudySpec> spec_;
  Shard shard_;
  long long total_ = 0;
};

// The plan of shard `shard` of the study; InputError for a shard outside 1..count.
StudyPlan plan_study(StudySpec spec, Shard shard = {});

}  // namespace deconflict
