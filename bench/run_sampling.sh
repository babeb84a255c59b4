# Helpers shared by bench/soak.sh and bench/chaos.sh (sourced, not run): loopback pinning,
# a scenario stretched to a duration, RSS sampling of a process tree, stopping only our own
# processes.

# pin_loopback TAG [XML]: unless CYCLONEDDS_URI is set already, every DDS program started from
# here uses lo only, with discovery tag TAG (no other run on this machine meets it) and, if
# given, more configuration inside <Domain> (fault injection, buffer sizes).
pin_loopback() {
  [[ -n ${CYCLONEDDS_URI:-} ]] && return 0
  export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General><Discovery><Tag>$1</Tag></Discovery>${2:-}</Domain></CycloneDDS>"
}

# stretch_scenario SRC SECONDS DST: SRC with its `duration:` replaced by SECONDS.
stretch_scenario() {
  grep -q '^duration:' "$1" || { echo "$1: no top-level 'duration:' line to replace" >&2; return 2; }
  sed "s/^duration:.*/duration: $2/" "$1" >"$3"
}

# process_label PID: simworld, coordinator (coordinator-sN with --strength N), agent-K, recorder.
process_label() {
  local args name
  mapfile -d '' -t args <"/proc/$1/cmdline" 2>/dev/null || return 1
  ((${#args[@]})) || return 1
  name=$(basename "${args[0]}")
  name=${name#swarm-}
  local i
  for ((i = 1; i + 1 < ${#args[@]}; i++)); do
    case ${args[i]} in
      --id) name+="-${args[i + 1]}" ;;
      --strength) name+="-s${args[i + 1]}" ;;
    esac
  done
  echo "$name"
}

# descendants PID: every process below PID (children, their children, ...).
descendants() {
  local c
  for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do
    echo "$c"
    descendants "$c"
  done
}

# sample_rss ROOT_PID PERIOD_S CSV: while ROOT_PID lives, appends "t_s,process,pid,rss_kb" for
# every descendant every PERIOD_S seconds (t_s since the call).
sample_rss() {
  local root=$1 period=$2 csv=$3 start p rss label
  start=$(date +%s.%N)
  echo "t_s,process,pid,rss_kb" >"$csv"
  while kill -0 "$root" 2>/dev/null; do
    local now
    now=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN{printf "%.1f", a - b}')
    for p in $(descendants "$root"); do
      rss=$(awk '/^VmRSS:/{print $2}' "/proc/$p/status" 2>/dev/null) || continue
      [[ -n $rss ]] || continue
      label=$(process_label "$p") || continue
      echo "$now,$label,$p,$rss" >>"$csv"
    done
    sleep "$period"
  done
}

# stop_tree PID...: SIGTERM to each PID and its descendants, up to 5 s, then SIGKILL.
stop_tree() {
  local pids=() p
  for p in "$@"; do pids+=("$p" $(descendants "$p")); done
  ((${#pids[@]})) || return 0
  kill -TERM "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 50); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  kill -KILL "${pids[@]}" 2>/dev/null || true
  for p in "$@"; do wait "$p" 2>/dev/null || true; done
}
