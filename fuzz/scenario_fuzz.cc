// Scenario YAML reader (LoadScenario). Property: a scenario that loads, written with
// ScenarioToYaml and loaded again, is the same scenario (the same ScenarioToYaml text, which holds
// every field at 17 significant digits).
// (A newline in the name, or bytes that are not UTF-8, broke it: text values are now refused
// unless they are one line of UTF-8; fuzz/regressions/scenario/.)
#include "fuzz/fuzz_support.h"
#include "scenarios/scenario.h"

using namespace skiskill;


extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::WriteInput("scenario.yaml", fuzz::AsText(data, size));
  Scenario first;
  if (!fuzz::Expected([&] { first = LoadScenario(path); })) return 0;
  const std::string text = ScenarioToYaml(first);
  const std::string again_path = fuzz::WriteInput("scenario.resolved.yaml", text);
  Scenario second;
  try {
    second = LoadScenario(again_path);
  } catch (const InputError& e) {
    fuzz::Fail(std::string("ScenarioToYaml's output does not load again: ") + e.what() +
               "\n--- ScenarioToYaml:\n" + text);
  }
  const std::string again = ScenarioToYaml(second);
  if (again != text)
    fuzz::Fail("scenario round trip differs\n--- first:\n" + text + "\n--- second:\n" + again);
  if (second.name != first.name || second.NumFrames() != first.NumFrames())
    fuzz::Fail("scenario round trip: name or frame count differs");
  return 0;
}
