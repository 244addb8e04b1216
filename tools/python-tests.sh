#!/usr/bin/env bash
# Runs the Python tools' tests (python/tests) for ctest.
# usage: tools/python-tests.sh [PATTERN [MODULE ...]]
#   PATTERN: the test files (default test_tools.py); MODULE: what they import (default
#   matplotlib numpy; ctest python_sweep: test_sweep.py dask.distributed).
# Installs python/requirements.txt with pip when a MODULE is missing; exits 77 (ctest: skipped)
# when they cannot be installed.
set -u
cd "$(dirname "$0")/.."
pattern=${1:-test_tools.py}
shift || true
modules=("$@")
[ ${#modules[@]} -gt 0 ] || modules=(matplotlib numpy)
check="import $(IFS=,; echo "${modules[*]}")"
if ! python3 -c "$check" 2>/dev/null; then
  python3 -m pip install -q --break-system-packages -r python/requirements.txt >/dev/null 2>&1 ||
    python3 -m pip install -q -r python/requirements.txt >/dev/null 2>&1 || true
fi
if ! python3 -c "$check" 2>/dev/null; then
  echo "python tools ($pattern): ${modules[*]} not available (pip install -r python/requirements.txt); skipped"
  exit 77
fi
exec python3 -m unittest discover -s python/tests -p "$pattern" -v
