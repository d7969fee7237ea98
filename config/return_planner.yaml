# shipauto-return-planner: the demo ship's turning model and the planner's limits.
service: {name: return-planner, log_level: info}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
topics:
  own_ship_state: {name: OwnShipState, reliability: reliable, depth: 5}
  target_track: {name: TargetTrack, reliability: reliable, depth: 5, max_instances: 256}   # the planner plans for at most 256 targets
  programmed_track: {name: ProgrammedTrack, reliability: reliable, durability: transient_local, depth: 1}
  return_plan: {name: ReturnPlan, reliability: reliable, durability: transient_local, depth: 1,
                deadline_ms: 2000, liveliness_lease_ms: 3000}
planner:
  vessel_id: own
  publish_rate_hz: 1
  replan_period_s: 10
  replan_course_change_deg: 5
  replan_speed_change_mps: 0.5
  max_target_age_s: 30
  intercept_angle_deg: 30
  safe_distance_m: 1000
  time_step_s: 1
  horizon_s: 1800
  max_type3_iterations: 20
  type3_step_s: 60
turn_model: {t1_s: 20, t2_s: 2, k_omega_per_s: 0.05, rudder_deg: 20}
