#!/usr/bin/env bash
# The distributed runtime's benchmarks (docs/benchmarks.md, "Distributed runtime"):
#   1. control-loop latency in real time, N = 4 and 32: PoseFrame(k) written by simworld ->
#      simworld holds Command(K, k) of every robot (swarm-simworld --latency-out), p50/p99/max,
#      beside a plain DDS round trip measured during the same run (swarm_bench_ddsping,
#      100 Hz, own domain) and, right after it, ddsperf ping/pong (100 Hz, own domain,
#      listener and waitset);
#   2. lockstep throughput (ticks/s), N = 4, 16, 64, processes launched directly, and
#      `swarm run --lockstep` (with the recorder) at N = 4;
#   3. resident memory of one agent (VmRSS, VmHWM from /proc/PID/status) during the real-time
#      runs at N = 4 and 32;
#   4. every latency row as a ratio to ddsperf of the same run (issue 15): p50 / ddsperf p50 and
#      p99 / ddsperf p99, against the listener and the waitset pong. Real-time rows use the
#      ddsperf measured right after that case; lockstep rows the one measured at the start;
#   5. right after each real-time case, beside ddsperf: swarm_bench_ddsping with nothing else of
#      ours running, in waitset and (a build that has --mode) listener mode: our DDS layer's
#      round trip against Cyclone's own tool under the same conditions.
# Processes: simworld, coordinator, N agents; no recorder (except in `swarm run`). Every
# process is started here, bounded in time, and stopped on exit (trap EXIT).
#
# Usage: bench/runtime_bench.sh [-h|--help] [BUILD_DIR]   (default: build; programs in BUILD_DIR/bin)
# Environment: RT_SECONDS (real-time run length, default 20), DOMAIN_BASE (default 60; uses
# DOMAIN_BASE .. DOMAIN_BASE+9), OUT (work directory, default a new /tmp/swarm-runtime-bench.*),
# RT_SIZES (default "4 32"), LS_SIZES (default "4 16 64"; empty: skip that part), SWARM_RUN
# (default 1; 0 skips the `swarm run --lockstep` row), DDS_TAG (a Cyclone discovery tag, default
# none: keeps the run apart from other DDS users of the host), CYCLONE_EXTRA (Cyclone XML, e.g.
# '<CycloneDDS><Domain><Internal>...</Internal></Domain></CycloneDDS>', merged after the loopback
# file for every process of the run and for ddsperf alike; recorded in results.txt), LOOPBACK_XML
# (the loopback file; default deploy/cyclonedds-loopback.xml of this checkout: give another
# checkout's to measure its binaries with the configuration they shipped with), PER_AGENT (robots
# per agent process, default 1: `swarm-agent --id A-B`, as `swarm run --robots-per-agent`).
# Before each case it waits (up to QUIET_WAIT s, default 120) until other processes use < 15 %
# CPU, and records that figure. Needs jq; ddsperf (cyclonedds-tools) is optional (without it the
# ratio columns are "-"). All DDS traffic is pinned to loopback.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/bench_lib.sh
source "$REPO/bench/bench_lib.sh"
bench_args "${BASH_SOURCE[0]}" "${1:-}"  # BUILD, BIN
RT_SECONDS=${RT_SECONDS:-20}
DOMAIN_BASE=${DOMAIN_BASE:-60}
RT_SIZES=${RT_SIZES-"4 32"}
LS_SIZES=${LS_SIZES-"4 16 64"}
SWARM_RUN=${SWARM_RUN:-1}
SECURE=${SECURE:-}
[[ -z $SECURE || $SECURE == sign || $SECURE == encrypt ]] ||
  { echo "runtime_bench: SECURE must be sign or encrypt, not '$SECURE'" >&2; exit 2; }
per_agent_arg runtime_bench
OUT=${OUT:-$(mktemp -d /tmp/swarm-runtime-bench.XXXXXX)}
mkdir -p "$OUT"

for p in swarm-simworld swarm-coordinator swarm-agent swarm swarm_bench_ddsping; do
  [[ -x $BIN/$p ]] || { echo "runtime_bench: $BIN/$p missing (build first)" >&2; exit 2; }
done
command -v jq >/dev/null || { echo "runtime_bench: jq missing" >&2; exit 2; }

