#include "evaluator/weights_file.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

TEST_CASE("evaluator/a_weights_file_sets_alpha_and_beta_by_name", "[evaluator]") {
  const fs::path path = TestTemp() / "skiskill_weights.yaml";
  std::ofstream(path) << "alpha: {knee_flexion: 1.0}\nbeta: {trunk.rz: 0.5}\n";
  const Weights w = ReadWeightsFile(path.string());
  CHECK(w.alpha[3] == 1.0);
  CHECK(w.beta[10] == 0.5);
  std::ofstream(path) << "alpha: {knee: 1.0}\n";
  CHECK_THROWS_WITH(ReadWeightsFile(path.string()), Catch::Contains("unknown motion"));
  for (const char* nothing : {"alpha: {}\nbeta: {}\n", "{}\n", "alpha: {edging: 0}\n"}) {
    std::ofstream(path) << nothing;
    INFO(nothing);
    CHECK_THROWS_WITH(ReadWeightsFile(path.string()), Catch::Contains("every weight is 0"));
  }
  std::ofstream(path) << "beta: {trunk.tz: -1}\n";  // a negative weight is a weight
  CHECK(ReadWeightsFile(path.string()).beta[9] == -1);
}
