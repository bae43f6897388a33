#!/usr/bin/env bash
# Installs the Debian 12 packages skiskill builds and runs with, when they are missing.
# Usage: bash tools/install_deps.sh   (as root, or with sudo available)
set -euo pipefail
packages=(build-essential cmake pkg-config libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libeigen3-dev
          libopencv-dev libassimp-dev libglm-dev catch2 libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
          libbenchmark-dev python3-matplotlib time
          pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
          clang libclang-rt-14-dev)  # clang + libFuzzer runtime: .ci/fuzz.sh (GCC's sanitizer runtimes come with gcc)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
run_as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
run_as_root apt-get update -qq
run_as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
