#!/bin/bash
# The shipauto services under a real systemd (issue 17). Boots a Debian 12 container with
# systemd-nspawn (systemd 252 as its PID 1, the host's network, its own /dev/shm), installs this
# build tree into it as deploy/README.md tells a user to, and checks:
#
#   start     systemctl start shipauto.target: every service active, READY within its
#             TimeoutStartSec, the service's start line in the journal of this invocation
#   flow      the simulator's demo scenario through estimator, monitor and planner, received on
#             the host by our probe (Fast DDS, UDP) and by the Cyclone DDS interop program
#   security  systemd-analyze security of every unit (the score is printed)
#   sigkill   SIGKILL of the estimator: restarted by Restart=on-failure, the flow resumes
#   watchdog  SIGSTOP of the monitor: the watchdog fires, systemd restarts it, the flow resumes
#   badyaml   a broken planner file: exit 2, not restarted, the problem in the journal
#   stop      systemctl stop of each service: exit 0 within a second
#   shm       every service with UDP off: the whole flow over SHM under the units' hardening
#             (seen in the recording), the SHM files in the container's /dev/shm
#   discovery the discovery-server unit, with dds.discovery_server in every service's file
#
# Each check prints one PASS/FAIL line with its timings; the end prints the timings again.
# Times are CLOCK_MONOTONIC (systemd's *TimestampMonotonic, the probe's reception times).
#
#   systemd_test.sh --build DIR --probe BIN --cyclone BIN [--cmake CMAKE] [--keep]
#
# Needs root (exit 77 = skipped otherwise), systemd-container, mmdebstrap, util-linux, iproute2
# and an overlayfs-capable kernel. The rootfs is built once by mmdebstrap (about 250 MB, 1-2
# minutes) into $SHIPAUTO_ROOTFS_CACHE (default /var/cache/shipauto-test), keyed by its package
# list and the host's versions of those packages; each run boots an overlay of it whose upper
# layer is deleted at the end, so a run never changes the cache. DDS domain 205 (no other test
# uses it; the container shares the host's network). --keep keeps the run directory (the
# container's changes, the logs) for a look after a failure.
set -uo pipefail

readonly DOMAIN=205
readonly SERVICES=(recorder wave-estimator stability-monitor return-planner simulator)
declare -A CONFIG_OF=([recorder]=recorder [wave-estimator]=wave_estimator [stability-monitor]=stability_monitor
                      [return-planner]=return_planner [simulator]=simulator)

BUILD="" PROBE="" CYCLONE="" CMAKE=cmake KEEP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD=${2:-}; shift 2 ;;
    --probe) PROBE=${2:-}; shift 2 ;;
    --cyclone) CYCLONE=${2:-}; shift 2 ;;
    --cmake) CMAKE=${2:-}; shift 2 ;;
    --keep) KEEP=1; shift ;;
    *) echo "systemd_test.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
for a in BUILD PROBE CYCLONE; do
  if [ -z "${!a}" ]; then
    echo "usage: systemd_test.sh --build DIR --probe BIN --cyclone BIN [--cmake CMAKE] [--keep]" >&2
    exit 2
  fi
done
[ -x "$PROBE" ] || { echo "systemd_test.sh: --probe $PROBE: not an executable" >&2; exit 2; }
[ -x "$CYCLONE" ] || { echo "systemd_test.sh: --cyclone $CYCLONE: not an executable" >&2; exit 2; }
[ -f "$BUILD/cmake_install.cmake" ] || { echo "systemd_test.sh: --build $BUILD: not a CMake build tree" >&2; exit 2; }

if [ "$(id -u)" != 0 ]; then
  echo "SKIP: needs root (systemd-nspawn, mount, nsenter)"
  exit 77
fi
missing=""
for tool in systemd-nspawn:systemd-container mmdebstrap:mmdebstrap nsenter:util-linux ss:iproute2 flock:util-linux; do
  command -v "${tool%%:*}" >/dev/null || missing="$missing ${tool#*:}"
done
if [ -n "$missing" ]; then
  echo "FAIL: missing host packages:$missing (make deps installs them)"
  exit 1
fi

PASSED=0 FAILED=0
declare -a SUMMARY=()
log() { printf '[systemd] %s\n' "$*"; }
pass() { PASSED=$((PASSED + 1)); printf 'PASS %s\n' "$*"; SUMMARY+=("PASS $*"); }
fail() { FAILED=$((FAILED + 1)); printf 'FAIL %s\n' "$*"; SUMMARY+=("FAIL $*"); }
now_us() { "$PROBE" --now; }
# Seconds between two microsecond times, 2 decimals.
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b - a) / 1e6 }'; }
# Polls `cmd...` every 0.1 s until it succeeds or `timeout_s` passes (the only limit: no step
# waits for a fixed time).
wait_until() { wait_every 0.1 "$@"; }
wait_every() {  # the same, polling every $1 s (for checks that cost more)
  local every=$1 timeout_s=$2
  shift 2
  local deadline=$(($(date +%s) + timeout_s))
  until "$@"; do
    [ "$(date +%s)" -ge "$deadline" ] && return 1
    sleep "$every"
  done
}

