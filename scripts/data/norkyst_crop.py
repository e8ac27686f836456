#!/usr/bin/env python3
"""Crop MET Norway's NorKyst-800m test file (shipped with OpenDrift) to a small NetCDF-3 file.

    pip download --no-deps --no-binary :all: opendrift==1.14.12 -d /tmp/od
    tar xzf /tmp/od/opendrift-1.14.12.tar.gz -C /tmp/od \
        opendrift-1.14.12/tests/test_data/14Jan2016_NorKyst_z_3d/NorKyst-800m_ZDEPTHS_his_00_3Dsubset.nc
    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install netCDF4==1.7.5.1.post1 numpy
    /tmp/venv/bin/python scripts/data/norkyst_crop.py \
        /tmp/od/opendrift-1.14.12/tests/test_data/14Jan2016_NorKyst_z_3d/NorKyst-800m_ZDEPTHS_his_00_3Dsubset.nc \
        crates/acs3d/data

Writes `norkyst-800m-crop.nc` (NetCDF-3 classic, so that the pure-Rust default build reads it
through the simplest path; the source is NetCDF-4) and `norkyst-800m-crop-check.json`: values
that netCDF4-python decodes from the ORIGINAL file at sample points of the crop, and the number
of cells per level where u or v is masked, which the runner's tests compare with what it
decodes from the crop.

The crop keeps every time step and depth level and the variables u, v (packed int16 numbers
copied unchanged, with their scale_factor, add_offset and _FillValue), h, X, Y, depth, time and
the grid mapping projection_stere; rows Y[Y0:Y0+NY] and columns X[X0:X0+NX].
"""

import hashlib
import json
import os
import sys

import netCDF4
import numpy as np

X0, NX = 0, 50
Y0, NY = 78, 36
COPIED = ["X", "Y", "depth", "time", "projection_stere", "h", "u", "v"]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def crop(src, dst):
    out = netCDF4.Dataset(dst, "w", format="NETCDF3_CLASSIC")
    for name in ("Conventions", "title", "type"):
        out.setncattr(name, src.getncattr(name))
    out.source = ("MET Norway NorKyst-800m forecast of 2016-01-14 00 UTC, z-level subset "
                  "NorKyst-800m_ZDEPTHS_his_00_3Dsubset.nc shipped in OpenDrift 1.14.12's tests")
    out.history = (src.getncattr("history") +
                   f"\nacs3d scripts/data/norkyst_crop.py: X[{X0}:{X0 + NX}], Y[{Y0}:{Y0 + NY}], "
                   "u v h X Y depth time projection_stere, NetCDF-3 classic")
    sizes = {"time": None, "depth": len(src.dimensions["depth"]), "Y": NY, "X": NX}
    for dim, size in sizes.items():
        out.createDimension(dim, size)
    for name in COPIED:
        var = src[name]
        var.set_auto_maskandscale(False)
        attrs = {k: var.getncattr(k) for k in var.ncattrs()}
        fill = attrs.pop("_FillValue", None)
        new = out.createVariable(name, var.dtype, var.dimensions, fill_value=fill)
        new.set_auto_maskandscale(False)
        for k, v in attrs.items():
            new.setncattr(k, v)
        index = tuple(
            slice(X0, X0 + NX) if d == "X" else slice(Y0, Y0 + NY) if d == "Y" else slice(None)
            for d in var.dimensions
        )
        new[:] = var[index] if var.dimensions else var.getValue()
    out.close()


def check(src):
    """Decoded values of the original file at sample points of the crop (crop indices)."""
    u, v = src["u"], src["v"]
    for var in (u, v):
        var.set_auto_maskandscale(True)  # crop() read raw numbers; decode here
    points = []
    rng = np.random.default_rng(19)
    while len(points) < 24:
        t, k = int(rng.integers(0, 3)), int(rng.integers(0, 12))
        j, i = int(rng.integers(0, NY)), int(rng.integers(0, NX))
        uu, vv = u[t, k, Y0 + j, X0 + i], v[t, k, Y0 + j, X0 + i]
        masked = bool(np.ma.is_masked(uu) or np.ma.is_masked(vv))
        points.append({"t": t, "k": k, "j": j, "i": i,
                       "u": None if masked else float(uu), "v": None if masked else float(vv)})
    # u and v come from a staggered grid and are masked at slightly different cells; a cell
    # has a current only where both have a value.
    window = [np.ma.getmaskarray(w[:, :, Y0:Y0 + NY, X0:X0 + NX]) for w in (u, v)]
    either = window[0] | window[1]
    masked = [[int(either[t, k].sum()) for k in range(either.shape[1])]
              for t in range(either.shape[0])]
    return {
        "layout": "crop indices: t time, k depth level, j row (Y increasing), i column (X "
                  "increasing); u, v decoded by netCDF4-python from the original file",
        "X": src["X"][X0:X0 + NX].tolist(),
        "Y": src["Y"][Y0:Y0 + NY].tolist(),
        "depth": src["depth"][:].tolist(),
        "time": src["time"][:].tolist(),
        "h_min": float(src["h"][Y0:Y0 + NY, X0:X0 + NX].min()),
        "h_max": float(src["h"][Y0:Y0 + NY, X0:X0 + NX].max()),
        "masked_u_or_v_per_time_and_level": masked,
        "points": points,
    }


def main():
    source, folder = sys.argv[1], sys.argv[2]
    os.makedirs(folder, exist_ok=True)
    src = netCDF4.Dataset(source)
    nc = os.path.join(folder, "norkyst-800m-crop.nc")
    crop(src, nc)
    with open(os.path.join(folder, "norkyst-800m-crop-check.json"), "w") as f:
        json.dump(check(src), f, indent=1)
        f.write("\n")
    print("source sha256", sha256(source))
    print("crop   sha256", sha256(nc), os.path.getsize(nc), "bytes")


if __name__ == "__main__":
    main()
