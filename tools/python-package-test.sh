#!/usr/bin/env bash
# ctest python_package: `pip install .` into a fresh virtual environment, then the Python tests
# (tests/python) against the installed package, from outside the source tree, with the installed
# `penumbra` tool; and the console scripts answer --help.
# usage: tools/python-package-test.sh VENV_DIR
# Exit 77 (skipped) only when the build backend cannot be downloaded (no registry); any build or
# test failure is a failure.
set -u
cd "$(dirname "$0")/.."
src=$(pwd)
venv=${1:?usage: tools/python-package-test.sh VENV_DIR}
rm -rf "$venv"
python3 -m venv "$venv" || { echo "python_package: python3 -m venv failed"; exit 1; }
py="$venv/bin/python"
log="$venv/pip.log"
if ! "$py" -m pip install -q "$src" >"$log" 2>&1; then
  if grep -q -E "Could not find a version that satisfies|No matching distribution|Failed to establish a new connection|Temporary failure in name resolution" "$log"; then
    echo "python_package: the build backend cannot be downloaded (no package registry); skipped"
    tail -5 "$log"
    exit 77
  fi
  echo "python_package: pip install . failed:"
  tail -40 "$log"
  exit 1
fi
for s in penumbra penumbra-sweep penumbra-show penumbra-mitsuba-check; do
  [ -x "$venv/bin/$s" ] || { echo "python_package: $s was not installed into $venv/bin"; exit 1; }
done
"$venv/bin/penumbra" --help >/dev/null || { echo "python_package: the installed penumbra tool does not run"; exit 1; }
"$venv/bin/penumbra-sweep" --help >/dev/null || { echo "python_package: penumbra-sweep --help failed"; exit 1; }
cd "$venv"  # not the source tree: the tests must import the installed package
where=$("$py" -c "import penumbra, os; print(os.path.dirname(penumbra.__file__))")
case "$where" in
  "$venv"/*) ;;
  *) echo "python_package: penumbra imported from $where, not from the venv"; exit 1 ;;
esac
PENUMBRA_BINARY="$venv/bin/penumbra" PENUMBRA_TEST_DATA="$src/tests/data" \
  exec "$py" -m unittest discover -s "$src/tests/python" -p "test_module.py" -v