# ------------------------------------------------------------------ rootfs (cached) ----
# The runtime libraries of the installed programs, as Debian packages, plus systemd and
# fastdds-tools (fast-discovery-server; `fastdds shm clean` for looking at /dev/shm by hand).
runtime_packages() {
  local libs lib pkgs=""
  libs=$(ldd "$BUILD"/bin/shipauto "$BUILD"/bin/shipauto-* | awk '/=> \// { print $3 }' | sort -u)
  for lib in $libs; do
    local p
    p=$(dpkg-query -S "$lib" 2>/dev/null || dpkg-query -S "$(realpath "$lib")" 2>/dev/null ||
        dpkg-query -S "/usr$lib" 2>/dev/null || dpkg-query -S "${lib#/usr}" 2>/dev/null) || {
      echo "systemd_test.sh: no Debian package owns $lib" >&2
      return 1
    }
    pkgs="$pkgs ${p%%:*}"
  done
  echo "$pkgs systemd systemd-sysv dbus fastdds-tools" | tr ' ' '\n' | sed '/^$/d' | sort -u | tr '\n' ' '
}
readonly MIRRORS=("deb http://deb.debian.org/debian bookworm main"
                  "deb http://deb.debian.org/debian bookworm-updates main"
                  "deb http://deb.debian.org/debian-security bookworm-security main")
CACHE=${SHIPAUTO_ROOTFS_CACHE:-/var/cache/shipauto-test}
PACKAGES=$(runtime_packages) || { echo "FAIL: cannot list the runtime packages"; exit 1; }
# What is in the rootfs: the recipe, the mirrors and each package with the host's version of it
# (a host upgrade rebuilds the rootfs, so that both sides run the same libraries).
KEY=$( {
  echo "recipe 1: mmdebstrap --variant=apt bookworm"
  printf '%s\n' "${MIRRORS[@]}"
  for p in $PACKAGES; do echo "$p $(dpkg-query -W -f='${Version}' "$p" 2>/dev/null || echo not-on-host)"; done
} | sha256sum | cut -c1-16)
ROOTFS=$CACHE/rootfs-$KEY
mkdir -p "$CACHE"
# One run at a time on this machine, held to the end: the runs share the rootfs (a run may
# replace it when the key changes) and the DDS domain.
exec 9>"$CACHE/lock"
flock -n 9 || { log "waiting for another run of this test (lock $CACHE/lock)"; flock 9; }
if [ -f "$ROOTFS/.shipauto-complete" ]; then
  log "rootfs: $ROOTFS (cached; packages: $PACKAGES)"
else
  for old in "$CACHE"/rootfs-*; do [ -e "$old" ] && rm -rf --one-file-system "$old"; done
  log "rootfs: building $ROOTFS with mmdebstrap (packages: $PACKAGES)"
  t0=$(now_us)
  if ! mmdebstrap --variant=apt --include="$(echo "$PACKAGES" | tr -s ' ' ',' | sed 's/,$//')" bookworm \
    "$ROOTFS.tmp" "${MIRRORS[@]}" >"$CACHE/mmdebstrap.log" 2>&1; then
    tail -20 "$CACHE/mmdebstrap.log"
    rm -rf --one-file-system "$ROOTFS.tmp"
    echo "FAIL: mmdebstrap failed (log: $CACHE/mmdebstrap.log)"
    exit 1
  fi
  mv "$ROOTFS.tmp" "$ROOTFS" && touch "$ROOTFS/.shipauto-complete"
  log "rootfs: built in $(secs "$t0" "$(now_us)") s, $(du -sh "$ROOTFS" | cut -f1)"
fi

# ------------------------------------------------------------ per-run overlay, boot ----
RUN=$(mktemp -d /var/tmp/shipauto-systemd.XXXXXX)
ROOT=$RUN/root
NSPAWN="" INIT="" PROBE_PID="" PROBE2_PID="" MOUNTED=0
mkdir -p "$RUN/upper" "$RUN/work" "$ROOT"

