// Each test process's own scratch folder: ctest runs test cases as parallel processes (and two
// builds may test at once), so every test writes under a name no other process can have. The
// folder is removed when the process exits.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace skiskill {

inline const std::filesystem::path& TestTemp() {
  static const struct Folder {
    std::filesystem::path path;
    Folder()
        : path(std::filesystem::temp_directory_path() /
               ("skiskill_test_" + std::to_string(getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } folder;
  return folder.path;
}

// A fresh, empty folder for one test, named after it, inside TestTemp().
inline std::filesystem::path FreshTestDir(const std::string& test) {
  const std::filesystem::path dir = TestTemp() / test;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `text` to `path`, making its folders.
inline void WriteTestFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

}  // namespace skiskill
