# Sourced by .ci/sanitize.sh and .ci/fuzz.sh: their build folders use Ninja (tools/install_deps.sh
# installs ninja-build). Make builds a target's objects only after every target it depends on is
# linked, which leaves a core idle behind each of the unity builds' few large files: the
# AddressSanitizer build took 720 s with Make and 436 s with Ninja (both unity, 2 cores).

# ninja_folder <dir>: a folder configured before with another generator (Make, before this file)
# is configured afresh, since CMake refuses to change a folder's generator.
ninja_folder() {
  local dir=$1
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$dir/CMakeCache.txt"; then
    echo "$dir was configured with another generator: removing its CMake cache to configure it for Ninja"
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
}
