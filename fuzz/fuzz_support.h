// Shared pieces of the libFuzzer targets (fuzz/README.md).
//
// The project's readers take a path, so each run writes its input to a file in a private temporary
// folder (made once per process, removed at exit). Around it the folder holds what the readers look
// for next to their file: a copy of scenarios/ (ladders name scenario files that must exist) and a
// link to body/model/meshes (a body model loads its meshes relative to itself).
//
// FUZZ_EXPECTED(...) runs a reader: InputError (bad input, said clearly) and RunError are the
// readers' contract and end the run quietly; any other exception escapes and crashes the fuzzer:
// a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "common/error.h"

namespace skiskill::fuzz {

namespace fs = std::filesystem;

// The private folder: <tmp>/skiskill-fuzz-XXXXXX with scenarios/ and body/model/meshes.
inline const fs::path& Workspace() {
  static const fs::path dir = [] {
    std::string pattern = (fs::temp_directory_path() / "skiskill-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    const fs::path root = pattern;
    const fs::path source = SKISKILL_SOURCE_DIR;
    // scenarios/: the YAML and CSV files only, copied (the ladder target writes beside them).
    for (const auto& entry : fs::recursive_directory_iterator(source / "scenarios")) {
      const fs::path relative = fs::relative(entry.path(), source);
      if (entry.is_directory()) {
        fs::create_directories(root / relative);
      } else if (entry.path().extension() == ".yaml" || entry.path().extension() == ".csv") {
        fs::copy_file(entry.path(), root / relative);
      }
    }
    // tests/ and results/sensitivity/ sit where the sweep files name their ladders from.
    fs::create_directories(root / "tests");
    fs::create_directories(root / "results" / "sensitivity");
    fs::create_directories(root / "body" / "model");
    fs::create_directory_symlink(source / "body" / "model" / "meshes",
                                 root / "body" / "model" / "meshes");
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(Workspace(), ignored);
    });
    return root;
  }();
  return dir;
}

// Writes bytes to Workspace()/relative and returns the file's path.
inline std::string WriteInput(const std::string& relative, std::string_view bytes) {
  const fs::path path = Workspace() / relative;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::perror(path.c_str());
    std::abort();
  }
  return path.string();
}

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A broken property: prints what and aborts (libFuzzer keeps the input as crash-*).
[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "FUZZ PROPERTY FAILED: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// SKISKILL_FUZZ_TOLERATE_OPEN=1 (set by .ci/fuzz.sh and the seed CTests): the targets let the
// open findings of fuzz/regressions/README.md pass, so fuzzing goes on past them to new ones. The
// regression CTests run without it: each open finding must still fail there.
inline bool TolerateOpenFindings() {
  static const bool tolerate = [] {
    const char* value = std::getenv("SKISKILL_FUZZ_TOLERATE_OPEN");
    return value && std::string(value) == "1";
  }();
  return tolerate;
}

// Runs `body`; true when it returned, false when it threw the project's InputError or RunError.
template <typename Body>
bool Expected(Body&& body) {
  try {
    body();
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const RunError&) {
    return false;
  }
}

}  // namespace skiskill::fuzz
