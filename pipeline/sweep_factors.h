// Internal to pipeline/: the table of the factors a sweep may vary, shared by the sweep reader
// (sweep_file.cc, in skiskill_pipeline_files, which the fuzzers link without the tracker) and the
// runner (sweep.cc, which applies a factor to a cell's scenario and tracker options).
#pragma once

#include <string>
#include <vector>

namespace skiskill {

struct Scenario;
struct TrackerOptions;

namespace sweep_internal {

// Every factor a sweep may vary: its range (that of the scenario or tracker key it sets, see
// scenarios/README.md), whether it must be a whole number, and how it is applied. One table: the
// names, the checks and the application all come from here.
struct SweepFactor {
  const char* name;
  double lower, upper;
  bool integer;
  bool tracker;  // a tracker option (applied once per cell), else a scenario setting
  void (*apply)(double value, Scenario* s, TrackerOptions* t);
};

const std::vector<SweepFactor>& FactorTable();
// The factor named `name`; nullptr when there is none.
const SweepFactor* FindFactor(const std::string& name);
// A value as a sweep's files write it: up to 10 significant digits.
std::string Number(double value);

}  // namespace sweep_internal
}  // namespace skiskill
