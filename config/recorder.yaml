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
topics:                               # type defaults to shipauto::<name> for shipauto's topic names
  - {name: OwnShipState}
  - {name: WaveElevation}
  - {name: TargetTrack}
  - {name: ProgrammedTrack, durability: transient_local}
  - {name: WaveEstimate, durability: transient_local}
  - {name: StabilityStatus, durability: transient_local}
  - {name: ReturnPlan, durability: transient_local}
