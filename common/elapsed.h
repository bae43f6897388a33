// Wall-clock time for the timings the programs report (stage times in a run's summary).
#pragma once

#include <chrono>

namespace skiskill {

// Milliseconds from `start` to now, on the steady clock.
inline double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace skiskill
