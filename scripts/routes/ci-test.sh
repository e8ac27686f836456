#!/usr/bin/env bash
# CI test of the route files: a Python virtual environment with the readers users load them
# with (gpxpy, fastkml and lxml with the OGC KML 2.2 schema fastkml ships, pymavlink's waypoint
# loader, pyproj and netCDF4-python; versions pinned below, from PyPI) reads back every format
# `acs3d export` writes for the committed real examples (results/real: Salish Sea, geographic;
# results/currents: NorKyst-800m, polar stereographic), plain and thinned, and
# scripts/routes/check.py compares every waypoint with paths.csv, the coordinates through pyproj
# to a centimetre. About 1 to 2 minutes, mostly pip; ROUTES_VENV=DIR reuses (or creates) a
# virtual environment there.
#   ACS3D_BIN=target/release/acs3d bash scripts/routes/ci-test.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(cd "$root" && realpath "${ACS3D_BIN:-target/release/acs3d}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
venv=${ROUTES_VENV:-$work/venv}
# shellcheck source=../lib/venv.sh
. "$root/scripts/lib/venv.sh"
make_venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check gpxpy==1.6.2 fastkml==1.4.0 lxml==6.2.1 \
    pymavlink==2.4.50 pyproj==3.7.2 netCDF4==1.7.6
# export finds a sweep's scenario files as its experiment.toml names them, from the repository.
cd "$root"
for sweep in real currents; do
    dirs=()
    for format in gpx kml qgc-plan qgc-wpl moos; do
        "$bin" export "$root/results/$sweep" --format "$format" --out "$work/$sweep/$format" >/dev/null
        "$bin" export "$root/results/$sweep" --format "$format" --simplify-m 200 \
            --out "$work/$sweep/$format-thinned" >/dev/null
        dirs+=("$work/$sweep/$format" "$work/$sweep/$format-thinned")
    done
    "$venv/bin/python" "$here/check.py" "$root/results/$sweep" "${dirs[@]}"
done