teardown() {
  local rc=$?
  [ -n "$PROBE_PID" ] && kill "$PROBE_PID" 2>/dev/null
  [ -n "$PROBE2_PID" ] && kill "$PROBE2_PID" 2>/dev/null
  if [ -n "$NSPAWN" ] && kill -0 "$NSPAWN" 2>/dev/null; then
    [ -n "$INIT" ] && nsenter -t "$INIT" -a systemctl poweroff --no-block >/dev/null 2>&1
    wait_until 30 bash -c "! kill -0 $NSPAWN 2>/dev/null" || {
      log "teardown: the container did not power off within 30 s, killing systemd-nspawn $NSPAWN"
      kill -TERM "$NSPAWN" 2>/dev/null
      wait_until 10 bash -c "! kill -0 $NSPAWN 2>/dev/null" || kill -KILL "$NSPAWN" 2>/dev/null
    }
    wait "$NSPAWN" 2>/dev/null
  fi
  if [ "$MOUNTED" = 1 ]; then
    umount "$ROOT" 2>/dev/null || umount -l "$ROOT"
  fi
  if [ "$KEEP" = 1 ]; then
    log "kept $RUN (upper: the container's changes; *.log)"
  elif ! mountpoint -q "$ROOT"; then
    rm -rf --one-file-system "$RUN"
  fi
  exit "$rc"
}
trap teardown EXIT
trap 'exit 1' INT TERM

if mount -t overlay overlay -o "lowerdir=$ROOTFS,upperdir=$RUN/upper,workdir=$RUN/work" "$ROOT" 2>"$RUN/mount.log"; then
  MOUNTED=1
else
  log "overlayfs unavailable ($(cat "$RUN/mount.log")): copying the rootfs"
  cp -a "$ROOTFS/." "$ROOT/"
fi

# Installation, as deploy/README.md "Installing" (DESTDIR: the container's root).
if ! DESTDIR=$ROOT "$CMAKE" --install "$BUILD" --prefix /usr >"$RUN/install.log" 2>&1; then
  cat "$RUN/install.log"
  echo "FAIL: cmake --install into the container's root failed"
  exit 1
fi
log "installed: DESTDIR=$ROOT $CMAKE --install $BUILD --prefix /usr ($(grep -c Installing "$RUN/install.log") files)"

# The test's own domain in the installed files (the shipped transports stay: UDP + SHM).
for s in "${SERVICES[@]}"; do
  f=$ROOT/etc/shipauto/${CONFIG_OF[$s]}.yaml
  sed -i "s/^  domain_id: 42$/  domain_id: $DOMAIN/" "$f"
  grep -q "^  domain_id: $DOMAIN$" "$f" || { echo "FAIL: $f: no 'domain_id: 42' to replace"; exit 1; }
done

t_boot=$(now_us)
systemd-nspawn -D "$ROOT" --register=no --keep-unit --boot --machine="shipauto-test-$$" >"$RUN/console.log" 2>&1 &
NSPAWN=$!
find_init() {
  local pid
  for pid in $(pgrep -P "$NSPAWN"); do
    [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = systemd ] && INIT=$pid && return 0
  done
  return 1
}
booted() {
  local state
  state=$(nsenter -t "$INIT" -a systemctl is-system-running 2>/dev/null)
  [ "$state" = running ] || [ "$state" = degraded ]
}
if ! wait_until 60 find_init || ! wait_until 120 booted; then
  tail -30 "$RUN/console.log"
  echo "FAIL: the container did not boot (systemd-nspawn $NSPAWN, init '${INIT}')"
  exit 1
fi
log "boot: systemd $(nsenter -t "$INIT" -a systemctl --version | head -1 | cut -d' ' -f2) is PID 1 of the container" \
  "(nspawn $NSPAWN, init $INIT), system running after $(secs "$t_boot" "$(now_us)") s"

ct() { nsenter -t "$INIT" -a "$@"; }
prop() { ct systemctl show --value -p "$2" "$1"; }
unit_of() { echo "shipauto-$1.service"; }
journal_of() { ct journalctl --no-pager -o cat _SYSTEMD_INVOCATION_ID="$(prop "$1" InvocationID)"; }
journal_has() {  # unit, texts...: every text on one line of the unit's current invocation
  local u=$1 out
  shift
  out=$(journal_of "$u") || return 1
  local t line=$out
  for t in "$@"; do line=$(echo "$line" | grep -F -- "$t") || return 1; done
}
dump_unit() {
  ct systemctl status --no-pager -l "$1" 2>&1 | sed 's/^/    /' | tail -15
}

# `systemctl stop shipauto.target` returns once the target is stopped, which is before its
# services (a target is ordered after what it wants, so it stops first; PartOf= then queues the
# services' stop jobs). A start issued at once would cancel those jobs: wait for them.
all_inactive() {
  local s
  for s in "${SERVICES[@]}"; do [ "$(prop "$(unit_of "$s")" ActiveState)" = inactive ] || return 1; done
}
stop_target() {
  ct systemctl stop shipauto.target
  wait_until 30 all_inactive || fail "stop: the services were not all inactive 30 s after systemctl stop shipauto.target"
}

# The steps of deploy/README.md "Running under systemd".
ct systemd-sysusers >"$RUN/sysusers.log" 2>&1 || { cat "$RUN/sysusers.log"; echo "FAIL: systemd-sysusers"; exit 1; }
ct systemctl daemon-reload
units_to_enable=()
for s in "${SERVICES[@]}"; do units_to_enable+=("shipauto-$s"); done
ct systemctl enable "${units_to_enable[@]}" shipauto.target >"$RUN/enable.log" 2>&1 ||
  { cat "$RUN/enable.log"; echo "FAIL: systemctl enable"; exit 1; }
