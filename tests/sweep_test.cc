// The sweep end to end on a small grid: the noise-free cell agrees, a rerun gives identical
// results, a finished cell is not run again, and two shards merge into the same study.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/files.h"
#include "tools/sweep_command.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

const std::string kSweep = std::string(SKISKILL_SOURCE_DIR) + "/tests/small_sweep.yaml";

fs::path Fresh(const std::string& name) {
  const fs::path path = fs::temp_directory_path() / ("skiskill_sweep_" + name);
  fs::remove_all(path);
  return path;
}

SweepSummary Run(const fs::path& out, int shard_index = 0, int shard_count = 1) {
  SweepRequest request;
  request.sweep_path = kSweep;
  request.out_dir = out.string();
  request.figures = false;
  request.shard_index = shard_index;
  request.shard_count = shard_count;
  return RunSweep(request, nullptr);
}

}  // namespace

TEST_CASE("a small sweep: the noise-free cell agrees and a rerun is identical", "[sweep]") {
  const fs::path a = Fresh("a"), b = Fresh("b");
  const SweepSummary first = Run(a);
  CHECK(first.cells_run == 2);
  CHECK(first.cells_failed == 0);
  const nlohmann::json cell = nlohmann::json::parse(ReadFileOrThrow(a / "cells/c000/cell.json"));
  CHECK(cell["values"]["noise_sigma_grey"] == 0.0);
  CHECK(cell["agreement"]["combined"]["agrees"] == true);
  CHECK(cell["agreement"]["smoothness"]["agrees"] == true);
  Run(b);
  CHECK(ReadFileOrThrow(a / "sweep.csv") == ReadFileOrThrow(b / "sweep.csv"));
  CHECK(ReadFileOrThrow(a / "summary.json") == ReadFileOrThrow(b / "summary.json"));
  // Resume: nothing left to run.
  const SweepSummary again = Run(a);
  CHECK(again.cells_run == 0);
  CHECK(again.cells_skipped == 2);
  // Shards, merged, are the same study.
  const fs::path s0 = Fresh("s0"), s1 = Fresh("s1"), merged = Fresh("merged");
  CHECK(Run(s0, 0, 2).cells_run == 1);
  CHECK(Run(s1, 1, 2).cells_run == 1);
  MergeSweep(kSweep, {s0.string(), s1.string()}, merged.string(), false, nullptr);
  CHECK(ReadFileOrThrow(merged / "sweep.csv") == ReadFileOrThrow(a / "sweep.csv"));
  CHECK_THROWS_WITH(MergeSweep(kSweep, {s0.string()}, Fresh("half").string(), false, nullptr),
                    Catch::Contains("1 of the sweep's 2 cells"));
}

TEST_CASE("a sweep with an unknown factor is refused with the allowed ones", "[sweep]") {
  const fs::path path = fs::temp_directory_path() / "skiskill_bad_sweep.yaml";
  std::ofstream(path) << "ladder: " << SKISKILL_SOURCE_DIR
                      << "/scenarios/paper/ladder.yaml\ngrid:\n  noise: [1]\n";
  CHECK_THROWS_WITH(LoadSweep(path.string()), Catch::Contains("unknown factor 'noise'") &&
                                                  Catch::Contains("noise_sigma_grey"));
}

TEST_CASE("a grid makes every combination, the last factor fastest", "[sweep]") {
  const fs::path path = fs::temp_directory_path() / "skiskill_grid_sweep.yaml";
  std::ofstream(path) << "ladder: " << SKISKILL_SOURCE_DIR
                      << "/scenarios/paper/ladder.yaml\ngrid:\n"
                      << "  noise_sigma_grey: [0, 4]\n  fps: [15, 30, 60]\n";
  const Sweep sweep = LoadSweep(path.string());
  REQUIRE(sweep.cells.size() == 6);
  CHECK(sweep.cells[1].values[1].value == 30);
  CHECK(sweep.cells[3].values[0].value == 4);
  CHECK(sweep.cells[5].id == "c005");
}
