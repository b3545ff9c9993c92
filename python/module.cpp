// The compiled part of the Python module `deconflict` (python/deconflict/
// wraps it): scenarios and solutions (through the library's own JSON readers
// and writers), the Problem an optimizer sees with NumPy evaluation, solve()
// with a Python callback on the library's Observer, studies, the parameter
// catalogue, and InputError as a ValueError with the CLI's one-line message.
// The GIL is released wherever the library works (evaluation, solve, study),
// so TBB and Python optimizers on other threads can run meanwhile.
#include "python/bindings.hpp"
#include "python/docstrings.hpp"

#include "cli/solve_options.hpp"
#include "core/error.hpp"
#include "core/json_io.hpp"
#include "detectors/catalog.hpp"
#include "generators/families.hpp"
#include "optimizers/plugins.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/catalog.hpp"
#include "solver/catalog.hpp"
#include "solver/solve.hpp"
#include "solver/summary.hpp"
#include "study/execution.hpp"
#include "study/rows.hpp"

#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>

namespace deconflict::python {

py::array_t<double> to_array(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

namespace {

std::string number_text(double v) { return py::str(py::float_(v)).cast<std::string>(); }

}  // namespace

std::span<const double> checked_rows(const Array& x, const Bounds& bounds, std::vector<double>& copy,
                                     std::size_t& rows) {
  if (x.ndim() != 1 && x.ndim() != 2)
    throw InputError("x must be one vector or a 2-D batch (one vector per row), got " + std::to_string(x.ndim()) +
                     " dimensions");
  const bool batch = x.ndim() == 2;
  rows = static_cast<std::size_t>(batch ? x.shape(0) : 1);
  const auto columns = static_cast<std::size_t>(x.shape(batch ? 1 : 0));
  if (columns != bounds.size())
    throw InputError("x has " + std::to_string(columns) + " components per vector, the problem " +
                     std::to_string(bounds.size()));
  const std::span<const double> given(x.data(), rows * columns);
  bool inside = true;
  for (std::size_t i = 0; inside && i < given.size(); ++i)
    inside = given[i] >= bounds.lower[i % columns] && given[i] <= bounds.upper[i % columns];
  if (inside) return given;
  copy.assign(given.begin(), given.end());
  std::vector<double> row;
  for (std::size_t k = 0; k < rows; ++k) {
    row.assign(given.begin() + static_cast<std::ptrdiff_t>(k * columns),
               given.begin() + static_cast<std::ptrdiff_t>((k + 1) * columns));
    if (bounds.snap(row)) {
      std::copy(row.begin(), row.end(), copy.begin() + static_cast<std::ptrdiff_t>(k * columns));
      continue;
    }
    for (std::size_t d = 0; d < columns; ++d) {
      const double v = row[d];
      if (v >= bounds.lower[d] && v <= bounds.upper[d]) continue;
      std::string where = batch ? "x[" + std::to_string(k) + ", " : "x[";
      where += std::to_string(d);
      where += "] = ";
      throw InputError(where + number_text(v) + " is outside the bounds [" + number_text(bounds.lower[d]) + ", " +
                       number_text(bounds.upper[d]) + "]");
    }
  }
  return copy;
}

namespace {

// ---- JSON: Python objects pass through json text, read by the library's readers.

nlohmann::json json_of(const py::handle& object, const std::string& source) {
  // NumPy scalars and arrays are written as the numbers they hold.
  const py::cpp_function plain([](const py::object& o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
    throw py::type_error(std::string(py::str(py::type::of(o).attr("__name__"))) + " is not JSON");
  });
  const std::string text = py::module_::import("json")
                               .attr("dumps")(object, py::arg("allow_nan") = false, py::arg("default") = plain)
                               .cast<std::string>();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": " + e.what());
  }
}

py::object object_of(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

bool is_path(const py::handle& h) {
  return py::isinstance<py::str>(h) || py::isinstance(h, py::module_::import("os").attr("PathLike"));
}

std::string path_of(const py::handle& h) { return py::str(py::module_::import("os").attr("fspath")(h)); }

// ---- Scenarios and solutions

double number_of(const py::handle& v, const std::string& what) {
  if (py::isinstance<py::str>(v) || v.is_none()) throw InputError(what + ": value must be a finite number");
  try {
    return v.cast<double>();
  } catch (const py::cast_error&) {
    throw InputError(what + ": value must be a finite number");
  }
}

struct PyScenario {
  std::shared_ptr<const Scenario> scenario;
};

PyScenario generated(const std::string& family, int index, const py::kwargs& options) {
  std::map<std::string, double> values;
  for (const auto& [key, value] : options) values[key.cast<std::string>()] = number_of(value, family + "." + key.cast<std::string>());
  if (index < 0) throw InputError("index must not be negative, got " + std::to_string(index));
  return {std::make_shared<const Scenario>(generate_scenario(family, family_options(family, values), index))};
}

// A scenario given as a Scenario, a path or a dict in docs/FORMATS.md's form.
PyScenario scenario_arg(const py::handle& h) {
  if (py::isinstance<PyScenario>(h)) return h.cast<PyScenario>();
  if (is_path(h)) return {std::make_shared<const Scenario>(read_scenario(path_of(h)))};
  if (py::isinstance<py::dict>(h)) return {std::make_shared<const Scenario>(scenario_from_json(json_of(h, "scenario"), "scenario"))};
  throw InputError("a scenario is a deconflict.Scenario, a path or a dict, got " +
                   std::string(py::str(py::type::of(h).attr("__name__"))));
}

struct PySolution {
  std::shared_ptr<const Scenario> scenario;
  SolutionRecord record;
};

py::dict breakdown_dict(const CostBreakdown& c) {
  py::dict d;
  d["length"] = c.length;
  d["speed"] = c.speed;
  d["eta"] = c.eta;
  d["collision"] = c.collision;
  return d;
}

py::list trace_list(const Trace& trace) {
  py::list out;
  for (const TraceEntry& e : trace) {
    py::dict d;
    d["wall_s"] = e.wall_s;
    d["evaluations"] = e.evaluations;
    d["iteration"] = e.iteration;
    d["cost"] = e.cost;
    d["feasible"] = e.feasible;
    out.append(d);
  }
  return out;
}

// A solution file's trajectories checked against a scenario, for evaluate().
PySolution evaluated(const py::handle& scenario_h, const py::handle& solution_h) {
  const PyScenario sc = scenario_arg(scenario_h);
  Solution plan;
  if (is_path(solution_h))
    plan = read_solution(path_of(solution_h), *sc.scenario);
  else if (py::isinstance<py::dict>(solution_h))
    plan = solution_from_json(json_of(solution_h, "solution"), *sc.scenario, "solution");
  else
    throw InputError("a solution is a path or a dict");
  return {sc.scenario, checked_record(*sc.scenario, std::move(plan))};
}

// ---- Options as the CLI and the study files have them

// A parameter's value: a number, or for a named choice one of its names
// ({"lns.inner": "pso"}), as --set takes it.
double param_number_of(const py::handle& v, const std::string& component, const std::string& parameter) {
  if (!py::isinstance<py::str>(v)) return number_of(v, "parameter " + component + "." + parameter);
  return component_param_value(component, parameter, py::str(v));
}

// {"pso": {"swarm": 40}} or {"pso.swarm": 40}, as --set takes them.
ComponentParams params_arg(const py::handle& params) {
  ComponentParams out;
  if (params.is_none()) return out;
  if (!py::isinstance<py::dict>(params))
    throw InputError(R"(params must be a dict: {"pso": {"swarm": 40}} or {"pso.swarm": 40})");
  for (const auto& [key, value] : params.cast<py::dict>()) {
    const std::string name = py::str(key);
    if (py::isinstance<py::dict>(value)) {
      for (const auto& [k, v] : value.cast<py::dict>()) {
        const std::string parameter = py::str(k);
        out[name][parameter] = param_number_of(v, name, parameter);
      }
      continue;
    }
    const auto dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size())
      throw InputError("params: '" + name + "' must be COMPONENT.PARAMETER (e.g. pso.swarm) or a component with a dict");
    out[name.substr(0, dot)][name.substr(dot + 1)] = param_number_of(value, name.substr(0, dot), name.substr(dot + 1));
  }
  return out;
}

std::optional<long long> whole_of(const py::handle& v, const std::string& what) {
  const double x = number_of(v, what);
  if (!(std::abs(x) < 9.2e18) || x != std::floor(x)) throw InputError(what + " must be a whole number");
  return static_cast<long long>(x);
}

// {"evaluations": N, "iterations": N, "time": S, "target": COST}, as a study
// file's budget; none of them: the CLI's default.
Budget budget_arg(const py::handle& budget) {
  std::optional<double> time_s, target;
  std::optional<long long> evaluations, iterations;
  if (!budget.is_none()) {
    if (!py::isinstance<py::dict>(budget))
      throw InputError(R"(budget must be a dict such as {"evaluations": 5000} or {"time": 0.5})");
    for (const auto& [key, value] : budget.cast<py::dict>()) {
      const std::string name = py::str(key);
      if (name == "time")
        time_s = number_of(value, "--time");
      else if (name == "target")
        target = number_of(value, "--target");
      else if (name == "evaluations")
        evaluations = whole_of(value, "--evaluations");
      else if (name == "iterations")
        iterations = whole_of(value, "--iterations");
      else
        throw InputError("budget: unknown key '" + name + "' (known: evaluations, iterations, time, target)");
    }
  }
  return cli::make_budget(time_s, evaluations, iterations, target);
}

std::uint64_t seed_arg(long long seed) {
  if (seed < 0 || seed > 9007199254740991LL)
    throw InputError("seed must be from 0 to 2^53 - 1, got " + std::to_string(seed));
  return static_cast<std::uint64_t>(seed);
}

struct Choices {
  std::string optimizer, seeder, encoding, detector;
};

SolveOptions options_of(const Choices& c, const py::handle& params, bool all_uavs) {
  SolveOptions o;
  o.optimizer = c.optimizer;
  o.seeder = c.seeder;
  o.encoding = c.encoding;
  o.detector = c.detector;
  o.params = params_arg(params);
  o.all_uavs = all_uavs;
  return o;
}

// ---- The observer: a Python callback, and Ctrl-C

// Calls the callback (with the GIL) on every improvement and iteration; its
// False or StopIteration ends the run, any other exception ends it and is
// raised once solve() returns. Ctrl-C (a pending KeyboardInterrupt) ends the
// run at the next iteration the same way.
class CallbackObserver final : public Observer {
 public:
  explicit CallbackObserver(py::object callback) : callback_(std::move(callback)) {}

