# Sourced by the install tests: `source install_to_temp.sh NAME BUILD_DIR SOURCE_DIR` sets build
# and source (absolute) and work (a fresh temporary folder, removed on exit), and installs the
# build into $work/prefix.
set -euo pipefail
build=$(realpath "$2")
source=$(realpath "$3")
work=$(mktemp -d "${TMPDIR:-/tmp}/skiskill-$1-XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
