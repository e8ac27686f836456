#!/usr/bin/env python3
"""Reference values for the racing statistics of acs3d-stats (special functions, chi-squared and
t distributions, Friedman test, Conover's post-hoc, Wilcoxon signed-rank, paired t-test).

The generated JSON is committed, so CI needs no Python. To regenerate:

    pip install scipy numpy
    python3 scripts/racing_reference.py

which rewrites crates/acs3d-stats/tests/data/racing_reference.json. Random data comes from
numpy.random.default_rng with fixed seeds. The Conover critical difference and irace's survivor
rule are written out here from irace's R/race.R (`aux2_friedman`), with scipy's t quantile.
"""

import json
import pathlib

import numpy as np
import scipy
import scipy.special as sp
import scipy.stats as st

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/acs3d-stats/tests/data"
VERSIONS = {"scipy": scipy.__version__, "numpy": np.__version__}


def special_cases():
    cases = []
    for a in (0.5, 1.0, 1.5, 2.0, 3.7, 10.0, 25.5, 60.0, 150.0):
        for x in (1e-3, 0.1, 0.9, 2.0, 5.0, 12.0, 40.0, 100.0, 300.0):
            cases.append({"fn": "gammainc", "a": a, "x": x, "value": float(sp.gammainc(a, x))})
            cases.append({"fn": "gammaincc", "a": a, "x": x, "value": float(sp.gammaincc(a, x))})
    for x in (0.01, 0.3, 0.5, 1.0, 2.5, 7.3, 19.0, 33.3, 61.2, 170.5, 500.25):
        cases.append({"fn": "gammaln", "a": x, "x": 0.0, "value": float(sp.gammaln(x))})
    for a in (0.5, 1.0, 2.5, 9.0, 40.0, 120.0):
        for b in (0.5, 1.0, 3.0, 17.0):
            for x in (0.01, 0.2, 0.5, 0.8, 0.99):
                cases.append({"fn": "betainc", "a": a, "b": b, "x": x,
                              "value": float(sp.betainc(a, b, x))})
    for df in (1, 2, 3, 4, 7, 12, 30, 57, 120, 399):
        for x in (0.05, 0.5, 1.0, 3.0, 8.0, 20.0, 60.0, 150.0, 400.0):
            cases.append({"fn": "chi2_sf", "a": df, "x": x, "value": float(st.chi2.sf(x, df))})
        for t in (-3.0, -0.4, 0.0, 0.7, 1.5, 2.2, 4.0, 9.0, 30.0):
            cases.append({"fn": "t_sf", "a": df, "x": t, "value": float(st.t.sf(t, df))})
        for q in (0.001, 0.025, 0.1, 0.5, 0.8, 0.95, 0.975, 0.995, 0.9999):
            cases.append({"fn": "t_ppf", "a": df, "x": q, "value": float(st.t.ppf(q, df))})
            cases.append({"fn": "chi2_ppf", "a": df, "x": q, "value": float(st.chi2.ppf(q, df))})
    for c in cases:
        c.setdefault("b", 0.0)
    return cases


def irace_survivors(rows, alpha):
    """irace's aux2_friedman survivor rule (k >= 3) with scipy's t quantile."""
    m = np.asarray(rows)
    n, k = m.shape
    r = np.apply_along_axis(st.rankdata, 1, m)
    R = r.sum(axis=0)
    o = np.argsort(R, kind="stable")
    p = st.friedmanchisquare(*m.T).pvalue
    A = float((r ** 2).sum())
    crit = st.t.ppf(1 - alpha / 2, (n - 1) * (k - 1)) * np.sqrt(
        2 * (n * A - float((R ** 2).sum())) / ((n - 1) * (k - 1)))
    alive = [True] * k
    if p < alpha:
        alive = [False] * k
        alive[o[0]] = True
        for j in o[1:]:
            if abs(R[j] - R[o[0]]) > crit:
                break
            alive[j] = True
    return float(crit), alive


def friedman_cases():
    rng = np.random.default_rng(2026)
    cases = []
    for n in (2, 3, 5, 8, 12, 20, 40):
        for k in (3, 4, 6, 10):
            for ties in (False, True):
                shift = rng.uniform(0, 1.5, k)
                m = rng.normal(0, 1, (n, k)) + shift
                if ties:
                    m = np.round(m * 2) / 2
                m = np.round(m, 6)
                res = st.friedmanchisquare(*m.T)
                crit, alive = irace_survivors(m, 0.05)
                cases.append({"rows": m.tolist(), "statistic": float(res.statistic),
                              "p_value": float(res.pvalue), "critical_difference": crit,
                              "alive": alive})
    return cases


def paired_cases():
    rng = np.random.default_rng(7)
    cases = []
    for n in (3, 5, 9, 14, 25, 49, 60):
        for shift in (0.0, 0.4, 1.5):
            for ties in (False, True):
                x = rng.normal(0, 1, n)
                y = x + rng.normal(shift, 1, n)
                if ties:
                    x, y = np.round(x * 2) / 2, np.round(y * 2) / 2
                x, y = np.round(x, 6), np.round(y, 6)
                d = x - y
                nz = d[d != 0]
                if len(nz) == 0:
                    continue
                r_ties = len(np.unique(np.abs(nz))) < len(nz)
                exact = len(nz) < 50 and len(nz) == n and not r_ties
                w = st.wilcoxon(x, y, zero_method="wilcox", correction=True,
                                method="exact" if exact else "approx")
                case = {"x": x.tolist(), "y": y.tolist(), "wilcoxon_exact": exact,
                        "wilcoxon_p": float(w.pvalue)}
                for alt in ("two-sided", "less", "greater"):
                    t = st.ttest_rel(x, y, alternative=alt)
                    case["t"] = float(t.statistic)
                    case["t_p_" + alt] = float(t.pvalue)
                cases.append(case)
    return cases


def dump(payload):
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "racing_reference.json"
    path.write_text(json.dumps({"versions": VERSIONS, **payload}, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    dump({"special": special_cases(), "friedman": friedman_cases(), "paired": paired_cases()})
