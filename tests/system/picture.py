"""Pictures for the emulated board's checks: QEMU's PPM screendumps, PNG in and out (zlib from
Python's standard library), and the few measures the checks compare: how much of a picture is
lit, where the character is (pixels unlike their row's backdrop) and how two such masks differ.

The renderer's backdrop is a vertical gradient with a floor (firmware/render): along one row it is
one colour except where the character or its shadow is, so a pixel far from its row's median
colour is the character's. Measures run on a grid of every STEP-th pixel (fast enough in Python
for a 1280x720 screen, fine enough for a character that fills a third of it).
"""

import struct
import zlib

STEP = 4


class Image:
    """width x height RGB, 8 bits a channel, rows top to bottom (bytes of 3 * width * height)."""

    def __init__(self, width, height, rgb):
        if len(rgb) != 3 * width * height:
            raise ValueError(f"{width}x{height} RGB needs {3 * width * height} bytes, got {len(rgb)}")
        self.width, self.height, self.rgb = width, height, rgb

    def pixel(self, x, y):
        i = 3 * (y * self.width + x)
        return self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]


def _ppm_tokens(data, count):
    """The header's first count tokens (comments skipped) and the offset after the one blank."""
    tokens, i = [], 0
    while len(tokens) < count:
        while i < len(data) and data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            while i < len(data) and data[i:i + 1] != b"\n":
                i += 1
            continue
        start = i
        while i < len(data) and not data[i:i + 1].isspace():
            i += 1
        if start == i:
            raise ValueError("PPM header ends early")
        tokens.append(data[start:i])
    return tokens, i + 1


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    try:
        (magic, width, height, maxval), offset = _ppm_tokens(data, 4)
        width, height, maxval = int(width), int(height), int(maxval)
    except ValueError as error:
        raise ValueError(f"{path}: not a binary PPM ({error})") from None
    if magic != b"P6" or maxval != 255:
        raise ValueError(f"{path}: expected a P6 PPM with maxval 255, got {magic!r} {maxval}")
    rgb = data[offset:offset + 3 * width * height]
    if len(rgb) != 3 * width * height:
        raise ValueError(f"{path}: {width}x{height} needs {3 * width * height} bytes of pixels, "
                         f"the file has {len(rgb)}")
    return Image(width, height, rgb)


def write_png(path, image):
    def chunk(kind, payload):
        body = kind + payload
        return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body))

    stride = 3 * image.width
    raw = b"".join(b"\0" + image.rgb[y * stride:(y + 1) * stride] for y in range(image.height))
    header = struct.pack(">IIBBBBB", image.width, image.height, 8, 2, 0, 0, 0)
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6))
            + chunk(b"IEND", b""))
    tmp = path + ".partial"
    with open(tmp, "wb") as f:
        f.write(data)
    import os
    os.replace(tmp, path)


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_png(path):
    """8-bit RGB or RGBA, not interlaced (what mimic render and this module write)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    i, idat, header = 8, [], None
    while i + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[i:i + 8])
        payload = data[i + 8:i + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", payload)
        elif kind == b"IDAT":
            idat.append(payload)
        elif kind == b"IEND":
            break
        i += 12 + length
    if header is None:
        raise ValueError(f"{path}: no IHDR")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError(f"{path}: expected 8-bit RGB or RGBA without interlace, got depth {depth} "
                         f"colour type {colour} interlace {interlace}")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = channels * width
    if len(raw) != (stride + 1) * height:
        raise ValueError(f"{path}: {len(raw)} bytes of pixel data for {width}x{height}")
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        row = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = row[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                row[x] = (row[x] + a) & 255
            elif kind == 2:
                row[x] = (row[x] + b) & 255
            elif kind == 3:
                row[x] = (row[x] + ((a + b) >> 1)) & 255
            elif kind == 4:
                row[x] = (row[x] + _paeth(a, b, c)) & 255
            elif kind != 0:
                raise ValueError(f"{path}: row {y} has filter {kind}")
        rows.append(bytes(row))
        previous = row
    if channels == 4:
        rows = [b"".join(r[x:x + 3] for x in range(0, stride, 4)) for r in rows]
    return Image(width, height, b"".join(rows))


def ink_fraction(image, threshold=48):
    """The share of all pixels with a channel brighter than threshold (text on a black console:
    its strokes are one pixel wide, so this one looks at every pixel, not the grid)."""
    lit = sum(1 for i in range(0, len(image.rgb), 3)
              if max(image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]) > threshold)
    return lit / (image.width * image.height)


class Mask:
    """Grid pixels unlike their row's backdrop: a set of (x, y) in grid units."""

    def __init__(self, image, threshold=40):
        self.width, self.height = image.width // STEP, image.height // STEP
        self.cells = set()
        for gy in range(self.height):
            row = [image.pixel(gx * STEP, gy * STEP) for gx in range(self.width)]
            median = [sorted(c[k] for c in row)[len(row) // 2] for k in range(3)]
            for gx, c in enumerate(row):
                if max(abs(c[k] - median[k]) for k in range(3)) > threshold:
                    self.cells.add((gx, gy))

    def fraction(self):
        return len(self.cells) / (self.width * self.height)

    def box(self):
        """(left, top, right, bottom) as fractions of the screen; None when empty."""
        if not self.cells:
            return None
        xs = [x for x, _ in self.cells]
        ys = [y for _, y in self.cells]
        return (min(xs) / self.width, min(ys) / self.height, (max(xs) + 1) / self.width,
                (max(ys) + 1) / self.height)


def difference(a, b):
    """1 - intersection over union of two masks: 0 the same shape, 1 nothing in common."""
    union = len(a.cells | b.cells)
    return 0.0 if union == 0 else 1.0 - len(a.cells & b.cells) / union


def scaled(image, width, height):
    """Nearest-neighbour resampling (to compare a host render with a screen of another size)."""
    out = bytearray(3 * width * height)
    for y in range(height):
        sy = y * image.height // height
        for x in range(width):
            sx = x * image.width // width
            i, j = 3 * (y * width + x), 3 * (sy * image.width + sx)
            out[i:i + 3] = image.rgb[j:j + 3]
    return Image(width, height, bytes(out))
