# shipauto-web: the bridge display, a read-only page on http.address:http.port.
service: {name: web, log_level: info}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
topics:
  # No deadline and no liveliness lease requested: any writer matches. (liveliness_lease_ms:
  # 2000 on stability_status would show a lost monitor within its lease, but then a writer
  # offering a longer lease, or none, would not match.)
  stability_status: {name: StabilityStatus, reliability: reliable, durability: transient_local, depth: 1}
  wave_estimate: {name: WaveEstimate, reliability: reliable, durability: transient_local, depth: 1}
  return_plan: {name: ReturnPlan, reliability: reliable, durability: transient_local, depth: 1}
  stability_criteria: {name: StabilityCriteria, reliability: reliable, durability: transient_local, depth: 1}
  programmed_track: {name: ProgrammedTrack, reliability: reliable, durability: transient_local, depth: 1}
  own_ship_state: {name: OwnShipState, reliability: reliable, depth: 1}
  target_track: {name: TargetTrack, reliability: reliable, depth: 1}
  # From the sensor bridge only (the simulator publishes neither): each own-ship value's
  # status, source and age; each AIS target's name, call sign, dimensions, heading and ages.
  own_ship_quality: {name: OwnShipStateQuality, reliability: reliable, depth: 1}
  target_info: {name: TargetInfo, reliability: reliable, depth: 1}
web:
  vessel_id: own
  # An input is shown as stale when its latest sample is older than this (s; 0: never by
  # age), or at once when its writer is lost.
  stale_after_s: {stability: 3, wave: 3, plan: 5, own_ship: 2, track: 0, criteria: 10, own_ship_quality: 2, targets: 10}
  history_s: 120            # the heel / M_x plot
  history_period_s: 0.5
  max_targets: 64
  max_target_age_s: 60
  polar: {length_m: 100, synchronous_band_pct: 10, parametric_band_pct: 10, max_speed_kn: 25}
http:
  address: 127.0.0.1        # loopback only; another address (e.g. 0.0.0.0) is an explicit choice
  port: 8080
  max_event_clients: 64
  worker_threads: 8
  max_queued_connections: 64
  max_uri_bytes: 2048
  max_header_bytes: 8192
  requests_per_s: 50        # per client address; 0: no limit
  request_burst: 100
  events_max_rate_hz: 5
  events_period_s: 1
  read_timeout_s: 5
  write_timeout_s: 5
  keep_alive_s: 5
