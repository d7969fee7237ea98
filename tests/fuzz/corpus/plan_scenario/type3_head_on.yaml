# Head-on target on the reciprocal of own ship's programmed track, own ship 2.5 km to
# starboard of the track: returning at once (type 1) or by the round turn (type 2) brings
# own ship into the target's way; holding the evasion course for a few type-3 steps first
# lets the target pass (seed 001: type 3 "a little more than three iterations").
# planner_test.cpp HeadOnOnTrackForcesType3WithIterations. Drawn in docs/figures/plan_type3.png.
name: head-on target, type 3 return
own_ship: {x_m: 2500, y_m: 0, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - id: T1
    x_m: 0
    y_m: 8000
    course_deg: 180
    speed_mps: 7.5
    rate_of_turn_dps: 0
    programmed_track: {x_m: 0, y_m: 0, course_deg: 180}
planner:
  intercept_angle_deg: 30
  safe_distance_m: 1852
  time_step_s: 1
  horizon_s: 1800
  max_type3_iterations: 20
  type3_step_s: 60
turn_model: {t1_s: 20, t2_s: 2, k_omega_per_s: 0.05, rudder_deg: 20}
