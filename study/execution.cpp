#include "study/execution.hpp"

#include "core/error.hpp"
#include "core/json_io.hpp"
#include "study/csv.hpp"
#include "study/report.hpp"
#include "study/rows.hpp"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sys/file.h>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <unistd.h>

namespace deconflict {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kStudyCopy = "study.json";
const char* const kRunMeta = "run.json";
const char* const kSolutions = "solutions";
const char* const kScenarios = "scenarios";
// The first line of pack_study_folder's bytes.
const char* const kPackMagic = "deconflict study folder 1\n";

std::string solution_path(const fs::path& dir, long long id) {
  return (dir / kSolutions / (std::to_string(id) + ".json")).string();
}

// A scenario's file name: its name, with path separators made harmless.
std::string scenario_file(const std::string& name) {
  std::string file = name;
  std::replace(file.begin(), file.end(), '/', '_');
  return file + ".json";
}

// Copies every file of from/sub whose name `keep` accepts into to/sub.
void copy_files(const fs::path& from, const fs::path& to, const char* sub,
                const std::function<bool(const fs::path&)>& keep) {
  std::error_code ec;
  if (!fs::is_directory(from / sub, ec)) return;
  fs::create_directories(to / sub);
  for (const auto& e : fs::directory_iterator(from / sub))
    if (e.is_regular_file() && keep(e.path()) && !fs::exists(to / sub / e.path().filename()))
      fs::copy_file(e.path(), to / sub / e.path().filename());
}

std::string path_in(const fs::path& dir, const char* name) { return (dir / name).string(); }

bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A file open for appending whose writes go straight to the kernel: once
// write() returns, a killed process has lost none of it.
class AppendFile {
 public:
  explicit AppendFile(std::string path)
      : path_(std::move(path)), fd_(::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw InputError(path_ + ": cannot open for appending: " + std::strerror(errno));
  }
  ~AppendFile() { ::close(fd_); }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void write(const std::string& text) {
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw InputError(path_ + ": cannot write: " + std::strerror(errno));
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_;
};

// An exclusive lock on a study folder for the life of one `study run`: two
// runs appending to the same runs.csv would duplicate and lose rows. flock
// locks are released by the kernel when the process dies, so a killed run
// never leaves the folder locked.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw InputError(folder.string() + ": cannot create directory: " + ec.message());
    const std::string path = (folder / ".lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd_);
      if (err == EWOULDBLOCK)
        throw InputError(folder.string() + ": another `study run` is using this folder; wait for it or choose another --out");
      throw InputError(path + ": cannot lock: " + std::strerror(err));
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

json run_meta(const std::string& name, long long total, const Shard& shard, long long in_shard, bool complete) {
  return {{"study", name},      {"runs_total", total}, {"shard", shard.text()}, {"runs_in_shard", in_shard},
          {"complete", complete}};
}

void write_meta(const fs::path& out, const json& meta) { write_file_atomically(path_in(out, kRunMeta), meta.dump(1) + "\n"); }

// The study file as the user wrote it when it can be read back; else its
// content re-serialised.
std::string study_copy_text(const StudySpec& study) {
  if (const auto text = read_text(study.source)) {
    try {
      if (json::parse(*text) == study.json) return *text;
    } catch (const json::exception&) {
    }
  }
  return study.json.dump(1) + "\n";
}

// Whether `out` is a folder of this study (its study.json is `study`);
// refuses one of another study, and results without a study.json.
bool holds_study(const json& study, const std::string& source, const fs::path& out) {
  const std::string copy = path_in(out, kStudyCopy);
  if (exists(copy)) {
    if (read_json_file(copy) != study)
      throw InputError(out.string() + ": made by a different study file (" + copy + " differs from " + source +
                       "); choose another --out");
    return true;
  }
  if (exists(path_in(out, kRunsFile)) || exists(path_in(out, kTracesFile)))
    throw InputError(out.string() + ": holds results but no " + kStudyCopy + "; not a study folder");
  return false;
}

// Creates the folder, or checks that it holds this study and shard. Returns
// whether run.json already says complete.
bool prepare_folder(const StudyPlan& plan, const fs::path& out) {
  const StudySpec& study = plan.spec();
  const Shard& shard = plan.shard();
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string() + ": cannot create directory: " + ec.message());
  const std::string copy = path_in(out, kStudyCopy);
  const long long total = plan.total(), in_shard = plan.size();
  if (holds_study(study.json, study.source, out)) {
    if (!exists(path_in(out, kRunMeta))) {  // killed between writing the two files
      write_meta(out, run_meta(study.name, total, shard, in_shard, false));
      return false;
    }
    const json meta = read_json_file(path_in(out, kRunMeta));
    const bool well_formed = meta.is_object() && meta.contains("shard") && meta["shard"].is_string() &&
                             meta.contains("runs_total") && meta["runs_total"].is_number_integer() &&
                             meta.contains("complete") && meta["complete"].is_boolean();
    if (!well_formed)
      throw InputError(path_in(out, kRunMeta) + ": not the run record deconflict writes (shard, runs_total, "
                                                "complete); remove it to start the folder again");
    const std::string was = meta.value("shard", std::string("?"));
    if (was != shard.text())
      throw InputError(out.string() + ": holds shard " + was + ", not " + shard.text() + "; choose another --out");
    if (meta.value("runs_total", -1LL) != total)
      throw InputError(out.string() + ": made when the study had " + std::to_string(meta.value("runs_total", -1LL)) +
                       " runs, it now has " + std::to_string(total) + " (did a scenario folder change?)");
    return meta.value("complete", false);
  }
  write_file_atomically(copy, study_copy_text(study));
  write_meta(out, run_meta(study.name, total, shard, in_shard, false));
  return false;
}

// The runs of the plan's shard not yet in the folder, in id order: the rows
// already there that belong to the shard are kept, each run once and
// checked against the plan, and traces only of those runs. Rewrites a file
// only when something was dropped (a torn line, a run not finished) or
// runs.csv lacked its stop column (written before it had one).
std::vector<long long> runs_to_do(const StudyPlan& plan, const fs::path& out, int& dropped) {
  const long long total = plan.total();
  std::vector<char> done(static_cast<std::size_t>(total), 0);
  TableNotes notes;
  const std::string runs_path = path_in(out, kRunsFile), traces_path = path_in(out, kTracesFile);
  const bool had_runs = exists(runs_path), had_traces = exists(traces_path);
  Table runs = read_runs_table(runs_path, plan.spec().checkpoints, notes);
  Table kept = runs.empty_like();
  int extra = 0;
  for (std::size_t k = 0; k < runs.rows.size(); ++k) {
    const long long id = runs.ids[k];
    if (!plan.holds(id) || done[static_cast<std::size_t>(id)]) {
      ++extra;
      continue;
    }
    const PlannedRun run = plan.run(id);
    const auto f = csv::split(runs.rows[k]);
    const std::string& problem = run.problem->name;
    const std::string& config = run.config->label;
    if ((*f)[1] != problem || (*f)[4] != config || (*f)[5] != std::to_string(run.seed))
      throw InputError(runs_path + ": run " + std::to_string(id) + " is " + (*f)[1] + " / " + (*f)[4] +
                       ", the study now says " + problem + " / " + config + " (did a scenario folder change?)");
    done[static_cast<std::size_t>(id)] = 1;
    kept.ids.push_back(id);
    kept.rows.push_back(runs.rows[k]);
  }
  if (!had_runs || notes.without_stop || notes.torn + notes.invalid + extra > 0) write_table(runs_path, kept);
  dropped += notes.torn + notes.invalid + extra;

  TableNotes trace_notes;
  Table traces = read_table(traces_path, traces_header(), trace_notes);
  Table kept_traces = traces.empty_like();
  int unfinished = 0;
  for (std::size_t k = 0; k < traces.rows.size(); ++k) {
    const long long id = traces.ids[k];
    if (id >= total || !done[static_cast<std::size_t>(id)]) {
      ++unfinished;
      continue;
    }
    kept_traces.ids.push_back(id);
    kept_traces.rows.push_back(traces.rows[k]);
  }
  if (!had_traces || trace_notes.torn + trace_notes.invalid + unfinished > 0) write_table(traces_path, kept_traces);
  dropped += trace_notes.torn + trace_notes.invalid + unfinished;

  std::vector<long long> pending;
  for (long long k = 0; k < plan.size(); ++k)
    if (!done[static_cast<std::size_t>(plan.id(k))]) pending.push_back(plan.id(k));
  return pending;
}

// Stops a run when the study is asked to stop.
class StopObserver final : public Observer {
 public:
  explicit StopObserver(const std::function<bool()>& stop) : stop_(stop) {}
  bool on_iteration(const IterationInfo& /*info*/) override { return !stop_(); }

