#include "detectors/catalog.hpp"

#include "detectors/exact.hpp"
#include "detectors/sampled.hpp"

namespace deconflict {

std::vector<ComponentInfo> detector_catalog() {
  return {
      {"exact",
       "exact continuous-time overlap of the envelopes' boxes (docs/FORMATS.md); a grid broad phase for many UAVs",
       {{"broad_phase_min_uavs", static_cast<double>(kDefaultBroadPhaseMinUavs), 0.0, 1.0e9,
         "use the broad phase from this many UAVs on (same conflicts, faster for many UAVs)", true}}},
      {"sampled",
       "the paper's simulator baseline: box overlap at fixed time steps only, so it can miss short conflicts",
       {{"step", 0.1, 1.0e-4, 10.0, "time between samples (s)", false}}},
  };
}

std::unique_ptr<Detector> make_detector(const std::string& name, const ParamValues& params) {
  const std::vector<ComponentInfo> catalog = detector_catalog();
  // Checked against this detector's own specs, whatever params were built against.
  const ParamValues values = checked_params(component_of(catalog, "detector", name), "detector", params.values());
  if (name == "exact")
    return std::make_unique<ExactDetector>(static_cast<int>(values.get_int("broad_phase_min_uavs")));
  return std::make_unique<SampledDetector>(values.get("step"));  // component_of() refused every other name
}

}  // namespace deconflict
