// Where a detector's pair tests put the conflicts they find, shared by the
// exact and the sampled detector so that a report, its severity and the
// question whether there is any conflict are one walk over the pairs with
// three sinks. A conflict comes as an interval with `begin`, `end` and
// `penetration` (the exact detector's pieces, the sampled one's runs of
// samples). Internal to detectors/.
#pragma once

#include "core/conflict.hpp"

#include <vector>

namespace deconflict::detail {

template <class Interval>
Conflict conflict_of(int a, int b, const Interval& m) {
  return Conflict{a, b, m.begin, m.end, m.penetration};
}

// The conflicts, in the order found. kStopAtFirst: only whether there is one.
struct ReportSink {
  static constexpr bool kStopAtFirst = false;
  std::vector<Conflict>* out;
  template <class Interval>
  void conflict(int a, int b, const Interval& m) {
    out->push_back(conflict_of(a, b, m));
  }
};

// conflict_severity() of the report, each conflict's term summed in report
// order, so both agree to the last bit (a test checks it).
struct SeveritySink {
  static constexpr bool kStopAtFirst = false;
  double total = 0.0;
  template <class Interval>
  void conflict(int a, int b, const Interval& m) {
    total += conflict_of(a, b, m).severity();
  }
};

struct AnySink {
  static constexpr bool kStopAtFirst = true;
  template <class Interval>
  void conflict(int, int, const Interval&) {}
};

}  // namespace deconflict::detail
