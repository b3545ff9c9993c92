#include "study/spec.hpp"

#include "core/error.hpp"
#include "core/json_io.hpp"
#include "core/limits.hpp"
#include "generators/families.hpp"
#include "generators/suite.hpp"
#include "optimizers/registry.hpp"
#include "solver/catalog.hpp"
#include "study/csv.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

namespace deconflict {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Sizes a study may have (docs/FORMATS.md): checked before anything is
// allocated for them.
constexpr long long kMaxProblems = 100'000;
constexpr long long kMaxRepetitions = 100'000;
constexpr long long kMaxRuns = 10'000'000;

// Every complaint is one line: the file, the field, what is wrong.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw InputError(source_ + ": " + field + ": " + why);
  }

  void only_keys(const json& j, const std::string& field, const std::set<std::string>& known) const {
    for (const auto& [key, value] : j.items()) {
      (void)value;
      if (known.count(key) == 0) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(field.empty() ? key : field + "." + key, "unknown field (known: " + list + ")");
      }
    }
  }

  const json& object(const json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, std::string("must be an object, got ") + j.type_name());
    return j;
  }

  std::string string(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, std::string("must be a string, got ") + j.type_name());
    const std::string s = j.get<std::string>();
    if (s.empty()) fail(field, "must not be empty");
    if (const std::string problem = limits::name_problem(s); !problem.empty()) fail(field, problem);
    return s;
  }

  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, std::string("must be a number, got ") + j.type_name());
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "must be finite");
    return v;
  }

  long long integer(const json& j, const std::string& field, long long min, long long max) const {
    const double v = number(j, field);
    if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail(field, "must be a whole number, got " + csv::number(v));
    const auto n = static_cast<long long>(v);
    if (n < min || n > max)
      fail(field, "must be from " + std::to_string(min) + " to " + std::to_string(max) + ", got " + std::to_string(n));
    return n;
  }

  // A number or a non-empty list of numbers.
  std::vector<double> numbers(const json& j, const std::string& field) const {
    if (!j.is_array()) return {number(j, field)};
    if (j.empty()) fail(field, "the list is empty");
    std::vector<double> values;
    for (std::size_t k = 0; k < j.size(); ++k) values.push_back(number(j[k], field + "[" + std::to_string(k) + "]"));
    return values;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// --- problems -------------------------------------------------------------

fs::path find_folder(const Reader& r, const std::string& folder, const std::string& field) {
  const fs::path given(folder);
  std::vector<fs::path> candidates{given};
  if (given.is_relative()) candidates.push_back(fs::path(r.source()).parent_path() / given);
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) return p;
  }
  r.fail(field, "no folder '" + folder + "' (looked in the current directory and beside the study file)");
}

void add_folder(const Reader& r, const json& entry, const std::string& field, int set, StudySpec& study) {
  r.only_keys(entry, field, {"folder"});
  ProblemSet ps;
  ps.name = r.string(entry["folder"], field + ".folder");
  const fs::path folder = find_folder(r, ps.name, field + ".folder");
  ps.folder = folder.string();
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) r.fail(field + ".folder", "'" + ps.name + "' holds no scenario files (*.json)");
  for (std::size_t k = 0; k < files.size(); ++k) {
    auto sc = std::make_shared<const Scenario>(read_scenario(files[k].string()));
    study.problems.push_back(StudyProblem{sc->name, set, sc->size(), static_cast<int>(k), sc});
  }
  study.problem_sets.push_back(std::move(ps));
}

