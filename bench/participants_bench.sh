#!/usr/bin/env bash
# What many participants on one host cost while nothing is being controlled (docs/runtime.md,
# "Many processes on one host"; docs/benchmarks.md, "Issue 14"): a coordinator and N agents of
# a generated scenario, started and left waiting for a world, so all that runs is Cyclone's own
# discovery and liveliness traffic. For each N of SIZES it reports, over MEASURE seconds after a
# warm-up: UDP datagrams received per second (all of it between these processes), the CPU they
# used (per cent of one core) and their threads' wake-ups per second (voluntary context
# switches), per process and in total. The figures are counts, not latencies, so a loaded
# machine changes them little; they grow like N^2 when every participant talks to every other.
#
# Every case runs in a network namespace of its own (created and removed here), so its loopback
# carries nothing else and its /proc/net/snmp counts only these processes; Cyclone is pinned to
# that namespace's lo. Needs root (ip netns).
#
# Usage: bench/participants_bench.sh [-h|--help] [BUILD_DIR]   (default: build)
# Environment: SIZES (default "16 64 128"), MEASURE (seconds, default 10), WARMUP (seconds before
# measuring, default 5 + N/8), CYCLONE_EXTRA (Cyclone XML merged after the loopback file, e.g.
# '<CycloneDDS><Domain><Discovery><LeaseDuration>10s</LeaseDuration></Discovery></Domain>
# </CycloneDDS>'), LABEL (names the variant in the output), OUT (work directory), CENSUS (seconds:
# after each measurement, bench/rtps_census.py counts the RTPS submessages on the namespace's lo by
# kind and writer, into n_N/census.txt).
# "Peer losses/s" counts the agents' "peer left or lost" log lines during the measurement: each is
# a participant whose lease expired while it ran, i.e. discovery that does not settle.
set -euo pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/bench_lib.sh
source "$REPO/bench/bench_lib.sh"
bench_args "${BASH_SOURCE[0]}" "${1:-}"  # BUILD, BIN
SIZES=${SIZES:-"16 64 128"}
MEASURE=${MEASURE:-10}
LABEL=${LABEL:-as shipped}
OUT=${OUT:-$(mktemp -d /tmp/swarm-participants-bench.XXXXXX)}
mkdir -p "$OUT"
for p in swarm-coordinator swarm-agent swarm; do
  [[ -x $BIN/$p ]] || { echo "participants_bench: $BIN/$p missing (build first)" >&2; exit 2; }
done
((EUID == 0)) || { echo "participants_bench: needs root (ip netns)" >&2; exit 2; }

NS=""
remove_ns() {
  cleanup
  if [[ -n $NS ]]; then ip netns del "$NS" 2>/dev/null || true; fi
  NS=""
}
trap remove_ns EXIT

udp_in() { ip netns exec "$NS" awk '/^Udp: [0-9]/ { print $2; exit }' /proc/net/snmp; }
# cpu_ticks PID...: utime + stime of the processes, in clock ticks. One awk for all of them:
# a fork per process took minutes on a machine this benchmark had overloaded.
cpu_ticks() {
  local files=()
  for p in "$@"; do files+=("/proc/$p/stat"); done
  awk '{ s += $14 + $15 } END { print s + 0 }' "${files[@]}" 2>/dev/null
}
# wakeups PID...: voluntary context switches of all their threads.
wakeups() {
  local files=()
  for p in "$@"; do files+=(/proc/"$p"/task/*/status); done
  awk '/^voluntary_ctxt_switches/ { s += $2 } END { print s + 0 }' "${files[@]}" 2>/dev/null
}

# losses DIR: "peer left or lost" lines in the agents' logs so far.
losses() { cat "$1"/agent-*.log | grep -c 'peer left or lost' || true; }

hz=$(getconf CLK_TCK)
{
  echo "participants_bench ($LABEL), $(date -u +%FT%TZ), $(git -C "$REPO" rev-parse --short HEAD 2>/dev/null || echo '?')"
  echo "CPU: $(awk -F': ' '/model name/ { print $2; exit }' /proc/cpuinfo), $(nproc) cores"
  echo "CYCLONEDDS_URI: $CYCLONEDDS_URI"
  echo "| N agents | participants | UDP datagrams/s | per participant | CPU (% of a core) | per participant | wake-ups/s per participant | peer losses/s |"
  echo "|---|---|---|---|---|---|---|---|"
} | tee "$OUT/results.txt"

for n in $SIZES; do
  dir=$OUT/n_$n
  mkdir -p "$dir"
  gen_scenario "$n" 60 "$dir/scenario.yaml" >/dev/null
  NS=swarm-pb-$$-$n
  ip netns add "$NS"
  ip -n "$NS" link set lo up
  run_in() { spawn "$1" ip netns exec "$NS" "${@:2}"; }
  run_in "$dir/coordinator.log" "$BIN/swarm-coordinator" --domain 0 --scenario "$dir/scenario.yaml"
  for id in $(seq 1 "$n"); do
    run_in "$dir/agent-$id.log" "$BIN/swarm-agent" --domain 0 --scenario "$dir/scenario.yaml" --id "$id"
  done
  sleep "${WARMUP:-$((5 + n / 8))}"
  # Each clock reading right before its counters, so both windows start their reads alike (on
  # a saturated machine the reads take a while); the slow log scan outside them.
  l0=$(losses "$dir")
  t0=$(now_s) u0=$(udp_in) c0=$(cpu_ticks "${PIDS[@]}") w0=$(wakeups "${PIDS[@]}")
  sleep "$MEASURE"
  t1=$(now_s) u1=$(udp_in) c1=$(cpu_ticks "${PIDS[@]}") w1=$(wakeups "${PIDS[@]}")
  l1=$(losses "$dir")
  alive=0
  for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=$((alive + 1)); done
  parts=$((n + 1))
  ((alive == parts)) || echo "participants_bench: N = $n: only $alive of $parts processes still run (see $dir)" >&2
  awk -v n="$n" -v p="$parts" -v du=$((u1 - u0)) -v dc=$((c1 - c0)) -v dw=$((w1 - w0)) -v dl=$((l1 - l0)) \
    -v t0="$t0" -v t1="$t1" -v hz="$hz" 'BEGIN { s = t1 - t0;
      printf "| %d | %d | %.0f | %.1f | %.1f | %.2f | %.1f | %.1f |\n", n, p, du / s, du / s / p,
        100 * dc / hz / s, 100 * dc / hz / s / p, dw / s / p, dl / s }' | tee -a "$OUT/results.txt"
  if [[ -n ${CENSUS:-} ]]; then
    ip netns exec "$NS" chrt -f 50 python3 "$REPO/bench/rtps_census.py" "$CENSUS" >"$dir/census.txt"
    sed 's/^/  /' "$dir/census.txt"
  fi
  remove_ns
done
echo "work directory: $OUT"
