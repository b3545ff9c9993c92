#include "optimizers/registry.hpp"

#include "core/error.hpp"

#include "optimizers/ceres/adapter.hpp"
#include "optimizers/chain.hpp"
#include "optimizers/ga.hpp"
#include "optimizers/lns.hpp"
#include "optimizers/nlopt/adapter.hpp"
#include "optimizers/none.hpp"
#include "optimizers/pagmo/adapter.hpp"
#include "optimizers/portfolio.hpp"
#include "optimizers/pso.hpp"
#include "optimizers/random_search.hpp"

#include <algorithm>
#include <cctype>
#include <mutex>
#include <shared_mutex>

namespace deconflict {

namespace {

const ComponentInfo kChain{
    "chain", "optimizers joined by '+' run in turn on one budget (pso+ceres); each starts from the best so far",
    {{"share", 0.8, 0.01, 0.99, "fraction of the budget for the stages before the last"}}};

std::vector<OptimizerEntry> own_entries() {
  std::vector<OptimizerEntry> own = {none_entry()};
  for (OptimizerEntry& e : pso_entries()) own.push_back(std::move(e));
  own.push_back(ceres_entry());
  own.push_back(ga_entry());
  own.push_back(random_search_entry());
  own.push_back(lns_entry());
  own.push_back(portfolio_entry());
  return own;
}

using Entries = std::vector<OptimizerEntry>;

bool holds(const Entries& entries, const std::string& name) {
  return std::any_of(entries.begin(), entries.end(), [&name](const OptimizerEntry& e) { return e.info.name == name; });
}

// The registry proper: built-in entries first, then run-time ones. The list
// is replaced, never changed, on a registration, so readers share it without
// copying the catalogue. Until a reader needs the whole list it holds only
// our own optimizers: NLopt's and pagmo's entries, dozens with their
// parameter tables, cost more to build than a small solve, and most runs
// name one of ours. A registration completes it first, so run-time entries
// always follow all the built-in ones.
struct Registry {
  std::shared_mutex mutex;
  std::shared_ptr<const Entries> entries = std::make_shared<const Entries>(own_entries());
  bool whole = false;
  std::size_t built_in = entries->size();
};

Registry& registry() {
  static Registry r;
  return r;
}

// Under the registry's unique lock.
void complete(Registry& r) {
  if (r.whole) return;
  r.entries = std::make_shared<const Entries>(with_pagmo_entries(with_nlopt_entries(own_entries())));
  r.built_in = r.entries->size();
  r.whole = true;
}

std::shared_ptr<const Entries> snapshot() {
  Registry& r = registry();
  {
    const std::shared_lock lock(r.mutex);
    if (r.whole) return r.entries;
  }
  const std::unique_lock lock(r.mutex);
  complete(r);
  return r.entries;
}

// A list holding every one of `names` if the registry has them: the partial
// one when it does, so a run naming our own optimizers builds no more.
std::shared_ptr<const Entries> snapshot_holding(const std::vector<std::string>& names) {
  Registry& r = registry();
  {
    const std::shared_lock lock(r.mutex);
    if (std::all_of(names.begin(), names.end(), [&r](const std::string& n) { return holds(*r.entries, n); }))
      return r.entries;
  }
  return snapshot();
}

// The entry called `stage`; InputError naming the known ones when none is.
const OptimizerEntry& entry_named(const Entries& entries, const std::string& stage) {
  for (const OptimizerEntry& e : entries)
    if (e.info.name == stage) return e;
  std::vector<ComponentInfo> infos;
  for (const OptimizerEntry& e : entries) infos.push_back(e.info);
  component_of(infos, "optimizer", stage);  // throws the message naming them
  throw InputError("unknown optimizer '" + stage + "'");  // not reached
}

void check_entry(const OptimizerEntry& entry) {
  const std::string& name = entry.info.name;
  if (name.empty()) throw InputError("register_optimizer: the name is empty");
  if (name == "seed" || name == kChain.name)
    throw InputError("register_optimizer: '" + name + "' is reserved (chains use it)");
  const bool plain = std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '.' || c == '-';
  });
  if (!plain)
    throw InputError("register_optimizer: name '" + name + "' may hold only letters, digits and _ : . - ('+' joins chains)");
  if (!entry.make) throw InputError("register_optimizer: '" + name + "' has no factory");
  for (const ParamSpec& p : entry.info.params) {
    if (!(p.min <= p.default_value && p.default_value <= p.max))
      throw InputError("register_optimizer: '" + name + "' parameter '" + p.name + "': default outside [min, max]");
  }
}

}  // namespace

std::vector<OptimizerEntry> optimizer_registry() { return *snapshot(); }

void register_optimizer(OptimizerEntry entry) {
  check_entry(entry);
  Registry& r = registry();
  const std::unique_lock lock(r.mutex);
  complete(r);
  for (const OptimizerEntry& e : *r.entries)
    if (e.info.name == entry.info.name)
      throw InputError("register_optimizer: an optimizer called '" + entry.info.name + "' is already registered");
  auto entries = std::make_shared<Entries>(*r.entries);
  entries->push_back(std::move(entry));
  r.entries = std::move(entries);
}

bool unregister_optimizer(const std::string& name) {
  Registry& r = registry();
  const std::unique_lock lock(r.mutex);
  const auto first = r.entries->begin() + static_cast<std::ptrdiff_t>(r.built_in);
  const auto it = std::find_if(first, r.entries->end(), [&name](const OptimizerEntry& e) { return e.info.name == name; });
  if (it == r.entries->end()) return false;
  auto entries = std::make_shared<Entries>(*r.entries);
  entries->erase(entries->begin() + (it - r.entries->begin()));
  r.entries = std::move(entries);
  return true;
}

std::vector<ComponentInfo> optimizer_catalog() {
  std::vector<ComponentInfo> infos;
  for (const OptimizerEntry& e : *snapshot()) infos.push_back(e.info);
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
  for (const std::string& stage : stages)
    if (stage == kChain.name) throw InputError("'chain' is not an optimizer; join names with '+', e.g. pso+ceres");
  const std::shared_ptr<const Entries> entries = snapshot_holding(stages);
  for (const std::string& stage : stages) {
    // NLopt's own names that are not offered get their reason, not the list.
    if (!holds(*entries, stage) && stage.starts_with("nlopt:")) check_nlopt_offered(stage.substr(6));
    entry_named(*entries, stage);
  }
  return stages;
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const ComponentParams& params, std::uint64_t seed) {
  const std::vector<std::string> stages = optimizer_stages(name);
  const std::shared_ptr<const Entries> entries = snapshot_holding(stages);
  std::vector<std::unique_ptr<Optimizer>> built;
  std::uint64_t state = seed;
  for (const std::string& stage : stages) {
    const OptimizerEntry& entry = entry_named(*entries, stage);
    const ParamValues values(entry.info.params, params_for(params, stage), stage);
    // A single optimizer keeps the user's seed; chain stages get streams of it.
    const std::uint64_t stage_seed = stages.size() == 1 ? seed : splitmix64(state);
    built.push_back(entry.make(values, stage_seed));
  }
  if (built.size() == 1) return std::move(built.front());
  const double share = params_of({kChain}, "component", "chain", params_for(params, "chain")).get("share");
  return std::make_unique<ChainOptimizer>(std::move(built), share);
}

}  // namespace deconflict
