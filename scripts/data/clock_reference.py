#!/usr/bin/env python3
"""An independent implementation of the time-dependent rule (docs/currents.md, eqs. (C3)-(C6))
and of the earliest-arrival optimum, on the shipped NorKyst-800m tidal series.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install netCDF4==1.7.5.1.post1 numpy
    /tmp/venv/bin/python scripts/data/clock_reference.py \
        crates/acs3d/data/norkyst-800m-tidal.nc crates/acs3d/tests/data/currents/clock-expected.json

It reads u and v with netCDF4-python (the Unidata C library decodes the packing and the fill
values; nothing of acs3d's reader is used) and writes, for several departures, the earliest
arrival over a lattice that the runner's test builds through acs3d's engine
(`clock_reference` in crates/acs3d/tests/): a straight line along the grid's X at row 60 plus
250 m (start X[2] + 250 m, 88 planes 750 m apart, 66 km), 21 lateral nodes 750 m apart
(corridor 7 500 m), one level at 5 m depth over a flat deep sea floor (so that no segment
touches the seabed), heading at most 60 degrees (a move changes the lateral index by at most
one), the vehicle at 1 m/s through the water, 4 pieces per segment.

Offsets of 250 m from the grid lines and 750 m spacings keep every piece midpoint off the
grid lines, where the "missing corner with a zero weight" rule would make the two readers'
last-bit rounding matter.

The rule, as docs/currents.md states it: a segment is cut into n pieces of length l; piece j
is entered at time t; s1 = ground speed (C1) with the current at its midpoint at time t,
tau1 = l / s1; s2 = (C1) at the same midpoint at t + tau1/2; the piece takes l / s2. The
current is bilinear in x and y (a corner with a non-zero weight must have a value), linear in
time between steps (a step with a non-zero weight must have a value). A piece whose t or
t + tau1/2 is outside the steps, with no current, a negative radicand or s <= 0 is impassable
then. A segment is in the graph when every piece midpoint has a current in every step. Each
node's label is the earliest arrival over its predecessors' moves started at their labels.
"""

import datetime
import json
import math
import sys

import netCDF4
import numpy as np

ROW, COL0, OFFSET = 60, 2, 250.0
INTERVALS, SPACING = 88, 750.0
HALF = 10  # lateral nodes each side
SPEED, SAMPLES = 1.0, 4
DEPARTURES = ["2015-11-16T00:00:00Z", "2015-11-16T03:00:00Z", "2015-11-16T06:00:00Z",
              "2015-11-16T07:30:00Z", "2015-11-16T12:00:00Z", "2015-11-16T18:00:00Z"]


def load(path):
    d = netCDF4.Dataset(path)
    x, y = np.asarray(d["X"][:], dtype=float), np.asarray(d["Y"][:], dtype=float)
    times = np.asarray(d["time"][:], dtype=float)
    u = np.ma.filled(d["u"][:, 0].astype(float), np.nan)
    v = np.ma.filled(d["v"][:, 0].astype(float), np.nan)
    return x, y, times, u, v


class Field:
    def __init__(self, x, y, times, u, v):
        self.x, self.y, self.times, self.u, self.v = x, y, times, u, v
        self.has_all = ~(np.isnan(u).any(0) | np.isnan(v).any(0))

    def locate(self, axis, p):
        if p < axis[0] or p > axis[-1]:
            return None
        i = min(max(int(np.searchsorted(axis, p, side="right")) - 1, 0), len(axis) - 2)
        return i, (p - axis[i]) / (axis[i + 1] - axis[i])

    def corners(self, px, py):
        cx, cy = self.locate(self.x, px), self.locate(self.y, py)
        if cx is None or cy is None:
            return None
        (i, fx), (j, fy) = cx, cy
        out = []
        for (ci, cj, w) in ((i, j, (1 - fx) * (1 - fy)), (i + 1, j, fx * (1 - fy)),
                            (i, j + 1, (1 - fx) * fy), (i + 1, j + 1, fx * fy)):
            if w != 0.0:
                out.append((ci, cj, w))
        return out

    def step_value(self, corners, k):
        su = sv = 0.0
        for ci, cj, w in corners:
            a, b = self.u[k, cj, ci], self.v[k, cj, ci]
            if math.isnan(a) or math.isnan(b):
                return None
            su += w * a
            sv += w * b
        return su, sv

    def at(self, corners, t):
        """The current at time t (seconds since 1970), or 'time' / None (no data)."""
        ts = self.times
        if t < ts[0] or t > ts[-1]:
            return "time"
        i = min(max(int(np.searchsorted(ts, t, side="right")) - 1, 0), len(ts) - 2)
        f = (t - ts[i]) / (ts[i + 1] - ts[i])
        if f == 0.0:
            return self.step_value(corners, i)
        if f == 1.0:
            return self.step_value(corners, i + 1)
        a, b = self.step_value(corners, i), self.step_value(corners, i + 1)
        if a is None or b is None:
            return None
        return a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])

    def data_everywhere(self, corners):
        return corners is not None and all(self.has_all[cj, ci] for ci, cj, _ in corners)


