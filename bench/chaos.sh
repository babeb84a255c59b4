#!/usr/bin/env bash
# Chaos soak (docs/faults.md, "Chaos soak"; issue 9 item 7): a real-time run with a primary and
# a standby coordinator, every DDS packet dropped with probability LOSS_PERMILLE / 1000
# (Cyclone's Internal/Test/XmitLossiness), and one fault at a time on an agent or a
# coordinator: SIGSTOP for 0.1..MAX_FAULT_S then SIGCONT, or SIGKILL and a restart after
# 0.2..MAX_FAULT_S, then 1..3 s of peace. Afterwards bench/chaos_check.py reads the
# recorder's run.mcap and summary.json and checks that connectivity was never lost, that no
# robot moved on data older than the documented bounds and that every robot whose agent was
# stopped or killed stood still within the command timeout. Exit status: the check's.
#
# Usage: bench/chaos.sh [MINUTES] [OUT_DIR]          (default 10, a new /tmp/swarm-chaos.*)
# Environment: BUILD (default build), SCENARIO (default scenarios/experiment2.yaml, its
# duration replaced), DOMAIN (default 72), SEED (default 1; $RANDOM is seeded with it, so a
# run's fault schedule repeats), LOSS_PERMILLE (default 200), MAX_FAULT_S (default 1.5).
# Faults stop FAULT_TAIL_S (default 5) before the end so the run finishes healed.
# A killed process comes back as it was (a coordinator with its strength). DDS stays on
# loopback (lo, own discovery tag).
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/run_sampling.sh
source "$REPO/bench/run_sampling.sh"

MINUTES=${1:-10}
OUT=${2:-$(mktemp -d /tmp/swarm-chaos.XXXXXX)}
BIN=${BUILD:-$REPO/build}/bin
SCENARIO=${SCENARIO:-$REPO/scenarios/experiment2.yaml}
DOMAIN=${DOMAIN:-72}
SEED=${SEED:-1}
LOSS_PERMILLE=${LOSS_PERMILLE:-200}
MAX_FAULT_S=${MAX_FAULT_S:-1.5}
FAULT_TAIL_S=${FAULT_TAIL_S:-5}
STALE_AFTER_S=0.05    # swarm-agent --stale-after default
COMMAND_TIMEOUT_S=0.5 # swarm-simworld --command-timeout default
if ! [[ $MINUTES =~ ^[0-9]+([.][0-9]+)?$ && $SEED =~ ^[0-9]+$ && $LOSS_PERMILLE =~ ^[0-9]+$ ]]; then
  echo "chaos: MINUTES, SEED and LOSS_PERMILLE must be numbers" >&2
  exit 2
fi
for p in swarm-simworld swarm-coordinator swarm-agent swarm-recorder; do
  [[ -x $BIN/$p ]] || { echo "chaos: $BIN/$p missing (build first)" >&2; exit 2; }
done
command -v zstd >/dev/null || { echo "chaos: zstd missing (scripts/setup.sh installs it)" >&2; exit 2; }
mkdir -p "$OUT/logs"
pin_loopback "chaos-$$" "<Internal><Test><XmitLossiness>$LOSS_PERMILLE</XmitLossiness></Test></Internal>"
RANDOM=$SEED

