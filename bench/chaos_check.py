#!/usr/bin/env python3
"""Checks of a chaos soak (bench/chaos.sh; docs/faults.md, "Chaos soak").

Reads the recorder's run.mcap (every pose frame and command it received, each with the
writer's DDS source timestamp as publish time) and summary.json, and the fault log, and checks:

1. connectivity never lost: min lambda2 > 0 and no disconnected tick in summary.json (the
   recorder computes lambda2 of every frame it logs);
2. no robot moved on stale data: for every step of the world k -> k+1 in which a robot's pose
   changed, the newest non-zero command of that robot published before frame k+1 answered a
   frame at most STALE_AFTER + COMMAND_TIMEOUT + DELIVERY older than frame k+1 (the agent
   answers only data younger than --stale-after, the world applies a command for at most
   --command-timeout; DELIVERY allows for DDS repairing lost packets). The world can only have
   used a command published before the step, so a violation found here is a real one. A step
   is unverifiable (counted, not judged) when the recorder holds no command of that robot
   published within COMMAND_TIMEOUT + DELIVERY before it: under loss the recorder may match a
   restarted agent's writer later than the world does, and then misses its first commands;
3. every stop within its bound: a robot whose agent was stopped (SIGSTOP) or killed did not
   move in any step that ended later than COMMAND_TIMEOUT + DELIVERY after the fault began,
   until the fault ended.

Times are CLOCK_REALTIME nanoseconds of one host (the fault log's `date +%s%N`, the frames'
and commands' DDS source timestamps). Exit 0 when every check holds, 1 otherwise, 2 on bad use.

  python3 bench/chaos_check.py --run OUT/run --faults OUT/faults.csv
"""

import argparse
import csv
import json
import struct
import subprocess
import sys
from collections import defaultdict

MAGIC = b"\x89MCAP0\r\n"
OP_CHANNEL, OP_MESSAGE, OP_CHUNK, OP_FOOTER, OP_DATA_END = 0x04, 0x05, 0x06, 0x02, 0x0F


def _string(buf, at):
    (n,) = struct.unpack_from("<I", buf, at)
    return buf[at + 4 : at + 4 + n].decode(), at + 4 + n


def _records(buf):
    """(opcode, content) of every record in buf."""
    at = 0
    while at + 9 <= len(buf):
        op, length = struct.unpack_from("<BQ", buf, at)
        yield op, buf[at + 9 : at + 9 + length]
        at += 9 + length