def ground_speed(c, e):
    along = c[0] * e[0] + c[1] * e[1]
    radicand = SPEED * SPEED - (c[0] ** 2 + c[1] ** 2) + along * along
    if radicand < 0:
        return None
    s = along + math.sqrt(radicand)
    return s if s > 0 else None


def pieces(p, q):
    d = (q[0] - p[0], q[1] - p[1])
    length = math.hypot(*d)
    e = (d[0] / length, d[1] / length, 0.0)
    return [(p[0] + (j + 0.5) / SAMPLES * d[0], p[1] + (j + 0.5) / SAMPLES * d[1])
            for j in range(SAMPLES)], e, length / SAMPLES


def segment_time(field, mids, e, l, t0):
    t = t0
    for corners in mids:
        c1 = field.at(corners, t)
        if c1 is None or c1 == "time":
            return None
        s1 = ground_speed(c1, e)
        if s1 is None:
            return None
        c2 = field.at(corners, t + l / s1 / 2)
        if c2 is None or c2 == "time":
            return None
        s2 = ground_speed(c2, e)
        if s2 is None:
            return None
        t += l / s2
    return t - t0


def lattice(field):
    x0 = field.x[COL0] + OFFSET
    y0 = field.y[ROW] + OFFSET
    node = lambda plane, i: (x0 + plane * SPACING, y0 + (i - HALF) * SPACING)
    moves = {}  # (plane, i, i') -> (corners of the pieces, e, l)
    for plane in range(INTERVALS):
        sources = [HALF] if plane == 0 else range(2 * HALF + 1)
        for i in sources:
            targets = [HALF] if plane + 1 == INTERVALS else range(2 * HALF + 1)
            for k in targets:
                if abs(k - i) > 1:  # heading 60 degrees: tan(60) * 750 m < 2 * 750 m
                    continue
                mids, e, l = pieces(node(plane, i), node(plane + 1, k))
                corners = [field.corners(*m) for m in mids]
                if all(field.data_everywhere(c) for c in corners):
                    moves[(plane, i, k)] = (corners, e, l)
    return moves


def earliest(field, moves, departure):
    labels = {HALF: departure}
    parents = []
    for plane in range(INTERVALS):
        nxt, par = {}, {}
        for (p, i, k), (corners, e, l) in moves.items():
            if p != plane or i not in labels:
                continue
            dt = segment_time(field, corners, e, l, labels[i])
            if dt is None:
                continue
            arrival = labels[i] + dt
            if k not in nxt or arrival < nxt[k]:
                nxt[k], par[k] = arrival, i
        labels = nxt
        parents.append(par)
    if HALF not in labels:
        return None
    path = [HALF]
    for plane in range(INTERVALS - 1, -1, -1):
        path.append(parents[plane][path[-1]])
    return labels[HALF] - departure, list(reversed(path))


def main():
    nc, out = sys.argv[1], sys.argv[2]
    field = Field(*load(nc))
    moves = lattice(field)
    results = []
    for iso in DEPARTURES:
        when = datetime.datetime.fromisoformat(iso.replace("Z", "+00:00")).timestamp()
        found = earliest(field, moves, when)
        travel, path = found if found else (None, None)
        results.append({"departure": iso, "travel_s": travel,
                        "lateral_offsets": [i - HALF for i in path] if path else None})
        print(iso, travel)
    doc = {
        "about": "earliest arrival over the lattice of scripts/data/clock_reference.py on "
                 "crates/acs3d/data/norkyst-800m-tidal.nc, by that script (netCDF4-python, numpy)",
        "row": ROW, "first_column": COL0, "offset_m": OFFSET, "intervals": INTERVALS,
        "spacing_m": SPACING, "half_width": HALF, "speed_mps": SPEED, "samples": SAMPLES,
        "depth_m": 5.0, "max_heading_deg": 60.0, "moves_in_graph": len(moves),
        "departures": results,
    }
    with open(out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
