#!/usr/bin/env bash
# Runs the Python tools' tests (python/tests) for ctest. Installs python/requirements.txt with pip
# when matplotlib or numpy is missing; exits 77 (ctest: skipped) when they cannot be installed.
set -u
cd "$(dirname "$0")/.."
if ! python3 -c "import matplotlib, numpy" 2>/dev/null; then
  python3 -m pip install -q --break-system-packages -r python/requirements.txt >/dev/null 2>&1 ||
    python3 -m pip install -q -r python/requirements.txt >/dev/null 2>&1 || true
fi
if ! python3 -c "import matplotlib, numpy" 2>/dev/null; then
  echo "python tools: matplotlib/numpy not available (pip install -r python/requirements.txt); skipped"
  exit 77
fi
exec python3 -m unittest discover -s python/tests -v
