# Head-on target, own ship 3.6 km to starboard of its track: type 1 passes too close, the
# round turn of type 2 is admissible (planner_test.cpp HeadOnOnTrackGivesType2...).
name: head-on target, type 2 return
own_ship: {x_m: 3600, y_m: 0, course_deg: 0, speed_mps: 7.5}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - {id: T1, x_m: 0, y_m: 8000, course_deg: 180, speed_mps: 7.5}
