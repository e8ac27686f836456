#!/usr/bin/env bash
# Merge the N shards of an acs3d sweep into one results folder, then run `acs3d compare` on it.
#
# Usually submitted by scripts/slurm/submit.sh with --dependency=afterok:<array job>; by hand:
#   ACS3D_EXPERIMENT=experiments/sweep-full.toml ACS3D_SHARDS=64 sbatch scripts/slurm/merge.sbatch
#
# Runs  acs3d merge --out RESULTS SHARD_ROOT/1-of-N ... SHARD_ROOT/N-of-N
# then  acs3d compare RESULTS   (without --require-improvement: a non-zero exit is a real failure).
# The merge writes into a fresh staging folder next to RESULTS, which then replaces RESULTS, so a
# re-run after a resubmission does not depend on how `acs3d merge` treats an existing folder.
#
# Environment:
#   ACS3D_SHARDS      N (required, or the script's first argument)
#   ACS3D_EXPERIMENT  the experiment TOML, used for the default folder names
#   ACS3D_BIN         the acs3d binary (default: target/release/acs3d if it exists, else acs3d on PATH)
#   ACS3D_SHARD_ROOT  default shards/<experiment name>
#   ACS3D_RESULTS     default results/<experiment name>
# Relative paths are taken from the submit directory.
#SBATCH --job-name=acs3d-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=acs3d-merge-%j.out
set -euo pipefail

die() { echo "merge.sbatch: $*" >&2; exit 2; }

cd "${SLURM_SUBMIT_DIR:-.}"

experiment_name() {
    awk '
        /^[[:space:]]*\[/ { exit }
        match($0, /^[[:space:]]*name[[:space:]]*=[[:space:]]*"[^"]*"/) {
            s = substr($0, RSTART, RLENGTH); sub(/^[^"]*"/, "", s); sub(/"$/, "", s); print s; exit
        }' "$1"
}

n=${ACS3D_SHARDS:-${1:-}}
[[ $n =~ ^[1-9][0-9]*$ ]] || die "shard count unknown: set ACS3D_SHARDS"

if [[ -n ${ACS3D_BIN:-} ]]; then
    bin=$ACS3D_BIN
elif [[ -x target/release/acs3d ]]; then
    bin=target/release/acs3d
else
    bin=acs3d
fi
command -v "$bin" >/dev/null || die "acs3d binary not found: $bin (set ACS3D_BIN)"

if [[ -z ${ACS3D_SHARD_ROOT:-} || -z ${ACS3D_RESULTS:-} ]]; then
    experiment=${ACS3D_EXPERIMENT:-}
    [[ -f $experiment ]] || die "set ACS3D_EXPERIMENT (or both ACS3D_SHARD_ROOT and ACS3D_RESULTS)"
    name=$(experiment_name "$experiment")
    [[ -n $name ]] || die "no top-level name = \"...\" in $experiment"
fi
shard_root=${ACS3D_SHARD_ROOT:-shards/$name}
results=${ACS3D_RESULTS:-results/$name}
results=${results%/}

# The shard folders in numeric order (the same set as SHARD_ROOT/*-of-N); all must be complete.
shards=()
missing=()
for ((k = 1; k <= n; k++)); do
    d=$shard_root/$k-of-$n
    shards+=("$d")
    [[ -f $d/runs.csv ]] || missing+=("$k")
done
if ((${#missing[@]})); then
    die "${#missing[@]} of $n shards incomplete (no runs.csv): ${missing[*]}; see scripts/slurm/resubmit-failed.sh"
fi
extra=("$shard_root"/*-of-"$n")
((${#extra[@]} == n)) || die "expected $n folders $shard_root/*-of-$n, found ${#extra[@]}"

# Never replace a folder that does not look like acs3d output.
if [[ -e $results ]] && [[ -n $(ls -A "$results") ]] &&
    [[ ! -f $results/experiment.toml && ! -f $results/runs.csv ]]; then
    die "$results exists and is not an acs3d results folder; set ACS3D_RESULTS"
fi
mkdir -p "$(dirname "$results")"
staging=$results.merging-${SLURM_JOB_ID:-$$}
rm -rf "$staging"

echo "merge.sbatch: $bin merge --out $staging $shard_root/{1..$n}-of-$n"
"$bin" merge --out "$staging" "${shards[@]}"
[[ -f $staging/runs.csv ]] || die "acs3d merge exited 0 but wrote no runs.csv"
rm -rf "$results"
mv "$staging" "$results"
echo "merge.sbatch: merged $n shards -> $results"

echo "merge.sbatch: $bin compare $results"
"$bin" compare "$results"
echo "merge.sbatch: done"
