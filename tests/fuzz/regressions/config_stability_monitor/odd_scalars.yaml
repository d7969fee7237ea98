# Numbers yaml-cpp and strtod disagree on, keys that are not scalars, tags.
service: {name: !!binary aGVsbG8=, status_log_period_s: 1e400}
dds: {domain_id: 0x10, lease_duration_s: .inf, announcement_period_s: -.nan, initial_peers: ["::1", "h:0", "h:65536", "h:000001"]}
? [complex, key]
: value
? {a: b}
: c
"": empty key
