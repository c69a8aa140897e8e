#!/usr/bin/env bash
# Sets up drake-catch on a fresh Debian machine: system tools, then a virtual environment.
#   graphviz  - `drake-catch diagram` draws the diagram with `dot`
#   chromium  - the playback test renders the HTML page headless
set -euo pipefail
cd "$(dirname "$0")"

missing=()
command -v dot >/dev/null || missing+=(graphviz)
command -v chromium >/dev/null || missing+=(chromium)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get update -qq >/dev/null 2>&1 || true
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    echo "setup.sh: please install ${missing[*]} (Debian packages); continuing without" >&2
  fi
fi

python3 -m venv .venv
.venv/bin/pip install -q --upgrade pip >/dev/null
# constraints.txt pins torch to the CPU build (a plain `torch` may pull a multi-GB
# CUDA build); elsewhere set PIP_EXTRA_INDEX_URL=https://download.pytorch.org/whl/cpu.
.venv/bin/pip install -q -c constraints.txt -e '.[test,ray,gym,realsense,radar,lcmlog]'
