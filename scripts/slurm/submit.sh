#!/usr/bin/env bash
# Submit an acs3d sweep to Slurm: a job array with one task per shard, then a merge job that runs
# once every task has succeeded (--dependency=afterok).
#
#   scripts/slurm/submit.sh [--indices LIST | --merge-only] EXPERIMENT.toml [N] [-- SBATCH_OPTION...]
#
#   N               number of shards (default: $ACS3D_SHARDS, else 8)
#   --indices LIST  submit only these array indices (sbatch --array syntax, e.g. 3,7,10-12); used by
#                   resubmit-failed.sh
#   --merge-only    submit only the merge job
#   -- OPTS         sbatch options for both jobs (e.g. -- --partition=long --account=proj)
#
# Environment:
#   SBATCH_EXTRA        sbatch options for both jobs (split on white space)
#   SBATCH_SWEEP_EXTRA  sbatch options for the array only (e.g. "--cpus-per-task=4 --time=08:00:00")
#   SBATCH_MERGE_EXTRA  sbatch options for the merge job only
#   ACS3D_BIN           acs3d binary (default target/release/acs3d, else acs3d on PATH)
#   ACS3D_SHARD_ROOT    shard folders (default shards/<experiment name>)
#   ACS3D_RESULTS       merged results (default results/<experiment name>)
# sbatch's own variables (SBATCH_PARTITION, SBATCH_ACCOUNT, ...) work as usual.
# Options given here override the #SBATCH defaults in sweep.sbatch and merge.sbatch.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; }
die() { echo "submit.sh: $*" >&2; exit 2; }

# shellcheck source=scripts/slurm/lib.sh
. "$here/lib.sh"
abspath() { if [[ $1 = /* ]]; then printf '%s\n' "$1"; else printf '%s\n' "$PWD/$1"; fi; }

indices=
merge_only=0
positional=()
pass=()
while (($#)); do
    case $1 in
        -h | --help) usage; exit 0 ;;
        --indices) [[ $# -ge 2 ]] || die "--indices needs a value"; indices=$2; shift 2 ;;
        --indices=*) indices=${1#--indices=}; shift ;;
        --merge-only) merge_only=1; shift ;;
        --) shift; pass=("$@"); break ;;
        -*) die "unknown option $1 (sbatch options go after --)" ;;
        *) positional+=("$1"); shift ;;
    esac
done
((${#positional[@]} >= 1 && ${#positional[@]} <= 2)) || { usage >&2; exit 2; }

experiment=${positional[0]}
n=${positional[1]:-${ACS3D_SHARDS:-8}}
name=$(checked_experiment_name "$experiment") || exit 2
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, got '$n'"
command -v sbatch >/dev/null || die "sbatch not found (is this a Slurm login node?)"

if [[ -n ${ACS3D_BIN:-} ]]; then
    bin=$ACS3D_BIN
elif [[ -x target/release/acs3d ]]; then
    bin=target/release/acs3d
else
    bin=$(command -v acs3d) || die "no acs3d binary: build it (cargo build --release -p acs3d) or set ACS3D_BIN"
fi
[[ -x $bin ]] || bin=$(command -v "$bin") || die "acs3d binary not found: $bin"

# Absolute paths, so that the jobs do not depend on their working directory.
ACS3D_BIN=$(abspath "$bin")
ACS3D_EXPERIMENT=$(abspath "$experiment")
ACS3D_SHARD_ROOT=$(abspath "${ACS3D_SHARD_ROOT:-shards/$name}")
ACS3D_RESULTS=$(abspath "${ACS3D_RESULTS:-results/$name}")
ACS3D_SHARD_ROOT=${ACS3D_SHARD_ROOT%/}
ACS3D_RESULTS=${ACS3D_RESULTS%/}
ACS3D_SHARDS=$n
export ACS3D_BIN ACS3D_EXPERIMENT ACS3D_SHARD_ROOT ACS3D_RESULTS ACS3D_SHARDS

logs=$ACS3D_SHARD_ROOT/logs
mkdir -p "$logs"

read -r -a extra <<<"${SBATCH_EXTRA:-}"
read -r -a sweep_extra <<<"${SBATCH_SWEEP_EXTRA:-}"
read -r -a merge_extra <<<"${SBATCH_MERGE_EXTRA:-}"

jobid() { local id; id=$(sbatch --parsable "$@") || return 1; printf '%s\n' "${id%%;*}"; }

dependency=()
if ((merge_only == 0)); then
    array=${indices:-1-$n}
    array_id=$(jobid --array="$array" --job-name="acs3d-sweep-$name" \
        --output="$logs/sweep-%A_%a.out" \
        "${extra[@]}" "${sweep_extra[@]}" "${pass[@]}" "$here/sweep.sbatch") ||
        die "sbatch of the array failed"
    echo "array job: $array_id (tasks $array of $n shards)"
    dependency=(--dependency="afterok:$array_id")
fi
merge_id=$(jobid "${dependency[@]}" --kill-on-invalid-dep=yes --job-name="acs3d-merge-$name" \
    --output="$logs/merge-%j.out" \
    "${extra[@]}" "${merge_extra[@]}" "${pass[@]}" "$here/merge.sbatch") ||
    die "sbatch of the merge job failed${array_id:+ (array $array_id is queued; scancel it or submit --merge-only)}"
echo "merge job: $merge_id${array_id:+ (after array $array_id succeeds)}"
echo "shards:    $ACS3D_SHARD_ROOT/<k>-of-$n  (logs in $logs)"
echo "results:   $ACS3D_RESULTS"
