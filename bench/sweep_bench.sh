#!/usr/bin/env bash
# Sweep runner benchmark (issue 6): not a test. For each of two sweeps,
#   drop-linear    the bundled one-mass model (5000 steps per case, output
#                  every 10 steps: ~20 small datasets per case), and
#   section-drop   the bundled fuselage section (10000 steps per case, output
#                  every 10 steps: ~230 datasets per case, the realistic one),
# it measures
#   1. a 200-case sweep at -j 1 and -j 2: wall time and speed-up;
#   2. the cost of writing results with full time histories at the default
#      output step: the same 200 cases with outputs.time_histories false vs
#      true (-j 1), and the share the runner itself measures around the
#      H5RunWriter calls;
#   3. memory: peak RSS of a 52-case and the 200-case sweep at -j 2 (flat if
#      nothing grows with the number of cases).
# Usage: bench/sweep_bench.sh [path/to/openkrash] [scratch dir] [sweeps...]
#   sweeps: drop-linear, section-drop (default: both)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build-sweep/openkrash}
work=${2:-$(mktemp -d /tmp/openkrash_sweep_bench.XXXXXX)}
shift $(( $# < 2 ? $# : 2 ))
which_sweeps=${*:-drop-linear section-drop}
mkdir -p "$work"

# sweep FILE MODEL STEPS TIME_HISTORIES SECOND_PARAMETER: STEPS sink rates x
# the 4 values of the second parameter.
sweep() {
  cat > "$1" <<JSON
{"schema": "openkrash.sweep/1", "model": "$2",
 "parameters": {"vertical_velocity": {"range": [1, 8], "steps": $3}, $5},
 "outputs": {"time_histories": $4}}
JSON
}

# run NAME SWEEP JOBS -> prints "seconds maxrss_kB", log in $work/NAME.log
run() {
  rm -rf "$work/$1"
  local t0 t1
  t0=$(date +%s.%N)
  /usr/bin/time -f "%M" -o "$work/$1.rss" "$bin" sweep "$2" -o "$work/$1" -j "$3" --no-progress > "$work/$1.log" 2>&1
  t1=$(date +%s.%N)
  echo "$(echo "$t1 - $t0" | bc -l) $(cat "$work/$1.rss")"
}

# bench NAME MODEL SECOND_PARAMETER
bench() {
  local name=$1 w="$work/$1"
  mkdir -p "$w"
  sweep "$w/s200.json" "$2" 50 true "$3"
  sweep "$w/s200_nohist.json" "$2" 50 false "$3"
  sweep "$w/s52.json" "$2" 13 true "$3"
  echo "== $name ($(basename "$2")), load $(cut -d' ' -f1-3 /proc/loadavg)"
  read -r t1 rss1 < <(run "$name/j1" "$w/s200.json" 1)
  read -r t2 rss2 < <(run "$name/j2" "$w/s200.json" 2)
  printf "200 cases  -j 1: %.2f s   -j 2: %.2f s   speed-up %.2f\n" "$t1" "$t2" "$(echo "$t1 / $t2" | bc -l)"
  read -r tn _ < <(run "$name/nohist" "$w/s200_nohist.json" 1)
  printf "200 cases  -j 1 without time histories: %.2f s -> writing time histories costs %.1f %% of the compute time\n" \
    "$tn" "$(echo "100 * ($t1 - $tn) / $tn" | bc -l)"
  echo "runner's own measure (-j 1): $(grep -o '[0-9.]* s in cases.*' "$work/$name/j1.log")"
  echo "runner's own measure (-j 2): $(grep -o '[0-9.]* s in cases.*' "$work/$name/j2.log")"
  read -r _ rss52 < <(run "$name/m52" "$w/s52.json" 2)
  printf "peak RSS -j 2: 52 cases %d kB, 200 cases %d kB (-j 1: %d kB)\n" "$rss52" "$rss2" "$rss1"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
for s in $which_sweeps; do
  case $s in
    drop-linear) bench drop-linear "$here/cases/drop-linear.json" \
      '"/springs/pad/stiffness": {"values": [2.5e5, 5e5, 1e6, 2e6]}' ;;
    section-drop) bench section-drop "$here/cases/section-drop.json" \
      '"/springs/subfloor_C/damping": {"values": [1000, 2000, 3000, 4000]}' ;;
    *) echo "unknown sweep $s (drop-linear, section-drop)" >&2; exit 2 ;;
  esac
done
echo "scratch: $work"
