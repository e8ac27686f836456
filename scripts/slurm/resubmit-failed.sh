#!/usr/bin/env bash
# Resubmit only the incomplete shards of an acs3d sweep, then a new merge job.
#
#   scripts/slurm/resubmit-failed.sh [--force] [--dry-run] EXPERIMENT.toml [N] [-- SBATCH_OPTION...]
#
# A shard k of N is complete when SHARD_ROOT/k-of-N/runs.csv exists (acs3d writes its final tables
# only when the shard has finished). Every other index (folder missing, or folder without runs.csv)
# is resubmitted through submit.sh --indices; the task then runs with --resume and continues from
# what the failed attempt left. A new merge job waits for the resubmitted tasks (afterok).
#
#   N          number of shards (default: read from the SHARD_ROOT/*-of-N folder names)
#   --force    resubmit even if jobs of this experiment are still queued or running
#   --dry-run  only print the incomplete indices
# SHARD_ROOT is $ACS3D_SHARD_ROOT, default shards/<experiment name>; the environment and the
# sbatch options after -- are passed to submit.sh unchanged (see submit.sh --help).
# If every shard is complete and the results folder has no runs.csv, only a merge job is submitted.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; }
die() { echo "resubmit-failed.sh: $*" >&2; exit 2; }

# shellcheck source=scripts/slurm/lib.sh
. "$here/lib.sh"

force=0
dry_run=0
positional=()
pass=()
while (($#)); do
    case $1 in
        -h | --help) usage; exit 0 ;;
        --force) force=1; shift ;;
        --dry-run) dry_run=1; shift ;;
        --) shift; pass=("$@"); break ;;
        -*) die "unknown option $1 (sbatch options go after --)" ;;
        *) positional+=("$1"); shift ;;
    esac
done
((${#positional[@]} >= 1 && ${#positional[@]} <= 2)) || { usage >&2; exit 2; }
experiment=${positional[0]}
name=$(checked_experiment_name "$experiment") || exit 2
shard_root=${ACS3D_SHARD_ROOT:-shards/$name}
shard_root=${shard_root%/}
results=${ACS3D_RESULTS:-results/$name}

n=${positional[1]:-}
if [[ -z $n ]]; then
    counts=$(find "$shard_root" -mindepth 1 -maxdepth 1 -type d -name '*-of-*' 2>/dev/null |
        sed 's/.*-of-//' | sort -u)
    [[ -n $counts ]] || die "no shard folders in $shard_root; give N"
    [[ $counts != *$'\n'* ]] || die "shard folders of several counts in $shard_root ($(echo "$counts" | tr '\n' ' ')); give N"
    n=$counts
fi
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, got '$n'"

# Incomplete indices, as sbatch --array ranges (3,7,10-12).
incomplete=()
for ((k = 1; k <= n; k++)); do
    [[ -f $shard_root/$k-of-$n/runs.csv ]] || incomplete+=("$k")
done
ranges=
for ((i = 0; i < ${#incomplete[@]}; i++)); do
    first=${incomplete[i]}
    while ((i + 1 < ${#incomplete[@]} && incomplete[i + 1] == incomplete[i] + 1)); do ((i += 1)); done
    last=${incomplete[i]}
    if ((first == last)); then r=$first; else r=$first-$last; fi
    ranges=${ranges:+$ranges,}$r
done

echo "shards: $shard_root/<k>-of-$n: $((n - ${#incomplete[@]})) complete, ${#incomplete[@]} incomplete${ranges:+ ($ranges)}"
((dry_run == 0)) || exit 0

if ((force == 0)) && command -v squeue >/dev/null; then
    active=$(squeue -h --me -n "acs3d-sweep-$name,acs3d-merge-$name" -o '%i %j %T' 2>/dev/null || true)
    if [[ -n $active ]]; then
        echo "$active" >&2
        die "jobs of '$name' are still queued or running; wait, scancel them, or use --force"
    fi
fi

if [[ -n $ranges ]]; then
    exec "$here/submit.sh" --indices "$ranges" "$experiment" "$n" -- "${pass[@]}"
elif [[ ! -f $results/runs.csv ]]; then
    echo "all shards complete; submitting the merge only"
    exec "$here/submit.sh" --merge-only "$experiment" "$n" -- "${pass[@]}"
else
    echo "all shards complete and $results/runs.csv exists: nothing to do" \
        "(merge again with: $here/submit.sh --merge-only $experiment $n)"
fi
