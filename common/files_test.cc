#include "common/files.h"

#include <catch2/catch.hpp>
#include <stdexcept>

#include "common/error.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

TEST_CASE("a file is written whole through a temporary and a rename", "[common]") {
  const fs::path dir = TestTemp() / "skiskill_common_atomic_write";
  fs::remove_all(dir);
  fs::create_directories(dir);
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second");
  CHECK(ReadFileOrThrow(dir / "a.txt") == "second");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
  CHECK_THROWS_AS(WriteFileAtomically(dir / "missing" / "b.txt", "x"), RunError);
  fs::remove_all(dir);
}
