// `deconflict suite list | generate | refresh-best`: the named benchmark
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

int run_refresh(const SuiteCli& o) {
  BestTable table = fs::exists(o.table) ? best_table_from_json(read_json_file(o.table), o.table)
                                        : empty_best_table(o.suite);
  int improved = 0;
  for (const std::string& dir : o.study_dirs) {
    const RefreshSummary s = refresh_best(table, dir);
    for (const std::string& line : s.improved) std::cout << "  " << line << "\n";
    std::cout << dir << ": " << s.considered << " instances of " << table.suite << " ran, " << s.improved.size()
              << " improved (each solution re-checked with the exact detector)\n";
    improved += static_cast<int>(s.improved.size());
  }
  write_file_atomically(o.table, best_table_to_json(table).dump(1) + "\n");
  std::cout << "wrote " << o.table << " (" << improved << " improvements)\n";
  return kExitOk;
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
      "refresh-best", "improve a best-known table from study folders run with \"solutions\": true");
  refresh->add_option("STUDY_DIR", o->study_dirs, "study folders")->required();
  refresh->add_option("--table", o->table, "the table (created for --suite when missing)")->required();
  refresh->add_option("--suite", o->suite, "suite of a new table")->default_val("deconflict-v1");
  refresh->callback([o, &action] { action = [o] { return run_refresh(*o); }; });
}

}  // namespace deconflict::cli
