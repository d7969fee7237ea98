# deploy/examples/discovery-server: discovery through a Fast DDS discovery server on host-a (192.168.50.11:11811)
# Install as /etc/shipauto/recorder.yaml on host-b (192.168.50.12).
# The recorder of config/recorder.yaml, writing /var/lib/shipauto/recording.db (StateDirectory=).
service: {name: recorder, log_level: info}
dds:
  domain_id: 42
  transports: {udp: true, shm: true, interfaces: [192.168.50.12], initial_peers: []}
  discovery_server: "192.168.50.11:11811"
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
