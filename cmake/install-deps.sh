#!/usr/bin/env bash
# Installs the Debian 12 packages polyhit builds on, and only those that are missing.
# Safe to run repeatedly: when everything is present it prints nothing and exits 0.
# Arguments name extra packages that one make target needs (clang, gcovr).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libembree-dev libxsimd-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libcli11-dev nlohmann-json3-dev
  python3 python3-matplotlib
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "polyhit: installing missing packages: ${missing[*]}" >&2
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "polyhit: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
# A fresh machine has no package lists; an install without them finds nothing.
if ! "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}" >/tmp/polyhit-apt.log 2>&1; then
  "${sudo[@]}" apt-get update >>/tmp/polyhit-apt.log 2>&1
  "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}" >>/tmp/polyhit-apt.log 2>&1 \
    || { cat /tmp/polyhit-apt.log >&2; echo "polyhit: apt-get install failed" >&2; exit 1; }
fi