# ---- statistics ----------------------------------------------------------------------------
# Latency over the ticks after a warm-up (discovery of N agents) and before the last frame
# (which simworld publishes but does not wait for in real time). Prints count missed p50 p90 p99 max (ns).
window_stats() {  # window_stats LATENCY_JSON SKIP_TICKS
  jq -r --argjson w "$2" '
    def pct(p): length as $n | .[([((p * $n) | ceil) - 1, 0] | max)];
    .latency_ns[$w:-1] as $win
    | ([$win[] | select(. != null)] | sort) as $v
    | [($v | length), ([$win[] | select(. == null)] | length),
       ($v | pct(0.5)), ($v | pct(0.9)), ($v | pct(0.99)), ($v | last)] | @tsv' "$1"
}
us() { awk -v x="$1" 'BEGIN { printf "%.0f", x / 1000 }'; }
# ratio NS US: a latency in ns over a ddsperf figure in µs, as "12.3×" ("-" when either is missing).
ratio() {
  awk -v a="$1" -v b="$2" 'BEGIN { if (a ~ /^[0-9.]+$/ && b ~ /^[0-9.]+$/ && b > 0) printf "%.1f×", a / 1000 / b; else printf "-" }'
}
# ratio_cells P50_NS P99_NS L50 L99 W50 W99: the four ratio cells of one row (listener, waitset).
ratio_cells() {
  echo "$(ratio "$1" "$3") | $(ratio "$2" "$4") | $(ratio "$1" "$5") | $(ratio "$2" "$6")"
}

