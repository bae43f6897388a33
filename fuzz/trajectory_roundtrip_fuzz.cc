// Trajectory write → read with extreme doubles: the input bytes are doubles (subnormals, ±0, the
// largest and smallest finite values, anything but NaN and inf, which the format rejects), laid
// out as rows of t and the 22 values; t is made strictly increasing by sorting. Property: written
// with WriteTrajectoryCsv and read with ReadTrajectoryCsv, every value is bit-identical.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "common/dof.h"
#include "fuzz/trajectory_compare.h"

using namespace skiskill;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int columns = 1 + kNumDofs;
  if (size < columns * sizeof(double)) return 0;  // not one whole row
  std::vector<double> numbers(size / sizeof(double));
  std::memcpy(numbers.data(), data, numbers.size() * sizeof(double));
  for (double& v : numbers) {
    // The reader's domain (common/trajectory.h): finite and at most kMaxTrajectoryMagnitude.
    if (!std::isfinite(v) || std::abs(v) > kMaxTrajectoryMagnitude) v = std::fmod(v, kMaxTrajectoryMagnitude);
    if (!std::isfinite(v)) v = 0;
  }
  const int rows = static_cast<int>(numbers.size() / columns);
  std::vector<double> times(rows);
  for (int i = 0; i < rows; ++i) times[i] = numbers[i * columns];
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());  // -0 == 0: one of them
  Trajectory trajectory;
  trajectory.t_s = times;
  trajectory.values.resize(static_cast<int>(times.size()), kNumDofs);
  for (int i = 0; i < static_cast<int>(times.size()); ++i) {
    for (int d = 0; d < kNumDofs; ++d) trajectory.values(i, d) = numbers[i * columns + 1 + d];
  }
  fuzz::CheckRoundTrip(trajectory);
  return 0;
}