  void on_improvement(const TraceEntry& e) override {
    if (callback_.is_none()) return;
    py::gil_scoped_acquire gil;
    py::dict info = progress("improvement", e.iteration, e.evaluations, e.wall_s, e.cost, e.feasible);
    tell(info);
  }

  bool on_iteration(const IterationInfo& i) override {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      keep(py::error_already_set());
    } else if (!callback_.is_none()) {
      tell(progress("iteration", i.iteration, i.evaluations, i.wall_s, i.best_cost, i.best_feasible));
    }
    return !stop_.load();
  }

  bool stop_requested() const override { return stop_.load(); }

  // The callback's exception or the KeyboardInterrupt, if any (with the GIL).
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static py::dict progress(const char* event, long long iteration, long long evaluations, double wall_s, double cost,
                           bool feasible) {
    py::dict d;
    d["event"] = event;
    d["iteration"] = iteration;
    d["evaluations"] = evaluations;
    d["wall_s"] = wall_s;
    d["cost"] = cost;
    d["feasible"] = feasible;
    return d;
  }

  void tell(const py::dict& info) {
    if (stop_.load()) return;
    try {
      const py::object answer = callback_(info);
      if (!answer.is_none() && !PyObject_IsTrue(answer.ptr())) stop_.store(true);
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_StopIteration))
        stop_.store(true);
      else
        keep(std::move(e));
    }
  }

  void keep(py::error_already_set e) {
    if (!error_) error_ = std::make_exception_ptr(std::move(e));
    stop_.store(true);
  }

  py::object callback_;
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;
};

