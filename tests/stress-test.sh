#!/bin/sh
# make stress-test: the unit and integration tests N times in a row while stress-ng keeps
# every core busy, then each test that failed in any run with how often it failed.
#   tests/stress-test.sh BUILD_DIR N JOBS
set -u
build=${1:?build dir}
n=${2:-5}
jobs=${3:-2}
case "$n" in '' | *[!0-9]*) echo "stress-test: STRESS_N must be a positive integer, got '$n'" >&2; exit 2 ;; esac
[ "$n" -ge 1 ] || { echo "stress-test: STRESS_N must be >= 1, got $n" >&2; exit 2; }
command -v stress-ng >/dev/null || { echo "stress-test: stress-ng is not installed (apt-get install stress-ng)" >&2; exit 2; }
cores=$(nproc)
log_dir="$build/testing/stress"
rm -rf "$log_dir" && mkdir -p "$log_dir"

# One CPU hog per core for as long as the runs last; killed on any exit.
stress-ng --cpu "$cores" --cpu-method matrixprod --timeout 0 --quiet &
hog=$!
trap 'kill $hog 2>/dev/null; wait $hog 2>/dev/null' EXIT INT TERM
echo "stress-test: $n run(s) of the unit and integration tests, ctest -j$jobs, stress-ng --cpu $cores (pid $hog)"

failed_runs=0
i=1
while [ "$i" -le "$n" ]; do
  start=$(date +%s)
  if (cd "$build" && ctest -j"$jobs" -L "unit|integration" --output-on-failure > "testing/stress/run-$i.log" 2>&1); then
    result=passed
  else
    result=FAILED
    failed_runs=$((failed_runs + 1))
    # ctest's list of the run's failures: "index:name" per line.
    cut -d: -f2- "$build/Testing/Temporary/LastTestsFailed.log" >> "$log_dir/failures.txt" 2>/dev/null
  fi
  summary=$(grep -E '^[0-9]+% tests passed' "$log_dir/run-$i.log" || echo "no summary")
  echo "stress-test: run $i/$n $result in $(( $(date +%s) - start )) s: $summary (load $(cut -d' ' -f1-3 /proc/loadavg))"
  i=$((i + 1))
done

if [ "$failed_runs" -eq 0 ]; then
  echo "stress-test: 0 failures in $n run(s)"
  exit 0
fi
echo "stress-test: $failed_runs of $n run(s) failed; failing tests (count, name), logs in $log_dir:"
sort "$log_dir/failures.txt" | uniq -c | sort -rn
exit 1
