#!/usr/bin/env bash
# Install the Debian 12 packages bolter needs, only when some are missing (idempotent).
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config clang clang-format libclang-rt-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libsqlite3-dev libzstd-dev zlib1g-dev iproute2 util-linux gnuplot-nox python3 python3-yaml openssl
  libsystemd-dev systemd dpkg-dev file libboost-dev
  chromium
)
# Debian's Chromium is the browser the web HMI's test drives headless (tests/bridge,
# puppeteer-core). Node.js and npm run the third-party JavaScript clients of the tests
# (tests/js) and bundle the web HMI (services/bridge/web); a machine that has them from
# elsewhere keeps its own.
command -v node >/dev/null && command -v npm >/dev/null || PKGS+=(nodejs npm)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#PKGS[@]} packages present"
else
  echo "setup-deps: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The npm packages of tests/js and of the web HMI (services/bridge/web), exactly as their
# lockfiles pin them; again only when a lockfile changed since the last install (npm ci
# replaces node_modules whole).
root="$(cd "$(dirname "$0")/.." && pwd)"
for js in "$root/tests/js" "$root/services/bridge/web"; do
  if ! cmp -s "$js/package-lock.json" "$js/node_modules/.package-lock.json.installed"; then
    echo "setup-deps: npm ci in ${js#"$root"/}"
    (cd "$js" && npm ci --no-audit --no-fund --loglevel=error)
    cp "$js/package-lock.json" "$js/node_modules/.package-lock.json.installed"
  fi
done
