#!/usr/bin/env bash
# The VRPN bridge against the real vrpn_server (github.com/vrpn/vrpn), not the project's
# scripted one (tests/mocap/test_vrpn_server.hpp):
#   scripts/vrpn-real-check.sh VRPN_SOURCE_DIR
# Builds vrpn_server from VRPN_SOURCE_DIR into a temporary directory (cmake; VRPN_BUILD_DIR=DIR
# builds there instead and keeps it, for a faster second run), then runs, each bounded in time:
#  a. vrpn_server with two vrpn_Tracker_NULL sensors (pose fixed: origin, identity) and two
#     vrpn_Tracker_Spin trackers (about +z and -z at 0.25 Hz): poses on swarm/pose as the
#     config maps them, read back by swarm-recorder (log.csv); then the server is stopped (went
#     away, bodies stale, refused);
#  b. in the same config a tracker name the server does not have, and a sensor number its
#     tracker does not have: a warning naming each;
#  c. a TCP server that answers with an HTTP error: "not a VRPN server (bad magic)", a warning;
#  d. a TCP server that accepts and never answers: the attempt ends after handshake_timeout, a
#     warning, and it is retried with the backoff.
# Prints every check and the log lines it matched; exits 0 if all pass, 1 if one fails, 2 on
# bad usage or a failed build. Everything listens on 127.0.0.1; DDS is pinned to lo with the
# discovery tag SWARM_DDS_TAG (default vrpn-real-check-PID) on domain SWARM_VRPN_DOMAIN (default
# 228). The binaries come from SWARM_BIN_DIR (default build/bin). Needs cmake, a C++ compiler
# and python3 (the two fake servers). KEEP=1 keeps the temporary directory.
set -euo pipefail