log "setup: systemd-sysusers, systemctl daemon-reload, systemctl enable ${units_to_enable[*]} shipauto.target"

# ------------------------------------------------------------------ host probe ----
PROBE_LOG=$RUN/probe.log
start_probe() {
  [ -n "$PROBE_PID" ] && kill "$PROBE_PID" 2>/dev/null && wait "$PROBE_PID" 2>/dev/null
  PROBE_LOG=$RUN/probe-$1.log
  shift
  "$PROBE" --domain "$DOMAIN" "$@" >"$PROBE_LOG" 2>&1 &
  PROBE_PID=$!
  wait_until 30 grep -q "probe ready" "$PROBE_LOG" || { cat "$PROBE_LOG"; echo "FAIL: the host probe did not start"; exit 1; }
}
# First probe line at or after time $2 (us) matching the awk condition $1 on the fields
# ($1 time, $2 topic, $3 writer, $4.. key=value); prints its time.
first_line_after() {
  awk -v since="$2" "\$1 >= since && ($1) { print \$1; found = 1; exit } END { exit !found }" "$PROBE_LOG"
}
probe_has() { first_line_after "$1" "$2" >/dev/null; }
# The lines that make a working flow (awk conditions on the probe's fields).
# shellcheck disable=SC2016
readonly FRESH_STATUS='$2 == "StabilityStatus" && $5 == "fresh=1"' TRACKING_WAVE='$2 == "WaveEstimate" && $4 == "status=1"' \
  ADMISSIBLE_PLAN='$2 == "ReturnPlan" && $5 == "admissible=1"' ANY_OWN_SHIP='$2 == "OwnShipState"'
# The writers of `topic` seen before time $2.
writers_before() { awk -v t="$1" -v before="$2" '$2 == t && $1 < before { print $3 }' "$PROBE_LOG" | sort -u; }
not_in() {  # awk condition: writer ($3) none of the given GUIDs
  local cond="1" g
  for g in "$@"; do cond="$cond && \$3 != \"$g\""; done
  echo "$cond"
}

# awk condition: writer among the given GUIDs (the old process).
one_of() {
  local cond="0" g
  for g in "$@"; do cond="$cond || \$3 == \"$g\""; done
  echo "$cond"
}

start_probe simple
log "host probe: $PROBE --domain $DOMAIN (Fast DDS, UDP only, simple discovery), pid $PROBE_PID"

# ------------------------------------------------------------------ start ----
declare -A TIMING=()
t_start=$(now_us)
ct systemctl start shipauto.target
t_started=$(now_us)
log "systemctl start shipauto.target returned after $(secs "$t_start" "$t_started") s"
for s in "${SERVICES[@]}"; do
  u=$(unit_of "$s")
  state=$(prop "$u" ActiveState)/$(prop "$u" SubState)
  exec_us=$(prop "$u" ExecMainStartTimestampMonotonic)
  ready_us=$(prop "$u" ActiveEnterTimestampMonotonic)
  timeout=$(prop "$u" TimeoutStartUSec)
  ready_s=$(secs "$exec_us" "$ready_us")
  line="running (/etc/shipauto/${CONFIG_OF[$s]}.yaml)"
  if [ "$state" != active/running ]; then
    fail "start $u: $state"
    dump_unit "$u"
  elif ! wait_until 10 journal_has "$u" "shipauto-$s " "$line"; then
    fail "start $u: no start line '$line' in the journal of invocation $(prop "$u" InvocationID)"
    journal_of "$u" | tail -5
  elif awk -v r="$ready_s" -v t="${timeout%s}" 'BEGIN { exit !(r > 0 && r < t) }'; then
    TIMING[start $s]="exec to READY $ready_s s"
    pass "start $u: active/running, READY $ready_s s after exec ($(secs "$t_start" "$ready_us") s after systemctl start; TimeoutStartSec $timeout), journal: \"$(journal_of "$u" | grep -F "$line" | tail -1 | sed 's/^.*\] //')\""
  else
    fail "start $u: READY $ready_s s after exec, TimeoutStartSec $timeout"
  fi
done

# ------------------------------------------------------------------ flow ----
flow_ok() {
  probe_has "$FRESH_STATUS" "$1" && probe_has "$TRACKING_WAVE" "$1" &&
    probe_has "$ADMISSIBLE_PLAN" "$1" && probe_has "$ANY_OWN_SHIP" "$1"
}
if wait_until 90 flow_ok "$t_start"; then
  t_own=$(first_line_after "$ANY_OWN_SHIP" "$t_start")
  t_wave=$(first_line_after "$TRACKING_WAVE" "$t_start")
  t_stab=$(first_line_after "$FRESH_STATUS" "$t_start")
  t_plan=$(first_line_after "$ADMISSIBLE_PLAN" "$t_start")
  TIMING[flow]="after systemctl start: OwnShipState $(secs "$t_start" "$t_own") s, WaveEstimate TRACKING $(secs "$t_start" "$t_wave") s, StabilityStatus fresh $(secs "$t_start" "$t_stab") s, ReturnPlan admissible $(secs "$t_start" "$t_plan") s"
  pass "flow to the host probe (Fast DDS, UDP): ${TIMING[flow]}; last: $(grep StabilityStatus "$PROBE_LOG" | tail -1 | cut -d' ' -f4-)"
