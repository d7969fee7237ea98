# shipauto-sensor-bridge in `make demo-gpsd`: gpsd (gpsfake) on port 29470, the gyro's
# IEC 61162-450 datagrams on 127.0.0.1:10110, a programmed leg from the configuration.
service: {name: sensor-bridge, log_level: info, status_log_period_s: 10}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
topics:
  own_ship_state: {name: OwnShipState, reliability: reliable, depth: 5, deadline_ms: 500}
  own_ship_state_quality: {name: OwnShipStateQuality, reliability: reliable, depth: 1}
  target_track: {name: TargetTrack, reliability: reliable, depth: 5}
  target_info: {name: TargetInfo, reliability: reliable, depth: 5}
  programmed_track: {name: ProgrammedTrack, reliability: reliable, durability: transient_local, depth: 1}
own_ship: {vessel_id: own, draft_m: 4.0, publish_rate_hz: 5}
origin: {lat_deg: 54.0, lon_deg: 10.0}
gpsd: {enabled: true, host: 127.0.0.1, port: 29470, reconnect_min_s: 0.5, reconnect_max_s: 4}
nmea_udp: {enabled: true, address: 127.0.0.1, port: 10110}
quantities:
  position: {sources: [gpsd], max_age_s: 2}
  course: {sources: [gpsd], max_age_s: 2}
  speed: {sources: [gpsd], max_age_s: 2}
  heading: {sources: [udp], max_age_s: 1}
  rate_of_turn: {sources: [udp], max_age_s: 1}
  heel: {sources: [gpsd], max_age_s: 2}
  pitch: {sources: [gpsd], max_age_s: 2}
targets: {timeout_s: 30, own_mmsi: 0, missing_rate_of_turn: straight}
programmed_track:
  source: yaml               # the route own ship should be on: to the north-east, then north
  arrival_radius_m: 300
  waypoints:
    - {id: START, lat_deg: 53.99, lon_deg: 10.0}
    - {id: TURN, lat_deg: 54.05, lon_deg: 10.1}
    - {id: END, lat_deg: 54.15, lon_deg: 10.1}
  period_s: 2