def mcap_messages(path):
    """(topic, publish_time_ns, decoded JSON) of every message, in file order."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(MAGIC):
        raise ValueError(f"{path}: not an MCAP file")
    topics = {}

    def walk(buf):
        for op, c in _records(buf):
            if op == OP_CHANNEL:
                (cid,) = struct.unpack_from("<H", c, 0)
                topics[cid], _ = _string(c, 4)
            elif op == OP_MESSAGE:
                cid, _seq, _log, pub = struct.unpack_from("<HIQQ", c, 0)
                yield topics.get(cid), pub, c[22:]
            elif op == OP_CHUNK:
                compression, at = _string(c, 28)
                (n,) = struct.unpack_from("<Q", c, at)
                body = c[at + 8 : at + 8 + n]
                if compression == "zstd":
                    body = subprocess.run(["zstd", "-dcq"], input=body, check=True,
                                          capture_output=True).stdout
                elif compression != "":
                    raise ValueError(f"{path}: chunk compression '{compression}' not handled")
                yield from walk(body)
            elif op in (OP_FOOTER, OP_DATA_END):
                return

    for topic, pub, payload in walk(data[len(MAGIC) :]):
        if topic in ("swarm/pose", "swarm/command"):
            yield topic, pub, json.loads(payload)


def number(x):
    return float(x)  # "inf", "-inf" and "nan" strings included


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", required=True, help="the recorder's output directory")
    ap.add_argument("--faults", required=True, help="faults.csv written by bench/chaos.sh")
    ap.add_argument("--stale-after", type=float, default=0.05)
    ap.add_argument("--command-timeout", type=float, default=0.5)
    ap.add_argument("--delivery", type=float, default=0.25,
                    help="allowance for DDS delivery and repair, s (default 0.25)")
    args = ap.parse_args()

    try:
        with open(f"{args.run}/summary.json") as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        print(f"chaos_check: {args.run}/summary.json: {e}", file=sys.stderr)
        return 2
    frames = {}  # tick -> (publish ns, {id: (x, y, theta)})
    commands = defaultdict(list)  # id -> [(publish ns, answered tick, nonzero)]
    for topic, pub, m in mcap_messages(f"{args.run}/run.mcap"):
        if topic == "swarm/pose":
            if m["tick"] not in frames:
                frames[m["tick"]] = (pub, {p["id"]: (number(p["x_m"]), number(p["y_m"]),
                                                     number(p["theta_rad"])) for p in m["poses"]})
        else:
            moving = any(number(m[k]) != 0.0 for k in ("vx_mps", "vy_mps", "v_mps", "omega_radps"))
            commands[m["robot_id"]].append((pub, m["tick"], moving))
    with open(args.faults) as f:
        faults = list(csv.DictReader(f))
    for c in commands.values():
        c.sort()

    ok = True
    ns = 1e9
    # 1. connectivity
    min_l2 = summary.get("min_lambda2")
    print(f"frames recorded: {len(frames)}; rows {summary.get('ticks')}, missing ticks "
          f"{summary.get('missing_ticks')}, incomplete rows {summary.get('incomplete_rows')}, "
          f"late commands {summary.get('late_commands')}")
    connected = min_l2 is not None and min_l2 > 0 and summary.get("disconnected_ticks") == 0
    ok &= connected
    print(f"1. connectivity never lost: min lambda2 {min_l2}, min det M {summary.get('min_det_m')}"
          f", disconnected ticks {summary.get('disconnected_ticks')}, collisions "
          f"{summary.get('collisions')} -> {'PASS' if connected else 'FAIL'}")

    # Steps k -> k+1 in which each robot moved, with the publish time of frame k+1.
    moves = defaultdict(list)  # id -> [publish ns of frame k+1]
    for k in sorted(frames):
        if k + 1 not in frames:
            continue
        (_, a), (t1, b) = frames[k], frames[k + 1]
        for rid, pa in a.items():
            pb = b.get(rid)
            if pb is not None and pb != pa:
                moves[rid].append(t1)

    # 2. data age of every moving step
    bound = args.stale_after + args.command_timeout + args.delivery
    window = (args.command_timeout + args.delivery) * ns
    worst, violations, steps, blind = 0.0, [], 0, 0
    for rid, times in moves.items():
        every = [pub for pub, _, _ in commands.get(rid, [])]
        cmds = [(pub, tick) for pub, tick, moving in commands.get(rid, []) if moving]
        i, j = -1, -1
        for t in times:
            while i + 1 < len(cmds) and cmds[i + 1][0] <= t:
                i += 1
            while j + 1 < len(every) and every[j + 1] <= t:
                j += 1
            if j < 0 or every[j] < t - window:
                blind += 1  # the recorder saw no command of this robot lately
                continue
            if i < 0 or cmds[i][1] not in frames:
                continue  # a command answering a frame not recorded
            steps += 1
            age = (t - frames[cmds[i][1]][0]) / ns
            worst = max(worst, age)
            if age > bound:
                violations.append((rid, t, age))
    ok &= not violations
    print(f"2. no robot moved on stale data: {steps} moving steps checked ({blind} unverifiable: "
          f"no recent command of that robot at the recorder), oldest data used "
          f"{worst * 1e3:.1f} ms (bound {bound * 1e3:.0f} ms = stale-after + command timeout + "
          f"delivery), {len(violations)} above -> {'PASS' if not violations else 'FAIL'}")
    for rid, t, age in violations[:10]:
        print(f"   robot {rid} moved at {t} ns on data {age * 1e3:.1f} ms old")

    # 3. stops of robots whose agent was stopped or killed
    stop_bound = args.command_timeout + args.delivery
    late, longest, agent_faults = [], 0.0, 0
    for f in faults:
        if not f["victim"].startswith("agent-"):
            continue
        agent_faults += 1
        rid, t0, t1 = int(f["victim"][6:]), int(f["start_ns"]), int(f["end_ns"])
        inside = [t for t in moves.get(rid, []) if t0 <= t <= t1]
        if inside:
            longest = max(longest, (inside[-1] - t0) / ns)
        if any(t > t0 + stop_bound * ns for t in inside):
            late.append((f["victim"], f["action"], (inside[-1] - t0) / ns))
    ok &= not late
    print(f"3. stops within the command timeout: {agent_faults} agent faults, last movement "
          f"{longest * 1e3:.0f} ms after a fault began at most (bound {stop_bound * 1e3:.0f} ms)"
          f", {len(late)} late -> {'PASS' if not late else 'FAIL'}")
    for v, a, s in late[:10]:
        print(f"   {v} ({a}): still moving {s * 1e3:.0f} ms after the fault began")
    by_action = defaultdict(int)
    for f in faults:
        by_action[(f["victim"].split("-")[0], f["action"])] += 1
    print("faults: " + ", ".join(f"{v} {a} x{n}" for (v, a), n in sorted(by_action.items())))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