// ---- Problem

struct PyProblem {
  std::shared_ptr<const PreparedProblem> prepared;
  const Problem& problem() const { return prepared->problem; }
};

PyProblem make_py_problem(const py::handle& scenario, const Choices& choices, const py::handle& params,
                          bool all_uavs) {
  const PyScenario sc = scenario_arg(scenario);
  const SolveOptions o = options_of(choices, params, all_uavs);
  for (const auto& [component, values] : o.params)
    if (component != o.seeder && component != o.encoding && component != o.detector)
      throw InputError("--set " + component + ".…: '" + component + "' is none of the chosen seeder, encoding or detector");
  const py::gil_scoped_release release;
  return {std::make_shared<const PreparedProblem>(prepare_problem(*sc.scenario, o))};
}

// cost and feasible at once; the breakdown when asked for.
struct PyEvaluation {
  py::object cost, feasible;
  std::vector<Evaluation> evaluations;
  bool batch = false;

  py::dict breakdown() const {
    if (!batch) return breakdown_dict(evaluations.front().breakdown);
    py::dict d;
    const auto column = [this](double CostBreakdown::*term) {
      py::array_t<double> a(static_cast<py::ssize_t>(evaluations.size()));
      for (std::size_t k = 0; k < evaluations.size(); ++k) a.mutable_data()[k] = evaluations[k].breakdown.*term;
      return a;
    };
    d["length"] = column(&CostBreakdown::length);
    d["speed"] = column(&CostBreakdown::speed);
    d["eta"] = column(&CostBreakdown::eta);
    d["collision"] = column(&CostBreakdown::collision);
    return d;
  }
};

