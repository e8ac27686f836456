#!/usr/bin/env python3
"""Reference values for the acs3d-stats tests (Mann-Whitney U, Fisher's exact test, normal tail,
Holm, quantiles).

The generated JSON is committed, so CI needs no Python. To regenerate:

    pip install scipy numpy statsmodels mpmath
    python3 scripts/stats_reference.py [NAME...]

which rewrites crates/acs3d-stats/tests/data/{mannwhitney,fisher,holm,normal,descriptive}_reference.json
(only the NAMEs given, e.g. `fisher`, when there are any; fisher needs scipy alone).
All random data comes from numpy.random.default_rng with the fixed seeds below, so the output is
reproducible for a given scipy/numpy/statsmodels version (recorded in each file's "versions").
Fisher's exact test: scipy.stats.fisher_exact on crafted 2x2 tables (zeros, all successes, ties,
400 vs 400, far tails) and seeded random ones, all three alternatives.
The Mann-Whitney references follow scipy.stats.mannwhitneyu with its defaults
(use_continuity=True, method="auto"), plus a few cases with method forced to "exact" or
"asymptotic".
"""

import json
import pathlib
import sys

import numpy as np
import scipy
import scipy.stats

try:  # not needed for `fisher` alone
    import mpmath
    import statsmodels
    from statsmodels.stats.multitest import multipletests
except ImportError:
    mpmath = statsmodels = multipletests = None

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/acs3d-stats/tests/data"
VERSIONS = {
    "scipy": scipy.__version__,
    "numpy": np.__version__,
    "statsmodels": statsmodels.__version__ if statsmodels else None,
    "mpmath": mpmath.__version__ if mpmath else None,
}
ALTERNATIVES = ["two-sided", "less", "greater"]


def r6(a):
    """Round to 6 decimals so the JSON decimal strings parse to the same f64 everywhere."""
    return [float(round(float(v), 6)) for v in a]


def auto_method(x, y):
    """scipy's _mwu_choose_method: asymptotic if both n > 8 or if there are ties."""
    ties = len(set(x + y)) < len(x) + len(y)
    if (len(x) > 8 and len(y) > 8) or ties:
        return "asymptotic"
    return "exact"


def mwu_case(name, x, y, method="auto"):
    case = {"name": name, "x": x, "y": y, "method": method}
    case["resolved_method"] = auto_method(x, y) if method == "auto" else method
    for alt in ALTERNATIVES:
        res = scipy.stats.mannwhitneyu(x, y, alternative=alt, method=method)
        case["u"] = float(res.statistic)
        case["p_" + alt.replace("-", "_")] = float(res.pvalue)
    return case


