#!/usr/bin/env python3
"""Crop MET Norway's NorKyst-800m surface series of 16-18 Nov 2015 (shipped with OpenDrift) to a
small NetCDF-3 file with 49 hourly steps, for currents that change with time (issue #26).

    pip download --no-deps --no-binary :all: opendrift==1.14.12 -d /tmp/od
    tar xzf /tmp/od/opendrift-1.14.12.tar.gz -C /tmp/od \
        opendrift-1.14.12/tests/test_data/16Nov2015_NorKyst_z_surface/norkyst800_subset_16Nov2015.nc \
        opendrift-1.14.12/tests/test_data/14Jan2016_NorKyst_z_3d/NorKyst-800m_ZDEPTHS_his_00_3Dsubset.nc
    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install netCDF4==1.7.5.1.post1 numpy
    /tmp/venv/bin/python scripts/data/norkyst_tidal_crop.py \
        /tmp/od/opendrift-1.14.12/tests/test_data/16Nov2015_NorKyst_z_surface/norkyst800_subset_16Nov2015.nc \
        /tmp/od/opendrift-1.14.12/tests/test_data/14Jan2016_NorKyst_z_3d/NorKyst-800m_ZDEPTHS_his_00_3Dsubset.nc \
        crates/acs3d/data

Writes `norkyst-800m-tidal.nc` (NetCDF-3 classic) and `norkyst-800m-tidal-check.json`: values
netCDF4-python decodes from the ORIGINAL surface file at sample points of the crop, and the
number of cells per time step where u or v is masked, which the runner's tests compare with
what it decodes from the crop.

The surface series has u and v only (one depth level, 0 m). The sea floor `h` comes from the
14 Jan 2016 file of the same model grid (NorKyst-800m's grid and bathymetry are fixed; the
script checks that the two files' X and Y coordinates agree on the crop exactly), so that the
crop is a sea-level terrain as well as a current series. Rows Y[Y0:Y0+NY] and columns
X[X0:X0+NX] of the surface file, time steps [0, NT): 2015-11-16 00:00 ... 2015-11-18 00:00 UTC.
The packed int16 numbers and the coordinates are copied unchanged with their attributes.
"""

import hashlib
import json
import os
import sys

import netCDF4
import numpy as np

X0, NX = 200, 90
Y0, NY = 125, 75
NT = 49
COPIED = ["X", "Y", "depth", "time", "projection_stere", "u", "v"]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def window(var):
    return tuple(
        slice(X0, X0 + NX) if d == "X" else slice(Y0, Y0 + NY) if d == "Y"
        else slice(0, NT) if d == "time" else slice(None)
        for d in var.dimensions
    )


def crop(src, floor, dst):
    # The sea floor file's grid must be the surface file's: same X, Y on the crop.
    fx, fy = floor["X"][:], floor["Y"][:]
    x, y = src["X"][X0:X0 + NX], src["Y"][Y0:Y0 + NY]
    fi, fj = int(np.searchsorted(fx, x[0])), int(np.searchsorted(fy, y[0]))
    assert np.array_equal(fx[fi:fi + NX], x) and np.array_equal(fy[fj:fj + NY], y), "grids differ"
    out = netCDF4.Dataset(dst, "w", format="NETCDF3_CLASSIC")
    for name in ("Conventions", "title", "type"):
        out.setncattr(name, src.getncattr(name))
    out.source = ("MET Norway NorKyst-800m surface currents 2015-11-16 00 UTC ... 2015-11-18 00 UTC, "
                  "subset norkyst800_subset_16Nov2015.nc shipped in OpenDrift 1.14.12's tests; h from "
                  "NorKyst-800m_ZDEPTHS_his_00_3Dsubset.nc (same grid) of the same tests")
    out.history = (src.getncattr("history") +
                   f"\nacs3d scripts/data/norkyst_tidal_crop.py: X[{X0}:{X0 + NX}], Y[{Y0}:{Y0 + NY}], "
                   f"time[0:{NT}], u v X Y depth time projection_stere, h from the 14 Jan 2016 file "
                   f"X[{fi}:{fi + NX}], Y[{fj}:{fj + NY}], NetCDF-3 classic")
    sizes = {"time": None, "depth": len(src.dimensions["depth"]), "Y": NY, "X": NX}
    for dim, size in sizes.items():
        out.createDimension(dim, size)
    for name in COPIED + ["h"]:
        var = floor[name] if name == "h" else src[name]
        var.set_auto_maskandscale(False)
        attrs = {k: var.getncattr(k) for k in var.ncattrs()}
        fill = attrs.pop("_FillValue", None)
        new = out.createVariable(name, var.dtype, var.dimensions, fill_value=fill)
        new.set_auto_maskandscale(False)
        for k, v in attrs.items():
            new.setncattr(k, v)
        if name == "h":
            new[:] = var[fj:fj + NY, fi:fi + NX]
        else:
            new[:] = var[window(var)] if var.dimensions else var.getValue()
    out.close()


def check(src):
    """Decoded values of the original file at sample points of the crop (crop indices)."""
    u, v = src["u"], src["v"]
    for var in (u, v):
        var.set_auto_maskandscale(True)
    points = []
    rng = np.random.default_rng(26)
    while len(points) < 24:
        t, j, i = int(rng.integers(0, NT)), int(rng.integers(0, NY)), int(rng.integers(0, NX))
        uu, vv = u[t, 0, Y0 + j, X0 + i], v[t, 0, Y0 + j, X0 + i]
        masked = bool(np.ma.is_masked(uu) or np.ma.is_masked(vv))
        points.append({"t": t, "k": 0, "j": j, "i": i,
                       "u": None if masked else float(uu), "v": None if masked else float(vv)})
    either = (np.ma.getmaskarray(u[0:NT, :, Y0:Y0 + NY, X0:X0 + NX]) |
              np.ma.getmaskarray(v[0:NT, :, Y0:Y0 + NY, X0:X0 + NX]))
    masked = [[int(either[t, k].sum()) for k in range(either.shape[1])] for t in range(NT)]
    return {
        "layout": "crop indices: t time, k depth level, j row (Y increasing), i column (X "
                  "increasing); u, v decoded by netCDF4-python from the original file",
        "X": src["X"][X0:X0 + NX].tolist(),
        "Y": src["Y"][Y0:Y0 + NY].tolist(),
        "depth": src["depth"][:].tolist(),
        "time": src["time"][0:NT].tolist(),
        "masked_u_or_v_per_time_and_level": masked,
        "points": points,
    }


def main():
    source, floor_source, folder = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(folder, exist_ok=True)
    src, floor = netCDF4.Dataset(source), netCDF4.Dataset(floor_source)
    nc = os.path.join(folder, "norkyst-800m-tidal.nc")
    crop(src, floor, nc)
    with open(os.path.join(folder, "norkyst-800m-tidal-check.json"), "w") as f:
        json.dump(check(src), f, indent=1)
        f.write("\n")
    print("source sha256", sha256(source))
    print("floor  sha256", sha256(floor_source))
    print("crop   sha256", sha256(nc), os.path.getsize(nc), "bytes")


if __name__ == "__main__":
    main()
