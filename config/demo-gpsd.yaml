# `make demo-gpsd`: the sensor bridge with a real gpsd 3.22 (gpsfake playing
# tests/data/nmea/crossing_{gnss,ais}.nmea: own ship under way with roll, two AIS targets
# crossing) and the gyro's $HEHDT/$HEROT sent as IEC 61162-450 datagrams; the return
# planner plans on what the bridge publishes; the stability monitor assesses the heel the
# motion sensor reports (in calm water: no wave sensors here, so it says CAUTION and why) and
# shipauto-alerts sends that level as ALR/ALF; the recorder keeps every sample; `watch`
# prints the plan and the level. DDS domain 42.
launch:
  name: demo-gpsd
  stop_timeout_s: 5
  output_dir: ../demo-output
  processes:
    - {name: recorder, executable: shipauto-recorder, config: recorder.yaml}
    - {name: gpsd, executable: ./gpsfake-demo.sh, args: ["29470"]}
    - {name: gyro, executable: shipauto,
       args: [nmea, send, ../tests/data/nmea/crossing_gyro.nmea, --udp, "127.0.0.1:10110", --rate, "20", --loop,
              --iec-450]}
    - {name: bridge, executable: shipauto-sensor-bridge, config: sensor_bridge_demo.yaml}
    - {name: planner, executable: shipauto-return-planner, config: return_planner.yaml}
    - {name: monitor, executable: shipauto-stability-monitor, config: stability_monitor.yaml}
    - {name: alerts, executable: shipauto-alerts, config: alerts.yaml}
    - {name: watch, executable: shipauto,
       args: [watch, --domain, "42", --period, "2", --summary, ../demo-output/summary-gpsd.txt]}
