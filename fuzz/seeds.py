#!/usr/bin/env python3
"""Writes the binary seed corpora of fuzz/ (the YAML seeds are plain files beside them):
VRPN streams, Create Open Interface bytes and CDR samples of swarm.idl's types. Run from
anywhere; rewrites fuzz/corpus/{vrpn_stream,create_oi,wire_*}/seed-*."""
import math
import pathlib
import struct

CORPUS = pathlib.Path(__file__).resolve().parent / "corpus"


def write(harness, name, data):
    d = CORPUS / harness
    d.mkdir(parents=True, exist_ok=True)
    (d / f"seed-{name}").write_bytes(data)


# --- VRPN (mocap/include/swarm/mocap/vrpn.hpp): big-endian, header 24 bytes, body padded to 8.
def vrpn_message(sender, type_id, body):
    header = struct.pack(">IiiiiI", 24 + len(body), 1, 2, sender, type_id, 0)
    return header + body + b"\0" * (-len(body) % 8)


def vrpn_description(is_sender, id_, name):
    body = struct.pack(">I", len(name) + 1) + name.encode() + b"\0"
    return vrpn_message(id_, -1 if is_sender else -2, body)


def vrpn_posquat(sender, type_id, sensor, pos, quat):
    return vrpn_message(sender, type_id, struct.pack(">ii3d4d", sensor, sensor, *pos, *quat))


cookie = b"vrpn: ver. 07.35  0".ljust(24, b"\0")
setup = (vrpn_description(True, 0, "Tracker0") + vrpn_description(True, 1, "Robot3")
         + vrpn_description(False, 7, "vrpn_Tracker Pos_Quat")
         + vrpn_description(False, 8, "vrpn_Tracker Velocity"))
identity = (0.0, 0.0, 0.0, 1.0)
turned = (0.0, 0.0, math.sin(0.3), math.cos(0.3))
write("vrpn_stream", "session", bytes([5]) + cookie + setup
      + vrpn_posquat(0, 7, 0, (1.0, 2.0, 0.1), identity)
      + vrpn_posquat(0, 7, 1, (-1.0, 0.5, 0.1), turned)
      + vrpn_posquat(1, 7, 0, (0.0, 0.0, 0.0), identity))
write("vrpn_stream", "dropped", bytes([0]) + cookie + setup
      + vrpn_posquat(0, 7, 0, (float("nan"), 0.0, 0.0), identity)  # non-finite
      + vrpn_posquat(0, 7, 0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 2.0))  # not a unit quaternion
      + vrpn_posquat(0, 7, 9, (0.0, 0.0, 0.0), identity)  # unknown sensor
      + vrpn_posquat(0, 8, 0, (0.0, 0.0, 0.0), identity)  # velocity: ignored
      + vrpn_message(0, 7, b"short"))  # malformed body
write("vrpn_stream", "bad-frame", bytes([96]) + cookie + setup + struct.pack(">I", 7) + b"\0" * 20)
write("vrpn_stream", "old-server", bytes([1]) + b"vrpn: ver. 06.01  0".ljust(24, b"\0") + setup)

# --- Create Open Interface (driver/include/swarm/driver/oi.hpp).
def drive(right, left):
    return bytes([145]) + struct.pack(">hh", right, left)


write("create_oi", "session", bytes([128, 131]) + drive(300, 100) + drive(-500, 500) + drive(0, 0)
      + bytes([128]))
write("create_oi", "full-unknown-partial", bytes([128, 132, 7, 173]) + drive(2000, -2000)
      + bytes([145, 1]))


# --- CDR of swarm.idl's types: XCDR1 aligns 8-byte values to 8, XCDR2 to 4; offsets count
# from the end of the 4-byte encapsulation header.
class Cdr:
    def __init__(self, big, xcdr2=False):
        self.order = ">" if big else "<"
        self.xcdr2 = xcdr2
        self.data = bytearray()

    def put(self, fmt, value):
        size = struct.calcsize(fmt)
        align = min(size, 4) if self.xcdr2 else size
        self.data += b"\0" * (-len(self.data) % align)
        self.data += struct.pack(self.order + fmt, value)

    def payload(self):
        kind = (6 if self.xcdr2 else 0) | (0 if self.order == ">" else 1)
        return bytes([0, kind, 0, 0]) + bytes(self.data)


