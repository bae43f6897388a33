#!/usr/bin/env bash
# CI job "install": the program and library as a user installs them, on a fresh Debian 12 machine
# after the main job's build (build/, configured by the README's test command; rebuilt here if
# needed). Each step prints its time.
#   1. install to a temporary prefix, move the prefix, run `skiskill run` from the moved copy with
#      the source tree unreachable (tests/install/relocated_run.sh);
#   2. configure, build and run the consumer project against the installed CMake package
#      (tests/install/consumer_build.sh);
#   3. build the .deb (cpack -G DEB) and check its contents and declared dependencies.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
step() { printf '\n==== install: %s ====\n' "$1"; step_start=$SECONDS; }
done_step() { printf '==== install: %s: %d s ====\n' "$1" $((SECONDS - step_start)); }

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DSKISKILL_WERROR=ON
fi
step build
cmake --build "$build" -j2
done_step build

step "relocated run"
bash tests/install/relocated_run.sh "$build" .
done_step "relocated run"

step "consumer project"
bash tests/install/consumer_build.sh "$build" .
done_step "consumer project"

step "debian package"
work=$(mktemp -d "${TMPDIR:-/tmp}/skiskill-deb-XXXXXX")
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work" > "$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/skiskill_*.deb)
echo "package: $(basename "$deb"), $(du -h "$deb" | cut -f1)"
dpkg-deb -I "$deb" > /dev/null  # a well-formed package
dpkg-deb -f "$deb" Package Version Architecture Installed-Size Depends Recommends Suggests
dpkg -c "$deb" > "$work/contents"
multiarch=$(gcc -print-multiarch)  # Debian's library folder: x86_64-linux-gnu on amd64
for path in ./usr/bin/skiskill ./usr/share/skiskill/body/model/skier.yaml \
            ./usr/share/skiskill/body/model/meshes/trunk.obj \
            ./usr/share/skiskill/scenarios/paper/ladder.yaml ./usr/share/skiskill/tools/plot_report.py \
            ./usr/include/skiskill/evaluator/evaluator.h ./usr/include/skiskill/pipeline/run.h \
            "./usr/lib/$multiarch/libskiskill_evaluator.a" "./usr/lib/$multiarch/libskiskill_pipeline.a" \
            "./usr/lib/$multiarch/cmake/skiskill/skiskill-config.cmake" \
            ./usr/lib/python3/dist-packages/skiskill/__init__.py; do
  grep -q " $path\$" "$work/contents" || { echo "install: the .deb lacks $path"; exit 1; }
done
depends=$(dpkg-deb -f "$deb" Depends)
for library in libosmesa6 libegl1 libassimp5 libyaml-cpp0.7 libopencv-core406 libopencv-videoio406; do
  grep -qw "$library" <<< "$depends" || { echo "install: Depends lacks $library"; exit 1; }
done
# Every shared library the program loads comes from a declared package (or libc's own).
for needed in $(readelf -d "$build/skiskill" | sed -n 's/.*NEEDED.*\[\(.*\)\]/\1/p'); do
  # (awk reads every line: an early exit would end ldconfig with SIGPIPE, failing the pipeline)
  file=$(ldconfig -p | awk -v lib="$needed" '$1 == lib && !found {print $NF; found = 1}')
  package=$(dpkg -S "$(realpath "$file")" 2> /dev/null | awk -F: 'NR == 1 {print $1}') || true
  [ -n "$package" ] || package=$(dpkg -S "$file" | awk -F: 'NR == 1 {print $1}')
  grep -qw "$package" <<< "$depends" || { echo "install: $needed is in $package, not in Depends"; exit 1; }
done
echo "install: the .deb holds bin/skiskill, share/skiskill, headers, libraries, the CMake package and the Python module, and declares every library skiskill loads"
done_step "debian package"