void add_family(const Reader& r, const json& entry, const std::string& field, int set, StudySpec& study) {
  ProblemSet ps;
  ps.family = r.string(entry["family"], field + ".family");
  ps.name = ps.family;
  ps.count = 1;
  for (const auto& [key, value] : entry.items()) {
    const std::string f = field + "." + key;
    if (key == "family") continue;
    if (key == "uavs") {
      for (const double n : r.numbers(value, f)) {
        if (n != std::floor(n) || n < 1 || n > 1e6) r.fail(f, "UAV counts must be whole numbers from 1 to 10^6");
        ps.uavs.push_back(static_cast<int>(n));
      }
    } else if (key == "count") {
      ps.count = static_cast<int>(r.integer(value, f, 1, kMaxProblems));
    } else {
      ps.options[key] = r.number(value, f);
    }
  }
  std::vector<FamilyOptions> per_size;
  try {
    if (ps.uavs.empty()) {  // the family's own default count
      per_size.push_back(family_options(ps.family, ps.options));
      ps.uavs.push_back(per_size.back().uavs);
    } else {
      for (const int n : ps.uavs) {
        std::map<std::string, double> values = ps.options;
        values["uavs"] = n;
        per_size.push_back(family_options(ps.family, values));
      }
    }
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
  const std::size_t first = study.problems.size();
  const auto count = static_cast<std::size_t>(ps.count);
  if (first + per_size.size() * count > static_cast<std::size_t>(kMaxProblems))
    r.fail(field, "the study would hold more than " + std::to_string(kMaxProblems) + " problems");
  study.problems.resize(first + per_size.size() * count);
  try {
    tbb::parallel_for(std::size_t{0}, per_size.size() * count, [&](std::size_t k) {
      const std::size_t size = k / count;
      const int index = static_cast<int>(k % count);
      auto sc = std::make_shared<const Scenario>(generate_scenario(ps.family, per_size[size], index));
      study.problems[first + k] = StudyProblem{sc->name, set, ps.uavs[size], index, sc};
    });
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
  study.problem_sets.push_back(std::move(ps));
}

// {"suite": NAME, "families": [...], "uavs": [...]}: the suite's instances of
// those families and UAV counts (all when not given).
void add_suite(const Reader& r, const json& entry, const std::string& field, int set, StudySpec& study) {
  r.only_keys(entry, field, {"suite", "families", "uavs"});
  ProblemSet ps;
  ps.suite = r.string(entry["suite"], field + ".suite");
  ps.name = ps.suite;
  SuiteSubset subset;
  if (entry.contains("families")) {
    const json& list = entry["families"];
    const std::string f = field + ".families";
    if (!list.is_array() || list.empty()) r.fail(f, "must be a non-empty list of family names");
    for (std::size_t k = 0; k < list.size(); ++k)
      subset.families.push_back(r.string(list[k], f + "[" + std::to_string(k) + "]"));
  }
  if (entry.contains("uavs"))
    for (const double n : r.numbers(entry["uavs"], field + ".uavs")) {
      if (n != std::floor(n) || n < 1 || n > 1e6)
        r.fail(field + ".uavs", "UAV counts must be whole numbers from 1 to 10^6");
      subset.uavs.push_back(static_cast<int>(n));
    }
  std::vector<SuiteInstance> instances;
  try {
    instances = suite_instances(ps.suite, subset);
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
  const std::size_t first = study.problems.size();
  study.problems.resize(first + instances.size());
  try {
    tbb::parallel_for(std::size_t{0}, instances.size(), [&](std::size_t k) {
      auto sc = std::make_shared<const Scenario>(suite_scenario(instances[k]));
      study.problems[first + k] = StudyProblem{sc->name, set, instances[k].uavs, instances[k].index, sc};
    });
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
  study.problem_sets.push_back(std::move(ps));
}

void read_problems(const Reader& r, const json& j, StudySpec& study) {
  if (!j.is_array()) r.fail("problems", std::string("must be a list, got ") + j.type_name());
  if (j.empty()) r.fail("problems", "the list is empty");
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string field = "problems[" + std::to_string(k) + "]";
    const json& entry = r.object(j[k], field);
    const bool family = entry.contains("family"), folder = entry.contains("folder"), suite = entry.contains("suite");
    if (int{family} + int{folder} + int{suite} != 1) r.fail(field, "give one of \"family\", \"folder\" or \"suite\"");
    if (family) add_family(r, entry, field, static_cast<int>(k), study);
    else if (folder) add_folder(r, entry, field, static_cast<int>(k), study);
    else add_suite(r, entry, field, static_cast<int>(k), study);
  }
  std::set<std::string> names;
  for (const StudyProblem& p : study.problems)
    if (!names.insert(p.name).second)
      r.fail("problems", "scenario '" + p.name + "' appears twice (two entries give the same scenarios?)");
}

// --- optimizers -----------------------------------------------------------

const std::set<std::string> kChoiceKeys = {"seeder", "encoding", "detector", "all_uavs", "decompose", "lns_parts", "protocol"};

// lns_parts as the CLI's --lns-parts takes it: a whole number of UAVs, 0 for never.
void check_lns_parts(const Reader& r, const std::string& field, const std::string& text) {
  const auto value = csv::to_double(text);
  if (!value || *value != std::floor(*value) || *value < 0 || *value > 1e6)
    r.fail(field, "lns_parts must be a whole number in [0, 1000000] (0: no part goes to lns)");
}

Protocol protocol_of(const Reader& r, const std::string& field, const std::string& text) {
  if (text == "anytime") return Protocol::anytime;
  if (text == "search") return Protocol::search;
  r.fail(field, "protocol '" + text + "' is neither \"anytime\" nor \"search\"");
}

// "anytime", "search" or a list of them, each once.
std::vector<Protocol> read_protocols(const Reader& r, const json& j, const std::string& field) {
  std::vector<Protocol> out;
  if (!j.is_array()) return {protocol_of(r, field, r.string(j, field))};
  if (j.empty()) r.fail(field, "the list is empty");
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string f = field + "[" + std::to_string(k) + "]";
    const Protocol p = protocol_of(r, f, r.string(j[k], f));
    if (std::find(out.begin(), out.end(), p) != out.end()) r.fail(f, "given twice");
    out.push_back(p);
  }
  return out;
}

// One optimizer entry before its sweep is unrolled.
struct Entry {
  std::string optimizer;
  std::string label;  // the user's name for the entry, if any
  std::map<std::string, std::string> choices;          // seeder, encoding, detector, all_uavs, decompose, lns_parts
  std::map<std::string, std::vector<double>> params;   // key as written -> values (a list sweeps)
  std::vector<Protocol> protocols;                     // empty: the study's
};

// The named choice a parameter key of `optimizer` stands for ("inner" of
// lns, "lns.inner"), or null: looked up without failing, for labels and
// for reading names.
std::optional<ParamSpec> named_choice(const std::string& optimizer, const std::string& key) {
  std::vector<std::string> owners;
  std::string name = key;
  if (const auto dot = key.rfind('.'); dot != std::string::npos) {
    owners = {key.substr(0, dot)};
    name = key.substr(dot + 1);
  } else {
    try {
      owners = optimizer_stages(optimizer);
    } catch (const InputError&) {
      return std::nullopt;
    }
  }
  const std::vector<ComponentInfo> catalog = optimizer_catalog();
  for (const std::string& owner : owners)
    if (const ParamSpec* spec = find_param(catalog, owner, name); spec && is_choice(*spec)) return *spec;
  return std::nullopt;
}

// A parameter's value as written in a study: a number, or a name of a
// named choice.
double setting_number(const Reader& r, const std::string& field, const std::string& optimizer, const std::string& key,
                      const std::string& text) {
  if (const std::optional<double> value = finite_number(text)) return *value;
  const std::optional<ParamSpec> spec = named_choice(optimizer, key);
  if (!spec) r.fail(field, "'" + text + "' is not a number");
  try {
    return param_value(*spec, key, text);
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
}

std::vector<double> setting_numbers(const Reader& r, const json& j, const std::string& field,
                                    const std::string& optimizer, const std::string& key) {
  const auto one = [&](const json& v, const std::string& f) {
    return v.is_string() ? setting_number(r, f, optimizer, key, v.get<std::string>()) : r.number(v, f);
  };
  if (!j.is_array()) return {one(j, field)};
  if (j.empty()) r.fail(field, "the list is empty");
  std::vector<double> values;
  for (std::size_t k = 0; k < j.size(); ++k) values.push_back(one(j[k], field + "[" + std::to_string(k) + "]"));
  return values;
}

// "pso[encoding=speed-only,phi_g=0.5]": every setting given, choices first.
// An entry with a label of its own shows only what its sweep varies.
std::string label_of(const Entry& e, const std::map<std::string, double>& values, Protocol protocol) {
  std::vector<std::string> items;
  if (protocol == Protocol::search) items.push_back("protocol=search");
  if (e.label.empty())
    for (const char* key : {"seeder", "encoding", "detector", "all_uavs", "decompose", "lns_parts"})
      if (const auto it = e.choices.find(key); it != e.choices.end())
        items.push_back(std::string(key) + "=" + it->second);
  for (const auto& [key, value] : values)
    if (e.label.empty() || e.params.at(key).size() > 1) {
      const std::optional<ParamSpec> named = named_choice(e.optimizer, key);
      items.push_back(key + "=" + (named ? param_text(*named, value) : csv::number(value)));
    }
  const std::string& base = e.label.empty() ? e.optimizer : e.label;
  if (items.empty()) return base;
  std::string label = base + "[";
  for (std::size_t k = 0; k < items.size(); ++k) label += (k ? "," : "") + items[k];
  return label + "]";
}

// The component a parameter key belongs to: "pso.swarm" -> pso; a bare key
// -> the optimizer, or the one stage of a chain that has it.
std::pair<std::string, std::string> component_of(const Reader& r, const std::string& field, const std::string& optimizer,
                                                 const std::string& key) {
  if (const auto dot = key.rfind('.'); dot != std::string::npos) {
    if (dot == 0 || dot + 1 == key.size()) r.fail(field, "write a parameter as KEY or COMPONENT.KEY");
    return {key.substr(0, dot), key.substr(dot + 1)};
  }
  std::vector<std::string> stages;
  try {
    stages = optimizer_stages(optimizer);
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
  if (stages.size() == 1) return {stages.front(), key};
  std::vector<std::string> owners;
  for (const ComponentInfo& info : optimizer_catalog())
    if (std::find(stages.begin(), stages.end(), info.name) != stages.end())
      for (const ParamSpec& p : info.params)
        if (p.name == key) owners.push_back(info.name);
  if (owners.size() != 1)
    r.fail(field, std::string(owners.empty() ? "no stage" : "several stages") + " of '" + optimizer +
                      "' take '" + key + "'; write STAGE.KEY, e.g. " + stages.front() + "." + key);
  return {owners.front(), key};
}

void add_setting(const Reader& r, const std::string& field, Entry& e, const std::string& key,
                 const std::string& text) {
  if (kChoiceKeys.count(key) != 0) {
    if (key == "all_uavs" && text != "0" && text != "1") r.fail(field, "all_uavs must be 0 or 1");
    if (key == "lns_parts") check_lns_parts(r, field, text);
    if (key == "decompose" && text != "auto" && text != "on" && text != "off")
      r.fail(field, "decompose must be auto, on or off");
    if (key == "protocol") {
      e.protocols = {protocol_of(r, field, text)};
      return;
    }
    e.choices[key] = text;
    return;
  }
  const double value = setting_number(r, field, e.optimizer, key, text);
  if (e.params.count(key) != 0) r.fail(field, "'" + key + "' is given twice");
  e.params[key] = {value};
}

Entry read_entry(const Reader& r, const json& j, const std::string& field) {
  Entry e;
  const json* params = nullptr;
  std::string name;
  if (j.is_string()) {
    name = r.string(j, field);
  } else {
    r.object(j, field);
    r.only_keys(j, field, {"name", "label", "params", "seeder", "encoding", "detector", "all_uavs", "decompose", "lns_parts",
                            "protocol"});
    if (!j.contains("name")) r.fail(field + ".name", "missing (the optimizer, e.g. \"pso\")");
    name = r.string(j["name"], field + ".name");
    if (j.contains("params")) params = &r.object(j["params"], field + ".params");
    if (j.contains("label")) {
      e.label = r.string(j["label"], field + ".label");
      if (e.label.find_first_of("[],") != std::string::npos) r.fail(field + ".label", "must not hold '[', ']' or ','");
    }
  }
  ConfigName parsed;
  try {
    parsed = parse_config_name(name);
  } catch (const InputError& err) {
    r.fail(j.is_string() ? field : field + ".name", err.what());
  }
  e.optimizer = parsed.optimizer;
  for (const auto& [key, text] : parsed.settings) add_setting(r, j.is_string() ? field : field + ".name", e, key, text);
  if (j.is_object()) {
    for (const std::string key : {"seeder", "encoding", "detector", "decompose"})
      if (j.contains(key)) {
        if (e.choices.count(key)) r.fail(field + "." + key, "also given in the name");
        add_setting(r, field + "." + key, e, key, r.string(j[key], field + "." + key));
      }
    if (j.contains("all_uavs")) {
      if (!j["all_uavs"].is_boolean()) r.fail(field + ".all_uavs", "must be true or false");
      e.choices["all_uavs"] = j["all_uavs"].get<bool>() ? "1" : "0";
    }
    if (j.contains("lns_parts")) {
      if (e.choices.count("lns_parts")) r.fail(field + ".lns_parts", "also given in the name");
      const std::string text = j["lns_parts"].is_number_integer() ? std::to_string(j["lns_parts"].get<long long>()) : "";
      check_lns_parts(r, field + ".lns_parts", text);
      e.choices["lns_parts"] = text;
    }
    if (j.contains("protocol")) {
      if (!e.protocols.empty()) r.fail(field + ".protocol", "also given in the name");
      e.protocols = read_protocols(r, j["protocol"], field + ".protocol");
    }
  }
  if (params != nullptr)
    for (const auto& [key, value] : params->items()) {
      const std::string f = field + ".params." + key;
      if (e.params.count(key) != 0) r.fail(f, "also given in the name");
      if (kChoiceKeys.count(key) != 0) r.fail(f, "'" + key + "' is a field of the entry, not a parameter");
      e.params[key] = setting_numbers(r, value, f, e.optimizer, key);
    }
  return e;
}

// Every combination of the swept values, the first key outermost.
std::vector<std::map<std::string, double>> combinations(const std::map<std::string, std::vector<double>>& params) {
  std::vector<std::map<std::string, double>> out{{}};
  for (const auto& [key, values] : params) {
    std::vector<std::map<std::string, double>> next;
    for (const auto& partial : out)
      for (const double v : values) {
        auto c = partial;
        c[key] = v;
        next.push_back(std::move(c));
      }
    out = std::move(next);
  }
  return out;
}

// The parameter value a component has when none is given (nullopt for a
// name no catalog knows).
std::optional<double> default_of(const std::string& component, const std::string& name) {
  const std::optional<ParamSpec> spec = find_component_param(component, name);
  return spec ? std::optional<double>(spec->default_value) : std::nullopt;
}

// What a configuration runs, whatever its label says: "pso" and
// "pso[swarm=40]" (the default swarm) are the same run and get the same key.
std::string run_key(const SolveOptions& o) {
  std::string key = o.optimizer + "|" + o.seeder + "|" + o.encoding + "|" + o.detector + "|" + (o.all_uavs ? "1" : "0") +
                    "|" + o.decompose + "|" + std::to_string(o.lns_parts_from);
  for (const auto& [component, values] : o.params)
    for (const auto& [name, value] : values)
      if (default_of(component, name) != value) key += "|" + component + "." + name + "=" + csv::number(value);
  return key;
}

// The configuration of one combination of an entry's swept values under one
// protocol, checked.
StudyConfig make_config(const Reader& r, const std::string& field, const Entry& e,
                        const std::map<std::string, double>& values, Protocol protocol) {
  StudyConfig c;
  c.label = label_of(e, values, protocol);
  c.protocol = protocol;
  SolveOptions& o = c.options;
  o.optimizer = e.optimizer;
  if (protocol == Protocol::search) {
    if (e.choices.count("seeder") != 0) r.fail(field, c.label + ": the search protocol runs without a seeder");
    o.seeder = "identity";  // offers nothing for a nominal plan with a conflict
    o.decompose = "off";    // by parts, a part without a seed would not be searched at all
  }
  if (const auto it = e.choices.find("seeder"); it != e.choices.end()) o.seeder = it->second;
  if (const auto it = e.choices.find("encoding"); it != e.choices.end()) o.encoding = it->second;
  if (const auto it = e.choices.find("detector"); it != e.choices.end()) o.detector = it->second;
  if (const auto it = e.choices.find("all_uavs"); it != e.choices.end()) o.all_uavs = it->second == "1";
  if (const auto it = e.choices.find("decompose"); it != e.choices.end()) {
    if (protocol == Protocol::search && it->second != "off")
      r.fail(field, c.label + ": the search protocol runs the whole plan at once (decompose off)");
    o.decompose = it->second;
  }
  // A study compares the optimizers it names: no part goes to lns unless
  // the entry asks for it.
  o.lns_parts_from = 0;
  if (const auto it = e.choices.find("lns_parts"); it != e.choices.end()) o.lns_parts_from = std::stoi(it->second);
  for (const auto& [key, value] : values) {
    const auto [component, name] = component_of(r, field + ".params." + key, e.optimizer, key);
    o.params[component][name] = value;
  }
  try {
    check_solve_options(o);
  } catch (const InputError& err) {
    r.fail(field, c.label + ": " + err.what());
  }
  return c;
}

void read_optimizers(const Reader& r, const json& j, const std::vector<Protocol>& protocols, StudySpec& study) {
  if (!j.is_array()) r.fail("optimizers", std::string("must be a list, got ") + j.type_name());
  if (j.empty()) r.fail("optimizers", "the list is empty");
  std::set<std::string> labels;
  std::map<std::string, std::string> label_of_run;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string field = "optimizers[" + std::to_string(k) + "]";
    const Entry e = read_entry(r, j[k], field);
    for (const Protocol protocol : e.protocols.empty() ? protocols : e.protocols)
      for (const auto& values : combinations(e.params)) {
        StudyConfig c = make_config(r, field, e, values, protocol);
        if (!labels.insert(c.label).second) r.fail(field, "configuration '" + c.label + "' appears twice");
        if (const auto [it, added] = label_of_run.emplace(run_key(c.options), c.label); !added)
          r.fail(field, "configuration '" + c.label + "' runs the same as '" + it->second + "' (defaults included)");
        study.configs.push_back(std::move(c));
      }
  }
}

// --- budget, checkpoints --------------------------------------------------

Budget read_budget(const Reader& r, const json& j) {
  r.object(j, "budget");
  r.only_keys(j, "budget", {"evaluations", "iterations", "time", "target"});
  Budget b;
  if (j.contains("evaluations"))
    b.evaluations = r.integer(j["evaluations"], "budget.evaluations", 1, 1'000'000'000'000LL);
  if (j.contains("iterations")) b.iterations = r.integer(j["iterations"], "budget.iterations", 0, 1'000'000'000'000LL);
  if (j.contains("time")) {
    b.time_s = r.number(j["time"], "budget.time");
    if (!(*b.time_s > 0.0) || *b.time_s > 1e6) r.fail("budget.time", "must be in (0, 1e6] seconds");
  }
  if (j.contains("target")) b.target_cost = r.number(j["target"], "budget.target");
  if (!b.evaluations && !b.iterations && !b.time_s)
    r.fail("budget", "give at least one of evaluations, iterations, time (s)");
  return b;
}

Checkpoints read_checkpoints(const Reader& r, const json& j, const Budget& budget) {
  r.object(j, "checkpoints");
  r.only_keys(j, "checkpoints", {"evaluations", "time"});
  if (j.empty()) r.fail("checkpoints", "give evaluations and/or time");
  Checkpoints c;
  if (j.contains("evaluations")) {
    const json& list = j["evaluations"];
    if (!list.is_array() || list.empty()) r.fail("checkpoints.evaluations", "must be a non-empty list");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string f = "checkpoints.evaluations[" + std::to_string(k) + "]";
      const long long e = r.integer(list[k], f, 1, 1'000'000'000'000LL);
      if (budget.evaluations && e > *budget.evaluations)
        r.fail(f, std::to_string(e) + " is beyond the budget of " + std::to_string(*budget.evaluations) +
                      " evaluations");
      c.evaluations.push_back(e);
    }
    std::sort(c.evaluations.begin(), c.evaluations.end());
    if (std::adjacent_find(c.evaluations.begin(), c.evaluations.end()) != c.evaluations.end())
      r.fail("checkpoints.evaluations", "a checkpoint is given twice");
  }
  if (j.contains("time")) {
    const json& list = j["time"];
    if (!list.is_array() || list.empty()) r.fail("checkpoints.time", "must be a non-empty list");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string f = "checkpoints.time[" + std::to_string(k) + "]";
      const double t = r.number(list[k], f);
      if (!(t > 0.0)) r.fail(f, "must be positive (seconds)");
      if (budget.time_s && t > *budget.time_s)
        r.fail(f, csv::number(t) + " s is beyond the budget of " + csv::number(*budget.time_s) + " s");
      c.time_s.push_back(t);
    }
    std::sort(c.time_s.begin(), c.time_s.end());
    if (std::adjacent_find(c.time_s.begin(), c.time_s.end()) != c.time_s.end())
      r.fail("checkpoints.time", "a checkpoint is given twice");
  }
  return c;
}

}  // namespace

