#!/usr/bin/env python3
"""Across replications: acs3d tune's elites against irace's (docs/tuning.md).

Usage: summary.py WORK_DIR [VARIANT]
  WORK_DIR  the folder of scripts/irace/replicate.sh (tune-S/test.csv and irace-S/sweep/runs.csv
            for every seed S it ran)
  VARIANT   the tuned variant (default improved)

One tuning run gives one elite, so a single comparison of two elites mostly measures the luck of
the two tuning runs. This treats each tuning run as one observation: per seed and scenario, each
elite's mean gap and optimal runs over the test seeds; then, per scenario, the two-sided
Mann-Whitney U test (scipy, asymptotic) of the per-tuning mean gaps and the one-sided one for
"acs3d tune's elites are worse", and the count of seeds on which each elite was significantly
better (compare.py's one-sided test at 0.05).
"""

import os
import statistics
import sys

from scipy.stats import mannwhitneyu

# compare.py's reader (same folder: Python puts the script's folder on the path).
from compare import gaps


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    work = sys.argv[1]
    variant = sys.argv[2] if len(sys.argv) == 3 else "improved"
    seeds = sorted(
        int(d[len("tune-"):])
        for d in os.listdir(work)
        if d.startswith("tune-") and d[len("tune-"):].isdigit()
        and os.path.isfile(os.path.join(work, d, "test.csv"))
        and os.path.isfile(os.path.join(work, f"irace-{d[len('tune-'):]}", "sweep", "runs.csv"))
    )
    if not seeds:
        sys.exit(f"{work}: no seed with both tune-S/test.csv and irace-S/sweep/runs.csv")
    per = {}  # scenario -> list of (seed, ours, theirs, which is better)
    for s in seeds:
        ours = gaps(os.path.join(work, f"tune-{s}", "test.csv"), lambda r: r["variant"] == variant)
        theirs = gaps(os.path.join(work, f"irace-{s}", "sweep", "runs.csv"), lambda r: True)
        if sorted(ours) != sorted(theirs):
            sys.exit(f"seed {s}: scenarios differ")
        for scenario in ours:
            keys = sorted(ours[scenario])
            if keys != sorted(theirs[scenario]):
                sys.exit(f"seed {s} {scenario}: seed indices differ")
            x = [ours[scenario][k] for k in keys]
            y = [theirs[scenario][k] for k in keys]
            p_irace = mannwhitneyu(y, x, alternative="less", method="asymptotic").pvalue
            p_ours = mannwhitneyu(x, y, alternative="less", method="asymptotic").pvalue
            verdict = "irace" if p_irace < 0.05 else ("acs3d tune" if p_ours < 0.05 else "neither")
            per.setdefault(scenario, []).append((s, x, y, verdict))
    print(f"{len(seeds)} replications (seeds {seeds[0]} … {seeds[-1]}), variant {variant}")
    print()
    print("| scenario | seed | acs3d tune mean gap (optimal runs) | irace mean gap (optimal runs) "
          "| better (one-sided MW, 0.05) |")
    print("|---|---|---|---|---|")
    for scenario in sorted(per):
        for s, x, y, verdict in per[scenario]:
            print(f"| {scenario} | {s} | {100 * statistics.mean(x):.3f} % "
                  f"({sum(g < 1e-12 for g in x)}/{len(x)}) | {100 * statistics.mean(y):.3f} % "
                  f"({sum(g < 1e-12 for g in y)}/{len(y)}) | {verdict} |")
    print()
    print("| scenario | tunings each | median of per-tuning mean gaps, acs3d tune / irace "
          "| p two-sided | p (acs3d tune worse) | seeds irace better / acs3d tune better |")
    print("|---|---|---|---|---|---|")
    for scenario in sorted(per):
        ours = [statistics.mean(x) for _, x, _, _ in per[scenario]]
        theirs = [statistics.mean(y) for _, _, y, _ in per[scenario]]
        p_two = mannwhitneyu(ours, theirs, alternative="two-sided", method="asymptotic").pvalue
        p_worse = mannwhitneyu(theirs, ours, alternative="less", method="asymptotic").pvalue
        wins_irace = sum(v == "irace" for *_, v in per[scenario])
        wins_ours = sum(v == "acs3d tune" for *_, v in per[scenario])
        print(f"| {scenario} | {len(ours)} | {100 * statistics.median(ours):.3f} % / "
              f"{100 * statistics.median(theirs):.3f} % | {p_two:.3g} | {p_worse:.3g} "
              f"| {wins_irace} / {wins_ours} |")


if __name__ == "__main__":
    main()