else
  fail "flow to the host probe: no fresh StabilityStatus, TRACKING WaveEstimate, admissible ReturnPlan and OwnShipState within 90 s"
  tail -5 "$PROBE_LOG"
fi

t0=$(now_us)
if "$CYCLONE" subscribe --domain "$DOMAIN" --network default --timeout-s 60 >"$RUN/cyclone.log" 2>&1 &&
  grep -q "OK: subscribe checks passed" "$RUN/cyclone.log"; then
  pass "flow to Cyclone DDS on the host (shipauto_cyclone_interop subscribe, default network): checks passed after $(secs "$t0" "$(now_us)") s; $(grep -m1 -i "StabilityStatus" "$RUN/cyclone.log" | sed 's/^ *//')"
else
  fail "flow to Cyclone DDS on the host: shipauto_cyclone_interop subscribe failed"
  sed 's/^/    /' "$RUN/cyclone.log" | tail -20
fi

# ------------------------------------------------------------------ security ----
declare -A SCORE=()
for u in shipauto-recorder shipauto-wave-estimator shipauto-stability-monitor shipauto-return-planner \
  shipauto-simulator shipauto-discovery-server; do
  line=$(ct systemd-analyze security --no-pager "$u.service" 2>&1 | grep "Overall exposure level")
  score=$(echo "$line" | sed -n 's/.*: \([0-9.]*\) \([A-Z]*\).*/\1 \2/p')
  if [ -n "$score" ]; then
    SCORE[$u]=$score
  else
    fail "security $u: no score from systemd-analyze security ($line)"
  fi
