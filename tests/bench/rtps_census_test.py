#!/usr/bin/env python3
"""bench/rtps_census.py counts submessages by kind and writer, in either byte order."""

import collections
import importlib.util
import struct
import sys
import unittest

spec = importlib.util.spec_from_file_location("rtps_census", sys.argv.pop(1))
census = importlib.util.module_from_spec(spec)
spec.loader.exec_module(census)

HEADER = b"RTPS" + bytes([2, 3, 1, 16]) + bytes(12)  # version 2.3, vendor, GUID prefix
SEDP_PUB_WRITER = bytes.fromhex("000003c2")
PMD_WRITER = bytes.fromhex("000200c2")


def submessage(sid: int, body: bytes, little: bool = True, length=None) -> bytes:
    n = len(body) if length is None else length
    return bytes([sid, 1 if little else 0]) + struct.pack("<H" if little else ">H", n) + body


def heartbeat(writer: bytes, little: bool = True) -> bytes:
    return submessage(0x07, bytes(4) + writer + bytes(20), little)


def data(writer: bytes, payload: bytes = b"x" * 8) -> bytes:
    return submessage(0x15, bytes(4) + bytes(4) + writer + bytes(8) + payload)


class ParseTest(unittest.TestCase):
    def count(self, message: bytes):
        kinds, writers = collections.Counter(), collections.Counter()
        return census.parse(message, kinds, writers), kinds, writers

    def test_counts_each_submessage_by_kind_and_writer(self):
        msg = HEADER + submessage(0x09, bytes(8)) + data(PMD_WRITER) + heartbeat(SEDP_PUB_WRITER) \
            + heartbeat(SEDP_PUB_WRITER, little=False)
        ok, kinds, writers = self.count(msg)
        self.assertTrue(ok)
        self.assertEqual(kinds, {"INFO_TS": 1, "DATA": 1, "HEARTBEAT": 2})
        self.assertEqual(writers, {("DATA", "000200c2"): 1, ("HEARTBEAT", "000003c2"): 2})

    def test_length_zero_extends_to_the_end(self):
        ok, kinds, _ = self.count(HEADER + submessage(0x15, bytes(4) + bytes(4) + PMD_WRITER, length=0)
                                  + heartbeat(SEDP_PUB_WRITER))
        self.assertTrue(ok)
        self.assertEqual(kinds, {"DATA": 1})

    def test_not_rtps_and_truncated(self):
        self.assertFalse(self.count(b"RTPX" + bytes(40))[0])
        self.assertFalse(self.count(b"RTPS")[0])
        ok, kinds, writers = self.count(HEADER + heartbeat(SEDP_PUB_WRITER)[:6])
        self.assertTrue(ok)
        self.assertEqual(kinds, {"HEARTBEAT": 1})
        self.assertEqual(writers, {})  # too short to name its writer

    def test_names_built_in_and_user_entities(self):
        self.assertEqual(census.entity_name("000200c2"), "participant message writer")
        self.assertEqual(census.entity_name("00000e03"), "user writer")
        self.assertEqual(census.entity_name("00000102"), "user writer (keyed)")


if __name__ == "__main__":
    unittest.main()