RUN_S=$(awk -v m="$MINUTES" 'BEGIN{printf "%d", m * 60}')
stretch_scenario "$SCENARIO" "$RUN_S" "$OUT/scenario.yaml"
mapfile -t AGENT_IDS < <(python3 - "$OUT/scenario.yaml" <<'EOF'
import re, sys
# Robots of the shipped scenarios are one flow mapping a line; scripted ones have "motion:".
for line in open(sys.argv[1]):
    m = re.match(r"\s*-\s*\{id:\s*(\d+),", line)
    if m and "motion:" not in line:
        print(m.group(1))
EOF
)
((${#AGENT_IDS[@]})) || { echo "chaos: no controlled robot found in $SCENARIO" >&2; exit 2; }

declare -A PID=()   # label -> pid of the live process
ALL_PIDS=()
start() {  # start LABEL PROGRAM ARGS...: background, log appended to logs/LABEL.log
  local label=$1
  shift
  "$@" --domain "$DOMAIN" >>"$OUT/logs/$label.log" 2>&1 &
  PID[$label]=$!
  ALL_PIDS+=("$!")
}
cleanup() {
  local p
  for p in "${ALL_PIDS[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
  stop_tree "${ALL_PIDS[@]}"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

now_ns() { date +%s%N; }
rand_s() { awk -v lo="$1" -v hi="$2" -v r="$RANDOM" 'BEGIN{printf "%.3f", lo + (hi - lo) * r / 32767}'; }

declare -A STRENGTH=([coordinator]=100 [standby]=50)
start coordinator "$BIN/swarm-coordinator" --strength "${STRENGTH[coordinator]}"
start standby "$BIN/swarm-coordinator" --strength "${STRENGTH[standby]}"
for id in "${AGENT_IDS[@]}"; do start "agent-$id" "$BIN/swarm-agent" --id "$id"; done
start recorder "$BIN/swarm-recorder" --out "$OUT/run"
sleep 2
start simworld "$BIN/swarm-simworld" --scenario "$OUT/scenario.yaml"
WORLD=${PID[simworld]}
T_END=$(($(date +%s) + RUN_S - FAULT_TAIL_S))
echo "chaos: $MINUTES min, seed $SEED, loss $LOSS_PERMILLE permille, agents ${AGENT_IDS[*]}," \
  "coordinators at strength 100 and 50; output in $OUT"

echo "start_ns,end_ns,victim,action,detail" >"$OUT/faults.csv"
VICTIMS=(coordinator standby "${AGENT_IDS[@]/#/agent-}")
sleep 3
RC_ALL=0
while (($(date +%s) < T_END)) && kill -0 "$WORLD" 2>/dev/null; do
  victim=${VICTIMS[RANDOM % ${#VICTIMS[@]}]}
  pid=${PID[$victim]}
  if ! kill -0 "$pid" 2>/dev/null; then # a fault ends every time; nothing may die by itself
    echo "chaos: $victim (pid $pid) is not running: it ended by itself (logs/$victim.log)" >&2
    RC_ALL=1
    break
  fi
  if ((RANDOM % 2)); then
    d=$(rand_s 0.1 "$MAX_FAULT_S")
    t0=$(now_ns)
    kill -STOP "$pid"
    sleep "$d"
    t1=$(now_ns) # before the fault ends: a robot may move a tick after SIGCONT
    kill -CONT "$pid"
    echo "$t0,$t1,$victim,stop,${d}s" >>"$OUT/faults.csv"
  else
    d=$(rand_s 0.2 "$MAX_FAULT_S")
    t0=$(now_ns)
    kill -KILL "$pid"
    wait "$pid" 2>/dev/null || true
    sleep "$d"
    t1=$(now_ns)
    if [[ $victim == agent-* ]]; then
      start "$victim" "$BIN/swarm-agent" --id "${victim#agent-}"
      detail="restarted after ${d}s"
    else
      start "$victim" "$BIN/swarm-coordinator" --strength "${STRENGTH[$victim]}"
      detail="restarted after ${d}s"
    fi
    echo "$t0,$t1,$victim,kill,$detail" >>"$OUT/faults.csv"
  fi
  sleep "$(rand_s 1 3)"
done
echo "chaos: $(($(wc -l <"$OUT/faults.csv") - 1)) faults injected; waiting for the run's end"

# The world ends the run; the rest exit on its RunControl (bounded here).
WORLD_RC=0
wait "$WORLD" || WORLD_RC=$?
for label in "${!PID[@]}"; do
  [[ $label == simworld ]] && continue
  for _ in $(seq 300); do kill -0 "${PID[$label]}" 2>/dev/null || break; sleep 0.1; done
  rc=0
  if kill -0 "${PID[$label]}" 2>/dev/null; then
    echo "chaos: $label still running 30 s after the run ended" >&2
    RC_ALL=1
  else
    wait "${PID[$label]}" || rc=$?
    ((rc == 0)) || { echo "chaos: $label exited $rc (logs/$label.log)" >&2; RC_ALL=1; }
  fi
done
((WORLD_RC == 0)) || { echo "chaos: simworld exited $WORLD_RC" >&2; RC_ALL=1; }

CHECK_RC=0
python3 "$REPO/bench/chaos_check.py" --run "$OUT/run" --faults "$OUT/faults.csv" \
  --stale-after "$STALE_AFTER_S" --command-timeout "$COMMAND_TIMEOUT_S" || CHECK_RC=$?
((RC_ALL == 0 && CHECK_RC == 0))
