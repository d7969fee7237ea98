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
topics:                               # type defaults to shipauto::<name> for shipauto's topic names
  - {name: OwnShipState}
  - {name: WaveElevation}
  - {name: TargetTrack}
  - {name: ProgrammedTrack, durability: transient_local}
  - {name: WaveEstimate, durability: transient_local}
  - {name: StabilityStatus, durability: transient_local}
  - {name: ReturnPlan, durability: transient_local}
