#!/usr/bin/env python3
"""Crop matplotlib's sample `topobathy.npz` to the Salish Sea straits as an ESRI ASCII grid.

Reproducible and standard-library only (the .npz is a zip of .npy arrays; numpy is not needed):

    pip download --no-deps matplotlib==3.11.2 -d /tmp/mpl
    python3 scripts/data/salish_sea_grid.py /tmp/mpl/matplotlib-3.11.2-*.whl \
        crates/acs3d-engine/data/salish-sea.asc

The source rows are equally spaced in Mercator northing, not in latitude, so the grid's `dy` is the
mean latitude step of the cropped rows; the script prints the largest row-centre error this makes
(see crates/acs3d-engine/data/README.md). Values are copied unchanged (metres, negative below sea
level); columns west to east, rows written north first as the format requires.
"""

import ast
import hashlib
import io
import math
import struct
import sys
import zipfile

MEMBER = "matplotlib/mpl-data/sample_data/topobathy.npz"
# Crop: source rows 0..47 (south to north), columns 30..99 (west to east).
ROWS = range(0, 48)
COLS = range(30, 100)
EARTH_RADIUS_M = 6_371_008.8


def load_npy(archive, name):
    raw = archive.read(name)
    if raw[:6] != b"\x93NUMPY":
        sys.exit(f"{name}: not a .npy array")
    major = raw[6]
    if major == 1:
        (header_len,), start = struct.unpack("<H", raw[8:10]), 10
    else:
        (header_len,), start = struct.unpack("<I", raw[8:12]), 12
    header = ast.literal_eval(raw[start : start + header_len].decode("latin1"))
    if header["descr"] != "<f4" or header["fortran_order"]:
        sys.exit(f"{name}: expected C-ordered little-endian float32, found {header}")
    body = raw[start + header_len :]
    count = len(body) // 4
    return header["shape"], struct.unpack(f"<{count}f", body)


def fmt(value):
    return str(int(value)) if value == int(value) else repr(value)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: salish_sea_grid.py MATPLOTLIB_WHEEL OUTPUT.asc")
    wheel, output = sys.argv[1], sys.argv[2]
    with zipfile.ZipFile(wheel) as whl:
        npz_bytes = whl.read(MEMBER)
    print(f"source {MEMBER} sha256 {hashlib.sha256(npz_bytes).hexdigest()}")
    with zipfile.ZipFile(io.BytesIO(npz_bytes)) as npz:
        (rows, cols), topo = load_npy(npz, "topo.npy")
        _, longitude = load_npy(npz, "longitude.npy")
        _, latitude = load_npy(npz, "latitude.npy")
    if len(longitude) != cols or len(latitude) != rows:
        sys.exit("topo, longitude and latitude sizes disagree")
    lons = [longitude[c] for c in COLS]
    lats = [latitude[r] for r in ROWS]
    dx = (lons[-1] - lons[0]) / (len(lons) - 1)
    dy = (lats[-1] - lats[0]) / (len(lats) - 1)
    lon_error = max(abs(lons[0] + i * dx - lon) for i, lon in enumerate(lons))
    lat_error = max(abs(lats[0] + i * dy - lat) for i, lat in enumerate(lats))
    print(f"dx {dx:.9f} deg, max column-centre error {lon_error:.6f} deg")
    print(
        f"dy {dy:.9f} deg, max row-centre error {lat_error:.6f} deg"
        f" = {math.radians(lat_error) * EARTH_RADIUS_M:.0f} m"
        f" ({lat_error / dy:.3f} of a row)"
    )
    # Longitudes are stored as 0..360 east; GIS tools expect -180..180.
    xll = lons[0] - 360.0 if lons[0] > 180.0 else lons[0]
    lines = [
        f"ncols {len(lons)}",
        f"nrows {len(lats)}",
        f"xllcenter {xll:.9f}",
        f"yllcenter {lats[0]:.9f}",
        f"dx {dx:.9f}",
        f"dy {dy:.9f}",
        "NODATA_value -99999",
    ]
    for r in reversed(ROWS):
        lines.append(" ".join(fmt(topo[r * cols + c]) for c in COLS))
    text = "\n".join(lines) + "\n"
    with open(output, "w", encoding="ascii", newline="\n") as out:
        out.write(text)
    sea = sum(1 for r in ROWS for c in COLS if topo[r * cols + c] < 0)
    cells = len(ROWS) * len(COLS)
    print(f"wrote {output}: {len(lons)} × {len(lats)} cells, {sea} of {cells} below sea level")
    print(f"grid sha256 {hashlib.sha256(text.encode('ascii')).hexdigest()}")


if __name__ == "__main__":
    main()
