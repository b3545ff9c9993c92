#include "core/geometry.hpp"

#include <cmath>
#include <limits>

namespace deconflict {

Box bounding_box(const Box& a, const Box& b) {
  const Vec3 lo = a.lo().cwiseMin(b.lo());
  const Vec3 hi = a.hi().cwiseMax(b.hi());
  Box box{0.5 * (lo + hi), 0.5 * (hi - lo)};
  // Rounding can leave centre ± half short of lo or hi (a box far off the
  // others loses the small ones' extent to the centre's ulp): grow the half
  // size ulp by ulp until the box holds both, or prefilters would miss.
  for (Eigen::Index k = 0; k < 3; ++k)
    while (box.center[k] - box.half_size[k] > lo[k] || box.center[k] + box.half_size[k] < hi[k])
      box.half_size[k] = std::nextafter(box.half_size[k], std::numeric_limits<double>::infinity());
  return box;
}

Envelope::Envelope(std::vector<Box> boxes) : boxes_(std::move(boxes)) {
  if (boxes_.empty()) return;
  bounds_ = boxes_.front();
  for (const Box& b : boxes_) bounds_ = bounding_box(bounds_, b);
}

Envelope quadrotor_envelope() {
  return Envelope({Box{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.05)},
                   Box{Vec3(0, 0, -0.2), Vec3(0.15, 0.15, 0.2)}});
}

}  // namespace deconflict
