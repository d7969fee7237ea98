#include <gtest/gtest.h>

#include <cmath>

#include "services/sensor_bridge/core/own_ship.hpp"
#include "services/sensor_bridge/core/plane.hpp"
#include "services/sensor_bridge/core/route.hpp"
#include "services/sensor_bridge/core/targets.hpp"
#include "tests/support/geodesic_oracle.hpp"

namespace shipauto::sensor_bridge {
namespace {

// Measured here: 0.0005 m at 5 km, 0.004 m at 10 km, 0.033 m at 20 km, 0.52 m at 50 km, at
// every latitude tried: the orthographic shortening d^3 / (6 R^2).
// The plane's point against the geodesic's polar coordinates (distance, azimuth) from the
// origin: the largest difference over a ring of bearings at `range_m`.
double worst_error_m(GeoPoint origin, double range_m) {
  const LocalPlane plane(origin);
  double worst = 0;
  for (int k = 0; k < 36; ++k) {
    const double brg = k * 10.0 * M_PI / 180.0;
    // A point about range_m away (spherical step; the oracle measures where it really is).
    const double dlat = range_m * std::cos(brg) / 111132.0;
    const double dlon = range_m * std::sin(brg) / (111320.0 * std::cos(origin.lat_deg * M_PI / 180.0));
    const GeoPoint p{origin.lat_deg + dlat, origin.lon_deg + dlon};
    double s = 0, az = 0;
    EXPECT_TRUE(test::vincenty_inverse(origin.lat_deg, origin.lon_deg, p.lat_deg, p.lon_deg, s, az));
    const PlanePoint q = plane.to_plane(p);
    const double ex = s * std::sin(az * M_PI / 180.0), ey = s * std::cos(az * M_PI / 180.0);
    worst = std::max(worst, std::hypot(q.x_m - ex, q.y_m - ey));
  }
  return worst;
}

TEST(LocalPlane, AgreesWithVincentyOverThePlanesExtent) {
  for (GeoPoint origin : {GeoPoint{54.0, 10.0}, GeoPoint{0.0, -30.0}, GeoPoint{-33.9, 151.2}, GeoPoint{70.5, 20.0}}) {
    EXPECT_LT(worst_error_m(origin, 1000), 0.001) << origin.lat_deg;
    EXPECT_LT(worst_error_m(origin, 10000), 0.01) << origin.lat_deg;
    EXPECT_LT(worst_error_m(origin, 20000), 0.05) << origin.lat_deg;
    EXPECT_LT(worst_error_m(origin, 50000), 0.6) << origin.lat_deg;
  }
  const LocalPlane plane(GeoPoint{54.0, 10.0});
  const PlanePoint o = plane.to_plane(GeoPoint{54.0, 10.0});
  EXPECT_NEAR(o.x_m, 0.0, 1e-6);
  EXPECT_NEAR(o.y_m, 0.0, 1e-6);
  EXPECT_GT(plane.to_plane(GeoPoint{54.0, 10.01}).x_m, 0.0);  // east is +x
  EXPECT_GT(plane.to_plane(GeoPoint{54.01, 10.0}).y_m, 0.0);  // north is +y
}

std::array<QuantityRule, kQuantityCount> rules() {
  std::array<QuantityRule, kQuantityCount> r;
  for (auto& q : r) q = QuantityRule{{Source::kGpsd}, 2.0};
  r[static_cast<int>(Quantity::kHeading)] = QuantityRule{{Source::kUdp, Source::kGpsd}, 1.0};
  return r;
}

constexpr std::int64_t kS = 1000000000LL;

TEST(OwnShipFusion, PriorityFreshnessAndNoDefault) {
  OwnShipFusion f(rules());
  EXPECT_FALSE(f.select(Quantity::kHeading, 0).has_value());
  EXPECT_TRUE(f.update(Quantity::kHeading, Source::kGpsd, 40.0, 0, 0));
  EXPECT_EQ(f.select(Quantity::kHeading, 0)->a, 40.0);
  EXPECT_TRUE(f.update(Quantity::kHeading, Source::kUdp, 41.0, 0, kS / 2));
  auto h = f.select(Quantity::kHeading, kS / 2);
  EXPECT_EQ(h->a, 41.0);  // udp first
  EXPECT_EQ(h->source, Source::kUdp);
  EXPECT_TRUE(f.update(Quantity::kHeading, Source::kGpsd, 42.0, 0, 2 * kS));
  h = f.select(Quantity::kHeading, 2 * kS);  // udp now 1.5 s old > 1 s: gpsd
  EXPECT_EQ(h->a, 42.0);
  EXPECT_EQ(h->source, Source::kGpsd);
  EXPECT_FALSE(f.select(Quantity::kHeading, 4 * kS).has_value());    // both stale: missing, not the last value
  EXPECT_FALSE(f.update(Quantity::kHeel, Source::kUdp, 3.0, 0, 0));  // heel has no udp source
  EXPECT_TRUE(f.update(Quantity::kPosition, Source::kGpsd, 1.0, 2.0, 4 * kS));
  EXPECT_TRUE(f.select(Quantity::kPosition, 4 * kS).has_value());
  f.invalidate(Quantity::kPosition, Source::kGpsd);  // fix lost: gone at once
  EXPECT_FALSE(f.select(Quantity::kPosition, 4 * kS).has_value());
  const auto stale = f.stale(4 * kS);
  bool named = false;
  for (const auto& s : stale) named = named || s.rfind("heading (udp 3.5 s, gpsd 2.0 s)", 0) == 0;
  EXPECT_TRUE(named) << (stale.empty() ? "" : stale.front());
}

TEST(MonotonicTime, RejectsStepsBackThenResyncs) {
  MonotonicTime m(0, 3);
  EXPECT_TRUE(m.accept(10));
  EXPECT_TRUE(m.accept(11));
  EXPECT_FALSE(m.accept(5));
  EXPECT_TRUE(m.accept(12));  // compared with 11, not with the rejected 5
  EXPECT_FALSE(m.accept(1));
  EXPECT_FALSE(m.accept(2));
  EXPECT_TRUE(m.accept(3));  // third step back in a row: a restarted source
  EXPECT_TRUE(m.accept(4));
}

nmea::ais::Position report(std::uint32_t mmsi, double lat, double lon) {
  nmea::ais::Position p;
  p.type = 1;
  p.mmsi = mmsi;
  p.lat_deg = lat;
  p.lon_deg = lon;
  p.sog_kn = 10.0;
  p.cog_deg = 90.0;
  p.rot_dpm = 6.0;
  return p;
}

TEST(TargetTable, OwnShipNotAvailableExpiry) {
  const LocalPlane plane(GeoPoint{54.0, 10.0});
  TargetTable t(std::nullopt, MissingRateOfTurn::kWithhold);
  auto own = t.position(report(211000001, 54.0, 10.0), true, plane, 0);
  EXPECT_FALSE(own.ok());
  EXPECT_EQ(t.own_mmsi().value(), 211000001u);
  EXPECT_FALSE(t.position(report(211000001, 54.0, 10.0), false, plane, 0).ok());  // own MMSI on VDM too
  auto a = t.position(report(244000001, 54.01, 10.0), false, plane, 0);
  ASSERT_TRUE(a.ok());
  EXPECT_NEAR(a.value()->sog_mps.value(), 10.0 * 1852 / 3600, 1e-12);
  EXPECT_NEAR(a.value()->rot_dps.value(), 0.1, 1e-12);
  EXPECT_FALSE(t.incomplete(*a.value()).has_value());
  auto na = report(244000002, 54.0, 10.0);
  na.lat_deg.reset();
  auto r = t.position(na, false, plane, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.problem().reason, nmea::Reason::kNotAvailable);
  auto no_rot = report(244000003, 54.0, 10.01);
  no_rot.rot_dpm.reset();
  no_rot.sog_kn = 102.2;  // "102.2 kn or more": no speed
  auto b = t.position(no_rot, false, plane, 0);
  ASSERT_TRUE(b.ok());
  auto missing = t.incomplete(*b.value());
  ASSERT_TRUE(missing.has_value());
  EXPECT_NE(missing->detail.find("speed rate_of_turn"), std::string::npos) << missing->detail;
  EXPECT_EQ(t.targets().size(), 2u);
  (void)t.position(report(244000001, 54.01, 10.0), false, plane, 5 * kS);
  const auto gone = t.expire(7 * kS, 6.0);  // 244000003 heard at 0, 7 s ago; 244000001 at 5 s
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0], 244000003u);
  TargetTable straight(211000001, MissingRateOfTurn::kStraight);
  no_rot.sog_kn = 5.0;
  auto c = straight.position(no_rot, false, plane, 0);
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(straight.incomplete(*c.value()).has_value());
}

