#include "problems/uav_decoder.hpp"

namespace deconflict {

void decode_plan(std::span<const UavDecoder> decoders, const Solution& nominal, std::span<const double> x,
                 Solution& out) {
  out.trajectories.resize(nominal.trajectories.size());
  std::size_t next = 0;
  for (std::size_t i = 0; i < out.trajectories.size(); ++i) {
    Trajectory4D& trajectory = out.trajectories[i];
    if (next < decoders.size() && decoders[next].uav == static_cast<int>(i)) {
      trajectory.points().clear();
      TrajectorySink sink(trajectory);
      decode_uav(decoders[next], x.data() + decoders[next].offset, sink);
      ++next;
    } else {
      trajectory.points() = nominal.trajectories[i].points();
    }
  }
}

}  // namespace deconflict
