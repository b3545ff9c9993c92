// Conflict lists compared to the bit, for the tests of every query that must
// answer as the exact detector's full report does (its other queries, the
// plan index, resolution by parts). The assertions are inside the helper:
// a failure is reported at a line of this file, under the name of the test
// that called it. Header only, like support.hpp.
#pragma once

#include "core/conflict.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <tuple>
#include <vector>

namespace deconflict::test {

// The same conflicts in the same order: pairs, intervals and depths.
inline void expect_same_conflicts(const std::vector<Conflict>& got, const std::vector<Conflict>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].a, want[k].a);
    EXPECT_EQ(got[k].b, want[k].b);
    EXPECT_EQ(got[k].t_begin, want[k].t_begin);
    EXPECT_EQ(got[k].t_end, want[k].t_end);
    EXPECT_EQ(got[k].penetration, want[k].penetration);
  }
}

// By pair, then by time: for lists whose order may differ.
inline std::vector<Conflict> by_pair(std::vector<Conflict> conflicts) {
  std::sort(conflicts.begin(), conflicts.end(), [](const Conflict& x, const Conflict& y) {
    return std::tie(x.a, x.b, x.t_begin) < std::tie(y.a, y.b, y.t_begin);
  });
  return conflicts;
}

}  // namespace deconflict::test
