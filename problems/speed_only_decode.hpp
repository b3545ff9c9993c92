// The speed-only encoding's decode of one variable UAV
// (problems/speed_only.hpp), templated on the scalar
// (problems/scalar_path.hpp): the encoding decodes with it on double, the
// Ceres stage on its Jets.
#pragma once

#include "problems/scalar_path.hpp"

#include <cstddef>
#include <vector>

namespace deconflict {

// What decoding one UAV needs: the places are fixed, only the times follow
// from x. Its block of x holds the speed of every sector but the last.
struct SpeedOnlyUav {
  double start_time = 0.0;
  double eta = 0.0;
  std::vector<Vec3> places;     // the route's start, then every sector's end
  std::vector<double> lengths;  // lengths[s]: from places[s] to places[s + 1]

  std::size_t size() const { return places.size() < 2 ? 0 : places.size() - 2; }
  std::size_t max_segments() const { return places.size() - 1; }
};

// The last sector ends at the ETA, or kMinSectorDuration after the sector
// before when that is later: the arrival is never moved later to keep the
// last speed in bounds.
template <class T, class Sink>
void decode_speed_only(const SpeedOnlyUav& u, const T* xk, Sink& out) {
  T t(u.start_time);
  out.add(t, lift<T>(u.places.front()), false);
  for (std::size_t s = 0; s < u.size(); ++s) {
    t += u.lengths[s] / xk[s];
    out.add(t, lift<T>(u.places[s + 1]), false);
  }
  const T last = t + kMinSectorDuration;
  out.add(value_of(last) > u.eta ? last : T(u.eta), lift<T>(u.places.back()), true);
}

}  // namespace deconflict
