#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/nmea/messages.hpp"
#include "services/sensor_bridge/core/plane.hpp"

namespace shipauto::sensor_bridge {

// One straight leg of the programmed track (ProgrammedTrack): a point on it and its course.
struct Leg {
  PlanePoint point;   // the leg's destination waypoint
  double course_deg;  // clockwise from north, from the origin waypoint to the destination
  std::string origin_id, destination_id;
};

// The active leg from a navigator's sentences: waypoints from WPL (and RMB's destination),
// the route from RTE (several sentences joined), the active leg's ends from RMB (origin and
// destination ids) or APB (destination id and the true bearing origin to destination).
// A leg exists only when both its ends are known, or the destination and APB's true bearing;
// nothing is guessed.
class RouteTracker {
 public:
  void waypoint(const nmea::Wpl& w) { waypoints_[w.id] = GeoPoint{w.lat_deg, w.lon_deg}; }
  void route(const nmea::Rte& r);
  void rmb(const nmea::Rmb& r);
  void apb(const nmea::Apb& a);
  std::optional<Leg> leg(const LocalPlane& plane) const;
  const std::vector<std::string>& route_waypoints() const { return route_; }
  std::size_t waypoints() const { return waypoints_.size(); }

 private:
  std::map<std::string, GeoPoint> waypoints_;
  std::vector<std::string> route_, pending_route_;
  int pending_next_ = 1;
  std::string origin_id_, destination_id_;
  std::optional<double> apb_bearing_true_deg_;
};

// A route of two or more waypoints from the configuration, for a ship whose navigator sends
// no route. The active leg starts at the first one and moves on when own ship arrives at the
// leg's destination: within `arrival_radius_m` of it, or past the line through it square to
// the leg. It never goes back, and stays on the last leg after the route's end.
class WaypointRoute {
 public:
  struct Waypoint {
    std::string id;
    GeoPoint geo;
  };
  WaypointRoute(std::vector<Waypoint> waypoints, double arrival_radius_m);
  // The active leg, after moving on for own ship at `own` (none known yet: the current leg).
  Leg leg(const LocalPlane& plane, const std::optional<PlanePoint>& own);
  std::size_t active_leg() const { return active_; }  // 0: first to second waypoint
  std::size_t legs() const { return waypoints_.size() - 1; }

 private:
  std::vector<Waypoint> waypoints_;
  double arrival_radius_m_;
  std::size_t active_ = 0;
};

// The leg from `from` to `to` in the plane (course of the straight line in the plane).
Leg leg_between(const LocalPlane& plane, GeoPoint from, GeoPoint to, const std::string& from_id,
                const std::string& to_id);

}  // namespace shipauto::sensor_bridge
