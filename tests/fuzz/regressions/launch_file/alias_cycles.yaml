# Anchors whose aliases refer to themselves, and aliases used where sections and lists are expected.
service: &s {name: *s, log_level: *s}
dds: &d {transports: *d, domain_id: *d}
topics: &t [*t, *t]
sensors: &x [{id: a, x_m: 1}, *x]
x: &y *y
