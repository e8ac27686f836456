#!/usr/bin/env python3
"""The IOHprofiler bridge, checked with the real tools (scripts/ioh/ci-test.sh runs this).

Usage: check.py SWEEP_DIR IOH_DIR
  SWEEP_DIR: a sweep folder after `acs3d anytime SWEEP_DIR` (anytime.csv, anytime_ecdf.csv)
  IOH_DIR:   `acs3d export SWEEP_DIR --format iohprofiler --out IOH_DIR`

1. The export has the layout IOHexperimenter itself writes: a tiny run of the `ioh` package's
   Analyzer logger is made and every key of its JSON (top level, scenario, run, best) must be in
   ours.
2. iohinspector's DataManager loads the export (every run, with its evaluations budget).
3. ERT: iohinspector's aggregate_running_time (fixed-target alignment, COCO's ERT) per algorithm
   and function must equal anytime.csv's `ert` at every target, to 1e-9 relative (∞ both ways).
   Its target grid is 50 log-spaced values; with f_min = 1e-4 and f_max = 10^5.8 they are
   10^(-4 + 0.2 i), so they hold our 21 positive targets; ε = 0 is checked on a linear grid from 0.
4. ECDF: iohinspector's get_data_ecdf (its continuous-target ECDF over [1e-4, 1]) at our budgets
   must equal anytime_ecdf.csv's `log_precision`, per algorithm and function and pooled over
   functions (scenario `*`), to 1e-9; and the discrete ECDF (`share`: pairs of run and target
   reached) is recomputed from iohinspector's fixed-budget alignment of the loaded data.
Exit status 0 when everything agrees, 1 otherwise (each disagreement printed).
"""

import csv
import json
import math
import pathlib
import sys
import tempfile

import numpy as np
import polars as pl

import ioh
from importlib.metadata import version
import iohinspector
from iohinspector import DataManager, aggregate_running_time, get_data_ecdf, align_data

TOL = 1e-9
failures = []


def close(a, b):
    if a is None or b is None or math.isinf(a) or math.isinf(b):
        return (a is None or math.isinf(a)) and (b is None or math.isinf(b))
    return abs(a - b) <= TOL * max(1.0, abs(b))


def fail(message):
    failures.append(message)
    print("MISMATCH:", message)


def num(text):
    return None if text == "" else float(text)


def algorithm_name(variant, cell, cells_of_variant):
    return f"{variant}@{cell}" if cells_of_variant[variant] > 1 else variant


def ioh_reference_keys():
    """The keys IOHexperimenter's own Analyzer logger writes."""
    with tempfile.TemporaryDirectory() as root:
        problem = ioh.get_problem(1, instance=1, dimension=2)
        logger = ioh.logger.Analyzer(root=root, folder_name="ref", algorithm_name="rs")
        problem.attach_logger(logger)
        for x in ([1.0, 2.0], [0.5, 0.5], [3.0, 1.0]):
            problem(x)
        logger.close()
        (path,) = pathlib.Path(root).glob("ref/*.json")
        doc = json.loads(path.read_text())
    scen = doc["scenarios"][0]
    run = scen["runs"][0]
    return set(doc), set(scen), set(run), set(run["best"])


def check_layout(ioh_dir):
    top, scen, run, best = ioh_reference_keys()
    files = sorted(pathlib.Path(ioh_dir).glob("*/IOHprofiler_f*_*.json"))
    if not files:
        fail(f"{ioh_dir}: no IOHprofiler_f*_*.json")
    for f in files:
        doc = json.loads(f.read_text())
        for have, want, where in [
            (set(doc), top, "top level"),
            (set(doc["scenarios"][0]), scen, "scenario"),
            (set(doc["scenarios"][0]["runs"][0]), run, "run"),
            (set(doc["scenarios"][0]["runs"][0]["best"]), best, "best"),
        ]:
            if not want <= have:
                fail(f"{f}: {where} lacks IOH's keys {sorted(want - have)}")
        if doc["maximization"] is not False or doc["attributes"] != ["evaluations", "raw_y"]:
            fail(f"{f}: maximization / attributes differ from IOH's minimisation layout")
    return len(files)


