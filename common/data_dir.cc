#include "common/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <fstream>
#include <system_error>

#include "common/error.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

// A folder holds skiskill's data when the default body model is there.
bool HoldsData(const fs::path& dir) {
  std::error_code error;
  return fs::is_regular_file(dir / "body" / "model" / "skier.yaml", error);
}

// How many folders above the binary's own are searched: bin/ -> prefix is one, the Python module's
// lib/python3/dist-packages/skiskill/ -> prefix is four, a test in build/tests/ -> build/ is one.
constexpr int kMaxLevelsUp = 4;

}  // namespace

fs::path ThisBinaryPath() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ThisBinaryPath), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path name = info.dli_fname;
    // A shared object (the Python module) is named by its full path; the main program may be
    // named as it was invoked (argv[0]), so it is taken from /proc instead.
    if (name.filename().string().find(".so") != std::string::npos && name.is_absolute()) {
      std::error_code error;
      const fs::path resolved = fs::canonical(name, error);
      if (!error) return resolved;
    }
  }
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : exe;
}

fs::path FindDataDir(const char* env_value, const fs::path& binary_path) {
  if (env_value != nullptr && *env_value != '\0') {
    const fs::path dir = env_value;
    if (!HoldsData(dir)) {
      throw InputError("SKISKILL_DATA_DIR", "",
                       "'" + dir.string() +
                           "' does not hold skiskill's data (no body/model/skier.yaml there); "
                           "set it to an installed share/skiskill folder or a source tree, or "
                           "unset it");
    }
    return dir;
  }
  fs::path folder = binary_path.parent_path();
  for (int level = 0; level <= kMaxLevelsUp && !folder.empty(); ++level) {
    const fs::path installed = folder / "share" / "skiskill";
    if (HoldsData(installed)) return installed;
    std::ifstream marker(folder / kBuildTreeDataFile);
    std::string source;
    if (marker && std::getline(marker, source) && HoldsData(source)) return source;
    if (folder == folder.parent_path()) break;
    folder = folder.parent_path();
  }
  throw InputError(
      "", "",
      "skiskill's data (body/model/skier.yaml, scenarios/, tools/plot_*.py) was not found from " +
          (binary_path.empty() ? std::string("the executable") : binary_path.string()) +
          ": expected share/skiskill/ beside its bin/ folder (an install), a " +
          kBuildTreeDataFile + " in a folder above it (a build tree), or $SKISKILL_DATA_DIR");
}

const fs::path& DataDir() {
  static const fs::path dir = FindDataDir(std::getenv("SKISKILL_DATA_DIR"), ThisBinaryPath());
  return dir;
}

}  // namespace skiskill
