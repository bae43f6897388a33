#include "common/trajectory.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/error.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

std::string Header(std::string_view skip = "", std::string_view extra = "") {
  std::string header = "t";
  for (std::string_view name : kDofNames) {
    if (name == skip) continue;
    header += ",";
    header += name;
  }
  if (!extra.empty()) header += "," + std::string(extra);
  return header + "\n";
}

std::string Row(double t, int fields = kNumDofs, const std::string& value = "0.5") {
  std::string row = std::to_string(t);
  for (int i = 0; i < fields; ++i) row += "," + value;
  return row + "\n";
}

// A fresh folder for one test (named after it, and the process: tests run in parallel).
// In the test process's own folder (tests/temp_folder.h), removed when the process exits.

std::string WriteTemp(const fs::path& dir, const std::string& text) {
  const fs::path path = dir / "trajectory.csv";
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

void RequireInputError(const fs::path& dir, const std::string& text, const std::string& fragment) {
  const std::string path = WriteTemp(dir, text);
  try {
    ReadTrajectoryCsv(path);
    FAIL("expected InputError containing '" << fragment << "'");
  } catch (const InputError& error) {
    INFO(error.what());
    CHECK(error.file() == path);
    CHECK(std::string(error.what()).find(fragment) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a trajectory survives a write and read exactly", "[common]") {
  Trajectory trajectory;
  trajectory.t_s = {0.0, 1.0 / 30.0, 2.0 / 30.0};
  trajectory.values = Eigen::MatrixXd::Random(3, kNumDofs);
  const std::string path = (FreshTestDir("trajectory_roundtrip") / "roundtrip.csv").string();
  WriteTrajectoryCsv(path, trajectory);
  const Trajectory read = ReadTrajectoryCsv(path);
  REQUIRE(read.t_s == trajectory.t_s);
  REQUIRE(read.values == trajectory.values);  // bit-exact: shortest round-trip text
}

TEST_CASE("common/a_trajectory_with_a_non_finite_value_is_not_written", "[common]") {
  Trajectory trajectory;
  trajectory.t_s = {0.0, 1.0 / 30.0};
  trajectory.values = Eigen::MatrixXd::Zero(2, kNumDofs);
  trajectory.values(1, 3) = std::numeric_limits<double>::quiet_NaN();
  const std::string path = (FreshTestDir("trajectory_nan") / "track.csv").string();
  CHECK_THROWS_WITH(WriteTrajectoryCsv(path, trajectory),
                    Catch::Contains(path) && Catch::Contains("trunk.rx") &&
                        Catch::Contains("row 1") && Catch::Contains("not finite"));
  CHECK_FALSE(fs::exists(path));
  trajectory.values(1, 3) = 0;
  trajectory.t_s[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(WriteTrajectoryCsv(path, trajectory), Catch::Contains("t of row 0"));
  CHECK_FALSE(fs::exists(path));
}

TEST_CASE("columns are matched by name, not position", "[common]") {
  std::string header = "t";
  for (int d = kNumDofs - 1; d >= 0; --d) header += "," + std::string(kDofNames[d]);
  std::string row = "0";
  for (int d = kNumDofs - 1; d >= 0; --d) row += "," + std::to_string(d);
  const Trajectory read = ReadTrajectoryCsv(WriteTemp(
      FreshTestDir("trajectory_by_name"), header + "\n" + row + "\n" + "1" + row.substr(1) + "\n"));
  for (int d = 0; d < kNumDofs; ++d) CHECK(read.values(0, d) == d);
}

TEST_CASE("malformed trajectories are refused with the file and the reason", "[common]") {
  const fs::path dir = FreshTestDir("trajectory_malformed");
  RequireInputError(dir, "", "empty file");
  RequireInputError(dir, Header("trunk.tx") + Row(0, 21) + Row(1, 21), "missing column 'trunk.tx'");
  RequireInputError(dir, Header("", "knee") + Row(0, 23) + Row(1, 23), "unknown column 'knee'");
  RequireInputError(dir, Header() + Row(0) + Row(1, kNumDofs, "abc"), "line 3, column trunk.tx");
  RequireInputError(dir, Header() + Row(0) + Row(1, kNumDofs, "nan"), "finite");
  RequireInputError(dir, Header() + Row(0) + Row(1, kNumDofs, "inf"), "finite");
  RequireInputError(dir, Header() + Row(1) + Row(1), "strictly increasing");
  RequireInputError(dir, Header() + Row(0), "at least 2 rows");
  RequireInputError(dir, Header() + Row(0) + Row(1, 20), "expected 23 fields");
}

TEST_CASE("a byte order mark before the header is accepted", "[common]") {
  const fs::path dir = FreshTestDir("trajectory_bom");
  const Trajectory read =
      ReadTrajectoryCsv(WriteTemp(dir, "\xEF\xBB\xBF" + Header() + Row(0) + Row(0.5)));
  REQUIRE(read.num_frames() == 2);
  CHECK(read.t_s[1] == 0.5);
  CHECK(read.values(1, DofIndexOrDie("trunk.tx")) == 0.5);
  // A BOM anywhere else is still not a column name.
  RequireInputError(dir, Header().substr(0, 2) + "\xEF\xBB\xBF" + Header().substr(2) + Row(0),
                    "line 1: unknown column");
}

TEST_CASE("values beyond 1e6 in magnitude are refused naming the line and column", "[common]") {
  const fs::path dir = FreshTestDir("trajectory_magnitude");
  RequireInputError(dir, Header() + Row(0) + Row(1, kNumDofs, "1e200"),
                    "line 3, column trunk.tx: expected a finite number of magnitude at most 1e6, "
                    "found '1e200'");
  RequireInputError(dir, Header() + Row(0) + Row(1, kNumDofs, "-1000000.5"),
                    "line 3, column trunk.tx");
  // Beyond double's range: still named as too large, not as "not a number".
  RequireInputError(dir, Header() + Row(0) + Row(1, kNumDofs, "1e400"),
                    "line 3, column trunk.tx: expected a finite number of magnitude");
  RequireInputError(dir, Header() + Row(0) + "2e7" + Row(0).substr(Row(0).find(',')),
                    "line 3, column t: expected a finite number of magnitude");
  // The limit itself is allowed.
  const Trajectory read =
      ReadTrajectoryCsv(WriteTemp(dir, Header() + Row(0) + Row(1, kNumDofs, "-1e6")));
  CHECK(read.values(1, 0) == -1e6);
}

TEST_CASE("a long trajectory reads back exactly", "[common]") {
  const fs::path dir = FreshTestDir("trajectory_million");
  // Speed is measured by bench/, not here: 10^5 rows prove the reader exact at length.
  constexpr int kRows = 100000;
  Trajectory big;
  big.t_s.resize(kRows);
  big.values.resize(kRows, kNumDofs);
  for (int i = 0; i < kRows; ++i) {
    big.t_s[i] = i / 1000.0;
    for (int d = 0; d < kNumDofs; ++d) big.values(i, d) = 0.001 * ((i * 31 + d * 7) % 2000) - 1;
  }
  const std::string path = (dir / "big.csv").string();
  WriteTrajectoryCsv(path, big);
  const Trajectory read = ReadTrajectoryCsv(path);
  REQUIRE(read.num_frames() == kRows);
  CHECK(read.values == big.values);
  CHECK(read.t_s == big.t_s);
  fs::remove_all(dir);
}
