# shellcheck shell=bash
# Shared by the runtime benchmarks (bench/runtime_bench.sh, bench/tick_profile.sh); sourced, not
# run. Needs REPO (the repository root). Sets CYCLONEDDS_URI (loopback only, plus DDS_TAG and
# CYCLONE_EXTRA) and gives the process bookkeeping: spawn, stop_pids, cleanup (trap EXIT),
# wait_exit, loadavg, cpu_busy, wait_quiet, now_s, gen_scenario (needs BIN), bench_args, the
# agents of a run (per_agent_arg, spawn_agents, peers_flags: PER_AGENT robots a process), and
# the DDS floor: ddsperf_baseline (Cyclone's ddsperf) and ddsping_after (our DDS layer).

# bench_args SCRIPT ARG: for -h/--help prints SCRIPT's header comment (up to `set -euo`) and
# exits 0; for another option says so and exits 2; else sets BUILD (ARG, default REPO/build) and
# BIN (BUILD/bin).
bench_args() {
  local name
  name=$(basename "$1" .sh)
  if [[ $2 == -h || $2 == --help ]]; then
    sed -n '2,/^set -euo/p' "$1" | sed '$d; s/^# \{0,1\}//'
    exit 0
  fi
  if [[ $2 == -* ]]; then
    echo "$name: unknown option $2 (usage: bench/$name.sh [-h|--help] [BUILD_DIR])" >&2
    exit 2
  fi
  BUILD=${2:-$REPO/build}
  BIN=$BUILD/bin
}

# Loopback only, for our processes and for ddsperf alike. Cyclone merges a comma-separated list
# of files and XML fragments in order, so the extras refine the loopback file (and cannot unpin lo
# unless they name an interface themselves). LOOPBACK_XML replaces the loopback file (e.g. another
# checkout's, to measure its binaries with the configuration they shipped with).
LOOPBACK_XML=${LOOPBACK_XML:-$REPO/deploy/cyclonedds-loopback.xml}
grep -q '<NetworkInterface name="lo"' "$LOOPBACK_XML" || {
  echo "bench: $LOOPBACK_XML does not pin the lo interface" >&2
  exit 2
}
CYCLONEDDS_URI="file://$LOOPBACK_XML"
if [[ -n ${DDS_TAG:-} ]]; then
  CYCLONEDDS_URI+=",<CycloneDDS><Domain id=\"any\"><Discovery><Tag>$DDS_TAG</Tag></Discovery></Domain></CycloneDDS>"
fi
if [[ -n ${CYCLONE_EXTRA:-} ]]; then
  if [[ $CYCLONE_EXTRA == *Interface* || $CYCLONE_EXTRA == *Peer* ]]; then
    echo "bench: CYCLONE_EXTRA may not set interfaces or peers (the run stays on lo)" >&2
    exit 2
  fi
  CYCLONEDDS_URI+=",$CYCLONE_EXTRA"
fi
export CYCLONEDDS_URI