def mannwhitney_cases():
    rng = np.random.default_rng(20240601)
    cases = []
    sizes = [3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 20, 30, 40, 50]
    # Continuous samples (no ties), every size pair both ways round, with and without a shift.
    for n1 in sizes:
        for n2 in sizes:
            for shift in (0.0, 1.0):
                x = r6(rng.normal(shift, 1.0, n1))
                y = r6(rng.normal(0.0, 1.0, n2))
                cases.append(mwu_case(f"normal n1={n1} n2={n2} shift={shift}", x, y))
    # Ties: small integer values (asymptotic with tie correction, also for small n).
    for n1, n2 in [(3, 5), (5, 3), (8, 8), (8, 30), (30, 8), (20, 20), (50, 45), (45, 50), (12, 7)]:
        x = [float(v) for v in rng.integers(0, 5, n1)]
        y = [float(v) for v in rng.integers(1, 6, n2)]
        cases.append(mwu_case(f"ties n1={n1} n2={n2}", x, y))
    # Censored-like ties: many values equal to one large sentinel.
    x = [float(v) for v in rng.integers(10, 40, 20)] + [100.0] * 5
    y = [float(v) for v in rng.integers(20, 60, 15)] + [100.0] * 15
    cases.append(mwu_case("censored sentinel ties", x, y))
    # Fully separated samples: tiny p-values, exact and asymptotic, both orders.
    for n1, n2 in [(50, 50), (3, 50), (50, 3), (8, 50), (50, 8), (9, 50), (50, 9), (8, 8), (30, 20)]:
        lo = r6(rng.uniform(0.0, 1.0, n1))
        hi = r6(rng.uniform(2.0, 3.0, n2))
        cases.append(mwu_case(f"separated low n1={n1} n2={n2}", lo, hi))
        hi = r6(rng.uniform(2.0, 3.0, n1))
        lo = r6(rng.uniform(0.0, 1.0, n2))
        cases.append(mwu_case(f"separated high n1={n1} n2={n2}", hi, lo))
    # Far tails: forced exact for 50 vs 50 (p = 1/C(100, 50)), asymptotic for 200 vs 200.
    lo, hi = r6(rng.uniform(0.0, 1.0, 50)), r6(rng.uniform(2.0, 3.0, 50))
    cases.append(mwu_case("separated exact n1=50 n2=50", lo, hi, method="exact"))
    cases.append(mwu_case("separated exact n1=50 n2=50 reversed", hi, lo, method="exact"))
    lo, hi = r6(rng.uniform(0.0, 1.0, 200)), r6(rng.uniform(2.0, 3.0, 200))
    cases.append(mwu_case("separated n1=200 n2=200", hi, lo))
    # All values equal.
    cases.append(mwu_case("all equal", [1.0] * 10, [1.0] * 12))
    # Forced methods: exact beyond 8 (the DP), asymptotic for small samples.
    for n1, n2 in [(10, 12), (15, 9), (20, 25), (30, 30)]:
        x = r6(rng.normal(0.7, 1.0, n1))
        y = r6(rng.normal(0.0, 1.0, n2))
        cases.append(mwu_case(f"forced exact n1={n1} n2={n2}", x, y, method="exact"))
    for n1, n2 in [(3, 4), (6, 5), (8, 3)]:
        x = r6(rng.normal(0.5, 1.0, n1))
        y = r6(rng.normal(0.0, 1.0, n2))
        cases.append(mwu_case(f"forced asymptotic n1={n1} n2={n2}", x, y, method="asymptotic"))
    return cases


def fisher_case(name, table):
    case = {"name": name, "table": table}
    for alt in ALTERNATIVES:
        res = scipy.stats.fisher_exact(table, alternative=alt)
        case["p_" + alt.replace("-", "_")] = float(res.pvalue)
        odds = float(res.statistic)
        case["odds_ratio"] = None if np.isnan(odds) else ("inf" if np.isinf(odds) else odds)
    return case


def fisher_cases():
    """[[ok_variant, fail_variant], [ok_baseline, fail_baseline]] and other crafted tables."""
    crafted = [
        ("all zero", [[0, 0], [0, 0]]),
        ("empty row", [[0, 0], [3, 4]]),
        ("all success", [[30, 0], [30, 0]]),
        ("all success, unequal n", [[12, 0], [40, 0]]),
        ("all failure", [[0, 30], [0, 30]]),
        ("zero cell", [[30, 0], [25, 5]]),
        ("zero cell other row", [[20, 10], [30, 0]]),
        ("two zero cells", [[10, 0], [0, 10]]),
        ("two zero cells reversed", [[0, 10], [10, 0]]),
        ("one run each", [[1, 0], [0, 1]]),
        ("one run each, same", [[1, 0], [1, 0]]),
        ("symmetric tie", [[3, 1], [1, 3]]),
        ("at the mode", [[5, 5], [5, 5]]),
        ("classic tea", [[8, 2], [1, 5]]),
        ("scipy example", [[74, 31], [43, 32]]),
        ("30 vs 30 one failure more", [[29, 1], [28, 2]]),
        ("30 vs 30 few fail vs many", [[28, 2], [15, 15]]),
        ("30 vs 30 reversed", [[15, 15], [28, 2]]),
        ("unequal rows", [[9, 1], [30, 20]]),
        ("400 vs 400 close", [[390, 10], [380, 20]]),
        ("400 vs 400 far", [[400, 0], [200, 200]]),
        ("400 vs 400 extreme", [[400, 0], [0, 400]]),
        ("400 vs 400 at half", [[200, 200], [200, 200]]),
        ("400 vs 400 near half", [[210, 190], [190, 210]]),
        ("400 vs 1000", [[300, 100], [700, 300]]),
        ("1000 vs 1000", [[600, 400], [550, 450]]),
    ]
    cases = [fisher_case(name, t) for name, t in crafted]
    rng = np.random.default_rng(20261218)
    for n1, n2 in [(3, 3), (5, 8), (10, 10), (10, 30), (30, 30), (50, 20), (100, 100), (400, 400)]:
        for _ in range(6):
            s1 = rng.uniform(0.0, 1.0)
            s2 = min(1.0, max(0.0, s1 + rng.normal(0.0, 0.3)))
            a, c = int(rng.binomial(n1, s1)), int(rng.binomial(n2, s2))
            cases.append(fisher_case(f"random n1={n1} n2={n2}", [[a, n1 - a], [c, n2 - c]]))
    return cases


