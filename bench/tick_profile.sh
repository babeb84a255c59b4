#!/usr/bin/env bash
# One real-time run (100 Hz) of simworld, coordinator, N agents and the recorder, profiled per
# tick (issue 15, docs/benchmarks.md "Issue 15"). Over a window after the warm-up it reads, for
# every thread of every process, /proc/PID/task/TID/status (voluntary and involuntary context
# switches) and /proc/PID/task/TID/schedstat (time on CPU, time runnable but waiting for a CPU),
# and prints them per tick: a voluntary switch is one block, so one wake-up, of that thread.
#   PERF=record  also `perf record --call-graph dwarf` (1 kHz) on the coordinator, agent 1 and
#                simworld during the window (reports: OUT/perf-{coordinator,agent1,simworld}.txt);
#   PERF=sched   also `perf sched record` of the whole machine during the window (OUT/sched-latency.txt:
#                per-task wake-up-to-run delays).
#
# Usage: bench/tick_profile.sh [-h|--help] [BUILD_DIR]   (default: build; programs in BUILD_DIR/bin)
# Environment: N (default 4), RUN_S (run length, default 14), WARMUP_S (default 4), WINDOW_S
# (default 5), DOMAIN (default 70), RECORDER (default 1; 0: without it, simworld --no-recorder),
# PERF (none, record, sched; default none), PER_AGENT (robots per agent process, default 1), OUT (default a new /tmp/swarm-tick-profile.*), DDS_TAG, CYCLONE_EXTRA
# (as bench/runtime_bench.sh). All DDS traffic is pinned to loopback.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/bench_lib.sh
source "$REPO/bench/bench_lib.sh"
bench_args "${BASH_SOURCE[0]}" "${1:-}"  # BUILD, BIN
N=${N:-4}
per_agent_arg tick_profile
RUN_S=${RUN_S:-14}
WARMUP_S=${WARMUP_S:-4}
WINDOW_S=${WINDOW_S:-5}
DOMAIN=${DOMAIN:-70}
RECORDER=${RECORDER:-1}
PERF=${PERF:-none}
OUT=${OUT:-$(mktemp -d /tmp/swarm-tick-profile.XXXXXX)}
mkdir -p "$OUT"
case $PERF in none | record | sched) ;; *)
  echo "tick_profile: PERF must be none, record or sched, not '$PERF'" >&2
  exit 2
  ;;
esac
((WARMUP_S + WINDOW_S + 2 <= RUN_S)) || { echo "tick_profile: RUN_S must cover WARMUP_S + WINDOW_S + 2" >&2; exit 2; }
for p in swarm-simworld swarm-coordinator swarm-agent swarm-recorder swarm; do
  [[ -x $BIN/$p ]] || { echo "tick_profile: $BIN/$p missing (build first)" >&2; exit 2; }
done

