#!/usr/bin/env bash
# One shard of an acs3d sweep, as a task of a Slurm job array.
#
# Usually submitted by scripts/slurm/submit.sh; by hand:
#   ACS3D_EXPERIMENT=experiments/sweep-full.toml ACS3D_SHARDS=64 \
#     sbatch --array=1-64 scripts/slurm/sweep.sbatch
#
# Task k of N (k = SLURM_ARRAY_TASK_ID, 1-based) runs
#   acs3d sweep EXPERIMENT --shard k/N --out SHARD_ROOT/k-of-N --threads CPUS --quiet [--resume]
# --resume is added when the shard folder already exists, so a resubmitted task continues where the
# previous attempt stopped. A shard is complete when SHARD_ROOT/k-of-N/runs.csv exists.
#
# Environment (sbatch passes the submitting shell's environment to the job):
#   ACS3D_EXPERIMENT  the experiment TOML (or give it as the script's first argument)
#   ACS3D_BIN         the acs3d binary (default: $SLURM_SUBMIT_DIR/target/release/acs3d if it exists,
#                     else `acs3d` on PATH)
#   ACS3D_SHARD_ROOT  the folder holding the shard folders (default: shards/<experiment name>)
#   ACS3D_SHARDS      N, the total number of shards (default: SLURM_ARRAY_TASK_COUNT; set it when only
#                     some indices are (re)submitted, e.g. --array=3,7, because the count is then 2)
# Relative paths are taken from the submit directory.
#
# The #SBATCH lines are defaults; options on the sbatch command line override them.
#SBATCH --job-name=acs3d-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=acs3d-sweep-%A_%a.out
set -euo pipefail

die() { echo "sweep.sbatch: $*" >&2; exit 2; }

cd "${SLURM_SUBMIT_DIR:-.}"

# The experiment's name: the top-level `name = "..."` key of the TOML file.
experiment_name() {
    awk '
        /^[[:space:]]*\[/ { exit }
        match($0, /^[[:space:]]*name[[:space:]]*=[[:space:]]*"[^"]*"/) {
            s = substr($0, RSTART, RLENGTH); sub(/^[^"]*"/, "", s); sub(/"$/, "", s); print s; exit
        }' "$1"
}

experiment=${ACS3D_EXPERIMENT:-${1:-}}
[[ -n $experiment ]] || die "no experiment: set ACS3D_EXPERIMENT or pass the TOML file as argument"
[[ -f $experiment ]] || die "experiment file not found: $experiment"

if [[ -n ${ACS3D_BIN:-} ]]; then
    bin=$ACS3D_BIN
elif [[ -x target/release/acs3d ]]; then
    bin=target/release/acs3d
else
    bin=acs3d
fi
command -v "$bin" >/dev/null || die "acs3d binary not found: $bin (set ACS3D_BIN)"

if [[ -n ${ACS3D_SHARD_ROOT:-} ]]; then
    shard_root=$ACS3D_SHARD_ROOT
else
    name=$(experiment_name "$experiment")
    [[ -n $name ]] || die "no top-level name = \"...\" in $experiment; set ACS3D_SHARD_ROOT"
    shard_root=shards/$name
fi

k=${SLURM_ARRAY_TASK_ID:-}
n=${ACS3D_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}
[[ $k =~ ^[0-9]+$ ]] || die "SLURM_ARRAY_TASK_ID is not set: submit with sbatch --array=1-N"
[[ $n =~ ^[0-9]+$ ]] || die "shard count unknown: set ACS3D_SHARDS"
((k >= 1 && k <= n)) || die "array index $k outside 1..$n (indices are 1-based: --array=1-$n)"

out=$shard_root/$k-of-$n
args=(sweep "$experiment" --shard "$k/$n" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet)
if [[ -d $out ]]; then
    args+=(--resume)
fi
mkdir -p "$shard_root"

echo "sweep.sbatch: job ${SLURM_JOB_ID:-?} (array ${SLURM_ARRAY_JOB_ID:-?}, task $k of $n) on $(hostname)"
echo "sweep.sbatch: $bin ${args[*]}"
start=$SECONDS
"$bin" "${args[@]}"
[[ -f $out/runs.csv ]] || die "acs3d exited 0 but $out/runs.csv is missing"
echo "sweep.sbatch: shard $k/$n done in $((SECONDS - start)) s -> $out"
