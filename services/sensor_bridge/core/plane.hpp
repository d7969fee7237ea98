#pragma once

namespace shipauto::sensor_bridge {

struct GeoPoint {
  double lat_deg = 0;
  double lon_deg = 0;
};

struct PlanePoint {
  double x_m = 0;  // east
  double y_m = 0;  // north
};

// The local plane of shipauto (x east, y north, metres) about an origin: the east and north
// components of the WGS-84 ECEF vector from the origin to the point, both on the ellipsoid
// (height 0), i.e. an orthographic projection onto the ellipsoid's tangent plane at the
// origin ("local tangent plane", ENU without the up component). README "The plane" states
// its error against geodesic distance and azimuth over the plane's extent.
class LocalPlane {
 public:
  explicit LocalPlane(GeoPoint origin);
  PlanePoint to_plane(GeoPoint p) const;
  GeoPoint origin() const { return origin_; }

 private:
  GeoPoint origin_;
  double ox_, oy_, oz_;  // ECEF of the origin, m
  double sin_lat_, cos_lat_, sin_lon_, cos_lon_;
};

// ECEF (m) of a point on the WGS-84 ellipsoid at height h_m.
void wgs84_ecef(GeoPoint p, double h_m, double& x, double& y, double& z);

}  // namespace shipauto::sensor_bridge
