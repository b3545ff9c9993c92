// The parts of a resolution by parts and their merges and splits
// (solver/parts.hpp); the conflict graph's components they start from
// (conflict_components(), solver/decompose.hpp).
#include "solver/parts.hpp"

#include "core/error.hpp"
#include "solver/decompose.hpp"
#include "solver/uav_sets.hpp"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <unordered_map>

namespace deconflict {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    int& up = parent[static_cast<std::size_t>(i)];
    up = parent[static_cast<std::size_t>(up)];
    i = up;
  }
  return i;
}

}  // namespace

std::vector<std::vector<int>> conflict_components(int uavs, const std::vector<Conflict>& conflicts) {
  std::vector<int> parent(static_cast<std::size_t>(std::max(uavs, 0)));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> in_conflict(parent.size(), 0);
  for (const Conflict& c : conflicts) {
    if (c.a < 0 || c.b < 0 || c.a >= uavs || c.b >= uavs)
      throw InputError("conflict between UAV indices " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                       " outside the " + std::to_string(uavs) + " UAVs");
    in_conflict[static_cast<std::size_t>(c.a)] = in_conflict[static_cast<std::size_t>(c.b)] = 1;
    const int ra = find_root(parent, c.a);
    const int rb = find_root(parent, c.b);
    // The smaller index is the root, so a component is found by its first UAV.
    parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<std::vector<int>> components;
  std::vector<int> slot(parent.size(), -1);
  for (int i = 0; i < uavs; ++i) {
    if (!in_conflict[static_cast<std::size_t>(i)]) continue;
    const int root = find_root(parent, i);
    int& s = slot[static_cast<std::size_t>(root)];
    if (s < 0) {
      s = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[static_cast<std::size_t>(s)].push_back(i);
  }
  return components;
}

namespace decompose_detail {

Parts::Parts(const WholePlan& whole) : whole_(whole) {
  const int uavs = whole_.scenario().size();
  owner_.assign(static_cast<std::size_t>(uavs), -1);
  for (const std::vector<int>& members : conflict_components(uavs, whole_.nominal_conflicts())) {
    for (const int i : members) owner_[static_cast<std::size_t>(i)] = static_cast<int>(parts_.size());
    Part part;
    part.members = members;
    parts_.push_back(std::move(part));
  }
}

std::vector<int> Parts::pending() const {
  std::vector<int> list;
  for (std::size_t p = 0; p < parts_.size(); ++p)
    if (parts_[p].alive && !parts_[p].accepted && !parts_[p].failed) list.push_back(static_cast<int>(p));
  list = by_first_uav(std::move(list));
  std::stable_sort(list.begin(), list.end(), [&](int a, int b) {
    return parts_[static_cast<std::size_t>(a)].members.size() < parts_[static_cast<std::size_t>(b)].members.size();
  });
  return list;
}

std::vector<int> Parts::accepted() const {
  std::vector<int> list;
  for (std::size_t p = 0; p < parts_.size(); ++p)
    if (parts_[p].alive && parts_[p].accepted) list.push_back(static_cast<int>(p));
  return by_first_uav(std::move(list));
}

std::vector<int> Parts::by_first_uav(std::vector<int> list) const {
  std::sort(list.begin(), list.end(), [&](int a, int b) {
    return parts_[static_cast<std::size_t>(a)].members.front() < parts_[static_cast<std::size_t>(b)].members.front();
  });
  list.erase(std::unique(list.begin(), list.end()), list.end());
  return list;
}

bool Parts::waiting(int i) const {
  const int q = owner_[static_cast<std::size_t>(i)];
  if (q < 0) return false;
  const Part& part = parts_[static_cast<std::size_t>(q)];
  return !part.accepted && !part.failed;
}

bool Parts::has_late(int p) const {
  const Part& part = parts_[static_cast<std::size_t>(p)];
  if (!part.alive || !part.accepted) return false;
  return std::any_of(part.members.begin(), part.members.end(), [&](int i) { return whole_.late(i); });
}

// Merges parts a and b into the one with the smaller first UAV; returns it.
int Parts::merge(int a, int b) {
  if (a == b) return a;
  if (parts_[static_cast<std::size_t>(b)].members.front() < parts_[static_cast<std::size_t>(a)].members.front())
    std::swap(a, b);
  Part& into = parts_[static_cast<std::size_t>(a)];
  Part& from = parts_[static_cast<std::size_t>(b)];
  into.members.insert(into.members.end(), from.members.begin(), from.members.end());
  into.members = sorted_unique(std::move(into.members));
  into.extra.insert(into.extra.end(), from.extra.begin(), from.extra.end());
  into.extra = sorted_unique(std::move(into.extra));
  into.clashed.insert(into.clashed.end(), from.clashed.begin(), from.clashed.end());
  into.clashed = sorted_unique(std::move(into.clashed));
  // Both plans are in the whole plan, or one is not and the merged part
  // needs seeding again.
  into.accepted = into.accepted && from.accepted;
  into.cost = into.cost + from.cost;
  into.failed = false;
  into.seeds.clear();
  from.alive = false;
  for (const int i : from.members) owner_[static_cast<std::size_t>(i)] = a;
  ++merges_;
  return a;
}

// UAV i, in no part, joins part p.
void Parts::absorb(int p, int i) {
  Part& part = parts_[static_cast<std::size_t>(p)];
  part.members.push_back(i);
  part.members = sorted_unique(std::move(part.members));
  part.cost += whole_.term(i);
  part.seeds.clear();
  owner_[static_cast<std::size_t>(i)] = p;
  ++merges_;
}

int Parts::join(int p, int i) {
  const int q = owner_[static_cast<std::size_t>(i)];
  if (q < 0) {
    absorb(p, i);
    return p;
  }
  return merge(p, q);
}

int Parts::refit(int p, const OwnPlan& plan, const std::vector<Conflict>& misfits, const std::vector<int>& obstacles,
                 int wave, std::string& note) {
  const std::vector<int> near = whole_.near_plan(parts_[static_cast<std::size_t>(p)].members, plan);
  std::vector<int> partners;
  for (const Conflict& c : misfits)
    for (const int i : {c.a, c.b})
      if (!contains(parts_[static_cast<std::size_t>(p)].members, i)) partners.push_back(i);
  partners = sorted_unique(std::move(partners));
  std::vector<int> merged;
  std::vector<int> added;
  std::vector<int> clashed;
  for (const int j : partners) {
    const int q = owner_[static_cast<std::size_t>(j)];
    const bool changed = q >= 0 && parts_[static_cast<std::size_t>(q)].accepted &&
                         parts_[static_cast<std::size_t>(q)].accepted_wave == wave;
    if (contains(parts_[static_cast<std::size_t>(p)].members, j)) continue;  // merged in already
    if ((changed && contains(parts_[static_cast<std::size_t>(p)].clashed, j)) || (!changed && contains(obstacles, j))) {
      p = join(p, j);
      merged.push_back(j);
    } else if (changed) {
      clashed.push_back(j);
    } else {
      added.push_back(j);
    }
  }
  Part& part = parts_[static_cast<std::size_t>(p)];
  part.clashed.insert(part.clashed.end(), clashed.begin(), clashed.end());
  part.clashed = sorted_unique(std::move(part.clashed));
  added.insert(added.end(), clashed.begin(), clashed.end());
  if (!added.empty()) {
    part.extra.insert(part.extra.end(), near.begin(), near.end());
    part.extra.insert(part.extra.end(), added.begin(), added.end());
    part.extra = sorted_unique(std::move(part.extra));
    part.extra.erase(
        std::remove_if(part.extra.begin(), part.extra.end(), [&](int j) { return contains(part.members, j); }),
        part.extra.end());
  }
  const Scenario& sc = whole_.scenario();
  note = "did not fit: " + (merged.empty() ? "" : "merged with " + uav_ids(sc, merged)) +
         (merged.empty() || added.empty() ? "" : "; ") +
         (added.empty() ? "" : "again among new obstacles near " + uav_ids(sc, sorted_unique(added)));
  return p;
}

bool Parts::repair(const std::vector<Conflict>& conflicts) {
  bool repaired = false;
  for (const Conflict& c : conflicts) {
    const int qa = owner_[static_cast<std::size_t>(c.a)];
    const int qb = owner_[static_cast<std::size_t>(c.b)];
    const bool failed = (qa >= 0 && parts_[static_cast<std::size_t>(qa)].failed) ||
                        (qb >= 0 && parts_[static_cast<std::size_t>(qb)].failed);
    // Two UAVs in no part keep their nominal plan, which had no conflict;
    // within one part the conflict is its own detector's verdict.
    if (failed || (qa < 0 && qb < 0) || qa == qb) continue;
    const int p = qa >= 0 ? join(qa, c.b) : join(qb, c.a);
    parts_[static_cast<std::size_t>(p)].accepted = false;
    repaired = true;
  }
  return repaired;
}

void Parts::split_left_out(int p, const std::vector<int>& left_out, bool out_of_time) {
  const int attempts = parts_[static_cast<std::size_t>(p)].attempts;
  std::vector<std::vector<int>> groups;
  std::unordered_map<int, std::size_t> group_of;
  for (const int u : left_out) {
    std::vector<int> members{u};
    if (!out_of_time) {
      const std::vector<int> partners = whole_.plan_index().partners(u);
      members.insert(members.end(), partners.begin(), partners.end());
      if (attempts > 0) {
        const std::vector<int> near = whole_.plan_index().near(u);
        members.insert(members.end(), near.begin(), near.end());
      }
    }
    std::size_t g = groups.size();
    if (out_of_time && !groups.empty()) g = 0;
    for (const int j : members)
      if (const auto it = group_of.find(j); it != group_of.end()) g = std::min(g, it->second);
    if (g == groups.size()) groups.emplace_back();
    for (const int j : members) {
      const auto it = group_of.find(j);
      if (it != group_of.end() && it->second != g) {  // two groups meet: one
        std::vector<int>& from = groups[it->second];
        for (const int m : from) group_of[m] = g;
        groups[g].insert(groups[g].end(), from.begin(), from.end());
        from.clear();
      }
      if (group_of.emplace(j, g).second) groups[g].push_back(j);
    }
  }
  for (std::vector<int>& members : groups) {
    if (members.empty()) continue;
    std::vector<int> lead;
    for (const int u : left_out)
      if (std::find(members.begin(), members.end(), u) != members.end()) lead.push_back(u);
    take_into_new_part(sorted_unique(std::move(members)), std::move(lead), attempts + 1);
  }
}

// A new part waiting for its plan, of `members` (ascending) taken from
// their parts, which keep the rest, their plans still in the whole plan.
void Parts::take_into_new_part(std::vector<int> members, std::vector<int> lead, int attempts) {
  const int g = static_cast<int>(parts_.size());
  std::vector<int> sources;
  for (const int j : members) {
    int& q = owner_[static_cast<std::size_t>(j)];
    if (q >= 0) {
      sources.push_back(q);
      if (parts_[static_cast<std::size_t>(q)].accepted) parts_[static_cast<std::size_t>(q)].cost -= whole_.term(j);
    }
    q = g;
  }
  for (const int q : sorted_unique(std::move(sources))) {
    Part& from = parts_[static_cast<std::size_t>(q)];
    std::erase_if(from.members, [&](int j) { return contains(members, j); });
    from.seeds.clear();
    if (from.members.empty()) from.alive = false;
  }
  Part part;
  part.members = std::move(members);
  part.lead = std::move(lead);
  part.attempts = attempts;
  parts_.push_back(std::move(part));
  ++splits_;
}

std::vector<int> Parts::split_late(int p) {
  std::vector<int> late;
  const Part& part = parts_[static_cast<std::size_t>(p)];
  if (part.members.size() < 2) return late;
  for (const int i : part.members)
    if (whole_.late(i)) late.push_back(i);
  if (late.empty()) return late;
  std::vector<int> singles;
  for (const int i : late) {
    Part single;
    single.members = {i};
    single.extra = parts_[static_cast<std::size_t>(p)].extra;
    single.accepted = true;
    single.accepted_wave = parts_[static_cast<std::size_t>(p)].accepted_wave;
    single.cost = whole_.term(i);
    Part& from = parts_[static_cast<std::size_t>(p)];
    from.members.erase(std::remove(from.members.begin(), from.members.end(), i), from.members.end());
    from.cost -= single.cost;
    from.seeds.clear();
    owner_[static_cast<std::size_t>(i)] = static_cast<int>(parts_.size());
    singles.push_back(static_cast<int>(parts_.size()));
    parts_.push_back(std::move(single));
  }
  Part& from = parts_[static_cast<std::size_t>(p)];
  if (from.members.empty()) from.alive = false;
  ++splits_;
  return singles;
}

int Parts::group_with_blockers(int p, int wave) {
  const Part& part = parts_[static_cast<std::size_t>(p)];
  if (!part.alive) return -1;
  const Scenario& sc = whole_.scenario();
  std::vector<int> members = part.members;
  for (const int i : part.members) {
    if (!whole_.late(i)) continue;
    for (const Conflict& c : whole_.misfits({i}, {nominal_trajectory(sc.uavs[static_cast<std::size_t>(i)])}))
      members.push_back(c.a == i ? c.b : c.a);
  }
  members = sorted_unique(std::move(members));
  if (members.size() == part.members.size()) return -1;
  Part group;
  group.members = members;
  group.accepted = true;
  group.grouped = true;
  group.accepted_wave = wave;
  group.cost = 0.0;
  for (const int j : members) {
    group.cost += whole_.term(j);
    const int q = owner_[static_cast<std::size_t>(j)];
    if (q < 0) continue;
    Part& from = parts_[static_cast<std::size_t>(q)];
    from.members.erase(std::remove(from.members.begin(), from.members.end(), j), from.members.end());
    from.cost -= whole_.term(j);
    from.seeds.clear();
    if (from.members.empty()) from.alive = false;
  }
  const int g = static_cast<int>(parts_.size());
  for (const int j : members) owner_[static_cast<std::size_t>(j)] = g;
  parts_.push_back(std::move(group));
  ++merges_;
  return g;
}

}  // namespace decompose_detail

}  // namespace deconflict
