# A target crossing the track from port where type 1 would bring own ship
# (planner_test.cpp CrossingTargetThatType1WouldMeet): type 1 is not admissible.
name: crossing target blocking type 1
own_ship: {x_m: 2000, y_m: 0, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: X1, x_m: -4000, y_m: 4400, course_deg: 90, speed_mps: 6}