 private:
  const std::function<bool()>& stop_;
};

// CPU time of the calling thread: a run's own effort, however busy the machine.
double thread_cpu_s() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Each problem of the pending runs, once, in out's scenario folder (and the
// solution folder made), for a study that saves its solutions.
void write_scenarios(const StudyPlan& plan, const fs::path& out, const std::vector<long long>& pending) {
  fs::create_directories(out / kSolutions);
  fs::create_directories(out / kScenarios);
  std::set<const StudyProblem*> written;
  for (const long long id : pending) {
    const StudyProblem* problem = plan.run(id).problem;
    if (!written.insert(problem).second) continue;
    const fs::path file = out / kScenarios / scenario_file(problem->name);
    if (!exists(file.string())) write_scenario(file.string(), *problem->scenario);
  }
}

// One run's rows for the result files and what it took.
struct FinishedRun {
  RunRows rows;
  double call_s = 0.0;
  double cpu_s = 0.0;
};

// Solves `run` on one core and writes its solution file when the study
// saves them; nothing when a stop cut it short (not a result).
std::optional<FinishedRun> run_one(const PlannedRun& run, bool save_solution, const std::function<bool()>& stop,
                                   const fs::path& out) {
  SolveOptions options = run.solve_options();
  StopObserver observer(stop);
  options.observer = &observer;
  // A run's share of the study is the whole call: also the checks
  // before solve's own clock starts and the clean-up after it stops.
  const auto call0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  const SolveResult result = solve(*run.problem->scenario, options);
  FinishedRun finished;
  finished.call_s = seconds_since(call0);
  finished.cpu_s = thread_cpu_s() - cpu0;
  if (stop()) return std::nullopt;
  if (save_solution) {  // before the rows: a run without its row is run again
    SolutionRecord record = result.record;
    record.extra["run_id"] = run.id;
    record.extra["problem"] = run.problem->name;
    record.extra["config"] = run.config->label;
    write_solution(solution_path(out, run.id), *run.problem->scenario, record);
  }
  finished.rows = rows_of(run, result, finished.cpu_s);
  return finished;
}

}  // namespace

StudyRunSummary run_study(const StudyPlan& plan, const StudyRunOptions& o) {
  if (o.out.empty()) throw InputError("study run: no output folder");
  const auto t_call = std::chrono::steady_clock::now();
  const fs::path out(o.out);
  const FolderLock folder_lock(out);
  const bool was_complete = prepare_folder(plan, out);

  StudyRunSummary summary;
  summary.total = plan.size();
  const std::vector<long long> pending = runs_to_do(plan, out, summary.dropped_lines);
  summary.resumed = summary.total - static_cast<long long>(pending.size());
  const bool save_solutions = plan.spec().save_solutions;
  if (save_solutions) write_scenarios(plan, out, pending);
  summary.jobs = o.jobs > 0 ? o.jobs : tbb::info::default_concurrency();

  std::atomic<bool> stopping{false};
  const std::function<bool()> stop = [&] {
    if (!stopping.load(std::memory_order_relaxed) && o.stop_requested && o.stop_requested()) stopping.store(true);
    return stopping.load(std::memory_order_relaxed);
  };
  const auto t0 = std::chrono::steady_clock::now();
  {
    AppendFile runs_file(path_in(out, kRunsFile)), traces_file(path_in(out, kTracesFile));
    std::mutex lock;
    tbb::task_arena arena(summary.jobs);
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, pending.size(), 1),
          [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t k = range.begin(); k != range.end(); ++k) {
              if (stop()) return;
              const std::optional<FinishedRun> run = run_one(plan.run(pending[k]), save_solutions, stop, out);
              if (!run) return;
              const std::lock_guard<std::mutex> guard(lock);
              traces_file.write(run->rows.traces);  // first: a run is done once its runs.csv row is in
              runs_file.write(run->rows.run);
              ++summary.ran;
              summary.run_s_sum += run->call_s;
              summary.run_cpu_s_sum += run->cpu_s;
              if (o.on_progress)
                o.on_progress(StudyProgress{summary.resumed + summary.ran, summary.total, summary.resumed,
                                            seconds_since(t0)});
            }
          },
          tbb::simple_partitioner());
    });
  }
  summary.runs_s = seconds_since(t0);
  summary.complete = summary.resumed + summary.ran == summary.total;
  if (summary.complete && (summary.ran > 0 || summary.dropped_lines > 0 || !was_complete)) {
    TableNotes notes;
    write_report(o.out, read_table(path_in(out, kRunsFile), runs_header(plan.spec().checkpoints), notes),
                 read_table(path_in(out, kTracesFile), traces_header(), notes));
    write_meta(out, run_meta(plan.spec().name, plan.total(), plan.shard(), summary.total, true));
  }
  summary.wall_s = seconds_since(t_call);
  return summary;
}

