# Several problems at once: calc plan lists them all with file:line:col and exits 2.
own_ship: {x_m: 0, y_m: abc, course_deg: 0, speed_mps: 0}
programmed_track: {x_m: 0, course_deg: 0}
targets:
  - {id: T1, x_m: 0, y_m: 8000, course_deg: 180, speed_mps: 7.5, colour: red}
  - {id: T1, x_m: 0, y_m: 9000, course_deg: 180, speed_mps: 99}
planner: {time_step_s: 0, horizon_s: 1800}
turn_model: {t1_s: 20, t2_s: 20}
