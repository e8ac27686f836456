#!/usr/bin/env python3
"""Write the tiny CF-NetCDF current fixtures of the runner's tests and their expected values.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install netCDF4==1.7.5.1.post1 numpy
    /tmp/venv/bin/python scripts/data/cf_fixture.py crates/acs3d/tests/data/currents

Writes, into the folder given:
  tiny-classic.nc   NetCDF-3 classic (CDF-1)
  tiny-nc4.nc       NetCDF-4 (HDF5), deflate + shuffle, chunked, as MET Norway's files are
  degrees.nc        the same currents on a longitude/latitude grid (must be refused where
                    metres are needed)
  unnamed.nc        the same currents without standard_name (found only by name)
  nofill.nc         NetCDF-3 without _FillValue: u's fills are the NetCDF default fill, v's
                    are a missing_value, and v has a valid_range that one raw value (1500)
                    lies outside
  expected.json     every value decoded by netCDF4-python (an independent reader: the Unidata
                    C library), for the Rust reader's tests to compare against

The currents are packed int16 with scale_factor, add_offset and _FillValue, the variables have
names a reader can't guess (`water_u`, `water_v`), so they must be found by `standard_name`, and
the Y axis decreases (north row first), so a reader must reorder it. The values are made up.
"""

import json
import os
import sys

import netCDF4
import numpy as np

NX, NY, NZ, NT = 4, 3, 3, 2
X = 500_000.0 + 800.0 * np.arange(NX)
Y = 7_000_000.0 - 800.0 * np.arange(NY)  # decreasing
DEPTH = np.array([0.0, 10.0, 50.0])
TIME = np.array([1452729600.0, 1452733200.0])  # 2016-01-14T00:00Z and 01:00Z
SCALE, OFFSET, FILL = 0.001, 0.25, -32767


def raw_currents():
    """int16 packed u and v, time × depth × y × x, with land and below-seabed cells filled."""
    t, z, y, x = np.meshgrid(
        np.arange(NT), np.arange(NZ), np.arange(NY), np.arange(NX), indexing="ij"
    )
    u = (100 * x - 50 * y + 20 * z + 7 * t - 120).astype(np.int16)
    v = (-30 * x + 90 * y - 40 * z - 11 * t + 60).astype(np.int16)
    land = (x == 0) & (y == 0)  # a coast corner at every depth
    seabed = (z == 2) & (x == NX - 1)  # the deepest level is below the seabed on one column
    for a in (u, v):
        a[land | seabed] = FILL
    return u, v


def write(path, fmt, degrees=False, unnamed=False, nofill=False):
    ds = netCDF4.Dataset(path, "w", format=fmt)
    ds.Conventions = "CF-1.6"
    ds.title = "acs3d test fixture: made-up currents"
    ds.createDimension("time", None)
    ds.createDimension("depth", NZ)
    ds.createDimension("Y", NY)
    ds.createDimension("X", NX)
    nc4 = fmt == "NETCDF4"
    opts = {"zlib": True, "shuffle": True, "complevel": 3} if nc4 else {}

    def var(name, dtype, dims, attrs, data, **kw):
        extra = dict(opts)
        extra.update(kw)
        v = ds.createVariable(name, dtype, dims, **extra)
        for k, val in attrs.items():
            v.setncattr(k, val)
        v.set_auto_maskandscale(False)
        v[:] = data

    if degrees:
        var("X", "f8", ("X",), {"units": "degrees_east", "standard_name": "longitude"},
            5.0 + 0.01 * np.arange(NX))
        var("Y", "f8", ("Y",), {"units": "degrees_north", "standard_name": "latitude"},
            62.0 - 0.01 * np.arange(NY))
    else:
        var("X", "f8", ("X",), {"units": "m", "axis": "X",
                                "standard_name": "projection_x_coordinate"}, X)
        var("Y", "f8", ("Y",), {"units": "m", "axis": "Y",
                                "standard_name": "projection_y_coordinate"}, Y)
    var("depth", "f8", ("depth",), {"units": "m", "positive": "down", "axis": "Z",
                                    "standard_name": "depth"}, DEPTH)
    var("time", "f8", ("time",), {"units": "seconds since 1970-01-01 00:00:00",
                                  "calendar": "gregorian", "standard_name": "time"}, TIME)
    h = 20.0 + 10.0 * np.arange(NX)[None, :] + 5.0 * np.arange(NY)[:, None]
    var("h", "f8", ("Y", "X"), {"units": "meter",
                                "standard_name": "sea_floor_depth_below_sea_level"}, h)
    u, v = raw_currents()
    chunk = {"chunksizes": (1, NZ, 2, 2)} if nc4 else {}
    for name, std, data in (("water_u", "x_sea_water_velocity", u),
                            ("water_v", "y_sea_water_velocity", v)):
        attrs = {"units": "meter second-1", "standard_name": std,
                 "scale_factor": np.float32(SCALE), "add_offset": np.float32(OFFSET)}
        if unnamed:
            del attrs["standard_name"]
        fill = np.int16(FILL)
        if nofill:
            fill = False  # no _FillValue attribute: FILL is then the NetCDF default fill
            if name == "water_v":
                attrs["missing_value"] = np.int16(FILL)
                attrs["valid_range"] = np.array([-1000, 1000], dtype=np.int16)
                data = data.copy()
                data[0, 0, 1, 1] = 1500
        var(name, "i2", ("time", "depth", "Y", "X"), attrs, data, fill_value=fill, **chunk)
    ds.close()


def decoded(path):
    """Values as netCDF4-python decodes them (mask, then scale and offset), y as in the file."""
    ds = netCDF4.Dataset(path)
    out = {}
    for name in ("water_u", "water_v"):
        data = ds[name][:]
        out[name] = [[None if m else float(x) for x, m in zip(row.data.ravel().tolist(),
                                                              np.ma.getmaskarray(row).ravel())]
                     for row in data]
    out["X"] = ds["X"][:].tolist()
    out["Y"] = ds["Y"][:].tolist()
    out["depth"] = ds["depth"][:].tolist()
    out["time"] = ds["time"][:].tolist()
    out["time_iso"] = [d.strftime("%Y-%m-%dT%H:%M:%SZ")
                       for d in netCDF4.num2date(ds["time"][:], ds["time"].units)]
    out["h"] = ds["h"][:].ravel().tolist()
    out["file_format"] = ds.file_format
    ds.close()
    return out


def main():
    folder = sys.argv[1]
    os.makedirs(folder, exist_ok=True)
    files = {"tiny-classic.nc": "NETCDF3_CLASSIC", "tiny-nc4.nc": "NETCDF4"}
    for name, fmt in files.items():
        write(os.path.join(folder, name), fmt)
    write(os.path.join(folder, "degrees.nc"), "NETCDF3_CLASSIC", degrees=True)
    write(os.path.join(folder, "unnamed.nc"), "NETCDF3_CLASSIC", unnamed=True)
    write(os.path.join(folder, "nofill.nc"), "NETCDF3_CLASSIC", nofill=True)
    expected = {
        "layout": "water_u/water_v: per time step, depth × y × x flattened as in the file "
                  "(y decreasing); null = masked",
        "files": {name: decoded(os.path.join(folder, name)) for name in files},
    }
    expected["files"]["nofill.nc"] = decoded(os.path.join(folder, "nofill.nc"))
    a, b = (expected["files"][n] for n in files)
    assert {k: v for k, v in a.items() if k != "file_format"} == \
           {k: v for k, v in b.items() if k != "file_format"}, "formats decode alike"
    with open(os.path.join(folder, "expected.json"), "w") as f:
        json.dump(expected, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
