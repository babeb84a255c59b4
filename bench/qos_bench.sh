#!/usr/bin/env bash
# What the hot path's QoS costs when nothing is lost (issue 15), against the DDS floor measured
# in the same round: ddsperf ping/pong, then swarm_bench_ddsping with each QoS (its --qos:
# command = swarm/command's reliable transient-local keep-last 1, volatile, best-effort,
# depth16), at 100 Hz for SECONDS each, in each receive mode of MODES, ROUNDS times with the
# order of the QoS reversed every other round. Before each round it waits (up to QUIET_WAIT s,
# default 120) until others use < 15 % of the CPUs and records that and the load before and
# after. All DDS traffic is pinned to loopback (bench_lib.sh).
#   bench/qos_bench.sh [-h|--help] [BUILD_DIR]
# Env: OUT (work directory, default a new /tmp/swarm-qos-bench.*), ROUNDS (3), SECONDS_EACH (8),
# MODES ("listener waitset"), QOS ("command volatile best-effort depth16"), DOMAIN (70),
# DDS_TAG and CYCLONE_EXTRA (bench_lib.sh; e.g. shared memory). Writes OUT/results.md: a table
# of p50 / p99 (µs) and p50 as a ratio to ddsperf's round trip of the same round and mode
# (twice what ddsperf prints: bench_lib.sh, ddsperf_baseline).
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/bench_lib.sh
source "$REPO/bench/bench_lib.sh"
bench_args "${BASH_SOURCE[0]}" "${1:-}"  # BUILD, BIN
ROUNDS=${ROUNDS:-3}
SECONDS_EACH=${SECONDS_EACH:-8}
MODES=${MODES:-"listener waitset"}
QOS=${QOS:-"command volatile best-effort depth16"}
DOMAIN=${DOMAIN:-70}
OUT=${OUT:-$(mktemp -d /tmp/swarm-qos-bench.XXXXXX)}
mkdir -p "$OUT"
[[ -x $BIN/swarm_bench_ddsping ]] || { echo "qos_bench: $BIN/swarm_bench_ddsping missing (build first)" >&2; exit 2; }
grep -qa -- '--qos command' "$BIN/swarm_bench_ddsping" ||
  { echo "qos_bench: $BIN/swarm_bench_ddsping has no --qos (older build)" >&2; exit 2; }
command -v jq >/dev/null || { echo "qos_bench: jq missing" >&2; exit 2; }
command -v ddsperf >/dev/null || { echo "qos_bench: ddsperf missing (cyclonedds-tools)" >&2; exit 2; }

ratio() {  # ratio US US: "12.3×", or "-" when either is missing
  awk -v a="$1" -v b="$2" 'BEGIN { if (a ~ /^[0-9.]+$/ && b ~ /^[0-9.]+$/ && b > 0) printf "%.1f×", a / b; else printf "-" }'
}

{
  echo "machine: $(lscpu | sed -n 's/^Model name:[[:space:]]*//p'), $(nproc) CPUs, $(uname -sr)"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)   CYCLONEDDS_URI: $CYCLONEDDS_URI"
  echo
  echo "| round | mode | QoS | p50 / p99 µs | / ddsperf round trip p50 | ddsperf round trip p50 / p99 µs | others' CPU before / after | load before → after |"
  echo "|---|---|---|---|---|---|---|---|"
} | tee "$OUT/results.md"
read -r -a qos_list <<<"$QOS"
for ((round = 1; round <= ROUNDS; round++)); do
  order=("${qos_list[@]}")
  if ((round % 2 == 0)); then
    order=()
    for ((i = ${#qos_list[@]} - 1; i >= 0; i--)); do order+=("${qos_list[i]}"); done
  fi
  for mode in $MODES; do
    dir=$OUT/round-$round
    mkdir -p "$dir"
    busy0=$(wait_quiet)
    load0=$(loadavg)
    read -r perf50 perf99 < <(ddsperf_baseline "$DOMAIN" "$SECONDS_EACH" "$dir/ddsperf-$mode.log" "$mode")
    rows=()
    for q in "${order[@]}"; do
      read -r p50 p99 < <(ddsping_after "$DOMAIN" "$SECONDS_EACH" "$dir" "$mode" "$q")
      rows+=("| $round | $mode | $q | $p50 / $p99 | $(ratio "$p50" "$perf50") | $perf50 / $perf99")
    done
    busy1=$(cpu_busy)
    load1=$(loadavg)
    for r in "${rows[@]}"; do
      echo "$r | $busy0 % / $busy1 % | $load0 → $load1 |" | tee -a "$OUT/results.md"
    done
  done
done
echo "qos_bench: $OUT/results.md"
