// `deconflict study run | merge | report | ioh`: comparison studies and
// parameter sweeps (README "Studies"). `run` runs a study file's runs in parallel into a folder,
// resumably and optionally as one shard of several, or, started by mpirun
// with several ranks, one shard per rank gathered on rank 0; `merge` joins
// shard folders; `report` hands a folder to the Python tool
// deconflict_tools.report; `ioh` writes a folder's IOH export again, in raw
// costs or in relative precision (study/report.hpp).
#include "apps/cli.hpp"
#include "cli/progress.hpp"
#include "core/error.hpp"
#include "study/execution.hpp"
#include "study/mpi.hpp"
#include "study/report.hpp"
#include "study/rows.hpp"
#include "study/spec.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

namespace deconflict::cli {

namespace {

namespace fs = std::filesystem;

constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it
constexpr int kExitInternal = 3;       // as main() reports a bug
// Under mpirun, rank r's shard folder is OUT/.ranks/shard-(r+1)-of-P, on the
// rank's own machine; rank 0 writes the folders it receives into
// OUT/.ranks/received/ and merges them through OUT/.ranks/merged/.
constexpr const char* kRanksFolder = ".ranks";

struct StudyRunCli {
  std::string study;
  std::string out;
  int jobs = 0;
  std::string shard;
  bool quiet = false;
};

// User and system CPU time of the whole process so far (every thread).
double process_cpu_s() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

std::string clock_text(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  const std::string mm = std::to_string(s / 60 % 60), ss = std::to_string(s % 60);
  return (s >= 3600 ? std::to_string(s / 3600) + ":" + (mm.size() < 2 ? "0" : "") : std::string()) + mm + ":" +
         (ss.size() < 2 ? "0" : "") + ss;
}

// "  412/1000 runs  38.2 runs/s  ETA 0:15": redrawn in place on a terminal
// (at most 4 times a second), a plain line every 30 s in a log file.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1) {}

  void update(const StudyProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool last = p.done == p.total;
    if (!last && printed_ && now - last_ < (tty_ ? std::chrono::milliseconds(250) : std::chrono::seconds(30))) return;
    last_ = now;
    const double ran = static_cast<double>(p.done - p.resumed);
    const double rate = p.elapsed_s > 0.0 ? ran / p.elapsed_s : 0.0;
    std::string line = "  " + std::to_string(p.done) + "/" + std::to_string(p.total) + " runs  " + fixed(rate, 1) +
                       " runs/s  ";
    line += rate > 0.0 ? "ETA " + clock_text(static_cast<double>(p.total - p.done) / rate) : std::string("ETA -");
    std::cerr << (tty_ ? "\r" : "") << line << (tty_ ? "   " : "\n") << std::flush;
    printed_ = true;
  }
  void finish() {
    if (enabled_ && printed_ && tty_) std::cerr << "\n";
  }

