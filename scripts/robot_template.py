#!/usr/bin/env python3
"""Draws config/ksera/robot_top.png, the KSERA robot's top seen from straight above, for template_cue.

The robot's specification, as its maker states it (and as `percept simulate` paints it): a disc of
0.2 m radius, light grey (BGR 222, 220, 218), with a red heading marker (BGR 30, 40, 225), a wedge
from 0.9 r ahead of the centre to 0.4 r behind it, 1.0 r wide at its back. The image is 64 px for
0.5 m, heading along +x, transparent outside the disc. A real robot's template would be a photograph
of its top. Standard library only (zlib), so it runs on a bare machine:

    python3 scripts/robot_template.py config/ksera/robot_top.png
"""
import struct
import sys
import zlib

SIZE, WIDTH_M, RADIUS_M = 64, 0.5, 0.2
TOP, MARKER = (222, 220, 218), (30, 40, 225)


def inside_triangle(p, a, b, c):
    def side(p1, p2, p3):
        return (p1[0] - p3[0]) * (p2[1] - p3[1]) - (p2[0] - p3[0]) * (p1[1] - p3[1])
    d1, d2, d3 = side(p, a, b), side(p, b, c), side(p, c, a)
    return not ((d1 < 0 or d2 < 0 or d3 < 0) and (d1 > 0 or d2 > 0 or d3 > 0))


def pixel(row, col):
    m = WIDTH_M / SIZE
    ahead, left = (col - (SIZE - 1) / 2) * m, ((SIZE - 1) / 2 - row) * m
    if ahead * ahead + left * left > RADIUS_M * RADIUS_M:
        return (0, 0, 0, 0)
    r = RADIUS_M
    if inside_triangle((ahead, left), (0.9 * r, 0), (-0.4 * r, 0.5 * r), (-0.4 * r, -0.5 * r)):
        b, g, rr = MARKER
    else:
        b, g, rr = TOP
    return (rr, g, b, 255)  # PNG stores RGBA


def png(rows):
    raw = b"".join(b"\x00" + bytes(v for px in row for v in px) for row in rows)
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    header = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: robot_template.py OUT.png")
    with open(sys.argv[1], "wb") as f:
        f.write(png([[pixel(r, c) for c in range(SIZE)] for r in range(SIZE)]))
