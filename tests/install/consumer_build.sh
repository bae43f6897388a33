#!/usr/bin/env bash
# The installed CMake package, used as a user would: installs the build to a temporary prefix,
# then configures, builds and runs tests/install/consumer against it (find_package(skiskill
# COMPONENTS evaluator: its link closure must be skiskill::common, Eigen and nlohmann_json's headers,
# with no YAML, GL, OpenCV or assimp target, and the program must load none of their libraries),
# checks that asking for no component defines every target, and that asking for version 1.0 of a
# 0.x package fails (SameMajorVersion).
# Usage: consumer_build.sh BUILD_DIR SOURCE_DIR
source "$(dirname "$0")/install_to_temp.sh" consumer "$1" "$2"
consumer="$source/tests/install/consumer"

cmake -S "$consumer" -B "$work/evaluator" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
grep "skiskill::evaluator links" "$work/configure.log"
cmake --build "$work/evaluator" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/evaluator/consumer"
needed=$(readelf -d "$work/evaluator/consumer" | sed -n 's/.*NEEDED.*\[\(.*\)\]/\1/p' | tr '\n' ' ')
echo "consumer: loads $needed"
if grep -qiE 'yaml|opencv|OSMesa|EGL|libGL|assimp' <<< "$needed"; then
  echo "consumer: the evaluator-only program loads a YAML, GL, OpenCV or assimp library"; exit 1
fi

cmake -S "$consumer" -B "$work/all" -DCMAKE_PREFIX_PATH="$work/prefix" -DSKISKILL_ALL_TARGETS=ON > "$work/all.log" \
  || { cat "$work/all.log"; exit 1; }
echo "consumer: every skiskill:: target is defined"

if cmake -S "$consumer" -B "$work/v1" -DCMAKE_PREFIX_PATH="$work/prefix" -DSKISKILL_WANTED_VERSION=1.0 > "$work/v1.log" 2>&1; then
  echo "consumer: find_package(skiskill 1.0) accepted a 0.x package"; exit 1
fi
grep -q "version" "$work/v1.log" || { cat "$work/v1.log"; exit 1; }
echo "consumer: find_package(skiskill 1.0) refused the 0.x package"
