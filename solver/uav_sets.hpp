// Sets of UAVs as resolution by parts (solver/decompose.hpp) keeps them: a
// part's members, its obstacles, the UAVs a plan meets, each an ascending
// vector of scenario indices; and how a note names them.
#pragma once

#include "core/scenario.hpp"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace deconflict::decompose_detail {

inline std::vector<int> sorted_unique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

inline bool contains(const std::vector<int>& sorted, int i) {
  return std::binary_search(sorted.begin(), sorted.end(), i);
}

// The UAVs' ids, space-separated.
inline std::string uav_ids(const Scenario& scenario, const std::vector<int>& uavs) {
  std::string s;
  for (const int i : uavs) s += (s.empty() ? "" : " ") + scenario.uavs[static_cast<std::size_t>(i)].id;
  return s;
}

}  // namespace deconflict::decompose_detail
