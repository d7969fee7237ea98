# deploy/examples/two-hosts: unicast discovery by initial peers (no multicast needed)
# Install as /etc/shipauto/wave_estimator.yaml on host-a (192.168.50.11).
# shipauto-wave-estimator: the demo's sensor array (the same positions as the simulator's).
service: {name: wave-estimator, log_level: info}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [192.168.50.11], initial_peers: [192.168.50.11, 192.168.50.12]}
  discovery_server: ""
topics:
  wave_elevation: {name: WaveElevation, reliability: reliable, depth: 20}
  own_ship_state: {name: OwnShipState, reliability: reliable, depth: 5}
  wave_estimate: {name: WaveEstimate, reliability: reliable, durability: transient_local, depth: 1,
                  deadline_ms: 1000, liveliness_lease_ms: 2000}
estimator:
  vessel_id: own
  publish_rate_hz: 2
  window_s: 60
  min_cycles: 2
  min_period_s: 2
  max_period_s: 30
  stale_after_s: 3
  aft_end_forward_m: -50          # the aft end of the 100 m hull is 50 m behind midships
  assumed_relative_heading_deg: 0 # used only with one sensor or a collinear array
sensors:
  - {id: bow, x_m: 40, y_m: 0}
  - {id: forward, x_m: 30, y_m: 0}
  - {id: aft-port, x_m: -40, y_m: -6}
  - {id: aft-starboard, x_m: -40, y_m: 6}