PyEvaluation evaluate(const PyProblem& self, const Array& x, bool parallel) {
  const Problem& problem = self.problem();
  std::vector<double> copy;
  std::size_t rows = 0;
  const std::span<const double> data = checked_rows(x, problem.bounds(), copy, rows);
  PyEvaluation result;
  result.evaluations.resize(rows);
  result.batch = x.ndim() == 2;
  {
    const py::gil_scoped_release release;
    problem.evaluate_rows(data, result.evaluations, parallel && rows > 1);
  }
  if (!result.batch) {
    result.cost = py::float_(result.evaluations.front().cost);
    result.feasible = py::bool_(result.evaluations.front().feasible);
    return result;
  }
  const auto n = static_cast<py::ssize_t>(rows);
  py::array_t<double> cost(n);
  py::array_t<bool> feasible(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    cost.mutable_data()[k] = result.evaluations[static_cast<std::size_t>(k)].cost;
    feasible.mutable_data()[k] = result.evaluations[static_cast<std::size_t>(k)].feasible;
  }
  result.cost = std::move(cost);
  result.feasible = std::move(feasible);
  return result;
}

PySolution to_solution(const PyProblem& self, const Array& x) {
  if (x.ndim() != 1) throw InputError("to_solution takes one vector");
  const Problem& problem = self.problem();
  std::vector<double> copy;
  std::size_t rows = 0;
  const std::span<const double> data = checked_rows(x, problem.bounds(), copy, rows);
  const Scenario& sc = problem.scenario();
  return {std::make_shared<const Scenario>(sc), checked_record(sc, problem.encoding().decode(data))};
}

py::list seeds_of(const PyProblem& self) {
  py::list out;
  for (const Seed& s : self.prepared->seeds) {
    py::dict d;
    d["origin"] = s.origin;
    d["x"] = s.x ? py::object(to_array(*s.x)) : py::none();
    d["cost"] = self.problem().evaluate(s.solution).cost;
    out.append(d);
  }
  return out;
}

// ---- solve and studies

// The summary is summary_json()'s, the same object `solve --json` prints.
struct PySolveResult {
  PySolution solution;
  nlohmann::json summary;
  std::string text;  // summary_text(): the lines `solve` prints
};

