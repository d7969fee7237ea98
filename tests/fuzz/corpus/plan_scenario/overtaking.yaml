# Own ship overtaking a slower target on a parallel line to port (planner_test.cpp
# OvertakingASlowerTargetOnAParallelLine): type 1.
name: overtaking a slower target
own_ship: {x_m: 2000, y_m: 0, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: SLOW, x_m: -2500, y_m: 1000, course_deg: 0, speed_mps: 4}
