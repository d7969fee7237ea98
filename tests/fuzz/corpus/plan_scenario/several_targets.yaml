# Three targets, one of them turning (planner_test.cpp SeveralTargetsIncludingATurningOne).
name: several targets
own_ship: {x_m: 2500, y_m: -500, course_deg: 15, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: A, x_m: 12000, y_m: 6000, course_deg: 260, speed_mps: 6}
  - {id: B, x_m: 0, y_m: -6000, course_deg: 0, speed_mps: 5}
  - {id: C, x_m: -9000, y_m: 2000, course_deg: 30, speed_mps: 4, rate_of_turn_dps: 0.3}
