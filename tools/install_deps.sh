#!/usr/bin/env bash
# Installs the Debian 12 packages skiskill builds and runs with, when they are missing.
# Usage: bash tools/install_deps.sh   (as root, or with sudo available)
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libeigen3-dev
          libopencv-dev libassimp-dev libglm-dev catch2 libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
          libbenchmark-dev python3-matplotlib time
          pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
          clang libclang-rt-14-dev  # clang + libFuzzer runtime: .ci/fuzz.sh (GCC's sanitizer runtimes come with gcc)
          libcpp-httplib-dev chromium  # skiskill fit's page server; its headless browser test
          opencv-doc)  # its examples/data/vtest.avi: the real clip of examples/vtest
# Node.js and npm run the browser test (tests/browser); Debian's when the machine has none.
command -v npm >/dev/null || packages+=(nodejs npm)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
run_as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
else
  echo "install_deps: installing ${missing[*]}"
  run_as_root apt-get update -qq
  run_as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# The browser test's driver, playwright-core, at the version package-lock.json pins (npm registry).
browser_tests="$(cd "$(dirname "$0")/.." && pwd)/tests/browser"
if [ ! -d "$browser_tests/node_modules/playwright-core" ]; then
  echo "install_deps: npm ci in tests/browser"
  npm ci --prefix "$browser_tests" --no-audit --no-fund --loglevel=error
fi