PySolveResult solve_py(const py::handle& scenario, const Choices& choices, const py::handle& params,
                       const py::handle& budget, long long seed, const py::object& callback, bool all_uavs,
                       bool parallel, const std::string& decompose) {
  const PyScenario sc = scenario_arg(scenario);
  SolveOptions o = options_of(choices, params, all_uavs);
  o.budget = budget_arg(budget);
  o.seed = seed_arg(seed);
  o.parallel = parallel;
  o.decompose = decompose;
  CallbackObserver observer(callback);
  o.observer = &observer;
  SolveResult result;
  {
    const py::gil_scoped_release release;
    result = solve(*sc.scenario, o);
  }
  observer.rethrow();
  nlohmann::json summary = summary_json(result);
  std::string text = summary_text(result);
  return {{sc.scenario, std::move(result.record)}, std::move(summary), std::move(text)};
}

// Runs work on a thread of its own while this one, holding the GIL now and
// then, watches for Ctrl-C: then `stop` is set, the work is waited for and
// KeyboardInterrupt raised. (Library threads never run Python signal handlers.)
template <class Work>
auto interruptible(Work work, std::atomic<bool>& stop) {
  auto future = std::async(std::launch::async, std::move(work));
  while (true) {
    {
      const py::gil_scoped_release release;
      if (future.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      stop.store(true);
      {
        const py::gil_scoped_release release;
        future.wait();
      }
      throw py::error_already_set();
    }
  }
  return future.get();
}

py::dict run_study_py(const py::handle& study_arg, const std::string& out, int jobs, const std::string& shard) {
  StudySpec spec = is_path(study_arg)                     ? read_study(path_of(study_arg))
                   : py::isinstance<py::dict>(study_arg) ? study_from_json(json_of(study_arg, "study"), "study")
                                                         : throw InputError("a study is a path or a dict");
  if (jobs < 0) throw InputError("--jobs must be at least 1 (0 = one per core)");
  const StudyPlan plan = plan_study(std::move(spec), shard.empty() ? Shard{} : parse_shard(shard));
  std::atomic<bool> stop{false};
  StudyRunOptions options;
  options.out = out;
  options.jobs = jobs;
  options.stop_requested = [&stop] { return stop.load(); };
  const StudyRunSummary s = interruptible([&] { return run_study(plan, options); }, stop);
  py::dict d;
  d["name"] = plan.spec().name;
  d["total"] = s.total;
  d["resumed"] = s.resumed;
  d["ran"] = s.ran;
  d["complete"] = s.complete;
  d["jobs"] = s.jobs;
  d["wall_s"] = s.wall_s;
  d["runs_s"] = s.runs_s;
  return d;
}

// ---- The parameter catalogue

py::list catalog_list(const std::vector<ComponentInfo>& catalog) {
  py::list out;
  for (const ComponentInfo& c : catalog) {
    py::list params;
    for (const ParamSpec& p : c.params) {
      py::dict d;
      d["name"] = p.name;
      d["default"] = p.integer ? py::object(py::int_(static_cast<long long>(p.default_value))) : py::float_(p.default_value);
      d["min"] = p.min;
      d["max"] = p.max;
      d["integer"] = p.integer;
      d["doc"] = p.doc;
      if (is_choice(p)) {  // a named choice: the value is a name's index
        const std::vector<std::string> names = choice_names(p);
        d["choices"] = names;
        d["max"] = static_cast<double>(names.size()) - 1.0;
      }
      params.append(d);
    }
    py::dict d;
    d["name"] = c.name;
    d["doc"] = c.doc;
    d["params"] = params;
    out.append(d);
  }
  return out;
}

void bind_scenarios(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", doc::scenario)
      .def(py::init([](const py::handle& h) { return scenario_arg(h); }), py::arg("source"))
      .def_static("load", [](const py::handle& path) { return PyScenario{std::make_shared<const Scenario>(read_scenario(path_of(path)))}; },
                  py::arg("path"), doc::scenario_load)
      .def_static("from_dict", [](const py::dict& d) { return scenario_arg(d); }, py::arg("data"), doc::scenario_from_dict)
      .def_static("generate", &generated, py::arg("family"), py::arg("index") = 0, doc::scenario_generate)
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario->name; }, doc::scenario_name)
      .def_property_readonly("uavs", [](const PyScenario& s) {
        std::vector<std::string> ids;
        for (const UavSpec& u : s.scenario->uavs) ids.push_back(u.id);
        return ids;
      }, doc::scenario_uavs)
      .def("__len__", [](const PyScenario& s) { return s.scenario->size(); })
      .def("to_dict", [](const PyScenario& s) { return object_of(scenario_to_json(*s.scenario)); }, doc::scenario_to_dict)
      .def("save", [](const PyScenario& s, const py::handle& path) { write_scenario(path_of(path), *s.scenario); },
           py::arg("path"), doc::scenario_save)
      .def("__repr__", [](const PyScenario& s) {
        return "<deconflict.Scenario '" + s.scenario->name + "', " + std::to_string(s.scenario->size()) + " UAVs>";
      });

  py::class_<PySolution>(m, "Solution", doc::solution)
      .def_property_readonly("cost", [](const PySolution& s) { return s.record.cost.total(); }, doc::solution_cost)
      .def_property_readonly("breakdown", [](const PySolution& s) { return breakdown_dict(s.record.cost); },
                             doc::solution_breakdown)
      .def_property_readonly("feasible", [](const PySolution& s) { return s.record.feasible; }, doc::solution_feasible)
      .def_property_readonly("on_time", [](const PySolution& s) { return s.record.on_time; }, doc::solution_on_time)
      .def_property_readonly("conflicting_pairs", [](const PySolution& s) { return conflicting_pairs(s.record.conflicts); },
                             doc::solution_conflicting_pairs)
      .def_property_readonly("trace", [](const PySolution& s) { return trace_list(s.record.trace); }, doc::solution_trace)
      .def_property_readonly("optimizer", [](const PySolution& s) { return s.record.optimizer; }, doc::solution_optimizer)
      .def("to_dict", [](const PySolution& s) { return object_of(solution_to_json(*s.scenario, s.record)); },
           doc::solution_to_dict)
      .def("save", [](const PySolution& s, const py::handle& path) { write_solution(path_of(path), *s.scenario, s.record); },
           py::arg("path"), doc::solution_save)
      .def("__repr__", [](const PySolution& s) {
        return "<deconflict.Solution cost " + py::str(py::float_(s.record.cost.total())).cast<std::string>() +
               (s.record.feasible ? ", feasible>" : ", infeasible>");
      });

  m.def("evaluate", &evaluated, py::arg("scenario"), py::arg("solution"), doc::evaluate);
}

