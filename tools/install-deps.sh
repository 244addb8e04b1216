#!/usr/bin/env bash
# Installs the Debian packages given as arguments that are not installed yet.
# Used by `make`; safe to run again (does nothing when everything is present).
set -u
missing=()
for p in "$@"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "penumbra: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "penumbra: error: packages ${missing[*]} are missing and this user cannot install them" >&2
    echo "penumbra: run as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get install -y -q "${missing[@]}"; then
  $SUDO apt-get update -q || true
  if ! $SUDO apt-get install -y -q "${missing[@]}"; then
    echo "penumbra: error: apt-get could not install: ${missing[*]}" >&2
    echo "penumbra: install them by hand (Debian 12: apt-get install ${missing[*]}) and run make again" >&2
    exit 1
  fi
fi
