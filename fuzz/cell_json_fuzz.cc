// A sweep's cells/<id>/cell.json as `skiskill sweep` and `sweep merge` read it back: through
// ParseCellJson (pipeline/sweep.h), which checks every field the results use, or throws
// InputError. Property: what it accepts, every field access of WriteResults and of the summary
// (repeated here with at(), for a sweep with the one factor noise_sigma_grey) takes without an
// exception. Malformed cells once crashed the program (a heap-use-after-free in sweep merge):
// fuzz/regressions/cell_json/.
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "evaluator/evaluator.h"
#include "fuzz/fuzz_support.h"
#include "pipeline/sweep.h"

using namespace skiskill;
using Json = nlohmann::ordered_json;

namespace {

const bool kAssumeFix = true;  // accessed with at(): ParseCellJson has checked every field

// cell[key] as WriteResults does it (const operator[]), or at() under the fix.
const Json& Field(const Json& json, const char* key) {
  return kAssumeFix ? json.at(key) : json[key];
}

std::string Number(double value) {  // pipeline/sweep.cc's
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

void WriteResultsOfOneCell(const Json& cell) {
  const std::vector<std::string> factors = {"noise_sigma_grey"};
  std::ostringstream tidy, timings;
  std::string prefix = Field(cell, "id").get<std::string>();
  for (const std::string& factor : factors)
    prefix += "," + Number(Field(Field(cell, "values"), factor.c_str()).get<double>());
  timings << Field(cell, "id").get<std::string>() << ","
          << Number(Field(cell, "wall_s").get<double>()) << "\n";
  tidy << prefix << ",*,failed," << (Field(cell, "failed").get<bool>() ? 1 : 0) << "\n";
  if (Field(cell, "failed").get<bool>()) return;
  for (const auto& [preset, a] : Field(cell, "agreement").items()) {
    tidy << prefix << ",*,agrees." << preset << "," << (Field(a, "agrees").get<bool>() ? 1 : 0);
    tidy << (Field(a, "matches_truth").get<bool>() ? 1 : 0) << "\n";
    if (a.contains("kendall_tau")) {
      tidy << Number(Field(a, "kendall_tau").get<double>());
      tidy << Number(Field(a, "spearman_rho").get<double>()) << "\n";
    }
  }
  for (const Json& skier : Field(cell, "skiers")) {
    const std::string name = Field(skier, "name").get<std::string>();
    for (const auto& [dof, value] : Field(skier, "velocity_correlation").items())
      tidy << name << dof << (value.is_null() ? "" : Number(value.get<double>())) << "\n";
    for (const auto& [dof, value] : Field(skier, "velocity_rmse").items())
      tidy << name << dof << Number(value.get<double>()) << "\n";
    for (const char* metric : {"smoothness_tracked", "smoothness_truth",
                               "smoothness_resampled_tracked", "smoothness_resampled_truth"})
      tidy << Number(Field(skier, metric).get<double>()) << "\n";
    if (skier.contains("weak_track")) tidy << Field(skier, "weak_track").get<bool>() << "\n";
    if (skier.contains("scores")) {
      for (std::string_view preset : kIntervalPresets) {
        const Json& entry = Field(Field(skier, "scores"), std::string(preset).c_str());
        for (const char* key : kCellScoreKeys) {
          const Json& value = Field(entry, key);
          tidy << (value.is_null() ? "" : Number(value.get<double>())) << "\n";
        }
      }
    }
  }
  // The summary: the cell's factor values against the levels, and every preset's agreement.
  const bool baseline = Field(Field(cell, "values"), "noise_sigma_grey").get<double>() == 0;
  for (std::string_view preset : kPresetNames) {
    const bool agrees =
        !Field(cell, "failed").get<bool>() &&
        Field(Field(Field(cell, "agreement"), std::string(preset).c_str()), "agrees").get<bool>();
    tidy << baseline << agrees;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(fuzz::AsText(data, size));
  fuzz::Expected([&] {
    // The real reader: every field the results use is checked, or InputError. What it accepts,
    // every access of WriteResults must then take without an exception.
    const Json cell = ParseCellJson(text, "cell.json", {"noise_sigma_grey"});
    std::vector<Json> cells = {cell, cell};
    std::sort(cells.begin(), cells.end(),
              [](const Json& a, const Json& b) { return a.at("index") < b.at("index"); });
    for (const Json& c : cells) WriteResultsOfOneCell(c);
  });
  return 0;
}
