# shipauto-recorder as installed in /etc/shipauto (systemd unit shipauto-recorder.service):
# every shipauto topic, raw CDR into SQLite under the service's state directory
# /var/lib/shipauto (StateDirectory=shipauto, the only place it may write). An existing
# recording is appended to, also after a restart. The demo's config/recorder.yaml writes
# ../demo-output/recording.db instead; everything else is the same.
service: {name: recorder, log_level: info}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [], initial_peers: []}
  discovery_server: ""
recorder:
  file: /var/lib/shipauto/recording.db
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
