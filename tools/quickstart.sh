#!/usr/bin/env bash
# One command each for a fresh machine: `bash tools/quickstart.sh run` (the default dam break) and
# `bash tools/quickstart.sh test` (the test suite). Both create .venv and install the package first.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-run}
shift || true

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
extras="test,plots,movie"
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e ".[$extras]"

# GGUI renders offscreen through Vulkan; on a machine without a GPU, Mesa's software driver provides it.
if ! ldconfig -p 2>/dev/null | grep -q libvulkan_lvp && ! ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq mesa-vulkan-drivers >/dev/null
  else
    echo "note: no software Vulkan driver (Debian/Ubuntu: apt-get install mesa-vulkan-drivers);" \
         "frames fall back to Taichi's CPU renderer"
  fi
fi

case "$what" in
  run) exec .venv/bin/taichi-sph run cases/dam_break.yaml "$@" ;;
  test) .venv/bin/ruff check -q . && .venv/bin/ruff format --check -q . &&
    exec .venv/bin/python -m pytest -q -n auto --maxprocesses 4 "$@" ;;  # lint and format, then the tests, one
    # worker a core (pytest-xdist)
  *) echo "usage: bash tools/quickstart.sh run|test [args]" >&2; exit 2 ;;
esac
