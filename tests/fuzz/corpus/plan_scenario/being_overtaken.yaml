# A faster target coming up the track from astern (planner_test.cpp
# BeingOvertakenAlongTheTrack): type 1 puts own ship in its way, type 2 lets it pass first.
name: being overtaken along the track
own_ship: {x_m: 2000, y_m: 0, course_deg: 0, speed_mps: 6}
programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
targets:
  - id: FAST
    x_m: 0
    y_m: -3000
    course_deg: 0
    speed_mps: 12
    programmed_track: {x_m: 0, y_m: 0, course_deg: 0}
