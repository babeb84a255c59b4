#!/usr/bin/env bash
# Memory soak (docs/benchmarks.md, "Memory soak"; issue 9 item 6): one real-time `swarm run`
# of a scenario stretched to MINUTES, every process's VmRSS sampled from /proc every
# SAMPLE_S seconds into DIR/rss.csv. After the warm-up, per process, in kB/min:
#   growth  (peak RSS of the second half - peak RSS of the first half) / half the time: what a
#           leak shows and a bounded sawtooth does not (bench/rss_growth.py);
#   slope   the least-squares slope, for reference (a sawtooth tilts it either way).
# Cyclone's receive buffers are rings (Sizing/ReceiveBufferSize, 1 MiB by default) filled front
# to back and recycled when full, so with the defaults a process's RSS climbs by what it
# receives (agents ~60-90 kB/min at experiment 2) for 10-20 minutes before the first ring is
# recycled: longer than a 30-minute soak can tell from a leak. The soak therefore runs with
# 256 KiB rings unless CYCLONE_XML says otherwise (CYCLONE_XML= keeps Cyclone's defaults).
# Exits 1 if any growth exceeds THRESHOLD_KB_MIN or the run failed, 2 on bad use.
#
# Usage: bench/soak.sh [MINUTES] [OUT_DIR]          (default 30, a new /tmp/swarm-soak.*)
# Environment:
#   BUILD             build directory (default build; programs in BUILD/bin)
#   SCENARIO          scenario file (default scenarios/experiment2.yaml); its duration is
#                     replaced by MINUTES
#   DOMAIN            DDS domain id (default 71)
#   SAMPLE_S          sampling period, s (default 10)
#   WARMUP_MIN        minutes left out (default: 10, or a third of a shorter run; with 256 KiB
#                     rings the coordinator's RSS settled after ~9.5 min)
#   THRESHOLD_KB_MIN  largest growth accepted, kB/min (default 16: 160 kB between the half peaks
#                     of a 30-minute soak, a few page-sized steps of malloc; a leak of one
#                     16-byte node a tick is 96 kB/min at 100 Hz, so one is caught)
#   SWARM_RUN_ARGS    extra arguments for `swarm run` (e.g. --lockstep)
#   CYCLONE_XML       extra Cyclone configuration inside <Domain> (default
#                     '<Sizing><ReceiveBufferSize>256KiB</ReceiveBufferSize></Sizing>', above)
# DDS stays on loopback: CYCLONEDDS_URI, when unset, pins lo with a discovery tag of its own.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=bench/run_sampling.sh
source "$REPO/bench/run_sampling.sh"

MINUTES=${1:-30}
OUT=${2:-$(mktemp -d /tmp/swarm-soak.XXXXXX)}
BIN=${BUILD:-$REPO/build}/bin
SCENARIO=${SCENARIO:-$REPO/scenarios/experiment2.yaml}
DOMAIN=${DOMAIN:-71}
SAMPLE_S=${SAMPLE_S:-10}
THRESHOLD_KB_MIN=${THRESHOLD_KB_MIN:-16}
CYCLONE_XML=${CYCLONE_XML-<Sizing><ReceiveBufferSize>256KiB</ReceiveBufferSize></Sizing>}
if ! [[ $MINUTES =~ ^[0-9]+([.][0-9]+)?$ ]] || awk -v m="$MINUTES" 'BEGIN{exit !(m < 1)}'; then
  echo "soak: MINUTES must be a number >= 1 (got '$MINUTES')" >&2
  exit 2
fi
WARMUP_MIN=${WARMUP_MIN:-$(awk -v m="$MINUTES" 'BEGIN{print (m / 3 < 10) ? m / 3 : 10}')}
[[ -x $BIN/swarm ]] || { echo "soak: $BIN/swarm missing (build first)" >&2; exit 2; }
mkdir -p "$OUT"
pin_loopback "soak-$$" "$CYCLONE_XML"

SECONDS_RUN=$(awk -v m="$MINUTES" 'BEGIN{printf "%d", m * 60}')
stretch_scenario "$SCENARIO" "$SECONDS_RUN" "$OUT/scenario.yaml"

echo "soak: $MINUTES min real-time run of $(basename "$SCENARIO") on domain $DOMAIN, RSS every" \
  "${SAMPLE_S}s into $OUT/rss.csv (warm-up $WARMUP_MIN min, threshold $THRESHOLD_KB_MIN kB/min," \
  "Cyclone extra: ${CYCLONE_XML:-none})"
# shellcheck disable=SC2086  # SWARM_RUN_ARGS is a word list
"$BIN/swarm" run "$OUT/scenario.yaml" --out "$OUT/run" --domain "$DOMAIN" ${SWARM_RUN_ARGS:-} \
  >"$OUT/swarm-run.log" 2>&1 &
RUN_PID=$!
trap 'stop_tree "$RUN_PID"' EXIT
trap 'exit 130' INT TERM

sample_rss "$RUN_PID" "$SAMPLE_S" "$OUT/rss.csv"
RUN_RC=0
wait "$RUN_PID" || RUN_RC=$?
trap - EXIT
echo "soak: swarm run exited $RUN_RC (log $OUT/swarm-run.log)"

SLOPE_RC=0
python3 "$REPO/bench/rss_growth.py" "$OUT/rss.csv" "$WARMUP_MIN" "$THRESHOLD_KB_MIN" || SLOPE_RC=$?
if ((RUN_RC != 0)); then
  echo "soak: the run itself failed (exit $RUN_RC)" >&2
  exit 1
fi
exit "$SLOPE_RC"
