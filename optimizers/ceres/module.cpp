// The `ceres` stage proper (optimizers/ceres/adapter.hpp): the module
// deconflict_ceres.so, the only code that includes Ceres' headers or links
// libceres. It links no deconflict library: it binds to the loading
// program's, and exports only its entry points.
#include "optimizers/ceres/internal.hpp"
#include "optimizers/ceres/adapter.hpp"
#include "optimizers/ceres/residuals.hpp"

#include "detectors/exact.hpp"
#include "problems/uav_decoder.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <vector>

namespace deconflict {

namespace {

using namespace ceres_stage;

// ---------------------------------------------------------------------------
// The time windows of a pair.

constexpr double kScanStep = 0.05;  // s between the instants at which nearness is checked
constexpr int kMaxScan = 20000;

// [begin, end] cut into windows so that each time a and b come within p.near
// of each other (widened by p.window) is a window of its own, and so is each
// stretch between: separate approaches get residuals of their own, and an
// approach that appears while polishing is still watched.
std::vector<Interval> pair_windows(const UavModel& ua, const Path<double>& pa, const UavModel& ub,
                                   const Path<double>& pb, double begin, double end, const CeresParams& p) {
  const double span = end - begin;
  const int steps = std::clamp(static_cast<int>(std::ceil(span / kScanStep)), 1, kMaxScan);
  const std::vector<BoxPair> pairs = box_pairs(ua, ub);
  std::vector<Interval> near;
  for (int s = 0; s <= steps; ++s) {
    const double t = begin + span * s / steps;
    const Vec<double> qa = position_at(pa, t);
    const Vec<double> qb = position_at(pb, t);
    double closest = std::numeric_limits<double>::infinity();
    for (const BoxPair& bp : pairs)
      closest = std::min(closest, hard_separation(offset_difference(qa, qb, bp.offset), bp.half));
    if (closest >= p.near) continue;
    const Interval w{t - span / steps - p.window, t + span / steps + p.window};
    if (!near.empty() && w.begin <= near.back().end)
      near.back().end = w.end;
    else
      near.push_back(w);
  }
  // The first and last windows reach out for ever, so lateness cannot move
  // anything out of sight.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Interval> windows;
  double from = -inf;
  for (const Interval& w : near) {
    if (w.begin > from) windows.push_back({from, w.begin});
    windows.push_back({std::max(from, w.begin), w.end});
    from = w.end;
  }
  windows.push_back({from, inf});
  return windows;
}

// ---------------------------------------------------------------------------
// One solve: L-BFGS (Ceres' GradientProblemSolver) on the surrogate, in
// variables θ with x = lo + (hi − lo)·(1 + sin θ)/2, so every iterate is
// within the bounds.

constexpr int kStride = 4;  // derivatives per pass: one waypoint and its speed
constexpr double kTolerance = 1e-12;
constexpr double kClearanceShare = 0.5;
constexpr double kLeastMargin = 1e-7;  // m: below this the barrier's softness reaches rounding
// A start on a bound is moved this fraction of the half width inside, where
// sin has a slope, so the component can still leave the bound.
constexpr double kBoundNudge = 1e-6;

// One term of the surrogate and where its parameter blocks start in x.
struct Term {
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<std::size_t> offsets;
};

class Surrogate final : public ceres::FirstOrderFunction {
 public:
  Surrogate(std::vector<Term> terms, const Bounds& bounds) : terms_(std::move(terms)), bounds_(bounds) {}

  void to_x(const double* theta, std::vector<double>& x) const {
    x.resize(bounds_.size());
    for (std::size_t k = 0; k < x.size(); ++k)
      x[k] = bounds_.lower[k] + (bounds_.upper[k] - bounds_.lower[k]) * 0.5 * (1.0 + std::sin(theta[k]));
  }

  std::vector<double> to_theta(const std::vector<double>& x) const {
    std::vector<double> theta(x.size(), 0.0);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double width = bounds_.upper[k] - bounds_.lower[k];
      if (!(width > 0.0)) continue;
      const double unit = 2.0 * (x[k] - bounds_.lower[k]) / width - 1.0;
      theta[k] = std::asin(std::clamp(unit, -1.0 + kBoundNudge, 1.0 - kBoundNudge));
    }
    return theta;
  }

