// A conflict between two UAVs: an open time interval during which some box of
// one overlaps some box of the other on all three axes. Detectors produce
// them; the cost and the writers consume them.
#pragma once

#include <vector>

namespace deconflict {

struct Conflict {
  int a = 0;  // scenario index, a < b
  int b = 0;
  double t_begin = 0.0;
  double t_end = 0.0;
  double penetration = 0.0;  // worst overlap depth over the interval (m): min over axes

  double duration() const { return t_end - t_begin; }
  // Its share of conflict_severity(); 1 s is added to the duration so that a
  // deep but brief overlap still weighs.
  double severity() const { return penetration * (1.0 + duration()); }
};

// How bad a set of conflicts is, for the penalty's slope: deeper and longer
// overlaps weigh more. Positive for any non-empty set.
double conflict_severity(const std::vector<Conflict>& conflicts);

}  // namespace deconflict
