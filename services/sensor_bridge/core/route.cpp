#include "services/sensor_bridge/core/route.hpp"

#include <cmath>
#include <stdexcept>

namespace shipauto::sensor_bridge {

void RouteTracker::route(const nmea::Rte& r) {
  if (r.number == 1) {
    pending_route_.clear();
    pending_next_ = 1;
  }
  if (r.number != pending_next_) {  // a sentence missing: start again with the next first one
    pending_route_.clear();
    pending_next_ = 1;
    return;
  }
  pending_route_.insert(pending_route_.end(), r.waypoints.begin(), r.waypoints.end());
  ++pending_next_;
  if (r.number == r.total) {
    route_ = pending_route_;
    pending_route_.clear();
    pending_next_ = 1;
  }
}

void RouteTracker::rmb(const nmea::Rmb& r) {
  origin_id_ = r.origin_id;
  destination_id_ = r.destination_id;
  if (!r.destination_id.empty()) waypoints_[r.destination_id] = GeoPoint{r.dest_lat_deg, r.dest_lon_deg};
}

void RouteTracker::apb(const nmea::Apb& a) {
  if (!a.destination_id.empty()) destination_id_ = a.destination_id;
  apb_bearing_true_deg_.reset();
  if (a.bearing_origin_to_dest_deg && a.bearing_origin_true) apb_bearing_true_deg_ = a.bearing_origin_to_dest_deg;
}

std::optional<Leg> RouteTracker::leg(const LocalPlane& plane) const {
  const auto dest = waypoints_.find(destination_id_);
  if (destination_id_.empty() || dest == waypoints_.end()) return std::nullopt;
  std::string origin = origin_id_;
  if (origin.empty()) {  // the waypoint before the destination on the route
    for (std::size_t i = 1; i < route_.size(); ++i) {
      if (route_[i] == destination_id_) origin = route_[i - 1];
    }
  }
  const auto from = waypoints_.find(origin);
  if (!origin.empty() && from != waypoints_.end() && origin != destination_id_) {
    return leg_between(plane, from->second, dest->second, origin, destination_id_);
  }
  if (apb_bearing_true_deg_) {
    return Leg{plane.to_plane(dest->second), std::fmod(*apb_bearing_true_deg_, 360.0), origin, destination_id_};
  }
  return std::nullopt;
}

WaypointRoute::WaypointRoute(std::vector<Waypoint> waypoints, double arrival_radius_m)
    : waypoints_(std::move(waypoints)), arrival_radius_m_(arrival_radius_m) {
  if (waypoints_.size() < 2) throw std::invalid_argument("a route needs at least two waypoints");
}

Leg WaypointRoute::leg(const LocalPlane& plane, const std::optional<PlanePoint>& own) {
  while (own && active_ + 1 < legs()) {  // the last leg stays
    const PlanePoint a = plane.to_plane(waypoints_[active_].geo), b = plane.to_plane(waypoints_[active_ + 1].geo);
    const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m, len = std::hypot(dx, dy);
    const double along = len > 0 ? ((own->x_m - a.x_m) * dx + (own->y_m - a.y_m) * dy) / len : 0.0;
    const bool arrived = std::hypot(own->x_m - b.x_m, own->y_m - b.y_m) <= arrival_radius_m_ || along >= len;
    if (!arrived) break;
    ++active_;
  }
  return leg_between(plane, waypoints_[active_].geo, waypoints_[active_ + 1].geo, waypoints_[active_].id,
                     waypoints_[active_ + 1].id);
}

Leg leg_between(const LocalPlane& plane, GeoPoint from, GeoPoint to, const std::string& from_id,
                const std::string& to_id) {
  const PlanePoint a = plane.to_plane(from), b = plane.to_plane(to);
  double course = std::atan2(b.x_m - a.x_m, b.y_m - a.y_m) * 180.0 / 3.14159265358979323846;
  if (course < 0) course += 360.0;
  if (course >= 360.0) course = 0.0;
  return Leg{b, course, from_id, to_id};
}

}  // namespace shipauto::sensor_bridge