def pose_frame(big, xcdr2, tick, poses):
    c = Cdr(big, xcdr2)
    c.put("Q", tick)
    c.put("q", 123456789)
    seq = Cdr(big, xcdr2)  # starts 4-aligned; XCDR1 needs no more before the first 8-byte value
    seq.put("I", len(poses))
    for id_, x, y, th, valid in poses:
        seq.put("i", id_)
        for v in (x, y, th):
            seq.put("d", v)
        seq.put("B", valid)
    if xcdr2:  # a sequence of structs has a DHEADER (its size in bytes) in XCDR2
        c.put("I", len(seq.data))
    c.data += seq.data
    return c.payload()


robots = [(3, 0.0, 0.0, 0.0, 1), (1, 2.0, 0.0, 0.5, 1), (4, 4.0, 0.0, -0.5, 1),
          (15, 6.0, 0.0, 3.0, 1), (9, 8.0, 0.0, 0.0, 1)]
write("wire_pose_frame", "complete-le", pose_frame(False, False, 7, robots))
write("wire_pose_frame", "complete-be", pose_frame(True, False, 7, robots))
write("wire_pose_frame", "complete-xcdr2", pose_frame(False, True, 7, robots))
write("wire_pose_frame", "bad-entries", pose_frame(False, False, 8, [
    (3, float("inf"), 0.0, 0.0, 1), (99, 0.0, 0.0, 0.0, 1), (1, 1.0, 1.0, 0.0, 0),
    (4, 1.0, 2.0, 3.0, 1), (4, 5.0, 6.0, 7.0, 1)]))


def connectivity(big, connected, log_det, edges, step=(1.0, 1.0, 0, 0, 1)):
    c = Cdr(big)
    c.put("Q", 11)
    c.put("q", 123456789)
    c.put("B", connected)
    for v in (log_det, 0.3, -0.5, -0.5):  # log D, lambda2, beta, log_det_scale
        c.put("d", v)
    saturation, guard, shortenings, connectivity_shortenings, feasible = step
    c.put("d", saturation)
    c.put("d", guard)
    c.put("i", shortenings)
    c.put("i", connectivity_shortenings)
    c.put("B", feasible)
    c.put("I", len(edges))
    for i, j, r in edges:
        c.put("i", i)
        c.put("i", j)
        c.put("d", r)
    return c.payload()


write("wire_connectivity", "edges-le", connectivity(False, 1, 1.5, [(3, 1, 0.9), (4, 15, 1.2)]))
write("wire_connectivity", "disconnected-be", connectivity(True, 0, float("-inf"), []))
write("wire_connectivity", "unknown-robot", connectivity(False, 1, 1.5, [(3, 77, 0.9)]))
write("wire_connectivity", "self-edge", connectivity(False, 1, 1.5, [(9, 9, 0.9)]))
write("wire_connectivity", "guarded-le",
      connectivity(False, 1, 1.5, [(3, 1, 0.9)], (0.75, 0.25, 2, 1, 1)))
write("wire_connectivity", "step-out-of-range",
      connectivity(False, 1, 1.5, [(3, 1, 0.9)], (1.5, float("nan"), 1, 2, 1)))


def command(big, robot, values):
    c = Cdr(big)
    c.put("i", robot)
    c.put("Q", 42)
    for v in values:
        c.put("d", v)
    return c.payload()


write("wire_command", "unicycle-le", command(False, 1, (0.0, 0.0, 0.3, -0.2)))
write("wire_command", "holonomic-be", command(True, 15, (0.1, -0.1, 0.0, 0.0)))
write("wire_command", "nan", command(False, 4, (0.0, 0.0, float("nan"), 0.0)))