# RSS and CPU sampler: every 0.25 s, the peak VmRSS, the newest VmHWM (kB) and the newest
# user + system CPU time (clock ticks, /proc/PID/stat) of each given pid into FILE.
start_sampler() {  # start_sampler FILE name=pid...
  local file=$1
  shift
  (
    declare -A rss hwm cpu
    while :; do
      for kv in "$@"; do
        name=${kv%%=*}
        pid=${kv#*=}
        if [[ -r /proc/$pid/status ]]; then
          r=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
          h=$(awk '/^VmHWM:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
          [[ -n $r ]] && ((r > ${rss[$name]:-0})) && rss[$name]=$r
          [[ -n $h ]] && hwm[$name]=$h
          c=$(awk '{ sub(/^.*\) /, ""); print $12 + $13 }' "/proc/$pid/stat" 2>/dev/null || true)
          [[ -n $c ]] && cpu[$name]=$c
        fi
      done
      : >"$file.tmp"
      for kv in "$@"; do
        name=${kv%%=*}
        echo "$name ${rss[$name]:-0} ${hwm[$name]:-0} ${cpu[$name]:-0}" >>"$file.tmp"
      done
      mv "$file.tmp" "$file"
      sleep 0.25
    done
  ) &
  SAMPLER=$!
}

# ---- secured runs (SECURE) -----------------------------------------------------------------
SEC=()
make_keys() {  # make_keys DIR: with SECURE, a keystore DIR/keys for DIR/scenario.yaml
  [[ -n $SECURE ]] || return 0
  "$BIN/swarm" keys init "$1/keys" >"$1/keys.log" 2>&1
  "$BIN/swarm" keys issue "$1/keys" --scenario "$1/scenario.yaml" --data "$SECURE" \
    --robots-per-agent "$PER_AGENT" >>"$1/keys.log" 2>&1
  KEYS=$1/keys
}
sec() {  # sec NAME: SEC = the flags that make process NAME join secured (none when plain)
  SEC=()
  [[ -z $SECURE ]] || SEC=(--keys "$KEYS" --identity "$1")
}
# ready_after LOG T0 LIMIT: seconds from T0 until LOG shows simworld's "peers matched and ready"
ready_after() {
  local t=0
  until grep -q "peers matched and ready" "$1" 2>/dev/null; do
    ((t >= $3 * 20)) && { echo "-"; return; }
    sleep 0.05
    t=$((t + 1))
  done
  awk -v a="$2" -v b="$(now_s)" 'BEGIN { printf "%.2f", b - a }'
}
# cpu_s TICKS: CPU clock ticks as seconds
cpu_s() {
  awk -v c="$1" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.2f s", c / hz }'
}

# ---- the benchmark -------------------------------------------------------------------------
{
  echo "machine: $(lscpu | sed -n 's/^Model name:[[:space:]]*//p'), $(nproc) CPUs, $(uname -sr)"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)   load at start: $(loadavg)"
  echo "work directory: $OUT"
  echo "CYCLONEDDS_URI: $CYCLONEDDS_URI"
  echo "protection of the runtime's processes: ${SECURE:-plain (not secured)}"
  echo "robots per agent process: $PER_AGENT"
} | tee "$OUT/results.txt"

# The DDS floor at the start, before any of our processes run (the lockstep rows' baseline).
mkdir -p "$OUT/floor"
busy_s=$(wait_quiet)
read -r sp50 sp99 < <(ddsperf_baseline $((DOMAIN_BASE + 9)) 8 "$OUT/floor/ddsperf.log" listener) || true
read -r sw50 sw99 < <(ddsperf_baseline $((DOMAIN_BASE + 9)) 8 "$OUT/floor/ddsperf-waitset.log" waitset) || true
echo "ddsperf at the start (others' CPU $busy_s %, load $(loadavg)): round trip, listener p50 / p99 $sp50 / $sp99 µs, waitset $sw50 / $sw99 µs" |
  tee -a "$OUT/results.txt"

RT_ROWS=()
AFTER_ROWS=()
RSS_ROWS=()
CPU_ROWS=()
RATIO_ROWS=()
dom=$DOMAIN_BASE
for n in $RT_SIZES; do
  dir=$OUT/rt_$n
  mkdir -p "$dir"
  gen_scenario "$n" "$RT_SECONDS" "$dir/scenario.yaml"
  busy0=$(wait_quiet)
  load0=$(loadavg)
  # Consumers first, each with the scenario file, so they are ready before frame 0.
  make_keys "$dir"
  sec coordinator
  spawn "$dir/coordinator.log" "$BIN/swarm-coordinator" --domain "$dom" --scenario "$dir/scenario.yaml" "${SEC[@]}"
  coord=$LAST_PID
  spawn_agents "$dir" "$dom" "$n"
  first_agent=$FIRST_AGENT
  peers_flags 1  # the coordinator
  sleep $((2 + n / 16 / PER_AGENT))
  sec simworld
  t_world=$(now_s)
  spawn "$dir/simworld.log" "$BIN/swarm-simworld" --domain "$dom" --scenario "$dir/scenario.yaml" \
    --no-recorder --latency-out "$dir/latency.json" "${PEERS[@]}" "${SEC[@]}"
  world=$LAST_PID
  start_sampler "$dir/rss.txt" agent1="$first_agent" coordinator="$coord" simworld="$world"
  discovery=$(ready_after "$dir/simworld.log" "$t_world" 30)
  # The plain DDS round trip, during the same run, on its own domain, at the same 100 Hz.
  sleep 3
  ping_secs=$((RT_SECONDS - 6))
  ((ping_secs < 3)) && ping_secs=3
  spawn "$dir/pong.log" "$BIN/swarm_bench_ddsping" pong --domain $((dom + 1)) --duration $((ping_secs + 20))
  spawn "$dir/ping.log" "$BIN/swarm_bench_ddsping" ping --domain $((dom + 1)) --rate 100 \
    --duration "$ping_secs" --out "$dir/ddsping.json"
  if ! wait_exit "$world" $((RT_SECONDS + 30)); then
    echo "runtime_bench: simworld (N = $n) did not end in time" >&2
    exit 1
  fi
  ((WAIT_RC == 0)) || { echo "runtime_bench: simworld (N = $n) exited $WAIT_RC (see $dir/simworld.log)" >&2; exit 1; }
  finish_case
  stop_pids "$SAMPLER"
  SAMPLER=""
  load1=$(loadavg)
  busy1=$(cpu_busy)
  read -r cnt missed p50 p90 p99 max < <(window_stats "$dir/latency.json" 200) || true
  read -r dp50 dp99 dmax dcnt < <(jq -r '[.p50, .p99, .max, .count] | @tsv' "$dir/ddsping.json") || true
  read -r pp50 pp99 < <(ddsperf_baseline $((dom + 2)) 8 "$dir/ddsperf.log" listener) || true
  read -r pw50 pw99 < <(ddsperf_baseline $((dom + 2)) 8 "$dir/ddsperf-waitset.log" waitset) || true
  read -r aw50 aw99 < <(ddsping_after $((dom + 2)) 8 "$dir" waitset) || true
  read -r al50 al99 < <(ddsping_after $((dom + 2)) 8 "$dir" listener) || true
  AFTER_ROWS+=("| $n | $pp50 / $pp99 µs | $al50 / $al99 µs | $(ratio "${al50}000" "$pp50") | $pw50 / $pw99 µs | $aw50 / $aw99 µs | $(ratio "${aw50}000" "$pw50") |")
  world_all=$(jq -r '"\(.count) ticks, p50 \(.p50/1000|floor) us, p99 \(.p99/1000|floor) us, max \(.max/1000|floor) us, first complete tick \(.first_complete_tick), missed \(.missed)"' "$dir/latency.json")
  RT_ROWS+=("| $n | $(us "$p50") µs | $(us "$p90") µs | $(us "$p99") µs | $(us "$max") µs | $cnt ($missed missed) | $(us "$dp50") / $(us "$dp99") / $(us "$dmax") µs ($dcnt) | $pp50 / $pp99 µs | $pw50 / $pw99 µs | $busy0 % / $busy1 % | $load0 → $load1 |")
  RATIO_ROWS+=("| real time N = $n: loop | $(ratio_cells "$p50" "$p99" "$pp50" "$pp99" "$pw50" "$pw99") | $load0 → $load1 |")
  RATIO_ROWS+=("| real time N = $n: swarm_bench_ddsping (during the run) | $(ratio_cells "$dp50" "$dp99" "$pp50" "$pp99" "$pw50" "$pw99") | $load0 → $load1 |")
  read -r _ a_rss a_hwm a_cpu < <(grep '^agent1 ' "$dir/rss.txt") || true
  read -r _ c_rss c_hwm c_cpu < <(grep '^coordinator ' "$dir/rss.txt") || true
  read -r _ w_rss w_hwm w_cpu < <(grep '^simworld ' "$dir/rss.txt") || true
  CPU_ROWS+=("| $n | ${SECURE:-plain} | $(cpu_s "$a_cpu") | $(cpu_s "$c_cpu") | $(cpu_s "$w_cpu") | $discovery s | $(us "$p50") / $(us "$p99") µs |")
  RSS_ROWS+=("| $n | $(awk -v k="$a_rss" 'BEGIN{printf "%.1f", k/1024}') MB | $(awk -v k="$a_hwm" 'BEGIN{printf "%.1f", k/1024}') MB | $(awk -v k="$c_hwm" 'BEGIN{printf "%.1f", k/1024}') MB | $(awk -v k="$w_hwm" 'BEGIN{printf "%.1f", k/1024}') MB |")
  echo "real time N = $n: whole run (simworld's own line): $world_all" | tee -a "$OUT/results.txt"
  dom=$((dom + 3))
done

LS_ROWS=()
ls_dom=$((DOMAIN_BASE + 6))
for n in $LS_SIZES; do
  dir=$OUT/ls_$n
  mkdir -p "$dir"
  # Long enough for > 3 s of wall time at the rates seen here.
  if ((n <= 4)); then dur=120; elif ((n <= 16)); then dur=30; else dur=15; fi
  gen_scenario "$n" "$dur" "$dir/scenario.yaml"
  busy0=$(wait_quiet)
  load0=$(loadavg)
  t0=$(now_s)
  make_keys "$dir"
  sec coordinator
  spawn "$dir/coordinator.log" "$BIN/swarm-coordinator" --domain "$ls_dom" --scenario "$dir/scenario.yaml" --lockstep "${SEC[@]}"
  spawn_agents "$dir" "$ls_dom" "$n" --lockstep
  peers_flags 1
  sec simworld
  spawn "$dir/simworld.log" "$BIN/swarm-simworld" --domain "$ls_dom" --scenario "$dir/scenario.yaml" --lockstep \
    --no-recorder --wait-peers 60 --latency-out "$dir/latency.json" "${PEERS[@]}" "${SEC[@]}"
  world=$LAST_PID
  if ! wait_exit "$world" $((dur * 3 + 90)); then
    echo "runtime_bench: lockstep simworld (N = $n) did not end in time" >&2
    exit 1
  fi
  t1=$(now_s)
  ((WAIT_RC == 0)) || { echo "runtime_bench: lockstep simworld (N = $n) exited $WAIT_RC (see $dir/simworld.log)" >&2; exit 1; }
  finish_case
  load1=$(loadavg)
  busy1=$(cpu_busy)
  read -r ticks loop_s lp50 lp99 < <(jq -r '[.ticks_published, .loop_wall_s, .p50, .p99] | @tsv' "$dir/latency.json") || true
  rate=$(awk -v t="$ticks" -v s="$loop_s" 'BEGIN { printf "%.0f", t / s }')
  whole=$(awk -v t="$ticks" -v a="$t0" -v b="$t1" 'BEGIN { printf "%.0f", t / (b - a) }')
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  RATIO_ROWS+=("| lockstep N = $n: loop (floor: ddsperf at the start) | $(ratio_cells "$lp50" "$lp99" "$sp50" "$sp99" "$sw50" "$sw99") | $load0 → $load1 |")
  LS_ROWS+=("| $n | $ticks | $(printf '%.2f' "$loop_s") s | **$rate** | $wall s | $whole | $(us "$lp50") / $(us "$lp99") µs | $busy0 % / $busy1 % | $load0 → $load1 |")
  ls_dom=$((ls_dom + 1))
done

# swarm run --lockstep (all processes including the recorder, as a user runs it), N = 4.
SR_ROW="swarm run --lockstep: skipped (SWARM_RUN=0)"
if [[ $SWARM_RUN != 0 ]]; then
  dir=$OUT/swarm_run_4
  mkdir -p "$dir"
  gen_scenario 4 120 "$dir/scenario.yaml"
  sr_busy=$(wait_quiet)
  t0=$(now_s)
  make_keys "$dir"
  sr_keys=()
  [[ -z $SECURE ]] || sr_keys=(--keys "$KEYS")
  spawn "$dir/swarm-run.log" "$BIN/swarm" run "$dir/scenario.yaml" --lockstep --out "$dir/out" --domain "$ls_dom" --timeout 120 "${sr_keys[@]}"
  sr=$LAST_PID
  wait_exit "$sr" 150 || { echo "runtime_bench: swarm run did not end" >&2; exit 1; }
  t1=$(now_s)
  PIDS=()
  SR_ROW="swarm run --lockstep, N = 4, 12001 ticks (recorder writing log.csv): $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f s wall, %.0f ticks/s", b - a, 12001 / (b - a) }') (exit $WAIT_RC; others' CPU before: $sr_busy %)"
