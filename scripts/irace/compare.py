#!/usr/bin/env python3
"""irace's elite against acs3d tune's elite on the same test seeds (docs/tuning.md).

Usage: compare.py TEST_CSV VARIANT RUNS_CSV
  TEST_CSV  acs3d tune's test.csv (columns variant, scenario, seed_index, seed, gap)
  VARIANT   the tuned variant whose rows of TEST_CSV are acs3d tune's elite
  RUNS_CSV  runs.csv of `acs3d sweep` on irace's elite at the same seeds

Prints a Markdown table per scenario: both medians and the one-sided Mann-Whitney U p-values
(scipy, asymptotic with tie and continuity correction) for "irace's gap is lower" and for
"acs3d tune's gap is lower". Runs are paired by seed index; a missing or extra seed is an error.
"""

import csv
import statistics
import sys

from scipy.stats import mannwhitneyu


def gaps(path, keep):
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if keep(row):
                gap = float(row["gap"]) if row["gap"] else 1e9
                out.setdefault(row["scenario"], {})[row["seed_index"]] = gap
    return out


def optimal(gaps):
    """Runs that found the exact optimum (a gap below 1e-12), as "k/n"."""
    return f"{sum(1 for g in gaps if g < 1e-12)}/{len(gaps)}"


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    test_csv, variant, runs_csv = sys.argv[1:]
    ours = gaps(test_csv, lambda r: r["variant"] == variant)
    theirs = gaps(runs_csv, lambda r: True)
    if sorted(ours) != sorted(theirs):
        sys.exit(f"scenarios differ: {sorted(ours)} vs {sorted(theirs)}")
    print("| scenario | n | acs3d tune median gap (optimal runs) | irace median gap (optimal runs) "
          "| p (irace lower) | p (acs3d tune lower) |")
    print("|---|---|---|---|---|---|")
    for scenario in sorted(ours):
        a, b = ours[scenario], theirs[scenario]
        if sorted(a) != sorted(b):
            sys.exit(f"{scenario}: seed indices differ")
        x = [a[k] for k in sorted(a)]
        y = [b[k] for k in sorted(a)]
        p_irace = mannwhitneyu(y, x, alternative="less", method="asymptotic").pvalue
        p_ours = mannwhitneyu(x, y, alternative="less", method="asymptotic").pvalue
        print(f"| {scenario} | {len(x)} | {100 * statistics.median(x):.3f} % ({optimal(x)}) "
              f"| {100 * statistics.median(y):.3f} % ({optimal(y)}) | {p_irace:.3g} | {p_ours:.3g} |")


if __name__ == "__main__":
    main()
