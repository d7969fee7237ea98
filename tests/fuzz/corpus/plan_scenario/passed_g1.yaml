# After passing: own ship 1 km to port of its northbound track (q_v = +1), the target on
# own starboard quarter (gamma = 135 deg) on 315 deg (dK = 45 deg), 500 m to starboard of its
# own track (q_c = -1): Table 1 situation G1, paired manoeuvre M(+,-), both type 1.
name: passed target, Table 1 G1
own_ship: {x_m: -1000, y_m: 0, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - id: T1
    x_m: 414.2135623730951
    y_m: -1414.2135623730951
    course_deg: 315
    speed_mps: 6
    programmed_track: {x_m: 60.66017177982119, y_m: -1767.766952966369, course_deg: 315}
planner: {safe_distance_m: 500}
