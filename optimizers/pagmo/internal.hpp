// Between the pagmo:* catalogue (optimizers/pagmo/catalog.cpp) and the module
// that runs pagmo (optimizers/pagmo/module.cpp): the table of algorithms
// both read and the module's entry points; not part of the optimizers'
// interface (optimizers/pagmo/adapter.hpp).
#pragma once

#include "optimizers/pagmo/adapter.hpp"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace deconflict {

// How one of pagmo's algorithms is offered and driven, apart from building
// it (which needs pagmo, so the module does it).
struct PagmoAlgorithm {
  std::string name;  // after "pagmo:"
  std::string doc;
  std::vector<ParamSpec> params;
  // Evaluations in each generation: the same in every generation of these
  // algorithms, which is how the adapter sees where generations end.
  long long (*generation_size)(const ParamValues& v, std::size_t dim) = nullptr;  // null: pop
  // The parameter fixing the generations of one call, for the algorithms
  // with a schedule over the call (empty = span the run's budget).
  std::string generations_param = {};
  // The generations of one call when only time limits the run.
  long long time_only_generations = 1000000;
  // Why a combination of values is refused (empty when it is fine).
  std::string (*refusal)(const ParamValues& v) = nullptr;

  long long evaluations_per_generation(const ParamValues& v, std::size_t dim) const;
};

// Every algorithm offered, in the order `list` shows them.
const std::vector<PagmoAlgorithm>& pagmo_algorithms();
// The algorithm called name (after "pagmo:"); InputError listing the known ones.
const PagmoAlgorithm& pagmo_algorithm(const std::string& name);

// Evaluates each x, in order, the way pagmo's algorithms do through the
// adapter (pagmo::problem::fitness, the adapter's problem, the run) until
// the run's budget ends; returns how many. For benchmarks: the adapter's own
// cost per evaluation, without any algorithm; not part of the interface.
namespace detail {
std::size_t evaluate_through_pagmo(Run& run, std::span<const std::vector<double>> xs);
}  // namespace detail

// The module's entry points (extern "C", looked up by name).
using PagmoMakeFunction = std::unique_ptr<Optimizer>(const std::string& algorithm, const ParamValues& params,
                                                     std::uint64_t seed);
using PagmoEvaluateFunction = std::size_t(Run& run, std::span<const std::vector<double>> xs);
inline constexpr const char* kPagmoMakeSymbol = "deconflict_pagmo_make";
inline constexpr const char* kPagmoEvaluateSymbol = "deconflict_pagmo_evaluate";

}  // namespace deconflict
