#!/usr/bin/env python3
"""What the DDS traffic on one interface is made of: a census of RTPS submessages.

Captures every UDP datagram on an interface (default lo) for a number of seconds and counts the
RTPS submessages in them by kind (DATA, HEARTBEAT, ACKNACK, ...) and, for the kinds that carry
one, by the writer's entity id, so that a benchmark can say which of Cyclone's built-in writers
(SPDP, SEDP, participant messages, type lookup) or which user writers a traffic figure comes from.
Used by bench/participants_bench.sh (CENSUS=SECONDS) inside a network namespace of its own.

Needs root (a packet socket). Counts datagrams as the interface sees them: a multicast datagram
once, however many sockets it is delivered to (/proc/net/snmp's InDatagrams counts each delivery).
On a saturated machine run it at a real-time priority (chrt -f 50), or the capture loses packets;
it prints the kernel's drop count so a lossy census is visible.
"""

import argparse
import collections
import socket
import struct
import sys
import time

ETH_P_ALL = 0x0003
PACKET_OUTGOING = 4
SOL_PACKET = 263
PACKET_STATISTICS = 6

SUBMESSAGES = {
    0x01: "PAD", 0x06: "ACKNACK", 0x07: "HEARTBEAT", 0x08: "GAP", 0x09: "INFO_TS",
    0x0C: "INFO_SRC", 0x0D: "INFO_REPLY_IP4", 0x0E: "INFO_DST", 0x0F: "INFO_REPLY",
    0x12: "NACK_FRAG", 0x13: "HEARTBEAT_FRAG", 0x15: "DATA", 0x16: "DATA_FRAG",
}

# Built-in entity ids (DDSI-RTPS 2.x, 9.3.1.3; Cyclone's type lookup service, XTypes 7.6.3.3.4).
ENTITIES = {
    "000100c2": "SPDP writer", "000003c2": "SEDP publications writer",
    "000004c2": "SEDP subscriptions writer", "000200c2": "participant message writer",
    "000300c3": "type lookup request writer", "000301c3": "type lookup reply writer",
    "000100c7": "SPDP reader", "000003c7": "SEDP publications reader",
    "000004c7": "SEDP subscriptions reader", "000200c7": "participant message reader",
    "000300c4": "type lookup request reader", "000301c4": "type lookup reply reader",
}


def entity_name(eid: str) -> str:
    if eid in ENTITIES:
        return ENTITIES[eid]
    kind = int(eid[6:], 16)
    what = {0x02: "user writer (keyed)", 0x03: "user writer", 0x04: "user reader",
            0x07: "user reader (keyed)"}.get(kind, f"entity kind {kind:#04x}")
    return what


def parse(payload: bytes, kinds: collections.Counter, writers: collections.Counter) -> bool:
    """Counts the submessages of one RTPS message; False when it is not RTPS."""
    if len(payload) < 20 or payload[:4] != b"RTPS":
        return False
    off = 20
    while off + 4 <= len(payload):
        sid, flags = payload[off], payload[off + 1]
        length = struct.unpack("<H" if flags & 1 else ">H", payload[off + 2:off + 4])[0]
        body = off + 4
        kind = SUBMESSAGES.get(sid, f"{sid:#04x}")
        kinds[kind] += 1
        # readerId at body+4 (DATA/DATA_FRAG: after extraFlags and octetsToInlineQos), writerId
        # right after it; HEARTBEAT and ACKNACK have readerId, writerId first.
        if sid in (0x15, 0x16) and body + 12 <= len(payload):
            writers[(kind, payload[body + 8:body + 12].hex())] += 1
        elif sid in (0x06, 0x07) and body + 8 <= len(payload):
            writers[(kind, payload[body + 4:body + 8].hex())] += 1
        if length == 0:  # "extends to the end of the message"
            break
        off = body + length
    return True


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("seconds", type=float, help="how long to capture")
    ap.add_argument("--interface", default="lo", help="interface to capture on (default lo)")
    ap.add_argument("--top", type=int, default=12, help="rows of the per-writer table (default 12)")
    args = ap.parse_args()
    if args.seconds <= 0:
        ap.error("seconds must be positive")

    try:
        sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(ETH_P_ALL))
    except PermissionError:
        print("rtps_census: needs root (a packet socket)", file=sys.stderr)
        return 2
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 64 << 20)
    try:
        sock.bind((args.interface, 0))
    except OSError as e:
        print(f"rtps_census: cannot capture on {args.interface}: {e}", file=sys.stderr)
        return 2
    sock.settimeout(0.2)

    kinds: collections.Counter = collections.Counter()
    writers: collections.Counter = collections.Counter()
    datagrams = rtps = multicast = nbytes = 0
    end = time.monotonic() + args.seconds
    while time.monotonic() < end:
        try:
            frame, addr = sock.recvfrom(65535)
        except socket.timeout:
            continue
        if addr[2] == PACKET_OUTGOING:  # on lo every packet is seen going out and coming in
            continue
        ip = frame[14:]  # lo frames carry an (all-zero) Ethernet header
        if len(ip) < 28 or ip[0] >> 4 != 4 or ip[9] != socket.IPPROTO_UDP:
            continue
        datagrams += 1
        multicast += ip[16] >= 224
        payload = ip[(ip[0] & 15) * 4 + 8:]
        if parse(payload, kinds, writers):
            rtps += 1
            nbytes += len(payload)
    stats = sock.getsockopt(SOL_PACKET, PACKET_STATISTICS, 8)
    _, dropped = struct.unpack("II", stats)

    s = args.seconds
    print(f"{rtps} RTPS datagrams in {s:g} s on {args.interface}: {rtps / s:.0f}/s "
          f"({multicast / s:.0f}/s multicast), {nbytes / s / 1e6:.2f} MB/s; "
          f"{datagrams - rtps} other UDP; capture dropped {dropped}")
    print("| submessage | per s |\n|---|---|")
    for kind, count in kinds.most_common():
        print(f"| {kind} | {count / s:.0f} |")
    print("| submessage | writer | entity id | per s |\n|---|---|---|---|")
    for (kind, eid), count in writers.most_common(args.top):
        print(f"| {kind} | {entity_name(eid)} | {eid} | {count / s:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
