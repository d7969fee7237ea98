# shipauto-sensor-bridge: gpsd on this computer, the gyro's HDT/ROT on UDP port 10110
# (services/sensor_bridge/README.md lists every key).
service: {name: sensor-bridge, log_level: info, status_log_period_s: 10}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
topics:
  own_ship_state: {name: OwnShipState, reliability: reliable, depth: 5, deadline_ms: 500}
  target_track: {name: TargetTrack, reliability: reliable, depth: 5}
  programmed_track: {name: ProgrammedTrack, reliability: reliable, durability: transient_local, depth: 1}
own_ship:
  vessel_id: own
  draft_m: 4.0              # the loading's mean draft: no sensor gives it
  publish_rate_hz: 5
# origin: {lat_deg: 54.0, lon_deg: 10.0}   # absent: the first good fix is the plane's origin
gpsd: {enabled: true, host: 127.0.0.1, port: 2947, reconnect_min_s: 0.5, reconnect_max_s: 8}
nmea_udp: {enabled: true, address: 0.0.0.0, port: 10110}
quantities:                 # sources in priority order; older than max_age_s: stale
  position: {sources: [gpsd, udp], max_age_s: 2}
  course: {sources: [gpsd, udp], max_age_s: 2}
  speed: {sources: [gpsd, udp], max_age_s: 2}
  heading: {sources: [udp, gpsd], max_age_s: 1}
  rate_of_turn: {sources: [udp, gpsd], max_age_s: 2}
  heel: {sources: [gpsd, udp], max_age_s: 1}
targets:
  timeout_s: 360            # unheard this long: the TargetTrack instance is disposed
  own_mmsi: 0               # 0: learnt from !AIVDO
  missing_rate_of_turn: withhold   # or straight: publish 0 deg/s for targets that send none
programmed_track:
  source: sentences         # the navigator's RMB/APB/RTE+WPL; or yaml (from:/to:), or none
  period_s: 2
