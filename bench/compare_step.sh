#!/bin/bash
# Compares step_bench binaries fairly on a shared, noisy machine.
#
#   bash bench/compare_step.sh FILTER ROUNDS LABEL:ENV:BINARY ...
#   e.g. bash bench/compare_step.sh 'krash' 3 before::/tmp/old_step_bench now::build/bench/step_bench
#
# ENV is VAR=value for that binary's runs, or empty. Each binary is copied
# three times: on this VM two byte-identical copies of one file ran 35 %
# apart (bench/RESULTS.md, stop 11), so a file's placement moves timings.
# The binaries and copies alternate round by round; the figure printed per
# benchmark is the best t_per_beam (ns per beam per step) over copies and
# rounds.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n 2,12p "$0" >&2
  exit 2
fi
filter=$1 rounds=$2
shift 2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
specs=()
for s in "$@"; do
  IFS=: read -r label env bin <<<"$s"
  for c in 1 2 3; do
    cp "$bin" "$dir/$label.$c"
    specs+=("$label:$env:$dir/$label.$c")
  done
done
for _ in $(seq "$rounds"); do
  for s in "${specs[@]}"; do
    IFS=: read -r label env bin <<<"$s"
    env $env "$bin" --benchmark_filter="$filter" --benchmark_min_time=0.3 2>/dev/null |
      grep -o '^[a-z]*/[a-z]*/[a-z]*:[0-9]*\|t_per_beam=[0-9.]*' | paste - - | sed "s|^|$label |"
  done
done | awk '{k = $1 " " $2; split($3, a, "="); v = a[2] + 0; if (!(k in m) || v < m[k]) m[k] = v}
            END {for (k in m) printf "%-8s %-28s %8.1f\n", substr(k, 1, index(k, " ") - 1), substr(k, index(k, " ") + 1), m[k]}' |
  sort -k2,2 -k1,1