if (($# != 1)) || [[ ! -f $1/vrpn_Connection.C ]]; then
  echo "usage: $0 VRPN_SOURCE_DIR (a vrpn source tree: vrpn_Connection.C at its top)" >&2
  exit 2
fi
src=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=${SWARM_BIN_DIR:-$repo/build/bin}
for b in swarm-mocap swarm-recorder; do
  [[ -x $bin/$b ]] || { echo "$0: $bin/$b missing (build it, or set SWARM_BIN_DIR)" >&2; exit 2; }
done
command -v python3 >/dev/null || { echo "$0: python3 is needed for the fake servers" >&2; exit 2; }

work=$(mktemp -d /tmp/vrpn-real-check.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if [[ ${KEEP:-0} == 1 ]]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface \
name=\"lo\" multicast=\"true\"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General><Discovery><Tag>${SWARM_DDS_TAG:-vrpn-real-check-$$}\
</Tag></Discovery></Domain></CycloneDDS>"
domain=${SWARM_VRPN_DOMAIN:-228}

# --- vrpn_server -----------------------------------------------------------------------------
build=${VRPN_BUILD_DIR:-$work/vrpn-build}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache
                                          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
echo "building vrpn_server from $src in $build"
# Servers only, no optional device libraries (the trackers used here need none).
if ! { cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
         -DVRPN_BUILD_CLIENTS=OFF -DVRPN_BUILD_SERVERS=ON -DVRPN_USE_HID=OFF \
         -DVRPN_USE_LOCAL_HIDAPI=OFF -DVRPN_USE_LIBUSB_1_0=OFF -DVRPN_USE_JSONNET=OFF \
         -DVRPN_BUILD_PYTHON=OFF -DVRPN_BUILD_PYTHON_HANDCODED_2X=OFF \
         -DVRPN_BUILD_PYTHON_HANDCODED_3X=OFF -DVRPN_BUILD_JAVA=OFF &&
       cmake --build "$build" -j"${SWARM_JOBS:-2}" --target vrpn_server; } >"$work/vrpn-build.log" 2>&1; then
  tail -30 "$work/vrpn-build.log" >&2
  echo "$0: building vrpn_server failed (log above)" >&2
  exit 2
fi
server=$build/server_src/vrpn_server
commit=${VRPN_COMMIT:-$(git -C "$src" rev-parse HEAD 2>/dev/null || echo "unknown (set VRPN_COMMIT)")}
echo "vrpn commit: $commit"

# --- helpers ---------------------------------------------------------------------------------
failures=0
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
# check NAME FILE TEXT...: each TEXT occurs (fixed string) in FILE; prints the first line of each.
check() {
  local name=$1 file=$2 ok=1 line
  shift 2
  for text in "$@"; do
    if line=$(grep -F -m1 -- "$text" "$file"); then echo "    $line"; else
      echo "    missing: $text"
      ok=0
    fi
  done
  if ((ok)); then pass "$name"; else fail "$name"; fi
}
# absent NAME FILE TEXT: TEXT does not occur in FILE.
absent() {
  if grep -F -q -- "$3" "$2"; then
    echo "    unexpected: $(grep -F -m1 -- "$3" "$2")"
    fail "$1"
  else pass "$1"; fi
}
# show_if_failed SINCE FILE...: the tail of each FILE when a check failed since SINCE failures.
show_if_failed() {
  local since=$1
  shift
  ((failures == since)) && return 0
  for f in "$@"; do
    echo "    --- last lines of $(basename "$f"):"
    tail -25 "$f" | sed 's/^/    | /'
  done
}
free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}
# wait_listening PORT: up to 10 s for a TCP listener on PORT (/proc/net/tcp: state 0A).
wait_listening() {
  local hex
  hex=$(printf ':%04X' "$1")
  for _ in $(seq 100); do
    awk -v p="$hex" '$4 == "0A" && substr($2, length($2) - 4) == p {f = 1} END {exit !f}' \
      /proc/net/tcp && return 0
    sleep 0.1
  done
  echo "$0: nothing listens on port $1 after 10 s" >&2
  return 1
}
# start_vrpn PORT LOG: vrpn_server on 127.0.0.1:PORT with $work/vrpn.cfg; sets vrpn_pid.
start_vrpn() {
  "$server" -f "$work/vrpn.cfg" -NIC 127.0.0.1 -millisleep 1 "$1" >>"$2" 2>&1 &
  vrpn_pid=$!
  pids+=("$vrpn_pid")
  wait_listening "$1"
}
# SIGTERM: background jobs of a non-interactive shell ignore SIGINT.
stop() { kill -TERM "$1" 2>/dev/null || true; wait "$1" 2>/dev/null || true; }
# A TCP server on 127.0.0.1 that is not VRPN: "reply" answers each client with an HTTP error,
# "silent" accepts and never answers; one line per accepted client in its log.
fake_server() {
  python3 -u - "$1" "$2" <<'EOF' >>"$3" 2>&1 &
import datetime, socket, sys
mode, port = sys.argv[1], int(sys.argv[2])
s = socket.socket()
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind(("127.0.0.1", port))
s.listen(8)
held = []
while True:
    c, _ = s.accept()
    held.append(c)
    print("accepted client", len(held), "at", datetime.datetime.now().strftime("%H:%M:%S.%f")[:-3])
    if mode == "reply":
        c.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")
EOF
  pids+=($!)
  wait_listening "$2"
}
# bridge CONFIG SECONDS LOG [ARGS...]: swarm-mocap for SECONDS, then SIGTERM (its normal end).
bridge() {
  local config=$1 seconds=$2 log=$3
  shift 3
  timeout -s TERM -k 5 "$seconds" "$bin/swarm-mocap" --config "$config" --domain "$domain" \
    --log-level debug "$@" >"$log" 2>&1 || true
}

# --- a, b: poses from the real server, a tracker it does not have ----------------------------
port=$(free_port)
label=127.0.0.1:$port
cat >"$work/vrpn.cfg" <<EOF
vrpn_Tracker_NULL	Tracker0	2	100.0
vrpn_Tracker_Spin	Spin0	1	100.0	0.0 0.0 1.0	0.25
vrpn_Tracker_Spin	Spin1	1	100.0	0.0 0.0 -1.0	0.25
EOF
# Sensor 0 of Tracker0 is left out on purpose (its reports must be dropped, not published),
# sensor 5 is one the NULL tracker does not have.
cat >"$work/mocap.yaml" <<EOF
trackers:
  - address: "Tracker0@$label"
    bodies: [{sensor: 1, robot: 2}, {sensor: 5, robot: 7}]
  - address: "Spin0@$label"
    bodies: [{sensor: 0, robot: 3}]
  - address: "Spin1@$label"
    bodies: [{sensor: 0, robot: 4}]
  - address: "Robot9@$label"
    bodies: [{sensor: 0, robot: 9}]
frame: {x_axis: x, y_axis: y, origin: [0.5, -0.25], yaw: z, yaw_offset: 0.125}
stale_after: 0.1
rate: 50
reconnect_max: 1.0
handshake_timeout: 0.5
EOF
# The recorder needs a scenario (the bridge publishes it); starts are where no robot is.
cat >"$work/scenario.yaml" <<EOF
name: vrpn_real_check
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 1.0, alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 1.0, r: 0.45}
limits: {v_max: 0.5}
rate: 50
duration: 60
robots:  # the log keeps these starts until a robot has a valid pose
  - {id: 2, start: [10.0, 10.0, 0.0], goal: [10.0, 10.0]}
  - {id: 3, start: [10.5, 10.0, 0.0], goal: [10.5, 10.0]}
  - {id: 4, start: [11.0, 10.0, 0.0], goal: [11.0, 10.0]}
  - {id: 7, start: [11.5, 10.0, 0.0], goal: [11.5, 10.0]}
  - {id: 9, start: [12.0, 10.0, 0.0], goal: [12.0, 10.0]}
EOF
echo "case a/b: vrpn_server on $label (Tracker0 NULL, Spin0 +z, Spin1 -z), config asks for Robot9 and sensor 5 too"
since=$failures
start_vrpn "$port" "$work/vrpn-server.log"
timeout -k 5 60 "$bin/swarm-recorder" --out "$work/rec" --domain "$domain" >"$work/recorder.log" 2>&1 &
recorder_pid=$!
pids+=("$recorder_pid")
bridge "$work/mocap.yaml" 5 "$work/a.log" --scenario "$work/scenario.yaml" &
bridge_pid=$!
pids+=("$bridge_pid")
# Meanwhile the server is stopped after 3 s. Not started again: vrpn_server sets SO_REUSEADDR
# only on Android, so on Linux a new one cannot bind the port while the closed connection is in
# TIME_WAIT (60 s); it then runs on without listening.
sleep 3
stop "$vrpn_pid"
wait "$bridge_pid" || true
wait "$recorder_pid" || true
log=$work/a.log
echo "  bridge log: $(wc -l <"$log") lines; server: $(grep -c . "$work/vrpn-server.log") lines"
check "a: connected to the real server (its cookie)" "$log" "[info] connected to tracker server $label (vrpn: ver. "
check "a: robots 2, 3, 4 tracked" "$log" "[info] robot 2: tracked (valid)" \
  "[info] robot 3: tracked (valid)" "[info] robot 4: tracked (valid)"
absent "a: robot 7 never tracked" "$log" "robot 7: tracked"
absent "a: robot 9 never tracked" "$log" "robot 9: tracked"
check "a: the unconfigured sensor 0 of Tracker0 is dropped and named" "$log" \
  "[warning] $label: dropped a report: unknown sensor 0 of tracker 'Tracker0' (counted, not published)"
check "b: the tracker the server lacks, at warning, naming tracker and robot" "$log" \
  "[warning] tracker server $label: tracker 'Robot9' has sent no report 1 s after connecting: robot 9 (sensor 0) never reports; the server has no tracker of that name or it sees none of its bodies (trackers reporting here: Spin0, Spin1, Tracker0)"
absent "b: not mistaken for a wrong sensor number" "$log" "sensor 0 (robot 9) has sent no report"
check "a: a sensor the tracker does not have, at warning" "$log" \
  "[warning] tracker 'Tracker0' on $label: sensor 5 (robot 7) has sent no report 1 s after connecting (the tracker reports sensors: 0, 1); the body is not tracked or its sensor number is wrong"
check "a: the server stopped: went away, bodies stale" "$log" \
  "[warning] tracker server $label went away: connection closed by the server; its 5 bodies are marked stale; reconnecting"
check "a: then refused, retried" "$log" \
  "[warning] cannot reach tracker server $label: Connection refused; retrying with backoff (up to 1 s)"
if [[ -f $work/rec/log.csv ]]; then
  # Robot 2 (NULL: position 0, identity): x = 0 - 0.5, y = 0 + 0.25, theta = 0 + 0.125, exactly.
  # Robots 3 and 4 (Spin +z / -z, 0.25 Hz): theta_3 rises, theta_4 falls, by about
  # 2 pi 0.25 / 50 rad a frame; both started together, so theta_3 + theta_4 = 2 yaw_offset.
  # Robot 9 never has a valid pose: the log keeps its scenario start.
  if python3 - "$work/rec/log.csv" <<'EOF'; then pass "a: poses on swarm/pose (recorder log.csv)"; else fail "a: poses on swarm/pose (recorder log.csv)"; fi
import csv, math, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
start = {2: "10", 3: "10.5", 4: "11", 7: "11.5", 9: "12"}  # x in the scenario
live = [r for r in rows if all(r[f"x_{k}"] != start[k] for k in (2, 3, 4))]  # 2, 3, 4 tracked
print(f"    {len(rows)} frames, {len(live)} with robots 2, 3 and 4 tracked (expected >= 100)")
ok = len(live) >= 100
for k in (2, 3, 4):
    same = all((r[f"x_{k}"], r[f"y_{k}"]) == ("-0.5", "0.25") for r in live)
    print(f"    robot {k} at (x, y) = (-0.5, 0.25) exactly in every such frame: {same}")
    ok = ok and same
exact = all(r["theta_2"] == "0.125" for r in live)
print(f"    robot 2 heading 0.125 exactly in every such frame: {exact}")
wrap = lambda a: math.remainder(a, 2 * math.pi)
for k, sign in ((3, 1), (4, -1)):
    steps = [wrap(float(b[f"theta_{k}"]) - float(a[f"theta_{k}"])) for a, b in zip(live, live[1:])]
    moving = [d for d in steps if d != 0]
    med = statistics.median(moving) if moving else 0
    jumps = sum(abs(d) > 0.3 for d in moving)
    print(f"    robot {k}: median heading step {med:+.4f} rad/frame over {len(moving)} frames "
          f"(expected about {sign * 2 * math.pi * 0.25 / 50:+.4f}); {jumps} steps above 0.3 rad")
    ok = ok and bool(moving) and sign * med > 0 and jumps == 0
sums = [abs(wrap(float(r["theta_3"]) + float(r["theta_4"]) - 0.25)) for r in live]
print(f"    |theta_3 + theta_4 - 0.25| <= {max(sums, default=1):.4f} rad (expected < 0.05)")
ok = ok and exact and max(sums, default=1) < 0.05
nine = all((r[f"x_{k}"], r[f"y_{k}"]) == (start[k], "10") for r in rows for k in (7, 9))
print(f"    robots 7 and 9 keep their scenario starts (never valid): {nine}")
sys.exit(0 if ok and nine else 1)
EOF
else
  fail "a: poses on swarm/pose (no recorder log.csv)"
fi
show_if_failed "$since" "$log" "$work/recorder.log" "$work/vrpn-server.log"

# --- c, d: TCP servers that are not VRPN ----------------------------------------------------
# not_vrpn CASE MODE SECONDS REASON: the bridge (Tracker0 only) against fake_server MODE for
# SECONDS: REASON at warning once, then at debug with the backoff; the server sees each attempt.
not_vrpn() {
  local name=$1 mode=$2 seconds=$3 reason=$4
  port=$(free_port)
  label=127.0.0.1:$port
  sed "s/127.0.0.1:[0-9]*/$label/; /Spin\|Robot9/,+1d" "$work/mocap.yaml" >"$work/$name.yaml"
  fake_server "$mode" "$port" "$work/$name-server.log"
  bridge "$work/$name.yaml" "$seconds" "$work/$name.log"
  stop "${pids[-1]}"
  check "$name: at warning, naming the server" "$work/$name.log" \
    "[warning] cannot reach tracker server $label: $reason; retrying with backoff (up to 1 s)"
  check "$name: retried with the backoff (debug while the reason repeats)" "$work/$name.log" \
    "[debug] tracker server $label: $reason; next attempt in 200 ms" \
    "$reason; next attempt in 400 ms" "$reason; next attempt in 800 ms"
  check "$name: the server saw the retries" "$work/$name-server.log" "accepted client 3"
}
echo "case c: an HTTP-like server"
since=$failures
not_vrpn c reply 4 'not a VRPN server (bad magic): it sent "HTTP/1.1 400 Bad Request"'
show_if_failed "$since" "$work/c.log" "$work/c-server.log"

echo "case d: a silent TCP server (handshake_timeout 0.5 s)"
since=$failures
reason="no answer to the VRPN handshake within 0.5 s (a TCP server that is not VRPN, e.g. HTTP, or one that hangs)"
not_vrpn d silent 5 "$reason"
absent "d: no connect-level failure (the TCP connect completes)" "$work/d.log" \
  "the TCP connect itself did not complete"
# Each attempt ends handshake_timeout after the server accepted it (both clocks: this host's).
if python3 - "$work/d-server.log" "$work/d.log" "$reason" <<'EOF'; then pass "d: each attempt ends 0.5 s after its accept"; else fail "d: each attempt ends 0.5 s after its accept"; fi
import datetime, sys
t = lambda hms: datetime.datetime.strptime(hms, "%H:%M:%S.%f")
accepts = [t(l.split()[-1]) for l in open(sys.argv[1]) if l.startswith("accepted client")]
ends = [t(l[1:13]) for l in open(sys.argv[2]) if sys.argv[3] in l]
gaps = [(e - a).total_seconds() for a, e in zip(accepts, ends)]
print("    accept -> timeout: " + ", ".join(f"{g:.3f} s" for g in gaps))
sys.exit(0 if len(gaps) >= 3 and all(0.45 <= g < 0.75 for g in gaps) else 1)
EOF
show_if_failed "$since" "$work/d.log" "$work/d-server.log"

echo "vrpn commit $commit: $failures check(s) failed"
((failures == 0))