  // ½Σr² over the terms and its gradient, by the chain rule through x(θ).
  bool Evaluate(const double* theta, double* cost, double* gradient) const override {
    std::vector<double>& x = scratch_x_;
    to_x(theta, x);
    std::vector<double>& g = scratch_g_;
    g.assign(x.size(), 0.0);
    *cost = 0.0;
    for (const Term& term : terms_) {
      const std::vector<int>& sizes = term.cost->parameter_block_sizes();
      std::vector<const double*> blocks;
      for (const std::size_t offset : term.offsets) blocks.push_back(x.data() + offset);
      residuals_.resize(static_cast<std::size_t>(term.cost->num_residuals()));
      jacobians_.resize(sizes.size());
      std::vector<double*> jacobian_ptrs;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        jacobians_[b].resize(residuals_.size() * static_cast<std::size_t>(sizes[b]));
        jacobian_ptrs.push_back(jacobians_[b].data());
      }
      if (!term.cost->Evaluate(blocks.data(), residuals_.data(), gradient ? jacobian_ptrs.data() : nullptr))
        return false;
      for (const double r : residuals_) *cost += 0.5 * r * r;
      if (!gradient) continue;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        const auto size = static_cast<std::size_t>(sizes[b]);
        for (std::size_t i = 0; i < residuals_.size(); ++i)
          for (std::size_t c = 0; c < size; ++c) g[term.offsets[b] + c] += jacobians_[b][i * size + c] * residuals_[i];
      }
    }
    if (gradient)
      for (std::size_t k = 0; k < x.size(); ++k)
        gradient[k] = g[k] * (bounds_.upper[k] - bounds_.lower[k]) * 0.5 * std::cos(theta[k]);
    return std::isfinite(*cost);
  }

  int NumParameters() const override { return static_cast<int>(bounds_.size()); }

 private:
  std::vector<Term> terms_;
  const Bounds& bounds_;
  // Evaluate() is const for Ceres; these only spare allocations.
  mutable std::vector<double> scratch_x_;
  mutable std::vector<double> scratch_g_;
  mutable std::vector<double> residuals_;
  mutable std::vector<std::vector<double>> jacobians_;
};

template <class Functor>
Term make_term(Functor* functor, const Models& models, std::initializer_list<std::size_t> uavs) {
  auto cost = std::make_unique<ceres::DynamicAutoDiffCostFunction<Functor, kStride>>(functor);
  Term term;
  for (const std::size_t i : uavs)
    if (models[i].size > 0) {
      cost->AddParameterBlock(static_cast<int>(models[i].size));
      term.offsets.push_back(models[i].offset);
    }
  cost->SetNumResiduals(functor->residuals());
  term.cost = std::move(cost);
  return term;
}

// The least hard separation of any box pair of a and b in their windows.
double pair_clearance(const UavModel& ua, const Path<double>& pa, const UavModel& ub, const Path<double>& pb,
                      const std::vector<Interval>& windows, Presence presence) {
  const Interval span = common_span(pa, pb, presence);
  double clearance = std::numeric_limits<double>::infinity();
  for (const Interval& w : windows) {
    const double lo = std::max(w.begin, span.begin);
    const double hi = std::min(w.end, span.end);
    if (lo > hi) continue;
    for (const BoxPair& bp : box_pairs(ua, ub)) {
      double hard = 0.0;
      closest_approach(pa, pb, bp, lo, hi, 1.0, &hard);
      clearance = std::min(clearance, hard);
    }
  }
  return clearance;
}

