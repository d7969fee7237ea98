# Every key of a launch file, one process found by path, one on PATH.
launch:
  name: every-key
  stop_timeout_s: 2.5
  output_dir: out
  processes:
    - name: shell
      executable: /bin/sh
      args: [-c, "echo hello"]
      start_delay_s: 0
      required: false
    - name: sleeper
      executable: sleep
      args: ["1"]
      start_delay_s: 0.25
      required: true