MergeSummary merge_study_folders(const std::vector<std::string>& inputs, const std::string& out) {
  if (inputs.empty()) throw InputError("study merge: give the folders to merge");
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw InputError(out + ": exists and is not an empty folder; merge into a new one");
  const json study = read_json_file(path_in(inputs.front(), kStudyCopy));
  const json first_meta = read_json_file(path_in(inputs.front(), kRunMeta));
  MergeSummary summary;
  summary.total = first_meta.value("runs_total", -1LL);
  if (summary.total < 0) throw InputError(path_in(inputs.front(), kRunMeta) + ": no runs_total");
  for (const std::string& in : inputs) {
    if (read_json_file(path_in(in, kStudyCopy)) != study)
      throw InputError(in + ": made by a different study file than " + inputs.front());
    if (read_json_file(path_in(in, kRunMeta)).value("runs_total", -1LL) != summary.total)
      throw InputError(in + ": holds a different number of runs than " + inputs.front());
  }
  TableNotes notes;
  const Table first = read_table(path_in(inputs.front(), kRunsFile), {}, notes);
  if (first.header.empty()) throw InputError(path_in(inputs.front(), kRunsFile) + ": missing or empty");
  Table runs{first.header, {}, {}, {}}, traces{traces_header(), {}, {}, {}};
  // The folder each run is taken from: its first.
  std::vector<int> owner(static_cast<std::size_t>(summary.total), -1);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    Table part = read_table(path_in(inputs[i], kRunsFile), first.header, notes);
    runs.text.insert(runs.text.end(), part.text.begin(), part.text.end());
    for (std::size_t k = 0; k < part.rows.size(); ++k) {
      const long long id = part.ids[k];
      if (id >= summary.total) {
        ++notes.invalid;
      } else if (owner[static_cast<std::size_t>(id)] >= 0) {
        ++summary.duplicates;
      } else {
        owner[static_cast<std::size_t>(id)] = static_cast<int>(i);
        runs.ids.push_back(id);
        runs.rows.push_back(part.rows[k]);
      }
    }
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    Table part = read_table(path_in(inputs[i], kTracesFile), traces_header(), notes);
    traces.text.insert(traces.text.end(), part.text.begin(), part.text.end());
    for (std::size_t k = 0; k < part.rows.size(); ++k) {
      const long long id = part.ids[k];
      if (id < summary.total && owner[static_cast<std::size_t>(id)] == static_cast<int>(i)) {
        traces.ids.push_back(id);
        traces.rows.push_back(part.rows[k]);
      }
    }
  }
  summary.merged = static_cast<long long>(runs.rows.size());
  summary.dropped_lines = notes.torn + notes.invalid;

  fs::create_directories(out, ec);
  if (ec) throw InputError(out + ": cannot create directory: " + ec.message());
  const std::string copy = read_text(path_in(inputs.front(), kStudyCopy)).value_or(study.dump(1) + "\n");
  write_file_atomically(path_in(out, kStudyCopy), copy);
  write_report(out, std::move(runs), std::move(traces));
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    copy_files(inputs[i], out, kSolutions, [&](const fs::path& file) {
      const auto id = csv::to_integer(file.stem().string());
      return id && *id >= 0 && *id < summary.total && owner[static_cast<std::size_t>(*id)] == static_cast<int>(i);
    });
    copy_files(inputs[i], out, kScenarios, [](const fs::path&) { return true; });
  }
  write_meta(out, run_meta(first_meta.value("study", std::string()), summary.total, Shard{}, summary.total,
                           summary.merged == summary.total));
  return summary;
}

