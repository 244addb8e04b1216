#!/usr/bin/env bash
# Same outputs as a base commit (result.json and skeleton JSON, timings aside) on a fixed set of
# scenes: builds the base in a git worktree and compares. See bench/compare_outputs.py for the
# scene set and the rules.
#   bash bench/compare_outputs.sh [--base REV] [--new BUILD/penumbra] [--quick] [--keep-going]
set -euo pipefail
exec python3 "$(dirname "$0")/compare_outputs.py" "$@"
