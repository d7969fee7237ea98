service: {name: stability-monitor}
ship:
  length_m: 100
  beam_m: -13