void check_study_folder(const StudySpec& study, const std::string& dir) { holds_study(study.json, study.source, dir); }

MergeSummary merge_study_folders_over(const std::vector<std::string>& inputs, const std::string& out,
                                      const std::string& scratch) {
  if (inputs.empty()) throw InputError("study merge: give the folders to merge");
  const std::string first_copy = path_in(inputs.front(), kStudyCopy);
  holds_study(read_json_file(first_copy), first_copy, out);
  std::error_code ec;
  fs::remove_all(scratch, ec);
  const MergeSummary summary = merge_study_folders(inputs, scratch);
  // run.json goes first and comes back last, and study.json is replaced in
  // one rename: a move cut short leaves a folder of this study that says it
  // is not complete, which running again puts right.
  const fs::path to(out), from(scratch);
  fs::remove(to / kRunMeta, ec);
  for (const char* name : {kStudyCopy, kRunsFile, kTracesFile, "ioh", kSolutions, kScenarios, kRunMeta}) {
    if (fs::is_directory(to / name, ec)) fs::remove_all(to / name);
    if (fs::exists(from / name, ec)) fs::rename(from / name, to / name);
  }
  fs::remove_all(scratch);
  return summary;
}

std::string pack_study_folder(const std::string& dir) {
  const fs::path root(dir);
  std::vector<std::string> names;
  for (const char* name : {kStudyCopy, kRunMeta, kRunsFile, kTracesFile})
    if (fs::is_regular_file(root / name)) names.emplace_back(name);
  for (const char* sub : {kSolutions, kScenarios}) {
    if (!fs::is_directory(root / sub)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(root / sub))
      if (e.is_regular_file()) files.push_back(std::string(sub) + "/" + e.path().filename().string());
    std::sort(files.begin(), files.end());
    names.insert(names.end(), files.begin(), files.end());
  }
  std::string packed = kPackMagic;
  for (const std::string& name : names) {
    const auto text = read_text((root / name).string());
    if (!text) throw InputError((root / name).string() + ": cannot read");
    packed += name + "\n" + std::to_string(text->size()) + "\n";
    packed += *text;
  }
  return packed;
}

