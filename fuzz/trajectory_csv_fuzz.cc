// Trajectory CSV reader (ReadTrajectoryCsv). Property: a trajectory that reads, written with
// WriteTrajectoryCsv and read again, has bit-identical times and values.
#include <cstring>

#include "common/trajectory.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/trajectory_compare.h"

using namespace skiskill;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::WriteInput("trajectory.csv", fuzz::AsText(data, size));
  Trajectory first;
  if (!fuzz::Expected([&] { first = ReadTrajectoryCsv(path, 1); })) return 0;
  fuzz::CheckRoundTrip(first);
  return 0;
}
