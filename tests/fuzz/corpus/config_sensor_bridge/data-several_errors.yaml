service: {name: stability-monitor, log_level: loud}
dds:
  domain_id: 999
ship:
  beam_m: 0
  draft_m: 12
  depth_m: 10
monitor:
  reference_heels_deg: [10, 95]
  colour: blue
