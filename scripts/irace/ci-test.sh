#!/usr/bin/env bash
# CI test of the irace bridge: installs Debian's r-cran-irace if missing, runs irace with its
# smallest budget against the release binary (small colonies), and checks that irace
# finishes and that its best configuration is accepted by `acs3d run`. irace needs at least 180
# evaluations for the six parameters; with 5 ants × 40 iterations that is about a minute.
#   ACS3D_BIN=target/release/acs3d bash scripts/irace/ci-test.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(cd "$root" && realpath "${ACS3D_BIN:-target/release/acs3d}")
# Debian installs the irace launcher inside the R library, not on PATH.
find_irace() {
    command -v irace 2>/dev/null && return 0
    command -v Rscript >/dev/null 2>&1 || return 1
    local launcher
    launcher=$(Rscript -e 'cat(system.file(package="irace", "bin", "irace"))' 2>/dev/null)
    [ -n "$launcher" ] && [ -x "$launcher" ] && echo "$launcher"
}
if ! irace_bin=$(find_irace); then
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends r-cran-irace
    irace_bin=$(find_irace)
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/target-runner" "$work/"
# paper-spheres only: it builds in a fraction of paper-seabed's time, and every irace run is a
# new process that rebuilds its scenario.
echo paper-spheres > "$work/instances.txt"
"$bin" tune "$root/experiments/tune.toml" --irace-parameters improved > "$work/parameters.txt"
cat > "$work/scenario.txt" <<SCENARIO
parameterFile = "parameters.txt"
targetRunner = "./target-runner"
trainInstancesFile = "instances.txt"
trainInstancesDir = ""
# irace's minimum for the six parameters of experiments/tune.toml's improved space.
maxExperiments = 180
parallel = 2
seed = 1
SCENARIO
cd "$work"
ACS3D_BIN=$bin ACS3D_VARIANT=improved ACS3D_ANTS=5 ACS3D_ITERATIONS=40 \
    "$irace_bin" --scenario scenario.txt > irace.log 2>&1 || {
    tail -30 irace.log
    echo "irace failed" >&2
    exit 1
}
# irace prints the best configurations as command lines at the end of its log.
best=$(grep -A1 '^# Best configurations as commandlines' irace.log | tail -1 | sed 's/^[0-9]* *//')
if [ -z "$best" ]; then
    tail -30 irace.log
    echo "no best configuration in irace's output" >&2
    exit 1
fi
echo "irace best: $best"
# shellcheck disable=SC2086
"$bin" run --scenario paper-spheres --variant improved --ants 5 --iterations 40 $best --json > best.json
grep -q '"status": *"ok"' best.json
echo "irace bridge: ok"
