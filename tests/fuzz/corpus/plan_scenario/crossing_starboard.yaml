# A target crossing from starboard (planner_test.cpp CrossingFromStarboard).
name: crossing from starboard
own_ship: {x_m: 2000, y_m: 0, course_deg: 10, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: S1, x_m: 9000, y_m: 5000, course_deg: 270, speed_mps: 6}
