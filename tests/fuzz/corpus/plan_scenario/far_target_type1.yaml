# A target far away: the direct return (type 1) is admissible at once.
name: far target, type 1 return
own_ship: {x_m: 2000, y_m: 0, course_deg: 20, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: FAR, x_m: 50000, y_m: 50000, course_deg: 200, speed_mps: 6}