// The surrogate's terms around x: one per variable UAV, one per pair with a
// variable UAV, its windows cut where the pair is near in the solution of x.
// The barrier's margin is at most kClearanceShare of the closest approach of
// x: a barrier wider than the gap x already keeps would only push it apart.
std::vector<Term> surrogate_terms(const std::shared_ptr<const Models>& models, std::span<const double> x,
                                  const Scenario& sc, double margin, const CeresParams& p) {
  std::vector<Term> terms;
  for (std::size_t i = 0; i < models->size(); ++i)
    if ((*models)[i].size > 0) terms.push_back(make_term(new UavTerm(models, i, sc.cost, p.weight), *models, {i}));
  const std::vector<Path<double>> paths = decode_all(*models, x);
  double begin = std::numeric_limits<double>::infinity();
  double end = -begin;
  for (const Path<double>& path : paths) {
    begin = std::min(begin, path.front().t);
    end = std::max(end, path.back().t);
  }
  struct Watched {
    std::size_t a;
    std::size_t b;
    std::vector<Interval> windows;
  };
  std::vector<Watched> watched;
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < models->size(); ++a)
    for (std::size_t b = a + 1; b < models->size(); ++b) {
      const UavModel& ua = (*models)[a];
      const UavModel& ub = (*models)[b];
      if ((ua.size == 0 && ub.size == 0) || ua.boxes.empty() || ub.boxes.empty()) continue;
      watched.push_back({a, b, pair_windows(ua, paths[a], ub, paths[b], begin, end, p)});
      clearance = std::min(clearance, pair_clearance(ua, paths[a], ub, paths[b], watched.back().windows, sc.presence));
    }
  if (clearance > 0.0) margin = std::max(kLeastMargin, std::min(margin, kClearanceShare * clearance));
  const SeparationSpec spec{margin, sc.presence};
  for (Watched& w : watched)
    terms.push_back(make_term(new PairTerm(models, w.a, w.b, std::move(w.windows), spec), *models, {w.a, w.b}));
  return terms;
}

// Hands iterates to the Run: only conflict-free ones (by the exact
// detector, whichever detector the problem uses) while the incumbent is
// feasible, since nothing else can be accepted. Each is one evaluation.
class Offerer {
 public:
  // The start was judged already.
  Offerer(Run& run, std::vector<double> start) : run_(run), last_(std::move(start)) {}

  void offer(const std::vector<double>& x) {
    if (x == last_) return;
    last_ = x;
    run_.problem().encoding().decode_into(x, scratch_);
    conflict_free_ = !exact_.any_conflict(run_.problem().scenario(), scratch_);
    if (conflict_free_ || !run_.best().evaluation.feasible) run_.evaluate(x);
  }
  bool conflict_free() const { return conflict_free_; }

 private:
  Run& run_;
  std::vector<double> last_;
  Solution scratch_;
  ExactDetector exact_;
  bool conflict_free_ = true;
};

// Offers every accepted iterate (the anytime trace shows the polish as it
// goes) and stops Ceres once the run is done.
class OfferIterates final : public ceres::IterationCallback {
 public:
  OfferIterates(Run& run, Offerer& offerer, const Surrogate& surrogate, const std::vector<double>& theta)
      : run_(run), offerer_(offerer), surrogate_(surrogate), theta_(theta) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0 && summary.step_is_successful) {
      surrogate_.to_x(theta_.data(), x_);
      offerer_.offer(x_);
    }
    return run_.done() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  Run& run_;
  Offerer& offerer_;
  const Surrogate& surrogate_;
  const std::vector<double>& theta_;
  std::vector<double> x_;
};

