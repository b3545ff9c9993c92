#include "geo/local_frame.hpp"

#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geodesic.hpp>

namespace deconflict {

LocalFrame::LocalFrame(const GeoPoint& origin)
    : origin_(origin),
      projection_(std::make_shared<const GeographicLib::AzimuthalEquidistant>(GeographicLib::Geodesic::WGS84())) {}

Vec3 LocalFrame::to_local(const GeoPoint& g) const {
  double x = 0.0;
  double y = 0.0;
  double azimuth = 0.0;
  double scale = 0.0;
  projection_->Forward(origin_.lat, origin_.lon, g.lat, g.lon, x, y, azimuth, scale);
  return {x, y, g.height - origin_.height};
}

GeoPoint LocalFrame::to_geo(const Vec3& p) const {
  GeoPoint g;
  double azimuth = 0.0;
  double scale = 0.0;
  projection_->Reverse(origin_.lat, origin_.lon, p.x(), p.y(), g.lat, g.lon, azimuth, scale);
  g.height = p.z() + origin_.height;
  return g;
}

}  // namespace deconflict
