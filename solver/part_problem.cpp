#include "solver/part_problem.hpp"

#include "problems/catalog.hpp"

namespace deconflict {

int sectors_per_leg(const SolveOptions& o) {
  const ParamValues params = params_of(encoding_catalog(), "encoding", o.encoding, params_for(o.params, o.encoding));
  return static_cast<int>(o.encoding == "speed-only" ? params.get_int("sectors") : params.get_int("waypoints") + 1);
}

Problem make_part_problem(const PlanPart& sub, const SolveOptions& o) {
  ProblemSpec spec;
  spec.encoding = o.encoding;
  spec.params = params_for(o.params, o.encoding);
  for (std::size_t k = 0; k < sub.scenario->uavs.size(); ++k)
    (k < sub.members ? spec.extra : spec.fixed).push_back(static_cast<int>(k));
  return make_problem(sub.scenario, sub.detector, spec);
}

}  // namespace deconflict