 private:
  bool enabled_;
  bool tty_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point last_;
};

// What one rank of an MPI run came to, for agree().
struct Outcome {
  int status = kExitOk;
  std::string error;  // the line to print, without "deconflict: "
};

// Runs f unless something failed already, turning what it throws into the
// outcome main() would make of it.
template <class F>
void attempt(Outcome& outcome, F&& f) {
  if (outcome.status != kExitOk) return;
  try {
    f();
  } catch (const InputError& e) {
    outcome = {kExitBadInput, e.what()};
  } catch (const std::exception& e) {
    outcome = {kExitInternal, std::string("internal error: ") + e.what()};
  }
}

// Collective: 0 when every rank succeeded. Otherwise the failing rank with
// the lowest number prints its line, before the second collective (so no
// rank can exit, which makes mpirun end the job, before the line is out),
// and every rank returns the largest status.
int agree(const mpi::World& world, const Outcome& outcome) {
  const long long first = world.min(outcome.status != kExitOk ? world.rank() : world.size());
  if (first == world.size()) return kExitOk;
  if (first == world.rank() && !outcome.error.empty()) std::cerr << "deconflict: " << outcome.error << std::endl;
  return static_cast<int>(world.max(outcome.status));
}

std::string shard_name(const Shard& shard) {
  return "shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

// `study run` on the P > 1 ranks of an MPI job: every rank checks the
// study file (rank 0 also the output folder) before anything runs; rank r
// runs shard r+1/P into its own resumable folder; rank 0 receives the other
// folders as bytes and merges them all into OUT, as `study merge` does.
int run_study_on_ranks(const StudyRunCli& o, const mpi::World& world) {
  const auto t0 = std::chrono::steady_clock::now();
  const int rank = world.rank(), ranks = world.size();
  Outcome outcome;
  std::optional<StudyPlan> plan;
  std::string out;
  attempt(outcome, [&] {
    if (!o.shard.empty())
      throw InputError("--shard " + o.shard + " under mpirun with " + std::to_string(ranks) +
                       " ranks: the ranks are the shards (rank r runs shard r+1/" + std::to_string(ranks) +
                       "); drop --shard");
    if (o.jobs < 0) throw InputError("--jobs must be at least 1 (0 = one per core)");
    plan.emplace(plan_study(read_study(o.study), Shard{rank + 1, ranks}));
    out = !o.out.empty() ? o.out : plan->spec().name;
    if (rank == 0) check_study_folder(plan->spec(), out);
  });
  if (const int status = agree(world, outcome)) return status;

  StudyRunOptions options;
  options.out = (fs::path(out) / kRanksFolder / shard_name(plan->shard())).string();
  options.jobs = o.jobs;
  // Rank 0 shows its own shard's progress; the others are quiet.
  ProgressLine progress(!o.quiet && rank == 0);
  options.on_progress = [&progress](const StudyProgress& p) { progress.update(p); };
  const InterruptGuard interrupt;
  options.stop_requested = [] { return InterruptGuard::interrupted(); };
  StudyRunSummary s;
  std::string packed;
  attempt(outcome, [&] {
    s = run_study(*plan, options);
    if (s.complete && rank != 0) packed = pack_study_folder(options.out);
  });
  progress.finish();
  const auto t_ran = std::chrono::steady_clock::now();
  if (outcome.status == kExitOk && !s.complete)
    outcome = {kExitInterrupted, "interrupted; run the same command again to go on from here"};
  if (const int status = agree(world, outcome)) return status;

  const auto t_gather = std::chrono::steady_clock::now();
  const std::vector<long long> counts = world.sum({s.total, s.resumed, s.ran, s.dropped_lines});
  MergeSummary merged;
  if (rank != 0) {
    world.send(0, packed);
  } else {
    const fs::path ranks_dir = fs::path(out) / kRanksFolder;
    std::vector<std::string> inputs = {options.out};
    for (int from = 1; from < ranks; ++from) {
      // Received even after a failure, so that no rank waits for ever.
      const std::string bytes = world.receive(from);
      const std::string dir = (ranks_dir / "received" / shard_name(Shard{from + 1, ranks})).string();
      attempt(outcome, [&] { unpack_study_folder(bytes, dir); });
      inputs.push_back(dir);
    }
    attempt(outcome, [&] {
      merged = merge_study_folders_over(inputs, out, (ranks_dir / "merged").string());
      fs::remove_all(ranks_dir / "received");
      if (merged.merged != merged.total || merged.total != counts[0])
        throw std::runtime_error("the ranks' folders hold " + std::to_string(merged.merged) + " of the " +
                                 std::to_string(merged.total) + " runs");
    });
  }
  if (const int status = agree(world, outcome)) return status;
  if (rank != 0) return kExitOk;

  const auto now = std::chrono::steady_clock::now();
  const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
  std::cout << "study " << plan->spec().name << " on " << ranks << " MPI ranks: " << counts[1] + counts[2] << " of "
            << counts[0] << " runs done (" << counts[1] << " found in " << (fs::path(out) / kRanksFolder).string()
            << ", " << counts[2] << " run now)\n";
  if (counts[3] > 0) std::cout << "  dropped " << counts[3] << " torn or unfinished lines left by an earlier run\n";
  std::cout << "  " << fixed(seconds(now - t0), 2) << " s in all: rank 0's shard " << fixed(s.wall_s, 2) << " s on "
            << s.jobs << " jobs, waiting for the other ranks " << fixed(seconds(t_gather - t_ran), 2)
            << " s, gathering their folders on rank 0 and merging " << fixed(seconds(now - t_gather), 2) << " s\n";
  std::cout << "  wrote " << out << "/runs.csv, traces.csv and ioh/ (IOHanalyzer); next: deconflict study report "
            << out << "\n";
  return kExitOk;
}

int run_study_command(const StudyRunCli& o) {
  // MPI starts only when mpirun (or srun) started this process. When it
  // cannot (its module missing), every rank fails alike and rank 0 says why.
  std::unique_ptr<const mpi::World> world;
  try {
    world = std::make_unique<const mpi::World>();
  } catch (const InputError&) {
    if (mpi::launched_rank() == 0) throw;
    return kExitBadInput;
  }
  if (world->size() > 1) return run_study_on_ranks(o, *world);
  if (mpi::launched_size() > 1 && o.shard.empty()) {
    // Every process would run the whole study into the same folder.
    if (mpi::launched_rank() == 0)
      std::cerr << "deconflict: started as " << mpi::launched_size() << " processes by an MPI launcher, but "
                << (mpi::built_with_mpi() ? "MPI sees only this one (another MPI's launcher?)"
                                          : "this deconflict was built without MPI")
                << ": give each process its own --shard, or see docs/CLUSTER.md\n";
    return kExitBadInput;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_s();
  const Shard shard = o.shard.empty() ? Shard{} : parse_shard(o.shard);
  if (o.jobs < 0) throw InputError("--jobs must be at least 1 (0 = one per core)");
  const StudyPlan plan = plan_study(read_study(o.study), shard);
  const std::string& name = plan.spec().name;
  StudyRunOptions options;
  options.jobs = o.jobs;
  options.out = !o.out.empty() ? o.out
                : shard.whole()
                    ? name
                    : name + "-shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
  ProgressLine progress(!o.quiet);
  options.on_progress = [&progress](const StudyProgress& p) { progress.update(p); };
  const InterruptGuard interrupt;  // Ctrl-C: stop, keep every finished run
  options.stop_requested = [] { return InterruptGuard::interrupted(); };
  const double read_s = seconds_since(t0);
  const StudyRunSummary s = run_study(plan, options);
  progress.finish();
  const double total_s = seconds_since(t0);
  const double cpu_s = process_cpu_s() - cpu0;

  std::cout << "study " << name << (shard.whole() ? "" : " shard " + shard.text()) << ": "
            << s.resumed + s.ran << " of " << s.total << " runs done (" << s.resumed << " found in " << options.out
            << ", " << s.ran << " run now)\n";
  if (s.dropped_lines > 0)
    std::cout << "  dropped " << s.dropped_lines << " torn or unfinished lines left by an earlier run\n";
  if (s.ran > 0) {
    // The framework's share: how much longer the whole command took than
    // the runs' own wall times spread over the jobs.
    const double ideal = s.run_s_sum / s.jobs;
    std::cout << "  " << fixed(total_s, 2) << " s in all on " << s.jobs << " jobs (study file " << fixed(read_s, 2)
              << " s, runs " << fixed(s.runs_s, 2) << " s, results " << fixed(s.wall_s - s.runs_s, 2)
              << " s); the runs' solve() calls sum to " << fixed(s.run_s_sum, 2) << " s = " << fixed(ideal, 2)
              << " s per job: framework overhead " << fixed(ideal > 0.0 ? 100.0 * (total_s / ideal - 1.0) : 0.0, 1)
              << " %\n";
    // The same in CPU time, which other work on the machine does not inflate.
    std::cout << "  CPU: the runs used " << fixed(s.run_cpu_s_sum, 2) << " s of the command's " << fixed(cpu_s, 2)
              << " s: framework overhead "
              << fixed(s.run_cpu_s_sum > 0.0 ? 100.0 * (cpu_s / s.run_cpu_s_sum - 1.0) : 0.0, 1) << " %\n";
  }
  if (!s.complete) {
    std::cerr << "deconflict: interrupted; run the same command again to go on from here\n";
    return kExitInterrupted;
  }
  std::cout << "  wrote " << options.out << "/runs.csv, traces.csv and ioh/ (IOHanalyzer); next: deconflict study "
            << "report " << options.out << "\n";
  return kExitOk;
}

int merge_command(const std::vector<std::string>& inputs, const std::string& out) {
  const MergeSummary s = merge_study_folders(inputs, out);
  std::cout << "merged " << inputs.size() << " folders into " << out << ": " << s.merged << " of " << s.total
            << " runs";
  if (s.duplicates > 0) std::cout << " (" << s.duplicates << " rows of runs found twice kept once)";
  std::cout << "\n";
  if (s.dropped_lines > 0) std::cout << "  dropped " << s.dropped_lines << " torn or invalid lines\n";
  if (s.merged < s.total)
    std::cerr << "deconflict: " << s.total - s.merged << " runs are missing (a shard not finished?); `study run "
              << "STUDY --out " << out << "` runs them\n";
  return kExitOk;
}

// DIR's runs.csv and traces.csv exported again for IOHanalyzer: raw costs
// into DIR/ioh, or with a best-known table the relative gaps into `out`.
int ioh_command(const std::string& dir, const std::string& best, std::string out) {
  const fs::path runs_path = fs::path(dir) / "runs.csv", traces_path = fs::path(dir) / "traces.csv";
  if (!fs::is_regular_file(runs_path)) throw InputError(dir + ": not a study folder (no runs.csv)");
  TableNotes notes;
  const Table runs = read_table(runs_path.string(), {}, notes);
  const Table traces = read_table(traces_path.string(), {}, notes);
  if (best.empty()) {
    if (!out.empty()) throw InputError("--out goes with --best (the export in raw costs is DIR/ioh)");
    write_ioh_export(runs, traces, dir);
    std::cout << "wrote " << (fs::path(dir) / "ioh").string() << " (IOHanalyzer, raw costs): " << runs.rows.size()
              << " runs\n";
    return kExitOk;
  }
  if (out.empty()) out = (fs::path(dir) / "ioh-precision").string();
  const long long left_out = write_ioh_precision(runs, traces, read_best_costs(best), out);
  std::cout << "wrote " << out << " (IOHanalyzer, relative precision): "
            << static_cast<long long>(runs.rows.size()) - left_out << " runs";
  if (left_out > 0) std::cout << "; " << left_out << " runs of problems " << best << " has no cost for left out";
  std::cout << "\n";
  return kExitOk;
}

int report_command(const std::string& dir, bool html, const std::string& best) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such study folder");
  if (!best.empty() && !fs::exists(best)) throw InputError("--best " + best + ": no such table or study folder");
  std::vector<std::string> args = {dir};
  if (html) args.emplace_back("--html");
  if (!best.empty()) args.insert(args.end(), {"--best", best});
  // The report's IOH export is this program's `study ioh`.
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) args.insert(args.end(), {"--cli", self.string()});
  return run_python_tool("report", std::move(args), "study report");
}

}  // namespace

