"""A reader of the 8-bit grey PNG files the engine writes (perception::SaveBinaryPng), with the
standard library alone: the tests compare the CLI's objects.png with the bindings' observation."""

import struct
import zlib

import numpy as np


def read_gray8(path) -> np.ndarray:
    """The image as (rows, cols) uint8; 8-bit greyscale, non-interlaced only."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a png"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 0, 0), f"{path}: not 8-bit grey, non-interlaced"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    out = np.zeros((height, width), dtype=np.uint8)
    previous = np.zeros(width, dtype=np.int32)
    stride = width + 1
    # undo each row's filter (none, sub, up, average, paeth), one byte a pixel
    for r in range(height):
        kind = raw[r * stride]
        line = np.frombuffer(raw, dtype=np.uint8, count=width, offset=r * stride + 1).astype(np.int32)
        row = np.zeros(width, dtype=np.int32)
        for c in range(width):
            left = row[c - 1] if c else 0
            up = previous[c]
            up_left = previous[c - 1] if c else 0
            if kind == 0:
                predict = 0
            elif kind == 1:
                predict = left
            elif kind == 2:
                predict = up
            elif kind == 3:
                predict = (left + up) // 2
            else:
                p = left + up - up_left
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - up_left)
                predict = left if pa <= pb and pa <= pc else (up if pb <= pc else up_left)
            row[c] = (line[c] + predict) & 0xFF
        out[r] = row
        previous = row
    return out
