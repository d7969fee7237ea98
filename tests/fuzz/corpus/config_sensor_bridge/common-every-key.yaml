# Every common key (service:, dds:, topics: QoS), security on with files that do not exist.
service: {name: fuzz, log_level: debug, status_log_period_s: 2.5}
dds:
  domain_id: 232
  transports: {udp: true, shm: false, interfaces: [127.0.0.1], initial_peers: [10.0.0.2, "host:7412", ":1", "a:99999"]}
  discovery_server: "127.0.0.1:11811"
  lease_duration_s: 2
  announcement_period_s: 0.5
  security: {enabled: true, identity_ca: ca.pem, cert: /nonexistent/cert.pem, key: "", permissions_ca: ca.pem,
             governance: governance.p7s, permissions: permissions.p7s}
topics:
  own_ship_state: {name: OwnShipState, reliability: best_effort, durability: volatile, depth: 10000,
                   deadline_ms: 0, liveliness_lease_ms: 3.6e6, max_instances: 1}
  wave_estimate: {name: "", reliability: sometimes, depth: 0, deadline_ms: -1}
