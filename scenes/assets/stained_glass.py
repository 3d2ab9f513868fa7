#!/usr/bin/env python3
"""Writes stained_glass.png (64x64, 8-bit sRGB RGB), the texture of the textured quad light in
scenes/shapes.toml: a 4x4 grid of coloured panes (one colour per quadrant), each with a round inset of
another colour,
between dark lead lines. Standard library only, deterministic; run once from this folder:
`python3 stained_glass.py`."""

import struct
import zlib

SIZE = 64
CELL = SIZE // 4
LEAD = (20, 18, 16)
# Saturated glass colours (sRGB-encoded), chosen so neighbouring panes differ.
PALETTE = [
    (200, 30, 40),  # ruby
    (30, 80, 200),  # cobalt
    (240, 190, 40),  # amber
    (40, 160, 70),  # emerald
    (150, 50, 170),  # violet
    (240, 240, 225),  # clear
]


def texel(x, y):
    cx, cy = x // CELL, y // CELL
    fx, fy = x % CELL, y % CELL
    if fx < 1 or fy < 1 or fx >= CELL - 1 or fy >= CELL - 1:
        return LEAD
    # The round inset: a lead ring, then a second colour inside.
    dx, dy = fx - (CELL - 1) / 2, fy - (CELL - 1) / 2
    r2 = dx * dx + dy * dy
    # Panes take the colour of their quadrant (so the light's colour still varies across it
    # when the lookup is blurred), insets vary pane by pane.
    pane = PALETTE[(cx // 2) + 2 * (cy // 2)]
    inset = PALETTE[(cx + 2 * cy + 3) % len(PALETTE)]
    if 12.0 <= r2 < 20.0:
        return LEAD
    return inset if r2 < 12.0 else pane


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def main():
    rows = b"".join(b"\x00" + bytes(c for x in range(SIZE) for c in texel(x, y)) for y in range(SIZE))
    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 9))
    png += chunk(b"IEND", b"")
    with open("stained_glass.png", "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main()
