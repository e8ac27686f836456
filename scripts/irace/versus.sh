#!/usr/bin/env bash
# irace against `acs3d tune` at the same budget (docs/tuning.md, "Quality at the same budget"):
# runs irace (scenario.txt: 400 evaluations of improved, 20 ants × 400 iterations, both paper
# scenarios) with the given irace seed, runs irace's best configuration on the test seeds of
# the `acs3d tune` output folder by `acs3d sweep`, and prints compare.py's table against that
# folder's test.csv.
#   ACS3D_BIN=target/release/acs3d bash scripts/irace/versus.sh [IRACE_SEED] [TUNE_DIR] [WORK_DIR]
# IRACE_SEED defaults to 1 (the seed of scenario.txt), TUNE_DIR to results/tune (written by
# `acs3d tune experiments/tune.toml --test`), WORK_DIR to a new temporary folder (kept: it holds
# irace.log, the elite's experiment file and its sweep).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
irace_seed=${1:-1}
tune_dir=$(realpath "${2:-$root/results/tune}")
work=${3:-$(mktemp -d)}
mkdir -p "$work"
work=$(realpath "$work")
bin=$(cd "$root" && realpath "${ACS3D_BIN:-target/release/acs3d}")
for f in test.csv elite-improved.toml; do
    if [ ! -f "$tune_dir/$f" ]; then
        echo "versus.sh: $tune_dir/$f is missing (run acs3d tune ... --test first)" >&2
        exit 2
    fi
done
irace_bin=$(command -v irace 2>/dev/null ||
    Rscript -e 'cat(system.file(package="irace", "bin", "irace"))' 2>/dev/null || true)
if [ -z "$irace_bin" ] || [ ! -x "$irace_bin" ]; then
    echo "versus.sh: irace not found (Debian: apt-get install r-cran-irace)" >&2
    exit 2
fi
cp "$here/target-runner" "$here/instances.txt" "$work/"
sed "s/^seed = .*/seed = $irace_seed/" "$here/scenario.txt" > "$work/scenario.txt"
"$bin" tune "$root/experiments/tune.toml" --irace-parameters improved > "$work/parameters.txt"
start=$(date +%s)
(cd "$work" && ACS3D_BIN=$bin ACS3D_VARIANT=improved ACS3D_ANTS=20 ACS3D_ITERATIONS=400 \
    "$irace_bin" --scenario scenario.txt > irace.log 2>&1) || {
    tail -30 "$work/irace.log"
    echo "versus.sh: irace failed" >&2
    exit 1
}
echo "irace (seed $irace_seed): $(($(date +%s) - start)) s wall"
grep -E '^# Total CPU user time' "$work/irace.log" || true
best=$(grep -A1 '^# Best configurations as commandlines' "$work/irace.log" | tail -1 |
    sed 's/^[0-9]* *//')
if [ -z "$best" ]; then
    echo "versus.sh: no best configuration in $work/irace.log" >&2
    exit 1
fi
echo "irace best: $best"
# The elite's experiment file: acs3d tune's (same scenarios, test seeds, master seed, fixed
# parameters) with irace's values in place of acs3d tune's.
{
    echo "# irace's elite for improved (scripts/irace/versus.sh, irace seed $irace_seed), on the"
    echo "# test seeds of $tune_dir/elite-improved.toml."
    sed -e '/^#/d' -e 's/^name = .*/name = "irace-elite-improved"/' -e '/^\[params\]/,$d' \
        "$tune_dir/elite-improved.toml"
    echo "[params]"
    echo "ants = 20"
    echo "iterations = 400"
    read -r -a words <<< "$best"
    for ((i = 0; i < ${#words[@]}; i += 2)); do
        key=${words[i]#--}
        key=${key//-/_}
        value=${words[i + 1]}
        if [[ $value =~ ^-?[0-9.eE+-]+$ ]]; then
            echo "$key = $value"
        else
            echo "$key = \"$value\""
        fi
    done
} > "$work/irace-elite-improved.toml"
"$bin" sweep "$work/irace-elite-improved.toml" --out "$work/sweep" --quiet --force
python3 "$here/compare.py" "$tune_dir/test.csv" improved "$work/sweep/runs.csv"
echo "(irace's files: $work)"
