service: {name: stability-monitor
ship:
  length_m: 100