ConfigName parse_config_name(const std::string& text) {
  ConfigName c;
  const auto open = text.find('[');
  c.optimizer = text.substr(0, open);
  if (c.optimizer.empty()) throw InputError("'" + text + "': no optimizer name");
  if (open == std::string::npos) {
    if (text.find(']') != std::string::npos) throw InputError("'" + text + "': ']' without '['");
    return c;
  }
  if (text.back() != ']') throw InputError("'" + text + "': the settings must end with ']'");
  const std::string inner = text.substr(open + 1, text.size() - open - 2);
  if (inner.empty()) return c;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = inner.find(',', begin);
    const std::string item = inner.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InputError("'" + text + "': '" + item + "' is not KEY=VALUE");
    const std::string key = item.substr(0, eq);
    if (!c.settings.emplace(key, item.substr(eq + 1)).second)
      throw InputError("'" + text + "': '" + key + "' is given twice");
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return c;
}

StudySpec study_from_json(const json& j, const std::string& source) {
  const Reader r(source);
  if (!j.is_object()) r.fail("(top level)", std::string("must be an object, got ") + j.type_name());
  r.only_keys(j, "", {"name", "description", "problems", "optimizers", "budget", "repetitions", "seed",
                      "checkpoints", "solutions", "protocol"});
  StudySpec study;
  study.source = source;
  study.json = j;
  study.name = j.contains("name") ? r.string(j["name"], "name") : fs::path(source).stem().string();
  if (study.name.find('/') != std::string::npos || study.name == "." || study.name == "..")
    r.fail("name", "must be a plain folder name (no '/', not . or ..): it names the output folder");
  if (const std::string problem = limits::name_problem(study.name); !problem.empty()) r.fail("name", problem);
  if (j.contains("description") && !j["description"].is_string()) r.fail("description", "must be a string");
  for (const std::string key : {"problems", "optimizers", "budget"})
    if (!j.contains(key)) r.fail(key, "missing");
  study.budget = read_budget(r, j["budget"]);
  if (j.contains("repetitions"))
    study.repetitions = static_cast<int>(r.integer(j["repetitions"], "repetitions", 1, kMaxRepetitions));
  if (j.contains("seed"))
    study.first_seed = static_cast<std::uint64_t>(r.integer(j["seed"], "seed", 0, 9'000'000'000'000'000LL));
  if (j.contains("checkpoints")) study.checkpoints = read_checkpoints(r, j["checkpoints"], study.budget);
  if (j.contains("solutions")) {
    if (!j["solutions"].is_boolean()) r.fail("solutions", "must be true or false");
    study.save_solutions = j["solutions"].get<bool>();
  }
  const std::vector<Protocol> protocols =
      j.contains("protocol") ? read_protocols(r, j["protocol"], "protocol") : std::vector<Protocol>{Protocol::anytime};
  read_optimizers(r, j["optimizers"], protocols, study);
  read_problems(r, j["problems"], study);
  if (run_count(study) > kMaxRuns)
    r.fail("(top level)", std::to_string(run_count(study)) + " runs (problems × optimizers × repetitions); at most " +
                              std::to_string(kMaxRuns) + " in one study: shard it into several");
  return study;
}

StudySpec read_study(const std::string& path) { return study_from_json(read_json_file(path), path); }

long long run_count(const StudySpec& study) {
  return static_cast<long long>(study.problems.size()) * static_cast<long long>(study.configs.size()) *
         study.repetitions;
}

}  // namespace deconflict
