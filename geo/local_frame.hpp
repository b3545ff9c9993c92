// The local frame in which geographic files are read and written: east and
// north (m) on the plane tangent to the WGS84 ellipsoid at an origin, by the
// azimuthal equidistant projection (GeographicLib's AzimuthalEquidistant,
// geodesics to nanometres), and up as the height above the ellipsoid less the
// origin's (RFC 7946's positions are longitude, latitude, height).
// Heights stay heights: a pad on the ground is at the same z across a city.
// A Cartesian tangent plane (ECEF rotated, GeographicLib's LocalCartesian)
// would put ground 10 km from the origin 7.8 m below z = 0, and 31 m at
// 20 km, the order of a vertical separation. Horizontal lengths in this
// frame are true to 1e-6 within 15 km of the origin, 1.6e-5 at 100 m up:
// below a millimetre on any separation minimum.
#pragma once

#include "core/geometry.hpp"

#include <memory>

namespace GeographicLib {
class AzimuthalEquidistant;
}

namespace deconflict {

struct GeoPoint {
  double lon = 0.0;     // degrees east, [-180, 180]
  double lat = 0.0;     // degrees north, [-90, 90]
  double height = 0.0;  // m above the WGS84 ellipsoid
};

// Where a scenario in local coordinates is put on the map when nothing says
// where: Seville (37.3891 N, 5.9845 W), the city of the paper's authors.
inline constexpr GeoPoint kDefaultOrigin{-5.9845, 37.3891, 0.0};

// Immutable, cheap to copy (the GeographicLib projection is shared).
class LocalFrame {
 public:
  explicit LocalFrame(const GeoPoint& origin);

  const GeoPoint& origin() const { return origin_; }
  Vec3 to_local(const GeoPoint& g) const;
  GeoPoint to_geo(const Vec3& p) const;

 private:
  GeoPoint origin_;
  std::shared_ptr<const GeographicLib::AzimuthalEquidistant> projection_;
};

}  // namespace deconflict
