#pragma once
// The samples of tests/data/scenarios/passed_g1.yaml (Table 1 situation G1, M(+,-)) for the
// tests that send it over DDS: own ship 1 km to port of its northbound track at 7.5 m/s, the
// target "T1" on its starboard quarter on 315 deg at 6 m/s.

#include "common/core/time.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"

namespace shipauto::test {

// Own ship at stamp_ns, `north_m` along its course from the scenario's start.
inline shipauto::OwnShipState passed_g1_own_ship(StampNs stamp_ns, double north_m = 0.0) {
  shipauto::OwnShipState own;
  own.vessel_id("own");
  own.stamp_ns(stamp_ns);
  own.x_m(-1000);
  own.y_m(north_m);
  own.course_deg(0);
  own.heading_deg(0);
  own.speed_mps(7.5);
  own.draft_m(4);
  return own;
}

inline shipauto::TargetTrack passed_g1_target(StampNs stamp_ns) {
  shipauto::TargetTrack t;
  t.target_id("T1");
  t.stamp_ns(stamp_ns);
  t.x_m(414.2135623730951);
  t.y_m(-1414.2135623730951);
  t.course_deg(315);
  t.speed_mps(6);
  return t;
}

}  // namespace shipauto::test