done
scores=""
for u in "${!SCORE[@]}"; do scores="$scores${scores:+, }$u ${SCORE[$u]}"; done
[ ${#SCORE[@]} = 6 ] && pass "security: systemd-analyze security (online, systemd 252): $scores"

# ------------------------------------------------------------------ watchdog ----
# SIGSTOP freezes the monitor's loop: no WATCHDOG=1 any more; after WatchdogSec systemd sends
# SIGABRT (and SIGCONT), the process dies, Restart=on-failure starts it again.
restarted() {  # unit, previous NRestarts, previous MainPID
  [ "$(prop "$1" NRestarts)" -gt "$2" ] && [ "$(prop "$1" ActiveState)" = active ] && [ "$(prop "$1" MainPID)" != "$3" ]
}
journal_mono() {  # monotonic us of the first journal line of unit $1 since $2 (us) containing $3
  ct journalctl --no-pager -o short-monotonic -u "$1" | grep -F "$3" | sed 's/^\[ *\([0-9.]*\)\].*/\1/' |
    awk -v since="$2" '{ t = $1 * 1e6; if (t >= since) { printf "%.0f\n", t; exit } }'
}
check_restart() {  # name, service, signal, topic, limit_s
  local name=$1 s=$2 sig=$3 topic=$4 limit=$5 u
  u=$(unit_of "$s")
  local n0 pid0 t_sig old cond t_event t_exec t_ready t_first event_text
  n0=$(prop "$u" NRestarts)
  pid0=$(prop "$u" MainPID)
  t_sig=$(now_us)
  old=$(writers_before "$topic" "$t_sig")
  ct systemctl kill -s "$sig" "$u"
  if ! wait_until "$limit" restarted "$u" "$n0" "$pid0"; then
    fail "$name $u: not restarted within $limit s of $sig (NRestarts $(prop "$u" NRestarts), $(prop "$u" ActiveState))"
    dump_unit "$u"
    return
  fi
  t_exec=$(prop "$u" ExecMainStartTimestampMonotonic)
  t_ready=$(prop "$u" ActiveEnterTimestampMonotonic)
  # shellcheck disable=SC2086
  cond="\$2 == \"$topic\" && $(not_in $old)"
  if ! wait_until 60 probe_has "$cond" "$t_sig"; then
    fail "$name $u: restarted, but no $topic of the new process at the host within 60 s"
    return
  fi
  t_first=$(first_line_after "$cond" "$t_sig")
  if [ "$sig" = SIGSTOP ]; then
    event_text="Watchdog timeout"
  else
    event_text="Main process exited"
  fi
  t_event=$(journal_mono "$u" "$t_sig" "$event_text")
  # Samples of the old process more than 0.5 s after the signal (in flight before it: fine).
  local stale
  # shellcheck disable=SC2086
  stale=$(awk -v after="$t_sig" "\$2 == \"$topic\" && \$1 > after + 500000 && ($(one_of $old))" "$PROBE_LOG" | wc -l)
  local exit_line
  exit_line=$(ct journalctl --no-pager -o cat -u "$u" | grep -F "Main process exited" | tail -1 | sed 's/^.*: Main/Main/')
  if [ "$sig" = SIGSTOP ]; then
    [ -n "$t_event" ] || { fail "$name $u: no 'Watchdog timeout' in the journal"; return; }
    TIMING[$name]="SIGSTOP to watchdog timeout $(secs "$t_sig" "$t_event") s, watchdog to restart (exec) $(secs "$t_event" "$t_exec") s, restart to READY $(secs "$t_exec" "$t_ready") s, restart to first $topic at the host $(secs "$t_exec" "$t_first") s"
  else
    TIMING[$name]="$sig to exit seen $(secs "$t_sig" "${t_event:-$t_sig}") s, $sig to restart (exec) $(secs "$t_sig" "$t_exec") s, restart to READY $(secs "$t_exec" "$t_ready") s, restart to first $topic at the host $(secs "$t_exec" "$t_first") s"
  fi
  if [ "$stale" != 0 ]; then
    fail "$name $u: $stale $topic samples of the stopped process arrived after the signal"
  else
    pass "$name $u: ${TIMING[$name]}; NRestarts $n0 -> $(prop "$u" NRestarts), pid $pid0 -> $(prop "$u" MainPID); journal: $exit_line"
  fi
}

check_restart sigkill wave-estimator SIGKILL WaveEstimate 30
u=$(unit_of wave-estimator)
t_exec=$(prop "$u" ExecMainStartTimestampMonotonic)
if wait_until 60 probe_has "$TRACKING_WAVE" "$t_exec" &&
  wait_until 60 probe_has "$FRESH_STATUS" "$(first_line_after "$TRACKING_WAVE" "$t_exec")"; then
  t_track=$(first_line_after "$TRACKING_WAVE" "$t_exec")
  TIMING[sigkill]="${TIMING[sigkill]:-}; restart to WaveEstimate TRACKING $(secs "$t_exec" "$t_track") s"
  pass "sigkill flow resumes: WaveEstimate TRACKING $(secs "$t_exec" "$t_track") s after the restart, then a fresh StabilityStatus"
else
  fail "sigkill flow resumes: no TRACKING WaveEstimate and fresh StabilityStatus within 60 s of the restart"
fi

check_restart watchdog stability-monitor SIGSTOP StabilityStatus 60
# The flow resumes: a fresh StabilityStatus of the restarted monitor.
u=$(unit_of stability-monitor)
t_exec=$(prop "$u" ExecMainStartTimestampMonotonic)
if wait_until 30 probe_has "$FRESH_STATUS" "$t_exec"; then
  TIMING[watchdog]="${TIMING[watchdog]:-}; restart to first fresh StabilityStatus $(secs "$t_exec" "$(first_line_after "$FRESH_STATUS" "$t_exec")") s"
  pass "watchdog flow resumes: fresh StabilityStatus $(secs "$t_exec" "$(first_line_after "$FRESH_STATUS" "$t_exec")") s after the restart"
else
  # What the restarted monitor matched (its readers log each matched writer): over UDP the
  # host probe is found; its inputs come from the simulator and estimator over SHM.
  matched=$(journal_of "$u" | grep -oE "(WaveEstimate|OwnShipState): writer matched" | sort -u | tr '\n' ',' | sed 's/,$//')
  fail "watchdog flow resumes: no fresh StabilityStatus within 30 s of the restart (the restarted monitor matched: ${matched:-no input writer}; last status: $(grep StabilityStatus "$PROBE_LOG" | tail -1 | cut -d' ' -f4-6))"
fi

# ------------------------------------------------------------------ badyaml ----
u=$(unit_of return-planner)
cfg=/etc/shipauto/return_planner.yaml
cp "$ROOT$cfg" "$RUN/return_planner.yaml.good"
sed -i 's/^  safe_distance_m: 1000$/  safe_distance_m: -1000/' "$ROOT$cfg"
if ! grep -q "safe_distance_m: -1000" "$ROOT$cfg"; then
  fail "badyaml: could not break $cfg"
else
  n0=$(prop "$u" NRestarts)
  t0=$(now_us)
  ct systemctl restart --no-block "$u"
  failed_state() { [ "$(prop "$u" ActiveState)" = failed ]; }
  if ! wait_until 30 failed_state; then
    fail "badyaml $u: not failed within 30 s ($(prop "$u" ActiveState)/$(prop "$u" SubState))"
  else
    t_fail=$(prop "$u" InactiveEnterTimestampMonotonic)
    status=$(prop "$u" ExecMainStatus) result=$(prop "$u" Result) sub=$(prop "$u" SubState) n1=$(prop "$u" NRestarts)
    msg=$(journal_of "$u" | grep -F "planner.safe_distance_m" | head -1)
    if [ "$status" = 2 ] && [ "$result" = exit-code ] && [ "$sub" = failed ] && [ "$n1" = "$n0" ] && [ -n "$msg" ]; then
      TIMING[badyaml]="restart to failed $(secs "$t0" "$t_fail") s"
      pass "badyaml $u: exit status $status, Result=$result, $sub (not auto-restart; NRestarts $n0 -> $n1), failed $(secs "$t0" "$t_fail") s after systemctl restart; journal: \"$msg\""
    else
      fail "badyaml $u: ExecMainStatus=$status Result=$result SubState=$sub NRestarts $n0 -> $n1, journal line '${msg}'"
      journal_of "$u" | tail -5
    fi
  fi
  cp "$RUN/return_planner.yaml.good" "$ROOT$cfg"
  ct systemctl reset-failed "$u"
  ct systemctl start "$u" || fail "badyaml: $u did not start again with the good file"
fi

# ------------------------------------------------------------------ stop ----
# Each service alone (the target's stop would run them in parallel): SIGTERM -> exit 0 < 1 s.
for s in simulator return-planner stability-monitor wave-estimator recorder; do
  u=$(unit_of "$s")
  ct systemctl stop "$u"
  t_exit=$(prop "$u" ActiveExitTimestampMonotonic)
  t_inactive=$(prop "$u" InactiveEnterTimestampMonotonic)
  status=$(prop "$u" ExecMainStatus) code=$(prop "$u" ExecMainCode) result=$(prop "$u" Result)
  took=$(secs "$t_exit" "$t_inactive")
  stopped_line=$(journal_of "$u" | grep -F "stopped (" | tail -1 | sed 's/^.*\] //')
  # ExecMainCode 1: CLD_EXITED (a normal exit, not a signal).
  if [ "$status" = 0 ] && [ "$code" = 1 ] && [ "$result" = success ] &&
    awk -v t="$took" 'BEGIN { exit !(t < 1.0) }' && [ -n "$stopped_line" ]; then
    TIMING[stop $s]="$took s"
    pass "stop $u: exit 0 after $took s (SIGTERM to inactive); journal: \"$stopped_line\""
  else
    fail "stop $u: ExecMainStatus=$status ExecMainCode=$code Result=$result after $took s, journal '$stopped_line'"
  fi
done
stop_target

# ------------------------------------------------------------------ shm ----
# Every service with UDP off: whatever flows between them, flows over Fast DDS's SHM transport
# under the units' hardening. The recorder's file shows it: a fresh StabilityStatus needs the
# simulator -> estimator -> monitor chain, an admissible ReturnPlan the simulator -> planner one.
# (An SHM-only participant does not discover UDP + SHM ones, so it is all or nothing; the host
# probe sees nothing in this phase.)
ct rm -f /var/lib/shipauto/recording.db /var/lib/shipauto/recording.db-wal /var/lib/shipauto/recording.db-shm
for s in "${SERVICES[@]}"; do
  f=$ROOT/etc/shipauto/${CONFIG_OF[$s]}.yaml
  cp "$f" "$RUN/${CONFIG_OF[$s]}.yaml.udp"
  sed -i 's/transports: {udp: true, shm: true,/transports: {udp: false, shm: true,/' "$f"
  grep -q "transports: {udp: false, shm: true," "$f" || fail "shm: $f has no shipped transports line to change"
done
recorded() {  # topic, JSON text: a recorded sample of the topic containing the text
  # grep -c reads to the end (-q would stop early and, with pipefail, fail the pipeline)
  [ "$(ct shipauto echo /var/lib/shipauto/recording.db "$1" --json 2>/dev/null | grep -cF "$2")" -gt 0 ]
}
shm_flow_ok() {
  recorded StabilityStatus '"inputs_fresh":true' && recorded WaveEstimate '"status":"TRACKING"' &&
    recorded ReturnPlan '"admissible":true'
}
t_start=$(now_us)
ct systemctl start shipauto.target
if wait_every 1 90 shm_flow_ok; then
  t_ok=$(now_us)
  transports=""
  for s in "${SERVICES[@]}"; do
    transports="$transports${transports:+, }$s $(journal_of "$(unit_of "$s")" | grep -oE "on domain $DOMAIN \([A-Za-z0-9+]*" | sed 's/.*(//')"
  done
  shm_files=$(ct find /dev/shm -maxdepth 1 -name 'fastrtps_*' -user shipauto | wc -l)
  shm_other=$(ct find /dev/shm -maxdepth 1 -name 'fastrtps_*' ! -user shipauto | wc -l)
  counts=$(ct shipauto record-info /var/lib/shipauto/recording.db | awk 'NR > 2 { printf "%s%s %s", sep, $1, $3; sep = ", " }')
  TIMING[shm]="systemctl start to fresh StabilityStatus, TRACKING WaveEstimate and admissible ReturnPlan in the recording <= $(secs "$t_start" "$t_ok") s"
  if [ "$shm_files" -gt 0 ] && [ "$shm_other" = 0 ]; then
    pass "shm: every service SHM only ($transports): ${TIMING[shm]}; recorded: $counts; the container's /dev/shm holds $shm_files fastrtps_* files, all owned by shipauto"
  else
    fail "shm: $shm_files fastrtps_* files of shipauto in the container's /dev/shm, $shm_other of other users"
  fi
else
  fail "shm: with every service SHM only, no fresh StabilityStatus, TRACKING WaveEstimate and admissible ReturnPlan in the recording within 90 s"
  ct shipauto record-info /var/lib/shipauto/recording.db
fi
stop_target
for s in "${SERVICES[@]}"; do cp "$RUN/${CONFIG_OF[$s]}.yaml.udp" "$ROOT/etc/shipauto/${CONFIG_OF[$s]}.yaml"; done

# ------------------------------------------------------------------ discovery server ----
port=11911
while [ -n "$(ss -Hlun "sport = :$port")" ] && [ $port -lt 11999 ]; do port=$((port + 1)); done
echo "SHIPAUTO_DISCOVERY_PORT=$port" >"$ROOT/etc/shipauto/discovery-server.env"
for s in "${SERVICES[@]}"; do
  f=$ROOT/etc/shipauto/${CONFIG_OF[$s]}.yaml
  sed -i "s/^  discovery_server: \"\"$/  discovery_server: \"127.0.0.1:$port\"/" "$f"
  grep -q "discovery_server: \"127.0.0.1:$port\"" "$f" || fail "discovery: $f has no 'discovery_server: \"\"' to set"
done
start_probe server --discovery-server "127.0.0.1:$port"
# A participant with simple discovery beside it: it must get nothing (the clients only talk
# to the server, so the flow the first probe sees went through the server).
SIMPLE_LOG=$RUN/probe-simple-ds.log
"$PROBE" --domain "$DOMAIN" >"$SIMPLE_LOG" 2>&1 &
PROBE2_PID=$!
ct systemctl enable --now shipauto-discovery-server >"$RUN/ds-enable.log" 2>&1
server_listening() { [ -n "$(ss -Hlun "sport = :$port")" ]; }
if ! wait_until 30 server_listening; then
  fail "discovery: shipauto-discovery-server not listening on UDP $port ($(prop shipauto-discovery-server ActiveState))"
  dump_unit shipauto-discovery-server.service
else
  t_start=$(now_us)
  ct systemctl start shipauto.target
  all_active=1
  for s in "${SERVICES[@]}"; do [ "$(prop "$(unit_of "$s")" ActiveState)" = active ] || all_active=0; done
  if [ $all_active = 1 ] && wait_until 90 flow_ok "$t_start"; then
    t_stab=$(first_line_after "$FRESH_STATUS" "$t_start")
    TIMING[discovery]="systemctl start to fresh StabilityStatus at the host $(secs "$t_start" "$t_stab") s"
    pass "discovery: shipauto-discovery-server listening on UDP $port, every service with dds.discovery_server \"127.0.0.1:$port\": all active, ${TIMING[discovery]} (the probe a client of the same server)"
    simple_samples=$(grep -cE "^[0-9]+ (StabilityStatus|WaveEstimate|ReturnPlan|OwnShipState) " "$SIMPLE_LOG")
    if [ "$simple_samples" = 0 ]; then
      pass "discovery: a probe with simple discovery on the same domain got no sample (the services are found through the server only)"
    else
      fail "discovery: a probe with simple discovery got $simple_samples samples from discovery-server clients"
    fi
  else
    fail "discovery: services active: $all_active; no full flow to the probe (discovery-server client) within 90 s"
    tail -5 "$PROBE_LOG"
  fi
fi
t0=$(now_us)
ct systemctl stop shipauto.target shipauto-discovery-server
t_returned=$(now_us)
if wait_until 30 all_inactive; then
  pass "final stop: systemctl stop shipauto.target returned after $(secs "$t0" "$t_returned") s, all five services inactive after $(secs "$t0" "$(now_us)") s"
else
  for s in "${SERVICES[@]}"; do fail "final stop: $(unit_of "$s") $(prop "$(unit_of "$s")" ActiveState) 30 s after systemctl stop"; done
fi

# ------------------------------------------------------------------ summary ----
echo
echo "== systemd test (domain $DOMAIN, $(ct systemctl --version | head -1)), timings =="
for k in "${!TIMING[@]}"; do echo "$k: ${TIMING[$k]}"; done | sort
echo "== systemd-analyze security =="
for u in "${!SCORE[@]}"; do echo "$u.service: ${SCORE[$u]}"; done | sort
echo "== $PASSED passed, $FAILED failed =="
[ "$FAILED" = 0 ]