# snapshot FILE name=pid...: one line per thread: name tid comm voluntary involuntary run_ns wait_ns.
# Few forks (three greps a process), so that it is quick next to a tick; a thread that ends
# between the reads is left out.
snapshot() {
  local file=$1 kv
  shift
  for kv in "$@"; do
    grep -H -e '' /proc/"${kv#*=}"/task/*/comm /proc/"${kv#*=}"/task/*/schedstat 2>/dev/null | sed "s|^|${kv%%=*} |" || true
    grep -H ctxt_switches /proc/"${kv#*=}"/task/*/status 2>/dev/null | sed "s|^|${kv%%=*} |" || true
  done | awk '
    { split($2, f, ":"); split(f[1], p, "/"); key = $1 " " p[5]; rest = substr($0, index($0, ":") + 1)
      if (!(key in seen)) { seen[key] = 1; order[++m] = key }
      if (p[6] == "comm") { gsub(/ /, "_", rest); comm[key] = rest }
      else if (p[6] == "schedstat") { split(rest, s, " "); run[key] = s[1]; wait[key] = s[2] }
      else if (rest ~ /^voluntary/) { split(rest, s, " "); v[key] = s[2] }
      else { split(rest, s, " "); i[key] = s[2] } }
    END { for (j = 1; j <= m; j++) { k = order[j]; if (k in run && k in v && k in i)
            print k, comm[k], v[k], i[k], run[k], wait[k] } }' >"$file"
}

gen_scenario "$N" "$RUN_S" "$OUT/scenario.yaml"
busy0=$(wait_quiet)
load0=$(loadavg)
names=()
world_flags=(--no-recorder)
if [[ $RECORDER != 0 ]]; then
  world_flags=()
  spawn "$OUT/recorder.log" "$BIN/swarm-recorder" --domain "$DOMAIN" --scenario "$OUT/scenario.yaml" --out "$OUT/rec"
  names+=("recorder=$LAST_PID")
fi
spawn "$OUT/coordinator.log" "$BIN/swarm-coordinator" --domain "$DOMAIN" --scenario "$OUT/scenario.yaml"
coord=$LAST_PID
names+=("coordinator=$coord")
spawn_agents "$OUT" "$DOMAIN" "$N"
names+=("${AGENT_NAMES[@]}")
agent1=$FIRST_AGENT
peers_flags $((RECORDER != 0 ? 2 : 1))  # the coordinator and the recorder
sleep 2
spawn "$OUT/simworld.log" "$BIN/swarm-simworld" --domain "$DOMAIN" --scenario "$OUT/scenario.yaml" \
  --latency-out "$OUT/latency.json" "${world_flags[@]}" "${PEERS[@]}"
world=$LAST_PID
names+=("simworld=$world")
sleep "$WARMUP_S"

snapshot "$OUT/before.txt" "${names[@]}"
t0=$(now_s)
case $PERF in
  record)
    perfs=()
    for kv in coordinator="$coord" agent1="$agent1" simworld="$world"; do
      perf record -q --call-graph dwarf,16384 -F 1000 -p "${kv#*=}" -o "$OUT/perf-${kv%%=*}.data" -- sleep "$WINDOW_S" \
        >"$OUT/perf-${kv%%=*}.log" 2>&1 &
      perfs+=($!)
    done
    wait "${perfs[@]}" || true
    ;;
  sched) perf sched record -q -o "$OUT/perf-sched.data" -- sleep "$WINDOW_S" >"$OUT/perf-sched.log" 2>&1 || true ;;
  none) sleep "$WINDOW_S" ;;
esac
t1=$(now_s)
snapshot "$OUT/after.txt" "${names[@]}"

wait_exit "$world" $((RUN_S + 30)) || { echo "tick_profile: simworld did not end in time" >&2; exit 1; }
finish_case
load1=$(loadavg)
busy1=$(cpu_busy)

ticks=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.0f", (b - a) * 100 }')
{
  echo "machine: $(lscpu | sed -n 's/^Model name:[[:space:]]*//p'), $(nproc) CPUs, $(uname -sr)"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)  N = $N, $PER_AGENT robot(s) per agent process, recorder $RECORDER, PERF $PERF, window $ticks ticks"
  echo "others' CPU before / after: $busy0 % / $busy1 %   load before → after: $load0 → $load1"
  echo "CYCLONEDDS_URI: $CYCLONEDDS_URI"
  echo "latency (simworld): $(jq -r '"p50 \(.p50/1000|floor) us, p99 \(.p99/1000|floor) us, missed \(.missed)"' "$OUT/latency.json")"
  echo
  echo "Per tick over the window, by thread (threads that did not run in it are left out)"
  echo "| process | thread | wake-ups (voluntary switches) | preempted (involuntary) | on CPU µs | runnable, waiting for a CPU µs |"
  echo "|---|---|---|---|---|---|"
  # Threads are matched by process name and tid; sums per process follow each group.
  awk -v k="$ticks" '
    NR == FNR { v[$1 " " $2] = $4; i[$1 " " $2] = $5; r[$1 " " $2] = $6; w[$1 " " $2] = $7; next }
    { key = $1 " " $2; dv = $4 - v[key]; di = $5 - i[key]; dr = $6 - r[key]; dw = $7 - w[key]
      if (dv + di == 0) next
      printf "| %s | %s | %.2f | %.2f | %.1f | %.1f |\n", $1, $3, dv / k, di / k, dr / k / 1000, dw / k / 1000
      sv[$1] += dv; si[$1] += di; sr[$1] += dr; sw[$1] += dw; if (!($1 in seen)) { seen[$1] = 1; order[++m] = $1 } }
    END { for (j = 1; j <= m; j++) { p = order[j]
            printf "| **%s (all)** | | **%.2f** | %.2f | %.1f | %.1f |\n", p, sv[p] / k, si[p] / k, sr[p] / k / 1000, sw[p] / k / 1000 } }
  ' "$OUT/before.txt" "$OUT/after.txt"
} | tee "$OUT/results.txt"

if [[ $PERF == record ]]; then
  for who in coordinator agent1 simworld; do
    perf report -i "$OUT/perf-$who.data" --no-children --stdio --sort dso,symbol --percent-limit 1.5 -g none \
      >"$OUT/perf-$who.txt" 2>/dev/null || true
  done
  echo "perf reports: $OUT/perf-{coordinator,agent1,simworld}.txt"
fi
if [[ $PERF == sched ]]; then
  perf sched latency -i "$OUT/perf-sched.data" --sort max >"$OUT/sched-latency.txt" 2>/dev/null || true
  echo "perf sched latency: $OUT/sched-latency.txt"
fi
