#include "optimizers/registry.hpp"

#include "core/error.hpp"

#include <algorithm>
#include "optimizers/ceres_polish.hpp"
#include "optimizers/chain.hpp"
#include "optimizers/ga.hpp"
#include "optimizers/nlopt_adapter.hpp"
#include "optimizers/none.hpp"
#include "optimizers/pagmo_adapter.hpp"
#include "optimizers/pso.hpp"
#include "optimizers/random_search.hpp"

namespace deconflict {

namespace {

const ComponentInfo kChain{
    "chain", "optimizers joined by '+' run in turn on one budget (pso+ceres); each starts from the best so far",
    {{"share", 0.8, 0.01, 0.99, "fraction of the budget for the stages before the last"}}};

const std::map<std::string, double>& params_for(const ComponentParams& params, const std::string& component) {
  static const std::map<std::string, double> kNone;
  const auto it = params.find(component);
  return it == params.end() ? kNone : it->second;
}

}  // namespace

const std::vector<OptimizerEntry>& optimizer_registry() {
  static const std::vector<OptimizerEntry> entries = with_pagmo_entries(with_nlopt_entries({
      none_entry(),
      pso_entry(),
      ceres_entry(),
      ga_entry(),
      random_search_entry(),
  }));
  return entries;
}

std::vector<ComponentInfo> optimizer_catalog() {
  std::vector<ComponentInfo> infos;
  for (const OptimizerEntry& e : optimizer_registry()) infos.push_back(e.info);
  infos.push_back(kChain);
  return infos;
}

std::vector<std::string> optimizer_stages(const std::string& name) {
  std::vector<std::string> stages;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = name.find('+', begin);
    const std::string stage = name.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (stage.empty()) throw InputError("optimizer '" + name + "': empty stage in the chain");
    if (!(stage == "seed" && begin == 0)) stages.push_back(stage);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  if (stages.empty()) throw InputError("optimizer '" + name + "': 'seed' alone is --optimizer none");
  std::vector<ComponentInfo> registered;
  for (const OptimizerEntry& e : optimizer_registry()) registered.push_back(e.info);
  for (const std::string& stage : stages)
    if (stage == kChain.name) throw InputError("'chain' is not an optimizer; join names with '+', e.g. pso+ceres");
  for (const std::string& stage : stages) {
    // NLopt's own names that are not offered get their reason, not the list.
    const bool registered_stage = std::any_of(registered.begin(), registered.end(),
                                              [&stage](const ComponentInfo& info) { return info.name == stage; });
    if (!registered_stage && stage.starts_with("nlopt:")) check_nlopt_offered(stage.substr(6));
    params_of(registered, "optimizer", stage, {});
  }
  return stages;
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const ComponentParams& params, std::uint64_t seed) {
  const std::vector<std::string> stages = optimizer_stages(name);
  std::vector<std::unique_ptr<Optimizer>> built;
  std::uint64_t state = seed;
  for (const std::string& stage : stages) {
    std::vector<ComponentInfo> registered;
    for (const OptimizerEntry& e : optimizer_registry()) registered.push_back(e.info);
    const ParamValues values = params_of(registered, "optimizer", stage, params_for(params, stage));
    // A single optimizer keeps the user's seed; chain stages get streams of it.
    const std::uint64_t stage_seed = stages.size() == 1 ? seed : splitmix64(state);
    for (const OptimizerEntry& e : optimizer_registry())
      if (e.info.name == stage) built.push_back(e.make(values, stage_seed));
  }
  if (built.size() == 1) return std::move(built.front());
  const double share = params_of({kChain}, "component", "chain", params_for(params, "chain")).get("share");
  return std::make_unique<ChainOptimizer>(std::move(built), share);
}

}  // namespace deconflict