def main(sweep_dir, ioh_dir):
    sweep = pathlib.Path(sweep_dir)
    n_files = check_layout(ioh_dir)
    ert_rows = list(csv.DictReader(open(sweep / "anytime.csv")))
    ecdf_rows = list(csv.DictReader(open(sweep / "anytime_ecdf.csv")))
    runs = list(csv.DictReader(open(sweep / "runs.csv")))
    cells = {}
    for r in runs:
        cells.setdefault(r["variant"], set()).add(r["cell"])
    cells_of_variant = {v: len(c) for v, c in cells.items()}
    budget = {(r["scenario"], algorithm_name(r["variant"], r["cell"], cells_of_variant)):
              int(r["ants"]) * int(r["iterations"]) for r in runs}

    dm = DataManager()
    dm.add_folder(str(ioh_dir))
    if dm.n_runs != len(runs):
        fail(f"iohinspector loads {dm.n_runs} runs, runs.csv has {len(runs)}")
    data = dm.load(monotonic=True, include_meta_data=True)

    # ERT per algorithm × function.
    checked_ert = 0
    groups = sorted({(r["scenario"], algorithm_name(r["variant"], r["cell"], cells_of_variant))
                     for r in ert_rows})
    for scenario, alg in groups:
        sub = data.filter((pl.col("function_name") == scenario) & (pl.col("algorithm_name") == alg))
        eval_max = budget[(scenario, alg)]
        log_grid = aggregate_running_time(sub, f_min=1e-4, f_max=10 ** 5.8, scale_f_log=True,
                                          eval_max=eval_max, free_vars=["algorithm_name"])
        lin_grid = aggregate_running_time(sub, f_min=0.0, f_max=1.0, scale_f_log=False,
                                          eval_max=eval_max, free_vars=["algorithm_name"])
        for r in ert_rows:
            if (r["scenario"], algorithm_name(r["variant"], r["cell"], cells_of_variant)) != (scenario, alg):
                continue
            eps = float(r["epsilon"])
            table = log_grid if eps > 0 else lin_grid
            match = table[np.isclose(table["raw_y"], eps, rtol=1e-12, atol=0.0)]
            if len(match) != 1:
                fail(f"{scenario}/{alg}: iohinspector has no target {eps}")
                continue
            theirs = float(match["ERT"].iloc[0])
            ours = num(r["ert"])
            if not close(ours, theirs):
                fail(f"{scenario}/{alg} ε={eps}: ERT acs3d {ours}, iohinspector {theirs}")
            succ = int(match["success_count"].iloc[0])
            if succ != int(r["successes"]):
                fail(f"{scenario}/{alg} ε={eps}: successes acs3d {r['successes']}, iohinspector {succ}")
            checked_ert += 1

    # ECDF: iohinspector's continuous one, and the discrete one from its fixed-budget alignment.
    epsilons = sorted({float(r["epsilon"]) for r in ert_rows})
    positive = [e for e in epsilons if e > 0]
    lb, ub = min(positive), max(positive)
    checked_ecdf = 0
    keys = []
    for r in ecdf_rows:
        key = (r["scenario"], algorithm_name(r["variant"], r["cell"], cells_of_variant))
        if key not in keys:
            keys.append(key)
    for scenario, alg in keys:
        rows = [r for r in ecdf_rows
                if (r["scenario"], algorithm_name(r["variant"], r["cell"], cells_of_variant)) == (scenario, alg)]
        budgets = [int(r["evaluations"]) for r in rows]
        sub = data.filter(pl.col("algorithm_name") == alg)
        if scenario != "*":
            sub = sub.filter(pl.col("function_name") == scenario)
        # Only numeric columns besides the group: get_data_ecdf averages every other column.
        sub = sub.select(["data_id", "algorithm_name", "evaluations", "raw_y"])
        theirs = get_data_ecdf(sub, eval_values=budgets, f_min=lb, f_max=ub, scale_f_log=True,
                               free_vars=["algorithm_name"])
        by_budget = dict(zip(theirs["evaluations"].astype(int), theirs["eaf"]))
        aligned = align_data(sub.cast({"evaluations": pl.Int64}), budgets, group_cols=["data_id"],
                             x_col="evaluations", y_col="raw_y", silence_warning=True)
        for r in rows:
            b = int(r["evaluations"])
            ours = num(r["log_precision"])
            if not close(ours, float(by_budget[b])):
                fail(f"{scenario}/{alg} at {b}: log_precision acs3d {ours}, iohinspector {by_budget[b]}")
            ys = aligned.filter(pl.col("evaluations") == b)["raw_y"].to_numpy()
            reached = sum(int(y <= e) for y in ys for e in epsilons)
            if reached != int(r["reached"]) or len(ys) * len(epsilons) != int(r["pairs"]):
                fail(f"{scenario}/{alg} at {b}: reached acs3d {r['reached']}/{r['pairs']}, "
                     f"from iohinspector's alignment {reached}/{len(ys) * len(epsilons)}")
            checked_ecdf += 1

    print(f"iohinspector {version('iohinspector')}, ioh {version('ioh')}: {n_files} JSON files, "
          f"{dm.n_runs} runs; {checked_ert} ERT values and {checked_ecdf} ECDF points compared, "
          f"{len(failures)} mismatches")
    return 0 if not failures and checked_ert and checked_ecdf else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
