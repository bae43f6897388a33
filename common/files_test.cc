#include "common/files.h"

#include <catch2/catch.hpp>
#include <stdexcept>

namespace fs = std::filesystem;
using namespace skiskill;

TEST_CASE("a staged folder appears only when committed", "[common]") {
  const fs::path target = fs::temp_directory_path() / "skiskill_staged";
  fs::remove_all(target);
  try {
    StagedDirectory staged(target);
    WriteFileAtomically(staged.path() / "a.txt", "half");
    throw std::runtime_error("failure mid-way");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(target));
  {
    StagedDirectory staged(target);
    WriteFileAtomically(staged.path() / "a.txt", "whole");
    staged.Commit();
  }
  CHECK(ReadFileOrThrow(target / "a.txt") == "whole");
  for (const auto& entry : fs::directory_iterator(target.parent_path())) {
    CHECK(entry.path().filename().string().find(".skiskill_staged.partial") == std::string::npos);
  }
}
