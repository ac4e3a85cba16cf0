#!/usr/bin/env bash
# Installs what is missing from Debian's packages (scripts/debian-packages.txt), then configures
# and builds slung in ./build (Release). Extra arguments go to the CMake configure step,
# e.g. scripts/setup.sh -DSLUNG_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"

mapfile -t packages < <(grep -v -e '^#' -e '^[[:space:]]*$' scripts/debian-packages.txt)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# node runs the independent MAVLink codec of the cross-check test (tests/mavlink/node, versions
# pinned in its package-lock.json). Debian's nodejs and npm only where node or npm is missing:
# they conflict with a node installed by other means.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "setup: installing nodejs npm"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends nodejs npm
fi
(cd tests/mavlink/node && npm ci --no-audit --no-fund --loglevel=error)

build_dir=${SLUNG_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j"$(nproc)"
