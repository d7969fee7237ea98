service: {name: stability-monitor}
monitor:
  vessel_id: own
  publish_rate_hz: 10
ship:
  length_m: 100
  beam_m: 13
  bream_m: 13
