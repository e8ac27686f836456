#!/usr/bin/env bash
# CI test of the IOHprofiler bridge: a Python virtual environment with iohinspector and ioh from
# PyPI (versions pinned below) loads the export of a small sweep (experiments/ioh-ci.toml), and
# its ERT and ECDF must agree with `acs3d anytime` on the same folder to 1e-9 (scripts/ioh/check.py).
# About 1 to 2 minutes, mostly pip; IOH_VENV=DIR reuses (or creates) a virtual environment there.
#   ACS3D_BIN=target/release/acs3d bash scripts/ioh/ci-test.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(cd "$root" && realpath "${ACS3D_BIN:-target/release/acs3d}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
venv=${IOH_VENV:-$work/venv}
# shellcheck source=../lib/venv.sh
. "$root/scripts/lib/venv.sh"
make_venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check iohinspector==0.0.8 ioh==0.4.2
"$bin" sweep "$root/experiments/ioh-ci.toml" --out "$work/sweep" --quiet
"$bin" anytime "$work/sweep"
"$bin" export "$work/sweep" --format iohprofiler --out "$work/ioh"
"$venv/bin/python" "$here/check.py" "$work/sweep" "$work/ioh"
