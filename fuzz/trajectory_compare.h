// The trajectory round trip both trajectory targets check.
#pragma once

#include <cstring>

#include "common/trajectory.h"
#include "fuzz/fuzz_support.h"

namespace skiskill::fuzz {

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// WriteTrajectoryCsv, ReadTrajectoryCsv: the same times and values, bit for bit (-0 stays -0).
inline void CheckRoundTrip(const Trajectory& first) {
  const std::string path = Workspace() / "roundtrip.csv";
  WriteTrajectoryCsv(path, first);
  Trajectory second;
  try {
    second = ReadTrajectoryCsv(path, 1);
  } catch (const InputError& e) {
    Fail(std::string("WriteTrajectoryCsv's output does not read again: ") + e.what());
  }
  if (second.num_frames() != first.num_frames() || second.values.rows() != first.values.rows() ||
      second.values.cols() != first.values.cols())
    Fail("trajectory round trip: a different size");
  for (int i = 0; i < first.num_frames(); ++i) {
    if (!SameBits(first.t_s[i], second.t_s[i]))
      Fail("trajectory round trip: t differs in row " + std::to_string(i));
    for (int d = 0; d < first.values.cols(); ++d) {
      if (!SameBits(first.values(i, d), second.values(i, d)))
        Fail("trajectory round trip: a value differs in row " + std::to_string(i) + ", column " +
             std::to_string(d));
    }
  }
}

}  // namespace skiskill::fuzz
