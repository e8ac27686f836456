#!/usr/bin/env python3
"""Reference values for `acs3d anytime`, computed independently of the Rust code.

Reads crates/acs3d/tests/data/anytime/{runs,convergence}.csv (a small real sweep, made from
experiment-source.toml beside them) and writes crates/acs3d/tests/data/anytime/reference.json:
per scenario × variant × cell and gap target ε, COCO's ERT and the 10 %/90 % quantiles of 1000
simulated restarts; per budget the runtime ECDF (share of (run, target) pairs reached) and
IOHprofiler's continuous-target ECDF; and the ECDF pooled over scenarios. The test
crates/acs3d/tests/anytime.rs checks `acs3d anytime` against it. To regenerate:

    pip install numpy
    python3 scripts/anytime_reference.py

Definitions (docs/anytime.md): evaluations = the `evaluations` column (ant constructions so far);
gap = (best_so_far - optimum) / optimum, taken as 0 when at most 1e-12 (rounding); a run reaches
ε at the first row whose gap <= ε; ERT = (sum of first hits of successful runs + budgets of the
others) / successes; a simulated restart draws runs uniformly (Xoshiro256++ seeded from a u64 by
SplitMix64, indices by Lemire's multiply-and-reject, as rand_xoshiro and acs3d-stats do) until a
successful one, adding the budgets of the unsuccessful draws; target k (0-based) uses seed 1 + k;
quantiles are numpy's linear ones.
"""

import csv
import json
import math
import pathlib

import numpy as np

DATA = pathlib.Path(__file__).resolve().parent.parent / "crates/acs3d/tests/data/anytime"
MASK = (1 << 64) - 1
EPSILONS = [10 ** (-k / 5) for k in range(21)] + [0.0]
DRAWS = 1000
SEED = 1


def splitmix64_stream(seed):
    x = seed
    while True:
        x = (x + 0x9E3779B97F4A7C15) & MASK
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        yield z ^ (z >> 31)


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & MASK


class Xoshiro256pp:
    def __init__(self, seed):
        sm = splitmix64_stream(seed)
        self.s = [next(sm) for _ in range(4)]

    def next_u64(self):
        s = self.s
        result = (rotl((s[0] + s[3]) & MASK, 23) + s[0]) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        return result

    def below(self, n):
        m = self.next_u64() * n
        if (m & MASK) < n:
            threshold = ((1 << 64) - n) % n
            while (m & MASK) < threshold:
                m = self.next_u64() * n
        return m >> 64


def load():
    runs = {}
    order = []
    for r in csv.DictReader(open(DATA / "runs.csv")):
        rid = int(r["run_id"])
        runs[rid] = {
            "key": (r["scenario"], r["variant"], r["cell"]),
            "optimum": float(r["optimum"]),
            "budget": int(r["ants"]) * int(r["iterations"]),
            "rows": [],
        }
        order.append(rid)
    for r in csv.DictReader(open(DATA / "convergence.csv")):
        run = runs[int(r["run_id"])]
        e = int(r["evaluations"])
        run["budget"] = e
        if r["best_so_far"] != "":
            g = (float(r["best_so_far"]) - run["optimum"]) / run["optimum"]
            run["rows"].append((e, 0.0 if g <= 1e-12 else g))
    return runs, order


def first_hit(run, eps):
    for e, g in run["rows"]:
        if g <= eps:
            return e
    return None


def gap_at(run, b):
    best = None
    for e, g in run["rows"]:
        if e <= b:
            best = g if best is None else min(best, g)
    return best


def ert_and_range(group, eps, seed):
    hits = [first_hit(r, eps) for r in group]
    budgets = [r["budget"] for r in group]
    succ = sum(h is not None for h in hits)
    if succ == 0:
        return None, None, None, 0
    total = sum(h if h is not None else b for h, b in zip(hits, budgets))
    rng = Xoshiro256pp(seed)
    lengths = []
    for _ in range(DRAWS):
        length = 0
        while True:
            i = rng.below(len(group))
            if hits[i] is not None:
                length += hits[i]
                break
            length += budgets[i]
        lengths.append(float(length))
    low, high = np.quantile(np.array(lengths), [0.1, 0.9])
    return total / succ, float(low), float(high), succ


def grid(max_budget):
    out = []
    j = 0
    while True:
        b = int(math.floor(10 ** (j / 20) + 0.5))
        if b > max_budget:
            break
        if not out or out[-1] != b:
            out.append(b)
        j += 1
    if max_budget > 0 and out[-1] != max_budget:
        out.append(max_budget)
    return out


def ecdf(group, label):
    positive = [e for e in EPSILONS if e > 0]
    lb, ub = math.log10(min(positive)), math.log10(max(positive))
    rows = []
    for b in grid(max(r["budget"] for r in group)):
        pairs = len(group) * len(EPSILONS)
        reached = sum(1 for r in group for e in EPSILONS if (h := first_hit(r, e)) is not None and h <= b)
        precision = 0.0
        for r in group:
            y = gap_at(r, b)
            if y is None:
                continue
            norm = 0.0 if y == 0 else min(1.0, max(0.0, (math.log10(y) - lb) / (ub - lb)))
            precision += 1.0 - norm
        rows.append({"scenario": label[0], "variant": label[1], "cell": label[2], "evaluations": b,
                     "pairs": pairs, "reached": reached, "share": reached / pairs,
                     "log_precision": precision / len(group)})
    return rows


def main():
    runs, order = load()
    groups = {}
    for rid in order:
        groups.setdefault(runs[rid]["key"], []).append(runs[rid])
    ert_rows, ecdf_rows = [], []
    for key, group in groups.items():
        for k, eps in enumerate(EPSILONS):
            e, lo, hi, succ = ert_and_range(group, eps, SEED + k)
            ert_rows.append({"scenario": key[0], "variant": key[1], "cell": key[2], "epsilon": eps,
                             "target": group[0]["optimum"] * (1 + eps), "runs": len(group),
                             "successes": succ, "ert": e, "ert_low": lo, "ert_high": hi})
        ecdf_rows.extend(ecdf(group, key))
    pooled = {}
    for key, group in groups.items():
        pooled.setdefault((key[1], key[2]), []).extend(group)
    for (variant, cell), group in pooled.items():
        ecdf_rows.extend(ecdf(group, ("*", variant, cell)))
    # One row per line: a reviewable diff when the reference changes.
    def rows(name, items):
        return f' "{name}": [\n' + ",\n".join("  " + json.dumps(r) for r in items) + "\n ]"
    head = json.dumps({"generator": "scripts/anytime_reference.py", "numpy": np.__version__})
    text = head[:-1] + ",\n" + rows("ert", ert_rows) + ",\n" + rows("ecdf", ecdf_rows) + "\n}\n"
    json.loads(text)
    (DATA / "reference.json").write_text(text)
    print(f"{len(ert_rows)} ERT rows, {len(ecdf_rows)} ECDF rows -> {DATA / 'reference.json'}")


if __name__ == "__main__":
    main()
