# Own ship already on its track and course: nothing to do (calc plan exits 0, "ok": false).
name: on track
own_ship: {x_m: 0, y_m: 100, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
