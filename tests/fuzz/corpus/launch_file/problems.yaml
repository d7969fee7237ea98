launch:
  name: ""
  stop_timeout_s: -1
  processes:
    - {name: a, executable: no-such-program, config: missing.yaml}
    - {name: a, executable: ./not/here, args: notalist}
    - {executable: "", start_delay_s: x, required: maybe, colour: red}
    - 42
