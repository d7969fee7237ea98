#!/bin/bash
# gpsfake for `make demo-gpsd`: gpsd 3.22 on two ptys (the GNSS receiver's and the AIS
# transponder's logs, tests/data/nmea/), looping, one 4-sentence GNSS cycle a second.
# gpsfake 3.22 does not stop on SIGTERM while it plays and leaves its gpsd behind when it is
# killed: it runs in a session of its own, and SIGTERM/SIGINT here kill that whole group.
# Usage: gpsfake-demo.sh PORT
dir=$(dirname "$0")/../tests/data/nmea
port=${1:-29470}
setsid gpsfake -q -c 0.25 -P "$port" "$dir/crossing_gnss.nmea" "$dir/crossing_ais.nmea" &
pid=$!
trap 'kill -KILL -- "-$pid" 2>/dev/null; wait "$pid" 2>/dev/null; exit 0' TERM INT
wait "$pid"