# ---- process bookkeeping -------------------------------------------------------------------
PIDS=()
SAMPLER=""
LAST_PID=""
spawn() {  # spawn LOG cmd...: background, remembered for cleanup; pid in LAST_PID
  local log=$1
  shift
  "$@" >"$log" 2>&1 &
  LAST_PID=$!
  PIDS+=("$LAST_PID")
}
stop_pids() {  # TERM, up to 3 s, then KILL; only our own pids
  local p alive
  for p in "$@"; do kill -TERM "$p" 2>/dev/null || true; done
  for _ in $(seq 30); do
    alive=0
    for p in "$@"; do kill -0 "$p" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for p in "$@"; do kill -KILL "$p" 2>/dev/null || true; done
  for p in "$@"; do wait "$p" 2>/dev/null || true; done
}
cleanup() {
  if [[ -n $SAMPLER ]]; then stop_pids "$SAMPLER"; fi
  ((${#PIDS[@]})) && stop_pids "${PIDS[@]}"
  PIDS=()
}
trap cleanup EXIT
trap 'exit 130' INT TERM

wait_exit() {  # wait_exit PID SECONDS: 0 if it ended in time (status in WAIT_RC)
  local pid=$1 limit=$2 t=0
  while kill -0 "$pid" 2>/dev/null; do
    if ((t >= limit * 10)); then return 1; fi
    sleep 0.1
    t=$((t + 1))
  done
  WAIT_RC=0
  wait "$pid" || WAIT_RC=$?
  return 0
}
finish_case() {  # after the world ended: others get 5 s to see RunControl, then are stopped
  local p
  for p in "${PIDS[@]}"; do wait_exit "$p" 5 || true; done
  stop_pids "${PIDS[@]}"
  PIDS=()
}
loadavg() { cut -d' ' -f1-3 /proc/loadavg; }
# Per cent of both CPUs busy over one second (our own processes have ended when this is called,
# so it is what others use). The load average lags by minutes and counts our own threads.
cpu_busy() {
  local a b
  a=$(awk '/^cpu / { print $2 + $3 + $4 + $7 + $8, $5 + $6 }' /proc/stat)
  sleep 1
  b=$(awk '/^cpu / { print $2 + $3 + $4 + $7 + $8, $5 + $6 }' /proc/stat)
  awk -v a="$a" -v b="$b" 'BEGIN { split(a, x, " "); split(b, y, " "); u = y[1] - x[1]; i = y[2] - x[2];
    printf "%.0f", ((u + i) > 0 ? 100 * u / (u + i) : 0) }'
}
# Waits (up to QUIET_WAIT s, default 120) until others use < 15 % CPU; prints the last figure.
wait_quiet() {
  local t=0 busy
  busy=$(cpu_busy)
  while ((busy >= 15 && t < ${QUIET_WAIT:-120})); do
    busy=$(cpu_busy)
    t=$((t + 1))
  done
  echo "$busy"
}
now_s() { date +%s.%N; }

# per_agent_arg NAME: checks PER_AGENT (robots per agent process, default 1) for script NAME.
per_agent_arg() {
  PER_AGENT=${PER_AGENT:-1}
  [[ $PER_AGENT =~ ^[1-9][0-9]*$ ]] || { echo "$1: PER_AGENT must be a count >= 1, not '$PER_AGENT'" >&2; exit 2; }
}
# spawn_agents DIR DOMAIN N [FLAG...]: the agents of robots 1..N of DIR/scenario.yaml, PER_AGENT
# robots a process (`swarm-agent --id A-B`, as `swarm run --robots-per-agent`), each logging to
# DIR/agent-A.log (A its first robot) and with the flags of `sec agent-IDS` (agent-3,
# agent-1-16: the identity `swarm keys issue --robots-per-agent` names) when the script defines
# sec. Sets FIRST_AGENT (the first one's pid), AGENT_PROCS (their count) and
# AGENT_NAMES (agentA=PID each).
spawn_agents() {
  local dir=$1 dom=$2 n=$3 first last ids
  shift 3
  FIRST_AGENT=""
  AGENT_PROCS=0
  AGENT_NAMES=()
  for ((first = 1; first <= n; first += PER_AGENT)); do
    last=$((first + PER_AGENT - 1))
    ((last > n)) && last=$n
    ids=$first
    ((last > first)) && ids=$first-$last
    SEC=()
    declare -F sec >/dev/null && sec "agent-$ids"
    spawn "$dir/agent-$first.log" "$BIN/swarm-agent" --domain "$dom" --scenario "$dir/scenario.yaml" --id "$ids" "$@" "${SEC[@]}"
    [[ -z $FIRST_AGENT ]] && FIRST_AGENT=$LAST_PID
    AGENT_PROCS=$((AGENT_PROCS + 1))
    AGENT_NAMES+=("agent$first=$LAST_PID")
  done
}
# peers_flags OTHERS: PEERS = the simworld flags for how many pose readers to wait for: OTHERS
# (the coordinator, the recorder) plus the agent processes of the last spawn_agents; none when
# each robot has its own (simworld's default counts one per robot).
peers_flags() {
  PEERS=()
  ((PER_AGENT == 1)) || PEERS=(--peers $(($1 + AGENT_PROCS)))
}

# ---- scenarios -----------------------------------------------------------------------------
# N single integrators on a square grid, 0.9 m apart (connected: rho2 = 2.3 m, and > r apart),
# goals: the same grid 1.2x larger and turned by 0.3 rad about its centroid. Experiment 4's
# gains. `swarm scenario` writes it: anyone can make the same file.
gen_scenario() {  # gen_scenario N DURATION FILE
  "$BIN/swarm" scenario grid "$1" --spacing 0.9 --goals scaled --duration "$2" -o "$3"
}

# ---- the DDS floor --------------------------------------------------------------------------
# ddsperf_baseline DOMAIN SECONDS LOG [waitset|listener]: ddsperf ping/pong at 100 Hz; prints the
# round trip in µs: twice the median of its per-second p50 and twice the worst per-second p99.
# Twice, because ddsperf prints half the round trip: its ping records (now - the ping's source
# timestamp) / 2 (update_roundtrip in src/tools/ddsperf/ddsperf.c of Cyclone DDS 0.10.2), a
# one-way estimate, while every figure of ours is a whole round trip (docs/benchmarks.md,
# "Issue 15, part 3").
ddsperf_baseline() {
  local dom=$1 secs=$2 log=$3 how=${4:-listener} pong
  if ! command -v ddsperf >/dev/null; then
    echo "- -"
    return
  fi
  spawn "$log.pong" timeout -k 2 $((secs + 15)) ddsperf -i "$dom" pong "$how"
  pong=$LAST_PID
  timeout -k 2 $((secs + 15)) ddsperf -i "$dom" -D "$secs" ping 100Hz "$how" >"$log" 2>&1 || true
  stop_pids "$pong"
  PIDS=()
  # Lines: "... size 12 mean 130.8us min 97.0us 50% 125.3us 90% 152.0us 99% 273.8us max ... cnt 89"
  local med worst
  med=$(awk '/ 50% / { for (i = 1; i < NF; i++) if ($i == "50%") print $(i + 1) + 0 }' "$log" | sort -n |
    awk '{ v[NR] = $1 } END { if (NR) printf "%.0f", 2 * v[int((NR + 1) / 2)]; else printf "-" }')
  worst=$(awk '/ 99% / { for (i = 1; i < NF; i++) if ($i == "99%" && $(i + 1) + 0 > w) w = $(i + 1) + 0 }
               END { if (w) printf "%.0f", 2 * w; else printf "-" }' "$log")
  echo "$med $worst"
}

# ddsping_after DOMAIN SECONDS DIR MODE [QOS]: swarm_bench_ddsping ping/pong at 100 Hz with nothing
# else of ours running (right after ddsperf, as its twin: our DDS layer against Cyclone's own
# tool); MODE waitset or listener ("-" when this build's swarm_bench_ddsping has no --mode); QOS
# one of its --qos names (default: command, the flag left out). Prints p50 p99 in µs. Needs BIN.
ddsping_after() {
  local dom=$1 secs=$2 dir=$3 mode=$4 qos=${5:-} pong how=() name=$4
  if grep -qa -- '--mode waitset|listener' "$BIN/swarm_bench_ddsping"; then
    how=(--mode "$mode")
  elif [[ $mode != waitset ]]; then
    echo "- -"
    return
  fi
  if [[ -n $qos ]]; then
    how+=(--qos "$qos")
    name+=-$qos
  fi
  spawn "$dir/pong-after-$name.log" "$BIN/swarm_bench_ddsping" pong --domain "$dom" --duration $((secs + 20)) "${how[@]}"
  pong=$LAST_PID
  "$BIN/swarm_bench_ddsping" ping --domain "$dom" --rate 100 --duration "$secs" "${how[@]}" \
    --out "$dir/ddsping-after-$name.json" >"$dir/ping-after-$name.log" 2>&1 || true
  stop_pids "$pong"
  PIDS=()
  jq -r '"\(.p50 / 1000 | round) \(.p99 / 1000 | round)"' "$dir/ddsping-after-$name.json" 2>/dev/null || echo "- -"
}
