#!/usr/bin/env python3
"""Checks that regenerated CSV tables differ from the committed (HEAD) ones only by added columns.

Usage: python3 scripts/check-added-columns.py results/paper/runs.csv ...  (run from the repo root)
"""
import csv, io, subprocess, sys

def read(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]

ok = True
for path in sys.argv[1:]:
    old = subprocess.run(["git", "show", f"HEAD:{path}"], capture_output=True, text=True, check=True).stdout
    new = open(path).read()
    oh, orows = read(old)
    nh, nrows = read(new)
    missing = [c for c in oh if c not in nh]
    added = [c for c in nh if c not in oh]
    if missing or len(orows) != len(nrows):
        print(f"{path}: missing columns {missing}, rows {len(orows)} -> {len(nrows)}"); ok = False; continue
    idx = [nh.index(c) for c in oh]
    diff = sum(1 for o, n in zip(orows, nrows) if [n[i] for i in idx] != o)
    print(f"{path}: {len(orows)} rows, added columns {added}, rows differing in old columns: {diff}")
    ok &= diff == 0
sys.exit(0 if ok else 1)
