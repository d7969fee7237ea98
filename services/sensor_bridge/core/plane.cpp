#include "services/sensor_bridge/core/plane.hpp"

#include <cmath>

namespace shipauto::sensor_bridge {

namespace {
constexpr double kA = 6378137.0;            // WGS-84 semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;  // flattening
constexpr double kE2 = kF * (2.0 - kF);     // first eccentricity squared
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}  // namespace

void wgs84_ecef(GeoPoint p, double h_m, double& x, double& y, double& z) {
  const double lat = p.lat_deg * kDeg, lon = p.lon_deg * kDeg;
  const double s = std::sin(lat), c = std::cos(lat);
  const double n = kA / std::sqrt(1.0 - kE2 * s * s);
  x = (n + h_m) * c * std::cos(lon);
  y = (n + h_m) * c * std::sin(lon);
  z = (n * (1.0 - kE2) + h_m) * s;
}

LocalPlane::LocalPlane(GeoPoint origin) : origin_(origin) {
  wgs84_ecef(origin, 0.0, ox_, oy_, oz_);
  sin_lat_ = std::sin(origin.lat_deg * kDeg);
  cos_lat_ = std::cos(origin.lat_deg * kDeg);
  sin_lon_ = std::sin(origin.lon_deg * kDeg);
  cos_lon_ = std::cos(origin.lon_deg * kDeg);
}

PlanePoint LocalPlane::to_plane(GeoPoint p) const {
  double x = 0, y = 0, z = 0;
  wgs84_ecef(p, 0.0, x, y, z);
  const double dx = x - ox_, dy = y - oy_, dz = z - oz_;
  PlanePoint out;
  out.x_m = -sin_lon_ * dx + cos_lon_ * dy;
  out.y_m = -sin_lat_ * cos_lon_ * dx - sin_lat_ * sin_lon_ * dy + cos_lat_ * dz;
  return out;
}

}  // namespace shipauto::sensor_bridge
