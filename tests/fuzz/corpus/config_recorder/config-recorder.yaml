# shipauto-recorder: every shipauto topic of the demo, raw CDR into SQLite.
service: {name: recorder, log_level: info}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
recorder:
  file: ../demo-output/recording.db   # relative to this file
  flush_interval_ms: 200
  batch_size: 5000
  max_buffer_mb: 64
  rotate_mb: 0                        # 0: one file; else start recording-0001.db, ... at this size
  rotate_s: 0                         # 0: no rotation by time
  depth: 1000                         # reader KEEP_LAST depth per instance
  # Every topic of a shipauto type, whatever its name: type, keyedness and the writer's
  # reliability/durability come from discovery (TRANSIENT_LOCAL history is recorded).
  allow: [{topic: "*", type: "shipauto::*"}]
  block: []                           # e.g. [{topic: "Debug*"}]
# The explicit form works too (type defaults to shipauto::<name>):
# topics:
#   - {name: OwnShipState}
#   - {name: Thing, type: "thirdparty::Thing"}
