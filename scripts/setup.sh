#!/usr/bin/env bash
# Sets up everything the project needs, idempotently: OSMesa for offscreen rendering, a virtualenv
# in .venv (or $UNN_VENV), the CPU build of torch, then this package with its test extras.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${UNN_VENV:-.venv}"

if ! ldconfig -p 2>/dev/null | grep -q libOSMesa; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "setup: installing libosmesa6 for offscreen rendering"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libosmesa6 >/dev/null
  else
    echo "setup: warning: libOSMesa not found; install libosmesa6 for offscreen pictures and videos" >&2
  fi
fi

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
stamp="$venv/.unn_rl-setup"
want="$(cat setup.cfg pyproject.toml scripts/setup.sh | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  # torch first, pinned to the CPU wheel: an unpinned torch pulls a CUDA build of several GB.
  "$venv/bin/python" -m pip install -q torch==2.13.0
  "$venv/bin/python" -m pip install -q "setuptools>=64" wheel
  "$venv/bin/python" -m pip install -q -e ".[test]"
  echo "$want" > "$stamp"
fi
