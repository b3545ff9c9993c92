// Optimizers written in Python, registered by name in the library's registry
// (optimizers/registry.hpp) so that solve, chains, studies and the catalogue
// see them like the C++ ones. Two shapes: an ask/tell class, constructed per
// run as cls(run, seeds), whose ask() gives a batch and tell(X, costs) hears
// the costs; or a callable run(run, seeds) that drives the Run itself.
//
// Threads: a study with several jobs calls an optimizer from TBB worker
// threads. The adapter takes the GIL for the Python code and releases it
// while the library evaluates, so the runs take turns in Python and evaluate
// side by side; each run has its own objects and its own seed, so its result
// does not depend on the others.
#include "python/bindings.hpp"
#include "python/docstrings.hpp"

#include "core/error.hpp"
#include "optimizers/registry.hpp"

#include <pybind11/stl.h>

#include <tuple>

namespace deconflict::python {

namespace {

// A Python object that C++ copies (inside std::function) on any thread: the
// shared_ptr is copied without the GIL; the reference is dropped with it, or
// left alone once the interpreter is gone.
class PyRef {
 public:
  explicit PyRef(py::object object) : object_(std::move(object)) {}
  PyRef(const PyRef&) = delete;
  PyRef& operator=(const PyRef&) = delete;
  ~PyRef() {
    if (!Py_IsInitialized()) {
      object_.release();
      return;
    }
    const py::gil_scoped_acquire gil;
    object_ = py::object();
  }
  const py::object& get() const { return object_; }

 private:
  py::object object_;
};

// The Run as a Python optimizer sees it, valid while its run lasts.
class RunView {
 public:
  RunView(Run& run, py::dict params, std::uint64_t seed) : run_(&run), params_(std::move(params)), seed_(seed) {}

  Run& run() const {
    if (run_ == nullptr) throw std::runtime_error("this Run has ended: use it only inside the optimizer's run");
    return *run_;
  }
  void end() { run_ = nullptr; }

  const py::dict& params() const { return params_; }
  std::uint64_t seed() const { return seed_; }

  // The cost of x, or None once the evaluation budget is spent.
  py::object evaluate(const Array& x) const {
    if (x.ndim() != 1) throw InputError("Run.evaluate takes one vector; use evaluate_batch for a 2-D batch");
    std::vector<double> copy;
    std::size_t rows = 0;
    const std::span<const double> data = checked_rows(x, run().problem().bounds(), copy, rows);
    std::optional<Evaluation> e;
    {
      const py::gil_scoped_release release;
      e = run().evaluate(data);
    }
    return e ? py::object(py::float_(e->cost)) : py::none();
  }

  // The costs of the rows of X; those past the evaluation budget stay inf.
  py::array_t<double> evaluate_batch(const Array& x) const {
    std::vector<double> copy;
    std::size_t count = 0;
    const std::span<const double> data = checked_rows(x, run().problem().bounds(), copy, count);
    // Run::evaluate_batch takes one vector per row.
    const std::size_t d = run().problem().dimension();
    std::vector<std::vector<double>> rows(count);
    for (std::size_t k = 0; k < count; ++k) rows[k].assign(data.begin() + k * d, data.begin() + (k + 1) * d);
    std::vector<Evaluation> out;
    {
      const py::gil_scoped_release release;
      run().evaluate_batch(rows, out);
    }
    py::array_t<double> costs(static_cast<py::ssize_t>(out.size()));
    for (std::size_t k = 0; k < out.size(); ++k) costs.mutable_data()[k] = out[k].cost;
    return costs;
  }

 private:
  Run* run_;
  py::dict params_;
  std::uint64_t seed_;
};

py::dict params_dict(const ParamValues& values) {
  py::dict d;
  for (const ParamSpec& p : values.specs()) {
    if (p.integer)
      d[py::str(p.name)] = py::int_(values.get_int(p.name));
    else
      d[py::str(p.name)] = py::float_(values.get(p.name));
  }
  return d;
}

// Asks for a batch, evaluates it, tells the costs; one iteration each.
void run_ask_tell(const py::object& cls, const py::object& view, const py::list& seeds) {
  const py::object optimizer = cls(view, seeds);
  RunView& v = view.cast<RunView&>();
  while (!v.run().done()) {
    Array batch = Array::ensure(optimizer.attr("ask")());
    if (!batch) throw py::error_already_set();
    if (batch.ndim() == 1) batch = batch.reshape({py::ssize_t{1}, batch.shape(0)});
    if (batch.shape(0) == 0) break;  // nothing more to try
    const long long before = v.run().evaluations();
    const py::array_t<double> costs = v.evaluate_batch(batch);
    optimizer.attr("tell")(batch, costs);
    if (v.run().evaluations() - before < batch.shape(0)) break;  // the evaluation budget is spent
    v.run().end_iteration();
  }
}

class PythonOptimizer final : public Optimizer {
 public:
  PythonOptimizer(std::string name, std::shared_ptr<const PyRef> factory, bool ask_tell, ParamValues params,
                  std::uint64_t seed)
      : name_(std::move(name)), factory_(std::move(factory)), ask_tell_(ask_tell), params_(std::move(params)),
        seed_(seed) {}

