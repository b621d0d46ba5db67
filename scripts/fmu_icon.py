"""Writes the FMUs' icon, model.png (FMI 2.0, section 2.1.5: an optional image at the archive's
root for tools that show one): a brake disc between two pads, the inner one pushed by the
wedge. Pure Python (zlib), so that build_fmu.sh needs no packages. Usage: fmu_icon.py OUT.png"""
import struct
import sys
import zlib

SIZE = 128
TRANSPARENT = (0, 0, 0, 0)
DISC = (150, 156, 164, 255)
PAD = (60, 60, 66, 255)
WEDGE = (232, 120, 30, 255)
SCREW = (90, 110, 160, 255)


def inside_polygon(x, y, points):
    """Even-odd rule at the pixel centre."""
    x, y = x + 0.5, y + 0.5
    hit = False
    for (x1, y1), (x2, y2) in zip(points, points[1:] + points[:1]):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            hit = not hit
    return hit


SHAPES = [  # painted in order, later over earlier
    (DISC, [(56, 8), (72, 8), (72, 120), (56, 120)]),           # the disc, edge on
    (PAD, [(74, 34), (82, 34), (82, 94), (74, 94)]),            # the fixed pad
    (PAD, [(46, 34), (54, 34), (54, 94), (46, 94)]),            # the moving pad
    (WEDGE, [(44, 30), (44, 98), (24, 98), (36, 30)]),          # the wedge behind it
    (SCREW, [(8, 58), (30, 58), (30, 70), (8, 70)]),            # the lead screw
]


def pixel(x, y):
    colour = TRANSPARENT
    for c, points in SHAPES:
        if inside_polygon(x, y, points):
            colour = c
    return colour


def png(width, height, rgba_rows):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))
    raw = b"".join(b"\0" + bytes(v for p in row for v in p) for row in rgba_rows)
    return (b"\x89PNG\r\n\x1a\n"
            + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    rows = [[pixel(x, y) for x in range(SIZE)] for y in range(SIZE)]
    with open(sys.argv[1], "wb") as f:
        f.write(png(SIZE, SIZE, rows))
