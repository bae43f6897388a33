#include "common/files.h"

#include <catch2/catch.hpp>
#include <fstream>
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

TEST_CASE("common/regular_file_problem_names_why_a_path_cannot_be_read_and_never_throws",
          "[common]") {
  const fs::path dir = FreshTestDir("regular_file_problem");
  std::ofstream(dir / "file.txt") << "x";
  CHECK(RegularFileProblem(dir / "file.txt").empty());
  CHECK(RegularFileProblem(dir / "missing.txt") == "no such file");
  CHECK(RegularFileProblem(dir / "missing" / "deeper.txt") == "no such file");
  CHECK(RegularFileProblem(dir) == "not a regular file");
  // A name longer than the system allows: is_regular_file(path) throws here.
  const fs::path too_long = dir / std::string(300, 'K');
  CHECK_THROWS_AS(fs::is_regular_file(too_long), fs::filesystem_error);
  std::string problem;
  CHECK_NOTHROW(problem = RegularFileProblem(too_long));
  CHECK(problem == std::make_error_code(std::errc::filename_too_long).message());
}
