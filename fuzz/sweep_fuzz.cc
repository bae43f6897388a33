// Sweep reader (LoadSweep). The input is written at results/sensitivity/ of a workspace holding a
// copy of scenarios/, so the seeds' ladder paths (../../scenarios/paper/ladder.yaml) exist; a
// first byte of '#' or anything else chooses that place or tests/ (../scenarios/...).
#include "fuzz/fuzz_support.h"
#include "pipeline/sweep.h"

using namespace skiskill;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool in_tests = size > 0 && (data[0] & 1);
  const std::string path =
      fuzz::WriteInput(in_tests ? "tests/fuzz_sweep.yaml" : "results/sensitivity/fuzz_sweep.yaml",
                       fuzz::AsText(data, size));
  Sweep sweep;
  if (!fuzz::Expected([&] { sweep = LoadSweep(path); })) return 0;
  for (const SweepCell& cell : sweep.cells) {
    if (cell.id.empty()) fuzz::Fail("LoadSweep returned a cell without an id");
  }
  return 0;
}
