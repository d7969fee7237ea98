service: {name: stability-monitor}
ship:
  length_m: one hundred
