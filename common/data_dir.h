// Where skiskill's data lives at run time: the default body model and its meshes, the scenarios
// and ladders, the plot scripts. Never a path compiled in (docs/install.md):
//   1. $SKISKILL_DATA_DIR when set (it must hold body/model/skier.yaml, or InputError naming it);
//   2. else, from the folder of the binary holding this code (the executable, or the Python
//      module) and each folder above it, the first of:
//        <folder>/share/skiskill            an installed tree (bin/skiskill, share/skiskill/...)
//        <folder>/skiskill-data-dir.txt     a build tree: CMake writes the source folder's path
//                                           into this file at configure time
//   3. else InputError saying what was looked for.
// The data folder mirrors the source layout: body/model/, scenarios/, tools/plot_*.py.
#pragma once

#include <filesystem>
#include <string>

namespace skiskill {

// The data folder, resolved once per process (the environment is read on the first call).
const std::filesystem::path& DataDir();

// Resolves the data folder from explicit inputs: `env_value` ($SKISKILL_DATA_DIR, nullptr when
// unset) and `binary_path` (the executable or shared object holding the code). For tests.
std::filesystem::path FindDataDir(const char* env_value, const std::filesystem::path& binary_path);

// The path of the executable or shared object holding this code (absolute, symlinks resolved).
std::filesystem::path ThisBinaryPath();

// The name of the file CMake writes into the build folder, holding the source folder's path.
inline constexpr const char* kBuildTreeDataFile = "skiskill-data-dir.txt";

}  // namespace skiskill
