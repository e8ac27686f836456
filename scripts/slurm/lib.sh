# shellcheck shell=bash
# Shell functions shared by submit.sh and resubmit-failed.sh (sourced, not run).
# The .sbatch scripts keep their own copy: Slurm runs a copy of them from its spool folder,
# where this file cannot be found by a relative path.

# The top-level `name = "..."` of an experiment file (before any [table]).
experiment_name() {
    awk '
        /^[[:space:]]*\[/ { exit }
        match($0, /^[[:space:]]*name[[:space:]]*=[[:space:]]*"[^"]*"/) {
            s = substr($0, RSTART, RLENGTH); sub(/^[^"]*"/, "", s); sub(/"$/, "", s); print s; exit
        }' "$1"
}

# The name of an existing experiment file, or a call to the caller's die().
checked_experiment_name() {
    [[ -f $1 ]] || die "experiment file not found: $1"
    local found
    found=$(experiment_name "$1")
    [[ -n $found ]] || die "no top-level name = \"...\" in $1"
    printf '%s\n' "$found"
}
