# A target crossing from port (planner_test.cpp CrossingFromPort).
name: crossing from port
own_ship: {x_m: -2000, y_m: 0, course_deg: -10, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: P1, x_m: -8000, y_m: 3500, course_deg: 90, speed_mps: 6}
