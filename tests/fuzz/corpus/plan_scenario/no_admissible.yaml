# 1 km off the track with a head-on target on it: even holding the course, the target
# passes inside L_d: no admissible return within the horizon (calc plan exits 1).
name: no admissible return
own_ship: {x_m: 1000, y_m: 0, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: T1, x_m: 0, y_m: 8000, course_deg: 180, speed_mps: 7.5}
