# Sourced by the CI bridges (scripts/ioh, scripts/routes): `make_venv DIR` makes a Python virtual
# environment in DIR unless one is there, installing Debian's python3 and python3-venv first
# where they are missing (a fresh Debian machine has neither venv nor, at times, python3).
make_venv() {
    local venv=$1
    if ! command -v python3 >/dev/null 2>&1; then
        apt-get update -q
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3 python3-venv
    fi
    if [ ! -x "$venv/bin/python" ]; then
        if ! python3 -m venv "$venv" 2>/dev/null; then
            # Debian ships venv separately.
            apt-get update -q
            DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends python3-venv
            rm -rf "$venv"
            python3 -m venv "$venv"
        fi
    fi
}