void bind_problem(py::module_& m) {
  py::class_<PyEvaluation>(m, "Evaluation", doc::evaluation)
      .def_readonly("cost", &PyEvaluation::cost, doc::evaluation_cost)
      .def_readonly("feasible", &PyEvaluation::feasible, doc::evaluation_feasible)
      .def_property_readonly("breakdown", &PyEvaluation::breakdown, doc::evaluation_breakdown)
      .def("__repr__", [](const PyEvaluation& e) {
        return "<deconflict.Evaluation cost=" + py::repr(e.cost).cast<std::string>() +
               " feasible=" + py::repr(e.feasible).cast<std::string>() + ">";
      });

  py::class_<PyProblem>(m, "Problem", doc::problem)
      .def(py::init([](const py::handle& scenario, const std::string& encoding, const std::string& seeder,
                       const std::string& detector, const py::handle& params, bool all_uavs) {
             return make_py_problem(scenario, {"none", seeder, encoding, detector}, params, all_uavs);
           }),
           py::arg("scenario"), py::kw_only(), py::arg("encoding") = "waypoint-speed", py::arg("seeder") = "auto",
           py::arg("detector") = "exact", py::arg("params") = py::none(), py::arg("all_uavs") = false)
      .def_property_readonly("dimension", [](const PyProblem& p) { return p.problem().dimension(); },
                             doc::problem_dimension)
      .def_property_readonly("bounds", [](const PyProblem& p) {
        return py::make_tuple(to_array(p.problem().bounds().lower), to_array(p.problem().bounds().upper));
      }, doc::problem_bounds)
      .def_property_readonly("variables", [](const PyProblem& p) {
        std::vector<std::string> ids;
        for (const int i : p.problem().encoding().variables())
          ids.push_back(p.problem().scenario().uavs[static_cast<std::size_t>(i)].id);
        return ids;
      }, doc::problem_variables)
      .def_property_readonly("seeds", &seeds_of, doc::problem_seeds)
      .def_property_readonly("scenario", [](const PyProblem& p) {
        return PyScenario{std::make_shared<const Scenario>(p.problem().scenario())};
      }, doc::problem_scenario)
      .def("evaluate", &evaluate, py::arg("x"), py::arg("parallel") = true, doc::problem_evaluate)
      .def("to_solution", &to_solution, py::arg("x"), doc::problem_to_solution);
}