def holm_cases():
    rng = np.random.default_rng(7)
    cases = []
    for m in (1, 2, 3, 5, 10, 40):
        p = [float(v) for v in rng.uniform(0.0, 0.2, m) ** 2]
        cases.append(p)
    cases.append([0.01, 0.01, 0.04, 0.04, 0.5, 1.0, 0.0])
    cases.append([0.3, 0.6, 0.9, 0.2])
    cases.append([1e-300, 1e-12, 0.049, 0.051])
    return [{"p": p, "adjusted": [float(v) for v in multipletests(p, method="holm")[1]]} for p in cases]


def normal_cases():
    mpmath.mp.dps = 50
    zs = [-8.0, -3.0, -1.5, -0.5, 0.0, 1e-8, 0.3, 1.0, 1.5, 1.9, 1.99, 2.0, 2.01, 2.5, 3.0, 4.0,
          5.0, 6.5, 8.0, 10.0, 12.5, 15.0, 20.0, 25.0, 30.0, 35.0, 37.0, 37.5]
    zs += [float(v) for v in np.linspace(0.05, 9.95, 100)]
    return [{"z": z, "sf": float(mpmath.ncdf(-z)), "scipy_sf": float(scipy.special.ndtr(-z))} for z in zs]


def descriptive_cases():
    rng = np.random.default_rng(11)
    cases = []
    for n in (1, 2, 3, 4, 5, 10, 17, 50):
        x = r6(rng.normal(5.0, 2.0, n))
        # Scalar calls: numpy's vectorised path may differ from the scalar one by an ulp.
        case = {"x": x, "q1": float(np.percentile(x, 25)), "median": float(np.median(x)),
                "q3": float(np.percentile(x, 75)),
                "mean": float(np.mean(x))}
        if n > 1:
            case["sd"] = float(np.std(x, ddof=1))
        cases.append(case)
    return cases


def dump(name, payload):
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / name
    versions = {k: v for k, v in VERSIONS.items() if v is not None}
    path.write_text(json.dumps({"versions": versions, "cases": payload}, indent=1) + "\n")
    print(f"wrote {path} ({len(payload)} cases)")


GENERATORS = {
    "mannwhitney": mannwhitney_cases,
    "fisher": fisher_cases,
    "holm": holm_cases,
    "normal": normal_cases,
    "descriptive": descriptive_cases,
}

if __name__ == "__main__":
    names = sys.argv[1:] or list(GENERATORS)
    unknown = [n for n in names if n not in GENERATORS]
    if unknown:
        sys.exit(f"unknown reference {unknown[0]!r} (expected one of {', '.join(GENERATORS)})")
    for name in names:
        dump(f"{name}_reference.json", GENERATORS[name]())
