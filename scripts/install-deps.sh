#!/usr/bin/env bash
# Installs the Debian packages reebtool needs, when any is missing.
# Runs apt-get as root, or through sudo when available. Says clearly what it
# could not install and exits non-zero in that case.
set -u

packages=(
  build-essential cmake pkg-config
  libopenmesh-dev libeigen3-dev libfftw3-dev catch2 libcli11-dev
  nlohmann-json3-dev libpng-dev libsqlite3-dev python3
)
# Optional: the peer comparison in benchmarks/ (built only when present).
optional=(libcgal-dev libbenchmark-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
missing_opt=()
if [ "${REEB_WITH_PEERS:-0}" = 1 ]; then
  for p in "${optional[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing_opt+=("$p")
  done
fi
all=("${missing[@]}" "${missing_opt[@]}")
if [ ${#all[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: missing ${all[*]}; not root and no sudo: install them by hand" >&2
  exit 1
fi

echo "install-deps: installing ${all[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq || echo "install-deps: apt-get update failed" >&2
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${all[@]}" >/dev/null || true

failed=()
for p in "${missing[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || failed+=("$p")
done
for p in "${missing_opt[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    echo "install-deps: optional package $p could not be installed (peer comparison disabled)" >&2
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "install-deps: could not install: ${failed[*]}" >&2
  exit 1
fi
echo "install-deps: done"
