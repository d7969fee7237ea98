# shipauto-sensor-bridge: gpsd on this computer, the gyro's HDT/ROT on UDP port 10110
# (services/sensor_bridge/README.md lists every key).
service: {name: sensor-bridge, log_level: info, status_log_period_s: 10}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
topics:
  own_ship_state: {name: OwnShipState, reliability: reliable, depth: 5, deadline_ms: 500}
  own_ship_state_quality: {name: OwnShipStateQuality, reliability: reliable, depth: 1}
  target_track: {name: TargetTrack, reliability: reliable, depth: 5, max_instances: 1000}   # AIS targets at a busy port
  target_info: {name: TargetInfo, reliability: reliable, depth: 5, max_instances: 1000}
  programmed_track: {name: ProgrammedTrack, reliability: reliable, durability: transient_local, depth: 1}
own_ship:
  vessel_id: own
  draft_m: 4.0              # the loading's mean draft: no sensor gives it
  publish_rate_hz: 5
  require: [position, course, speed]   # no OwnShipState without these; others go out NaN when stale or missing
# origin: {lat_deg: 54.0, lon_deg: 10.0}   # absent: the first good fix is the plane's origin
gpsd: {enabled: true, host: 127.0.0.1, port: 2947, reconnect_min_s: 0.5, reconnect_max_s: 8}
nmea_udp: {enabled: true, address: 0.0.0.0, port: 10110}
# nmea_serial: {device: /dev/ttyUSB0, baud: 38400}   # a gyro or motion sensor on a serial line (source: serial)
# nmea_tcp: {host: 192.168.1.20, port: 10110}        # a multiplexer or device server (source: tcp)
quantities:                 # sources (gpsd, udp, serial, tcp) in priority order; older than max_age_s: stale
  position: {sources: [gpsd, udp], max_age_s: 2}
  course: {sources: [gpsd, udp], max_age_s: 2}
  speed: {sources: [gpsd, udp], max_age_s: 2}
  heading: {sources: [udp, gpsd], max_age_s: 1}
  rate_of_turn: {sources: [udp, gpsd], max_age_s: 2}
  heel: {sources: [gpsd, udp], max_age_s: 1}    # negate: [udp] for a sensor with roll positive to port
  pitch: {sources: [gpsd, udp], max_age_s: 1}   # in OwnShipStateQuality only
targets:
  timeout_s: 360            # unheard this long: the TargetTrack instance is disposed
  own_mmsi: 0               # 0: learnt from !AIVDO
  missing_rate_of_turn: withhold   # or straight: publish 0 deg/s for targets that send none
programmed_track:
  source: sentences         # the navigator's RMB/APB/RTE+WPL; or yaml (waypoints:), or none
  # source: yaml
  # arrival_radius_m: 500   # the next leg within this of the active leg's destination
  # waypoints:
  #   - {id: W1, lat_deg: 54.00, lon_deg: 10.00}
  #   - {id: W2, lat_deg: 54.05, lon_deg: 10.10}
  #   - {id: W3, lat_deg: 54.10, lon_deg: 10.10}
  period_s: 2
