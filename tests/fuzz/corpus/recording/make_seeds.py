#!/usr/bin/env python3
"""Writes the recording seed corpus from docs/recording-format.md, independently of the C++ writer."""
import struct
import zlib
from pathlib import Path

def string(s):
    b = s.encode()
    return struct.pack('<I', len(b)) + b

def record(kind, body):
    head = struct.pack('<IB', len(body), kind)
    return head + body + struct.pack('<I', zlib.crc32(head + body))

def stream(sid, name, type_, version=1):
    return record(1, struct.pack('<I', sid) + string(name) + string(type_) + struct.pack('<I', version))

def packet(sid, t, payload):
    return record(2, struct.pack('<Iq', sid, t) + payload)

def end(reason=0):
    return record(3, bytes([reason]))

PREAMBLE = b'\x89PERCEPT' + struct.pack('<I', 1)
f64 = lambda *v: struct.pack('<%dd' % len(v), *v)
payloads = {
    'AudioFrame': struct.pack('<iiq', 16000, 1, 0) + struct.pack('<I', 1) + string('m') + struct.pack('<I2f', 2, 0.5, -0.5),
    'Image': struct.pack('<q', 0) + string('cam') + struct.pack('<iiBB', 2, 2, 0, 3) + bytes(range(12)),
    'AngleHistogram': struct.pack('<I', 3) + f64(0, 90, 180) + struct.pack('<I', 2) + f64(.5, .5) + struct.pack('<I', 2) + b'\x01\x01\x01',
    'DirectionEstimate': f64(90) + b'\x01' + f64(5) + f64(0.5) + b'\x00' + b'\x01' + f64(80) + string('audio'),
    'TimeDifferences': struct.pack('<Iii', 1, 0, 1) + f64(1e-4, 0.5),
    'Detections': struct.pack('<I', 1) + f64(1, 2, 3, 4, 0.9) + string('face'),
    'Tracks': struct.pack('<Ii', 1, 3) + f64(1, 2, 3, 4, 0.9),
    'Pose2D': f64(1, 2, 0.5) + string('image'),
    'ParticleSet': string('floor') + struct.pack('<I', 2) + f64(1, 2, 3, .5, 4, 5, 6, .5),
    'Flag': b'\x01',
    'HeadCommand': f64(10, 0, 90),
    'BaseVelocity': f64(0.2, 0.1),
    'Event': string('start') + string('detail'),
}
here = Path(__file__).parent
every = PREAMBLE
for i, (type_, payload) in enumerate(payloads.items()):
    every += stream(i, type_.lower(), type_)
for t in range(3):
    for i, payload in enumerate(payloads.values()):
        every += packet(i, t * 1000, payload)
(here / 'every_type.prec').write_bytes(every + end(0))
(here / 'cut_short.prec').write_bytes(every[:len(every) - 7])
(here / 'empty_stream.prec').write_bytes(PREAMBLE + stream(0, 'quiet', '', 0) + end(1))
(here / 'unknown_kind.prec').write_bytes(PREAMBLE + record(9, b'future') + stream(0, 'f', 'Flag') + packet(0, 5, b'\x00') + end(2))
(here / 'unknown_type.prec').write_bytes(PREAMBLE + stream(0, 'n', 'Number', 3) + packet(0, 1, f64(1.5)) + end(0))
