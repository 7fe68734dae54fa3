# Sourced by tools/run_samples.sh and tools/test.sh (from the clone's root): sets PY to the Python to install
# into and run with. Inside an active virtual environment that is its python; otherwise .venv/ in the clone,
# created on first use, because a stock OS Python refuses `pip install` (PEP 668, externally managed). When the
# venv module or ensurepip is missing (Debian ships them as python3-venv), it is installed as root.

in_venv() { "$1" -c 'import sys; sys.exit(sys.prefix == sys.base_prefix)' 2>/dev/null; }

if in_venv python3; then  # already inside one (activated, or its bin/ first on PATH)
  PY=python3
  VIRTUAL_ENV="$(python3 -c 'import sys; print(sys.prefix)')"
else
  PY="$PWD/.venv/bin/python"
  if ! "$PY" -m pip --version >/dev/null 2>&1; then  # missing, or left half-made by a failed attempt
    command -v python3 >/dev/null 2>&1 || { echo "$0: python3 not found; install it (Debian: apt-get install python3 python3-venv)" >&2; exit 2; }
    if ! python3 -c 'import venv, ensurepip' 2>/dev/null; then
      if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "$0: installing python3-venv (the venv module and ensurepip)" >&2
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null \
          || { echo "$0: apt-get install python3-venv failed" >&2; exit 2; }
      else
        echo "$0: python3 has no venv/ensurepip; install them as root (Debian: apt-get install python3-venv)," \
             "or activate a virtual environment and run this again" >&2
        exit 2
      fi
    fi
    rm -rf .venv
    echo "$0: creating .venv (activate it afterwards with: source .venv/bin/activate)" >&2
    python3 -m venv .venv || { echo "$0: python3 -m venv .venv failed" >&2; exit 2; }
  fi
  export VIRTUAL_ENV="$PWD/.venv"
  export PATH="$VIRTUAL_ENV/bin:$PATH"
fi