fi

{
  echo
  echo "Control-loop latency, real time (100 Hz, $RT_SECONDS s, ticks after the first 2 s; no recorder)"
  echo "| N | p50 | p90 | p99 | max | ticks | DDS round trip, same run: p50 / p99 / max (count) | ddsperf listener round trip after the run: 2 × median per-s p50 / 2 × worst per-s p99 | ddsperf waitset, same | others' CPU before / after | load (1/5/15 min) before → after |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${RT_ROWS[@]}"
  echo
  echo "Right after each real-time run, nothing else of ours running: ddsperf and swarm_bench_ddsping (our DDS layer), 8 s each at 100 Hz, p50 / p99"
  echo "| N (run before) | ddsperf listener | ddsping listener | ddsping / ddsperf listener p50 | ddsperf waitset | ddsping waitset | ddsping / ddsperf waitset p50 |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${AFTER_ROWS[@]}"
  echo
  echo "Lockstep throughput (processes directly, no recorder)"
  echo "| N | ticks | tick loop | ticks/s (loop) | wall incl. start-up | ticks/s (wall) | latency p50 / p99 | others' CPU before / after | load before → after |"
  echo "|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${LS_ROWS[@]}"
  echo
  echo "$SR_ROW"
  echo
  echo "Resident memory during the real-time runs (peak VmRSS sampled every 0.25 s; VmHWM)"
  echo "| N | agent VmRSS | agent VmHWM | coordinator VmHWM | simworld VmHWM |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${RSS_ROWS[@]}"
  echo
  echo "CPU time (user + system) of each process over its whole life in the real-time run ($RT_SECONDS s of ticks; agents start 2 + N/16 s before simworld), discovery (simworld start -> 'peers matched and ready'); protection: ${SECURE:-plain}"
  echo "| N | protection | agent 1 | coordinator | simworld | discovery | loop p50 / p99 |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${CPU_ROWS[@]}"
  echo
  echo "Latency as a ratio to ddsperf's round trip in the same run (2 × its printed median per-s p50, 2 × its worst per-s p99: ddsperf prints half the round trip)"
  echo "| row | p50 / ddsperf listener p50 | p99 / listener p99 | p50 / ddsperf waitset p50 | p99 / waitset p99 | load before → after |"
  echo "|---|---|---|---|---|---|"
  printf '%s\n' "${RATIO_ROWS[@]}"
  echo "ddsperf round trip at the start: listener $sp50 / $sp99 µs, waitset $sw50 / $sw99 µs (p50 / p99)"
  echo
  echo "load at end: $(loadavg)"
} | tee -a "$OUT/results.txt"
