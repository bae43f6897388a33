// Determinism: the same ladder gives byte-identical frames, tracks, scores and reports whether it
// runs with one job or two, and through the EGL or the OSMesa context. Only what measures time
// (seconds in report.json, the ms columns of diagnostics.csv) may differ.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/files.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file())
      files[entry.path().lexically_relative(dir).generic_string()] = ReadFileOrThrow(entry.path());
  }
  return files;
}

// report.json without the keys that hold times.
nlohmann::json WithoutTimes(nlohmann::json json) {
  if (json.is_object()) {
    for (const char* key : {"wall_s", "figures_s", "seconds"}) json.erase(key);
    for (auto& [key, value] : json.items()) value = WithoutTimes(value);
  } else if (json.is_array()) {
    for (auto& value : json) value = WithoutTimes(value);
  }
  return json;
}

// diagnostics.csv without its render_ms and solve_ms columns.
std::string WithoutMs(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (keep.empty()) {
      for (const std::string& name : fields) keep.push_back(!name.ends_with("_ms"));
    }
    for (size_t i = 0; i < fields.size() && i < keep.size(); ++i) {
      if (keep[i]) out += fields[i] + ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("a ladder gives the same bytes with 1 or 2 jobs and through EGL or OSMesa",
          "[determinism]") {
  const fs::path root =
      fs::temp_directory_path() / ("skiskill_determinism_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string ladder =
      std::string(SKISKILL_SOURCE_DIR) + "/scenarios/knobs/pairs/smoothness.yaml";
  const struct {
    const char* out;
    const char* options;
  } runs[] = {{"a", "--jobs 1 --backend osmesa"}, {"b", "--jobs 2 --backend egl"}};
  for (const auto& run : runs) {
    const std::string command = std::string(SKISKILL_EXE) + " run " + ladder + " --out '" +
                                (root / run.out).string() + "' " + run.options +
                                " --keep-frames --no-figures --quiet";
    REQUIRE(std::system(command.c_str()) == 0);
  }
  const auto a = Files(root / "a"), b = Files(root / "b");
  REQUIRE(a.size() == b.size());
  int frames = 0;
  for (const auto& [name, bytes] : a) {
    INFO(name);
    REQUIRE(b.count(name));
    if (name == "report.json") {
      CHECK(WithoutTimes(nlohmann::json::parse(bytes)) ==
            WithoutTimes(nlohmann::json::parse(b.at(name))));
    } else if (name.ends_with("diagnostics.csv")) {
      CHECK(WithoutMs(bytes) == WithoutMs(b.at(name)));
    } else {
      CHECK(bytes == b.at(name));  // frames, overlays, tracks, velocities, scores, accuracy
    }
    frames += name.find("frames_folder/frames/") != std::string::npos;
  }
  CHECK(frames > 40);  // the comparison covered the rendered frames
  fs::remove_all(root);
}