void unpack_study_folder(const std::string& packed, const std::string& dir) {
  const auto bad = [&dir](const std::string& why) { return InputError(dir + ": received study folder " + why); };
  const std::string magic = kPackMagic;
  if (packed.compare(0, magic.size(), magic) != 0) throw bad("has no header");
  const fs::path root(dir);
  std::error_code ec;
  fs::remove_all(root, ec);
  fs::create_directories(root, ec);
  if (ec) throw InputError(dir + ": cannot create directory: " + ec.message());
  std::size_t at = magic.size();
  while (at < packed.size()) {
    const std::size_t name_end = packed.find('\n', at);
    const std::size_t size_end = name_end == std::string::npos ? name_end : packed.find('\n', name_end + 1);
    if (size_end == std::string::npos) throw bad("is cut short");
    const fs::path name(packed.substr(at, name_end - at));
    const auto size = csv::to_integer(packed.substr(name_end + 1, size_end - name_end - 1));
    // Only the names pack_study_folder writes: a file, or one in a subfolder.
    const bool plain = !name.empty() && name.is_relative() &&
                       std::none_of(name.begin(), name.end(), [](const fs::path& part) {
                         return part == ".." || part == "." || part.empty();
                       }) &&
                       std::distance(name.begin(), name.end()) <= 2;
    if (!plain) throw bad("names a file " + name.string());
    if (!size || *size < 0 || static_cast<std::size_t>(*size) > packed.size() - size_end - 1)
      throw bad("is cut short at " + name.string());
    fs::create_directories((root / name).parent_path());
    write_file_atomically((root / name).string(), packed.substr(size_end + 1, static_cast<std::size_t>(*size)));
    at = size_end + 1 + static_cast<std::size_t>(*size);
  }
}

}  // namespace deconflict
