// `deconflict suite list | generate | refresh-best | check-best`: the named benchmark
// suites (generators/suite.hpp) and their best-known tables
// (study/best_known.hpp).
#include "apps/cli.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "generators/suite.hpp"
#include "study/best_known.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace deconflict::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SuiteCli {
  std::string suite;
  std::vector<std::string> families;
  std::vector<int> uavs;
  std::string out;
  std::string table;
  std::vector<std::string> study_dirs;
  bool json = false;
};

int run_list(const SuiteCli& o) {
  json all = json::array();
  for (const std::string& suite : suite_names()) {
    json instances = json::array();
    for (const SuiteInstance& i : suite_instances(suite))
      instances.push_back({{"name", i.name}, {"family", i.family}, {"generator", i.generator}, {"uavs", i.uavs},
                           {"index", i.index}, {"options", i.options}});
    all.push_back({{"name", suite}, {"description", suite_description(suite)}, {"instances", instances}});
  }
  if (o.json) {
    std::cout << all.dump(2) << "\n";
    return kExitOk;
  }
  for (const json& s : all) {
    std::cout << s["name"].get<std::string>() << ": " << s["description"].get<std::string>() << "\n";
    // One line per (family, UAV count) cell.
    std::string cell;
    for (const json& i : s["instances"]) {
      const std::string key = i["family"].get<std::string>() + " " + std::to_string(i["uavs"].get<int>());
      if (key == cell) continue;
      cell = key;
      std::string options;
      for (const auto& [k, v] : i["options"].items()) {
        const double x = v.get<double>();
        options += " " + k + "=" + (x == std::floor(x) ? std::to_string(static_cast<long long>(x)) : fixed(x, 2));
      }
      std::cout << "  " << i["family"].get<std::string>() << "  " << i["uavs"].get<int>() << " UAVs  ("
                << i["generator"].get<std::string>() << options << " for i0)\n";
    }
  }
  return kExitOk;
}

int run_generate(const SuiteCli& o) {
  const std::vector<SuiteInstance> instances = suite_instances(o.suite, SuiteSubset{o.families, o.uavs});
  // Generate every scenario before writing any, so a failure writes nothing.
  std::vector<Scenario> scenarios;
  for (const SuiteInstance& i : instances) scenarios.push_back(suite_scenario(i));
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out + ": cannot create directory: " + ec.message());
  for (const Scenario& sc : scenarios) {
    const std::string path = (fs::path(o.out) / (sc.name + ".json")).string();
    write_scenario(path, sc);
    std::cout << path << "\n";
  }
  return kExitOk;
}

BestTable read_or_new_table(const SuiteCli& o) {
  return fs::exists(o.table) ? best_table_from_json(read_json_file(o.table), o.table) : empty_best_table(o.suite);
}

int run_refresh(const SuiteCli& o) {
  BestTable table = read_or_new_table(o);
  std::map<std::string, SolutionRecord> solutions;
  std::size_t improved = 0;
  std::size_t filled = 0;
  for (const std::string& dir : o.study_dirs) {
    RefreshSummary s = refresh_best(table, dir, o.table);
    for (const std::string& line : s.improved) std::cout << "  " << line << "\n";
    for (const std::string& line : s.filled) std::cout << "  " << line << " (a solution file for the entry)\n";
    std::cout << dir << ": " << s.considered << " instances of " << table.suite << " ran, " << s.improved.size()
              << " improved, " << s.filled.size() << " given their solution file (each re-checked)\n";
    improved += s.improved.size();
    filled += s.filled.size();
    for (auto& [name, record] : s.solutions) solutions[name] = std::move(record);
  }
  write_best_table(table, o.table, solutions);
  std::cout << "wrote " << o.table << " (" << improved << " improvements, " << filled
            << " entries given their file; " << solutions.size() << " solution files written)\n";
  return kExitOk;
}

int run_check(const SuiteCli& o) {
  if (!fs::exists(o.table)) throw InputError(o.table + ": no such table");
  const BestTable table = best_table_from_json(read_json_file(o.table), o.table);
  const std::vector<std::string> problems = check_best_table(table, o.table);
  int entries = 0;
  for (const auto& [name, b] : table.instances) entries += b.cost ? 1 : 0;
  for (const std::string& line : problems) std::cout << "  " << line << "\n";
  std::cout << o.table << ": " << entries - static_cast<int>(problems.size()) << " of " << entries
            << " entries hold (solution file present, conflict-free by the exact detector and by every pair, "
               "within bounds, cost equal within 1e-9)\n";
  return problems.empty() ? kExitOk : kExitNoFeasible;
}

}  // namespace

void add_suite(CLI::App& app, Action& action) {
  auto o = std::make_shared<SuiteCli>();
  CLI::App* suite = app.add_subcommand("suite", "named benchmark suites and their best-known costs");
  suite->require_subcommand(1);

  CLI::App* list = suite->add_subcommand("list", "the suites and their (family, UAV count) cells");
  list->add_flag("--json", o->json, "every instance with its generator options, as one JSON object");
  list->callback([o, &action] { action = [o] { return run_list(*o); }; });

  CLI::App* generate = suite->add_subcommand("generate", "write a suite's scenario files (or a subset's)");
  generate->add_option("NAME", o->suite, "suite, e.g. deconflict-v1")->required();
  generate->add_option("--family", o->families, "only these families (repeatable)");
  generate->add_option("--uavs", o->uavs, "only these UAV counts (repeatable)");
  generate->add_option("--out", o->out, "output folder (created if missing)")->required();
  generate->callback([o, &action] { action = [o] { return run_generate(*o); }; });

  CLI::App* refresh = suite->add_subcommand(
      "refresh-best", "improve a best-known table from study folders run with \"solutions\": true, writing each entry's "
      "checked solution file beside it (TABLE without .json, /NAME.sol.json)");
  refresh->add_option("STUDY_DIR", o->study_dirs, "study folders")->required();
  refresh->add_option("--table", o->table, "the table (created for --suite when missing)")->required();
  refresh->add_option("--suite", o->suite, "suite of a new table")->default_val("deconflict-v1");
  refresh->callback([o, &action] { action = [o] { return run_refresh(*o); }; });

  CLI::App* check = suite->add_subcommand(
      "check-best", "check every entry of a best-known table against its solution file (exit 1 when one fails)");
  check->add_option("TABLE", o->table, "the table, e.g. bench/suite/deconflict-v1-best.json")->required();
  check->callback([o, &action] { action = [o] { return run_check(*o); }; });
}

}  // namespace deconflict::cli