nmea::Wpl wpl(double lat, double lon, const std::string& id) { return nmea::Wpl{lat, lon, id}; }

TEST(RouteTracker, LegFromWaypointsAndRmbOrApb) {
  const LocalPlane plane(GeoPoint{54.0, 10.0});
  RouteTracker r;
  EXPECT_FALSE(r.leg(plane).has_value());
  r.waypoint(wpl(54.0, 10.0, "A"));
  r.waypoint(wpl(54.03, 10.05, "B"));
  r.waypoint(wpl(54.06, 10.05, "C"));
  // RTE over two sentences: A B / C.
  r.route(nmea::Rte{2, 1, 'c', "R1", {"A", "B"}});
  EXPECT_TRUE(r.route_waypoints().empty());
  r.route(nmea::Rte{2, 2, 'c', "R1", {"C"}});
  EXPECT_EQ(r.route_waypoints(), (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_FALSE(r.leg(plane).has_value());  // no active leg yet
  // APB names the destination only: the origin is the waypoint before it on the route.
  nmea::Apb apb{0.0, 'L', false, false, std::nullopt, false, "B", std::nullopt, false, std::nullopt, false};
  r.apb(apb);
  auto leg = r.leg(plane);
  ASSERT_TRUE(leg.has_value());
  EXPECT_EQ(leg->origin_id, "A");
  double s = 0, az = 0;
  ASSERT_TRUE(test::vincenty_inverse(54.0, 10.0, 54.03, 10.05, s, az));
  EXPECT_NEAR(leg->course_deg, az, 0.01);  // from the origin of the plane: the geodesic's azimuth
  EXPECT_NEAR(std::hypot(leg->point.x_m, leg->point.y_m), s, 0.01);
  // RMB with origin and destination ids (and the destination's position) takes over.
  nmea::Rmb rmb{0.1, 'R', "B", "C", 54.06, 10.05, std::nullopt, std::nullopt, std::nullopt, false};
  r.rmb(rmb);
  leg = r.leg(plane);
  ASSERT_TRUE(leg.has_value());
  EXPECT_EQ(leg->destination_id, "C");
  // B to C along the meridian 10.05 E: in the plane about the origin's meridian (10.0 E) the
  // course of that line is the oracle's, 0.04 deg west of north.
  double sb = 0, azb = 0, sc = 0, azc = 0;
  ASSERT_TRUE(test::vincenty_inverse(54.0, 10.0, 54.03, 10.05, sb, azb));
  ASSERT_TRUE(test::vincenty_inverse(54.0, 10.0, 54.06, 10.05, sc, azc));
  const double d2r = M_PI / 180;
  const double course_bc = std::atan2(sc * std::sin(azc * d2r) - sb * std::sin(azb * d2r),
                                      sc * std::cos(azc * d2r) - sb * std::cos(azb * d2r)) /
                               d2r +
                           360.0;
  EXPECT_NEAR(leg->course_deg, std::fmod(course_bc, 360.0), 0.01);
  EXPECT_GT(leg->course_deg, 359.9);
  // A destination without a known origin: only APB's true bearing gives the course.
  RouteTracker lone;
  nmea::Rmb far{0.1, 'R', "", "Z", 54.1, 10.1, std::nullopt, std::nullopt, std::nullopt, false};
  lone.rmb(far);
  EXPECT_FALSE(lone.leg(plane).has_value());
  apb.destination_id = "Z";
  apb.bearing_origin_to_dest_deg = 33.0;
  apb.bearing_origin_true = false;  // magnetic: not used
  lone.apb(apb);
  EXPECT_FALSE(lone.leg(plane).has_value());
  apb.bearing_origin_true = true;
  lone.apb(apb);
  ASSERT_TRUE(lone.leg(plane).has_value());
  EXPECT_DOUBLE_EQ(lone.leg(plane)->course_deg, 33.0);
}

TEST(OwnShipFusion, AssessSaysValidStaleMissingOrNotUsedWithSourceAndAge) {
  auto r = rules();
  r[static_cast<int>(Quantity::kPitch)] = QuantityRule{{}, 1.0};  // no source: not used
  OwnShipFusion f(r);
  auto a = f.assess(Quantity::kHeading, 0);
  EXPECT_EQ(a.status, Status::kMissing);  // nothing ever came
  EXPECT_FALSE(a.source.has_value());
  EXPECT_EQ(a.age_s, -1.0);
  EXPECT_EQ(f.assess(Quantity::kPitch, 0).status, Status::kNotUsed);
  f.update(Quantity::kHeading, Source::kGpsd, 40.0, 0, 0);
  f.update(Quantity::kHeading, Source::kUdp, 41.0, 0, kS);
  a = f.assess(Quantity::kHeading, kS + kS / 2);  // udp 0.5 s: valid, first in priority
  EXPECT_EQ(a.status, Status::kValid);
  EXPECT_EQ(a.source, Source::kUdp);
  EXPECT_DOUBLE_EQ(a.age_s, 0.5);
  EXPECT_EQ(a.value->a, 41.0);
  a = f.assess(Quantity::kHeading, 3 * kS);  // udp 2 s, gpsd 3 s, both > 1 s: stale, the freshest named
  EXPECT_EQ(a.status, Status::kStale);
  EXPECT_EQ(a.source, Source::kUdp);
  EXPECT_DOUBLE_EQ(a.age_s, 2.0);
  EXPECT_FALSE(a.value.has_value());  // no value: never the last one as if it were current
  f.invalidate(Quantity::kHeading, Source::kUdp);
  f.invalidate(Quantity::kHeading, Source::kGpsd);
  EXPECT_EQ(f.assess(Quantity::kHeading, 3 * kS).status, Status::kMissing);
}

TEST(OwnShipFusion, NegatesTheSourcesConfiguredTheOtherWayRound) {
  auto r = rules();
  r[static_cast<int>(Quantity::kHeel)] = QuantityRule{{Source::kUdp, Source::kGpsd}, 1.0};
  r[static_cast<int>(Quantity::kHeel)].negate[static_cast<int>(Source::kUdp)] = true;
  OwnShipFusion f(r);
  f.update(Quantity::kHeel, Source::kUdp, 3.5, 0, 0);  // this sensor: positive to port
  EXPECT_EQ(f.select(Quantity::kHeel, 0)->a, -3.5);
  f.update(Quantity::kHeel, Source::kGpsd, 2.0, 0, 2 * kS);
  EXPECT_EQ(f.select(Quantity::kHeel, 2 * kS)->a, 2.0);  // gpsd's sign is ours
}

TEST(TimeOfDay, ContinuesAcrossMidnightWithAndWithoutADate) {
  TimeOfDay gga;
  const std::int64_t day = 86400 * kS;
  EXPECT_EQ(gga.unwrap(86399.5).value(), 86399 * kS + kS / 2);
  EXPECT_EQ(gga.unwrap(0.5).value(), day + kS / 2);                  // past midnight: the next day
  EXPECT_EQ(gga.unwrap(86399.9).value(), 86399 * kS + 9 * kS / 10);  // a late one from before it
  EXPECT_EQ(gga.unwrap(1.0).value(), day + kS);
  EXPECT_EQ(gga.unwrap(43000.0).value(), day + 43000 * kS);  // less than 12 h on: the same day
  EXPECT_FALSE(gga.unwrap(-1.0).has_value());
  EXPECT_FALSE(gga.unwrap(86401.0).has_value());
  EXPECT_FALSE(gga.unwrap(std::nan("")).has_value());

  TimeOfDay rmc;                         // 2026-12-31 23:59:59 then 2027-01-01 00:00:00: days since 1970 from the date
  const std::int64_t d20261231 = 20818;  // date -d 2026-12-31 +%s / 86400
  EXPECT_EQ(rmc.unwrap(86399.0, 311226).value(), d20261231 * day + 86399 * kS);
  EXPECT_EQ(rmc.unwrap(0.0, 10127).value(), (d20261231 + 1) * day);
  EXPECT_EQ(rmc.unwrap(1.0).value(), (d20261231 + 1) * day + kS);  // a GGA after it: the same day
  EXPECT_EQ(rmc.unwrap(0.0, 10180).value(), 3652 * day);           // 1980-01-01: two-digit years 80..99 are 19xx
  EXPECT_FALSE(rmc.unwrap(0.0, 320126).has_value());               // day 32
  EXPECT_FALSE(rmc.unwrap(0.0, 11326).has_value());                // month 13
  MonotonicTime mono(0);
  TimeOfDay t;
  for (double s : {86398.0, 86399.0, 0.0, 1.0}) EXPECT_TRUE(mono.accept(*t.unwrap(s))) << s;
}

TEST(WaypointRoute, MovesOnAtEachArrivalNeverBackAndStaysOnTheLastLeg) {
  const LocalPlane plane(GeoPoint{54.0, 10.0});
  WaypointRoute route({{"A", {54.0, 10.0}}, {"B", {54.01, 10.0}}, {"C", {54.01, 10.02}}, {"D", {54.0, 10.02}}}, 100.0);
  EXPECT_EQ(route.legs(), 3u);
  const PlanePoint a = plane.to_plane({54.0, 10.0}), b = plane.to_plane({54.01, 10.0}),
                   c = plane.to_plane({54.01, 10.02}), d = plane.to_plane({54.0, 10.02});
  Leg l = route.leg(plane, std::nullopt);  // no position yet: the first leg
  EXPECT_EQ(l.origin_id, "A");
  EXPECT_EQ(l.destination_id, "B");
  EXPECT_NEAR(std::remainder(l.course_deg, 360.0), 0.0, 1e-6);  // north (359.999999999994 in the plane)
  l = route.leg(plane, PlanePoint{a.x_m + 50, b.y_m - 150});    // 150 m short, 158 m away: not yet
  EXPECT_EQ(l.destination_id, "B");
  l = route.leg(plane, PlanePoint{b.x_m + 60, b.y_m - 70});  // within 100 m of B: on to B -> C
  EXPECT_EQ(l.origin_id, "B");
  EXPECT_EQ(l.destination_id, "C");
  EXPECT_NEAR(l.course_deg, std::atan2(c.x_m - b.x_m, c.y_m - b.y_m) * 180 / M_PI, 1e-9);
  l = route.leg(plane, a);  // back at the start: the route does not go back
  EXPECT_EQ(l.destination_id, "C");
  l = route.leg(plane, PlanePoint{c.x_m + 500, c.y_m + 400});  // past the line through C square to B -> C, far off
  EXPECT_EQ(l.destination_id, "D");
  EXPECT_NEAR(l.point.x_m, d.x_m, 1e-9);
  l = route.leg(plane, PlanePoint{d.x_m, d.y_m - 5000});  // beyond the end: the last leg stays
  EXPECT_EQ(l.destination_id, "D");
  EXPECT_EQ(route.active_leg(), 2u);
  // A position far beyond several legs at once moves on over all of them in one call.
  WaypointRoute jump({{"A", {54.0, 10.0}}, {"B", {54.01, 10.0}}, {"C", {54.02, 10.0}}, {"D", {54.03, 10.0}}}, 10.0);
  EXPECT_EQ(jump.leg(plane, plane.to_plane({54.025, 10.0})).destination_id, "D");
  EXPECT_THROW(WaypointRoute({{"A", {54.0, 10.0}}}, 10.0), std::invalid_argument);
}

TEST(TargetTable, KeepsStaticDataWithZeroAsNotAvailableAndForgetsItWithTheTarget) {
  const LocalPlane plane(GeoPoint{54.0, 10.0});
  TargetTable t(211000001, MissingRateOfTurn::kWithhold);
  nmea::ais::StaticData s5;
  s5.type = 5;
  s5.mmsi = 244000001;
  s5.name = "CROSSING A";
  s5.callsign = "DA1234";
  s5.destination = "KIEL";
  s5.ship_type = 70;
  s5.to_bow_m = 80, s5.to_stern_m = 20, s5.to_port_m = 6, s5.to_starboard_m = 7;
  s5.draught_m = 5.5;
  EXPECT_EQ(t.static_data(s5, false, 0), nullptr);  // no position yet: kept for later
  auto a = t.position(report(244000001, 54.01, 10.0), false, plane, kS);
  ASSERT_TRUE(a.ok());
  const StaticInfo& info = a.value()->info;
  EXPECT_EQ(info.name.value(), "CROSSING A");
  EXPECT_EQ(info.callsign.value(), "DA1234");
  EXPECT_EQ(info.destination.value(), "KIEL");
  EXPECT_EQ(info.length_m().value(), 100);  // 80 to the bow + 20 to the stern
  EXPECT_EQ(info.beam_m().value(), 13);
  EXPECT_EQ(info.draught_m.value(), 5.5);
  EXPECT_EQ(info.heard_ns, 0);
  // Type 24 part B with zero dimensions (not available) keeps nothing of them; part A, the name.
  nmea::ais::StaticData b;
  b.type = 24;
  b.mmsi = 244000002;
  b.part = 1;
  b.callsign = "DB5678";
  b.ship_type = 37;
  b.to_bow_m = 0, b.to_stern_m = 0, b.to_port_m = 0, b.to_starboard_m = 0;
  b.draught_m = 0.0;
  (void)t.static_data(b, false, 2 * kS);
  auto bt = t.position(report(244000002, 54.0, 10.01), false, plane, 2 * kS);
  ASSERT_TRUE(bt.ok());
  EXPECT_FALSE(bt.value()->info.to_bow_m.has_value());
  EXPECT_FALSE(bt.value()->info.length_m().has_value());
  EXPECT_FALSE(bt.value()->info.draught_m.has_value());
  EXPECT_EQ(bt.value()->info.ship_type.value(), 37);
  nmea::ais::StaticData part_a;
  part_a.type = 24;
  part_a.mmsi = 244000002;
  part_a.part = 0;
  part_a.name = "CROSSING B";
  const Target* updated = t.static_data(part_a, false, 3 * kS);
  ASSERT_NE(updated, nullptr);  // it has a position: the updated target comes back
  EXPECT_EQ(updated->info.name.value(), "CROSSING B");
  EXPECT_EQ(updated->info.callsign.value(), "DB5678");  // part B's stays
  EXPECT_EQ(t.static_data(s5, true, 3 * kS), nullptr);  // own ship's static data: never a target's
  // Static data of an MMSI never heard with a position is forgotten after the timeout.
  nmea::ais::StaticData lone = s5;
  lone.mmsi = 244000077;
  (void)t.static_data(lone, false, 3 * kS);
  (void)t.expire(100 * kS, 10.0);  // everything gone
  EXPECT_TRUE(t.targets().empty());
  auto again = t.position(report(244000077, 54.0, 10.0), false, plane, 100 * kS);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again.value()->info.name.has_value());
}

}  // namespace
}  // namespace shipauto::sensor_bridge