  std::string name() const override { return name_; }

  void run(Run& run, const std::vector<Seed>& seeds) const override {
    run.set_optimizer_name(name_);
    if (run.problem().dimension() == 0) return;  // nothing to optimise
    const py::gil_scoped_acquire gil;
    py::list starts;
    for (const Seed& s : seeds)
      if (s.x) starts.append(to_array(*s.x));
    const py::object view = py::cast(RunView(run, params_dict(params_), seed_));
    // The view must not outlive the run, whatever the Python code keeps of it.
    struct Ender {
      const py::object& view;
      ~Ender() { view.cast<RunView&>().end(); }
    } ender{view};
    if (ask_tell_)
      run_ask_tell(factory_->get(), view, starts);
    else
      factory_->get()(view, starts);
  }

 private:
  std::string name_;
  std::shared_ptr<const PyRef> factory_;
  bool ask_tell_;
  ParamValues params_;
  std::uint64_t seed_;
};

using ParamTuple = std::tuple<std::string, double, double, double, std::string, bool>;

void register_python_optimizer(const std::string& name, const py::object& factory, bool ask_tell,
                               const std::vector<ParamTuple>& params, const std::string& doc) {
  OptimizerEntry entry;
  entry.info.name = name;
  entry.info.doc = doc;
  for (const auto& [pname, def, lo, hi, pdoc, integer] : params) entry.info.params.push_back({pname, def, lo, hi, pdoc, integer});
  auto ref = std::make_shared<const PyRef>(factory);
  entry.make = [name, ref, ask_tell](const ParamValues& values, std::uint64_t seed) {
    return std::make_unique<PythonOptimizer>(name, ref, ask_tell, values, seed);
  };
  register_optimizer(std::move(entry));
}

}  // namespace

void bind_python_optimizers(py::module_& m) {
  py::class_<RunView>(m, "Run", doc::run)
      .def_property_readonly("dimension", [](const RunView& v) { return v.run().problem().dimension(); },
                             doc::run_dimension)
      .def_property_readonly("lower", [](const RunView& v) { return to_array(v.run().problem().bounds().lower); },
                             doc::run_lower)
      .def_property_readonly("upper", [](const RunView& v) { return to_array(v.run().problem().bounds().upper); },
                             doc::run_upper)
      .def_property_readonly("params", &RunView::params, doc::run_params)
      .def_property_readonly("seed", &RunView::seed, doc::run_seed)
      .def("evaluate", &RunView::evaluate, py::arg("x"), doc::run_evaluate)
      .def("evaluate_batch", &RunView::evaluate_batch, py::arg("X"), doc::run_evaluate_batch)
      .def("end_iteration", [](const RunView& v) { v.run().end_iteration(); }, doc::run_end_iteration)
      .def("done", [](const RunView& v) { return v.run().done(); }, doc::run_done)
      .def_property_readonly("evaluations", [](const RunView& v) { return v.run().evaluations(); },
                             doc::run_evaluations)
      .def_property_readonly("iterations", [](const RunView& v) { return v.run().iterations(); }, doc::run_iterations)
      .def_property_readonly("evaluations_left", [](const RunView& v) { return v.run().evaluations_left(); },
                             doc::run_evaluations_left)
      .def_property_readonly("best_cost", [](const RunView& v) { return v.run().best().evaluation.cost; },
                             doc::run_best_cost)
      .def_property_readonly("best_x", [](const RunView& v) -> py::object {
        const auto& x = v.run().best().x;
        return x ? py::object(to_array(*x)) : py::none();
      }, doc::run_best_x);

  m.def("_register_optimizer", &register_python_optimizer, py::arg("name"), py::arg("factory"), py::arg("ask_tell"),
        py::arg("params"), py::arg("doc"));
  m.def("unregister_optimizer", &unregister_optimizer, py::arg("name"), doc::unregister_optimizer);
}

}  // namespace deconflict::python