void bind_solve_and_study(py::module_& m) {
  py::class_<PySolveResult>(m, "SolveResult", doc::solve_result)
      .def_readonly("solution", &PySolveResult::solution, doc::solve_result_solution)
      .def_property_readonly("trace", [](const PySolveResult& r) { return trace_list(r.solution.record.trace); },
                             doc::solve_result_trace)
      .def_property_readonly("summary", [](const PySolveResult& r) { return object_of(r.summary); },
                             doc::solve_result_summary)
      .def_property_readonly("cost", [](const PySolveResult& r) { return r.solution.record.cost.total(); },
                             doc::solve_result_cost)
      .def_property_readonly("feasible", [](const PySolveResult& r) { return r.solution.record.feasible; },
                             doc::solve_result_feasible)
      .def("__str__", [](const PySolveResult& r) { return r.text; })
      .def("__repr__", [](const PySolveResult& r) {
        return "<deconflict.SolveResult cost " + py::str(py::float_(r.solution.record.cost.total())).cast<std::string>() +
               ", " + r.summary.at("evaluations").dump() + " evaluations>";
      });

  m.def("solve",
        [](const py::handle& scenario, const std::string& optimizer, const py::handle& params, const py::handle& budget,
           long long seed, const py::object& callback, const std::string& seeder, const std::string& encoding,
           const std::string& detector, bool all_uavs, bool parallel, const std::string& decompose) {
          return solve_py(scenario, {optimizer, seeder, encoding, detector}, params, budget, seed, callback, all_uavs,
                          parallel, decompose);
        },
        py::arg("scenario"), py::kw_only(), py::arg("optimizer") = SolveOptions{}.optimizer, py::arg("params") = py::none(),
        py::arg("budget") = py::none(), py::arg("seed") = 1, py::arg("callback") = py::none(),
        py::arg("seeder") = "auto", py::arg("encoding") = "waypoint-speed", py::arg("detector") = "exact",
        py::arg("all_uavs") = false, py::arg("parallel") = false, py::arg("decompose") = "auto", doc::solve);

  m.def("_run_study", &run_study_py, py::arg("study"), py::arg("out"), py::arg("jobs"), py::arg("shard"));
  m.def("_timing_column", &timing_column, py::arg("name"));
  m.def("_add_module_dir", &add_module_dir, py::arg("dir"));
}

}  // namespace

}  // namespace deconflict::python

PYBIND11_MODULE(_deconflict, m) {
  using namespace deconflict;
  using namespace deconflict::python;
  m.doc() = "deconflict's library: scenarios, problems, solve, studies and the parameter catalogue";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError).attr("__doc__") = doc::input_error;
  bind_scenarios(m);
  bind_problem(m);
  bind_solve_and_study(m);
  bind_python_optimizers(m);
  m.def("optimizer_catalog", [] { return catalog_list(optimizer_catalog()); }, doc::optimizer_catalog);
  m.def("seeder_catalog", [] { return catalog_list(seeder_catalog()); }, doc::seeder_catalog);
  m.def("encoding_catalog", [] { return catalog_list(encoding_catalog()); }, doc::encoding_catalog);
  m.def("detector_catalog", [] { return catalog_list(detector_catalog()); }, doc::detector_catalog);
  m.def("family_catalog", [] { return catalog_list(family_catalog()); }, doc::family_catalog);
  m.def(
      "catalog",
      [] {
        py::dict out;
        for (const CatalogSection& section : full_catalog()) out[py::str(section.kind)] = catalog_list(section.items);
        return out;
      },
      doc::catalog);
}
