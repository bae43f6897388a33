#include "common/trajectory.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/error.h"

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

std::string WriteTemp(const std::string& text) {
  static int counter = 0;
  const fs::path path =
      fs::temp_directory_path() / ("skiskill_traj_" + std::to_string(counter++) + ".csv");
  std::ofstream(path) << text;
  return path.string();
}

void RequireInputError(const std::string& text, const std::string& fragment) {
  const std::string path = WriteTemp(text);
  try {
    ReadTrajectoryCsv(path);
    FAIL("expected InputError containing '" << fragment << "'");
  } catch (const InputError& error) {
    INFO(error.what());
    CHECK(std::string(error.what()).find(path) != std::string::npos);
    CHECK(std::string(error.what()).find(fragment) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a trajectory survives a write and read exactly", "[common]") {
  Trajectory trajectory;
  trajectory.t_s = {0.0, 1.0 / 30.0, 2.0 / 30.0};
  trajectory.values = Eigen::MatrixXd::Random(3, kNumDofs);
  const std::string path = (fs::temp_directory_path() / "skiskill_roundtrip.csv").string();
  WriteTrajectoryCsv(path, trajectory);
  const Trajectory read = ReadTrajectoryCsv(path);
  REQUIRE(read.t_s == trajectory.t_s);
  REQUIRE(read.values == trajectory.values);  // bit-exact: shortest round-trip text
}

TEST_CASE("columns are matched by name, not position", "[common]") {
  std::string header = "t";
  for (int d = kNumDofs - 1; d >= 0; --d) header += "," + std::string(kDofNames[d]);
  std::string row = "0";
  for (int d = kNumDofs - 1; d >= 0; --d) row += "," + std::to_string(d);
  const Trajectory read =
      ReadTrajectoryCsv(WriteTemp(header + "\n" + row + "\n" + "1" + row.substr(1) + "\n"));
  for (int d = 0; d < kNumDofs; ++d) CHECK(read.values(0, d) == d);
}

TEST_CASE("malformed trajectories are refused with the file and the reason", "[common]") {
  RequireInputError("", "empty file");
  RequireInputError(Header("trunk.tx") + Row(0, 21) + Row(1, 21), "missing column 'trunk.tx'");
  RequireInputError(Header("", "knee") + Row(0, 23) + Row(1, 23), "unknown column 'knee'");
  RequireInputError(Header() + Row(0) + Row(1, kNumDofs, "abc"), "line 3, column trunk.tx");
  RequireInputError(Header() + Row(0) + Row(1, kNumDofs, "nan"), "finite");
  RequireInputError(Header() + Row(0) + Row(1, kNumDofs, "inf"), "finite");
  RequireInputError(Header() + Row(1) + Row(1), "strictly increasing");
  RequireInputError(Header() + Row(0), "at least 2 rows");
  RequireInputError(Header() + Row(0) + Row(1, 20), "expected 23 fields");
}