// Polishes from x with the given margin; true when the last iterate offered
// was conflict-free (or nothing was offered).
bool polish_once(Run& run, const std::shared_ptr<const Models>& models, const std::vector<double>& x,
                 double margin, const CeresParams& p) {
  ceres::GradientProblemSolver::Options options;
  options.logging_type = ceres::SILENT;
  // Each accepted step costs at most one evaluation of the true cost.
  options.max_num_iterations = static_cast<int>(std::min<long long>(p.iterations, run.evaluations_left()));
  if (const auto& limit = run.budget().time_s) options.max_solver_time_in_seconds = *limit - run.elapsed();
  if (options.max_num_iterations <= 0 || options.max_solver_time_in_seconds <= 0.0) return true;
  // Ceres' defaults stop a creeping descent along a barrier long before it
  // arrives; the true cost, not these tolerances, decides what is kept.
  options.function_tolerance = kTolerance;
  options.parameter_tolerance = kTolerance;
  options.update_state_every_iteration = true;

  const Bounds& bounds = run.problem().bounds();
  auto* surrogate = new Surrogate(surrogate_terms(models, x, run.problem().scenario(), margin, p), bounds);
  const ceres::GradientProblem problem(surrogate);  // owns surrogate
  std::vector<double> theta = surrogate->to_theta(x);
  std::vector<double> start;
  surrogate->to_x(theta.data(), start);
  Offerer offerer(run, x);
  offerer.offer(start);  // the nudged start, if a bound moved it
  OfferIterates callback(run, offerer, *surrogate, theta);
  options.callbacks.push_back(&callback);

  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, theta.data(), &summary);
  // A step accepted in the iteration that converged gets no callback.
  std::vector<double> last;
  surrogate->to_x(theta.data(), last);
  offerer.offer(last);
  return offerer.conflict_free();
}

// Below this relative gain a solve counts as a miss: the scheme has converged.
constexpr double kMinGain = 1e-7;

// The stage on a run whose problem has variables (CeresPolish::run).
void polish(Run& run, const std::vector<Seed>& seeds, const CeresParams& p) {
  std::optional<Models> models = build_models(run.problem());
  if (!models) return;  // an encoding without a templated decode
  const auto shared = std::make_shared<const Models>(std::move(*models));

  std::vector<double> start;
  if (run.best().x) {
    start = *run.best().x;
  } else {
    for (const Seed& seed : seeds)
      if (seed.x) {
        start = *seed.x;
        break;
      }
  }
  if (start.empty()) return;  // nothing to polish

  double margin = p.margin;
  int misses = 0;
  while (!run.done()) {
    const double before = run.best().evaluation.cost;
    const bool conflict_free = polish_once(run, shared, start, margin, p);
    run.end_iteration();
    const double after = run.best().evaluation.cost;
    if (after < before && run.best().x) start = *run.best().x;
    if (after < before - kMinGain * std::abs(before)) {
      misses = 0;
      margin = std::max(p.min_margin, margin * p.shrink);
      continue;
    }
    if (++misses >= p.patience) break;
    // A conflicting result asks for more room; a clean one that did not win
    // may have been held back by the margin.
    margin = conflict_free ? std::max(p.min_margin, margin * p.shrink) : margin / p.shrink;
  }
}

// What the surrogate's terms decode, on the Jets Ceres differentiates them
// with (each component of x seeds one derivative), reduced to values.
std::optional<Solution> decode(const Problem& problem, std::span<const double> x) {
  const std::optional<Models> models = build_models(problem);
  if (!models || x.size() != problem.dimension()) return std::nullopt;
  using Jet = ceres::Jet<double, kStride>;
  std::vector<Jet> jets;
  for (std::size_t k = 0; k < x.size(); ++k) jets.emplace_back(x[k], static_cast<int>(k % kStride));
  Solution s;
  for (const UavModel& u : *models) {
    Path<Jet> path;
    decode_path(u, jets.data() + u.offset, path);
    Trajectory4D traj;
    for (const Knot<double>& k : values_of(path)) traj.push_back(k.t, Vec3(k.p[0], k.p[1], k.p[2]));
    s.trajectories.push_back(std::move(traj));
  }
  return s;
}

}  // namespace

}  // namespace deconflict

// The module's entry points, looked up by name (optimizers/ceres/internal.hpp);
// everything else in the module is hidden.
#define DECONFLICT_MODULE_ENTRY extern "C" __attribute__((visibility("default")))

DECONFLICT_MODULE_ENTRY void deconflict_ceres_run(deconflict::Run& run, const std::vector<deconflict::Seed>& seeds,
                                                  const deconflict::CeresParams& params) {
  deconflict::polish(run, seeds, params);
}

DECONFLICT_MODULE_ENTRY std::optional<deconflict::Solution> deconflict_ceres_decode(const deconflict::Problem& problem,
                                                                                    std::span<const double> x) {
  return deconflict::decode(problem, x);
}
