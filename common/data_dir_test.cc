#include "common/data_dir.h"

#include <catch2/catch.hpp>

#include "common/error.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// A data folder: what DataDir() checks for, the default body model.
void MakeDataFolder(const fs::path& dir) { WriteTestFile(dir / "body/model/skier.yaml", "x"); }

}  // namespace

TEST_CASE("SKISKILL_DATA_DIR wins when it holds the data, and is named when it does not",
          "[common]") {
  const fs::path dir = FreshTestDir("data_dir_env");
  MakeDataFolder(dir / "data");
  MakeDataFolder(dir / "prefix/share/skiskill");
  const fs::path binary = dir / "prefix/bin/skiskill";
  CHECK(FindDataDir((dir / "data").c_str(), binary) == dir / "data");
  CHECK(FindDataDir(nullptr, binary) == dir / "prefix/share/skiskill");
  CHECK(FindDataDir("", binary) == dir / "prefix/share/skiskill");  // set but empty: unset
  try {
    FindDataDir((dir / "empty").c_str(), binary);
    FAIL("an empty SKISKILL_DATA_DIR was accepted");
  } catch (const InputError& e) {
    CHECK(e.file() == "SKISKILL_DATA_DIR");
    CHECK_THAT(e.what(), Catch::Contains((dir / "empty").string()));
  }
}

TEST_CASE("an installed binary finds share/skiskill above it, a build tree its marker file",
          "[common]") {
  const fs::path dir = FreshTestDir("data_dir_search");
  // Installed: bin/skiskill, and the Python module three folders below the prefix.
  MakeDataFolder(dir / "usr/share/skiskill");
  CHECK(FindDataDir(nullptr, dir / "usr/bin/skiskill") == dir / "usr/share/skiskill");
  CHECK(FindDataDir(nullptr, dir / "usr/lib/python3/dist-packages/skiskill/_skiskill.so") ==
        dir / "usr/share/skiskill");
  // A build tree: the marker names the source folder; a test binary sits one folder lower.
  MakeDataFolder(dir / "source");
  WriteTestFile(dir / "build" / kBuildTreeDataFile, (dir / "source").string() + "\n");
  CHECK(FindDataDir(nullptr, dir / "build/skiskill") == dir / "source");
  CHECK(FindDataDir(nullptr, dir / "build/tests/test_cli") == dir / "source");
  // A marker naming a folder that no longer holds the data (the source moved) is passed over.
  fs::remove_all(dir / "source");
  CHECK_THROWS_AS(FindDataDir(nullptr, dir / "build/skiskill"), InputError);
  CHECK_THROWS_WITH(FindDataDir(nullptr, dir / "elsewhere/bin/skiskill"),
                    Catch::Contains("SKISKILL_DATA_DIR"));
}

TEST_CASE("this process finds the data of its own build tree", "[common]") {
  CHECK(fs::is_regular_file(DataDir() / "body/model/skier.yaml"));
  CHECK(ThisBinaryPath().is_absolute());
}