void add_study(CLI::App& app, Action& action) {
  CLI::App* study = app.add_subcommand("study", "comparison studies and parameter sweeps (README: Studies)");
  study->require_subcommand(1);

  auto run = std::make_shared<StudyRunCli>();
  CLI::App* cmd = study->add_subcommand(
      "run", "run every (problem x configuration x seed) of a study file, in parallel and resumably");
  cmd->add_option("STUDY", run->study, "study file (docs/FORMATS.md; see examples/studies/)")->required();
  cmd->add_option("--out", run->out, "output folder (default: the study's name; for a shard NAME-shard-K-of-N)");
  cmd->add_option("--jobs", run->jobs, "runs at once, each on one core (default: one per core)");
  cmd->add_option("--shard", run->shard, "run only shard K of N (runs i with i mod N = K-1), e.g. 2/3");
  cmd->add_flag("--quiet", run->quiet, "no progress line");
  cmd->callback([run, &action] { action = [run] { return run_study_command(*run); }; });

  auto inputs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* merge = study->add_subcommand("merge", "combine the folders of a study's shards into one");
  merge->add_option("DIR", *inputs, "study folders (shards) to merge")->required();
  merge->add_option("--out", *out, "merged folder to write (must be new or empty)")->required();
  merge->callback([inputs, out, &action] { action = [inputs, out] { return merge_command(*inputs, *out); }; });

  auto dir = std::make_shared<std::string>();
  auto html = std::make_shared<bool>(false);
  CLI::App* report =
      study->add_subcommand("report", "write DIR/report.md and its plots (python3 -m deconflict_tools.report)");
  report->add_option("DIR", *dir, "study folder")->required();
  report->add_flag("--html", *html, "also DIR/report.html: the report as one page with interactive plots");
  auto best = std::make_shared<std::string>();
  report->add_option("--best", *best,
                     "best-known costs: a table like bench/suite/deconflict-v1-best.json, or the folder of a "
                     "(longer) study whose cheapest feasible run per problem is taken (default: the suite's table)");
  report->callback([dir, html, best, &action] {
    action = [dir, html, best] { return report_command(*dir, *html, *best); };
  });

  auto ioh_dir = std::make_shared<std::string>();
  auto ioh_best = std::make_shared<std::string>();
  auto ioh_out = std::make_shared<std::string>();
  CLI::App* ioh = study->add_subcommand(
      "ioh", "export DIR's traces for IOHanalyzer again: raw costs into DIR/ioh, or relative precision with --best");
  ioh->add_option("DIR", *ioh_dir, "study folder")->required();
  ioh->add_option("--best", *ioh_best,
                  "best-known costs, a table like bench/suite/deconflict-v1-best.json: raw_y is then each cost's "
                  "relative gap to its problem's");
  ioh->add_option("--out", *ioh_out, "with --best, the folder to write (default DIR/ioh-precision)");
  ioh->callback([ioh_dir, ioh_best, ioh_out, &action] {
    action = [ioh_dir, ioh_best, ioh_out] { return ioh_command(*ioh_dir, *ioh_best, *ioh_out); };
  });
}

}  // namespace deconflict::cli
