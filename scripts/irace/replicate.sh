#!/usr/bin/env bash
# Replications of the irace comparison (docs/tuning.md, "Quality at the same budget"): for each
# seed s in FIRST … LAST, `acs3d tune experiments/tune.toml` with master_seed = s (s = 1 is the
# committed results/tune/) and `--test`, then scripts/irace/versus.sh with irace seed s against
# that tuning. One tuning per tuner and seed gives one elite each; the replications show how much
# of a single comparison is the luck of the tuning run. Test seeds are the file's, fixed before
# any result was seen; for s > 1 their run streams come from master seed s (not the committed
# ones), the same for both elites of a seed. summary.py then compares the tuners with each tuning
# run as one observation.
#   ACS3D_BIN=target/release/acs3d bash scripts/irace/replicate.sh FIRST LAST [WORK_DIR]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
if [ $# -lt 2 ]; then
    echo "usage: $0 FIRST LAST [WORK_DIR]" >&2
    exit 2
fi
first=$1
last=$2
work=${3:-$(mktemp -d)}
mkdir -p "$work"
work=$(realpath "$work")
bin=$(cd "$root" && realpath "${ACS3D_BIN:-target/release/acs3d}")
for ((s = first; s <= last; s++)); do
    sed "s/^master_seed = .*/master_seed = $s/" "$root/experiments/tune.toml" > "$work/tune-$s.toml"
    start=$(date +%s)
    "$bin" tune "$work/tune-$s.toml" --out "$work/tune-$s" --test --quiet --force > /dev/null
    echo "== seed $s: acs3d tune $(($(date +%s) - start)) s wall;" \
        "elite: $(sed -n '/^\[params\]/,$p' "$work/tune-$s/elite-improved.toml" | tail -n +4 |
            tr '\n' ' ')"
    ACS3D_BIN=$bin bash "$here/versus.sh" "$s" "$work/tune-$s" "$work/irace-$s" | grep -v '^(irace'
done
python3 "$here/summary.py" "$work"
