// Shared set-up for the benchmarks: the default model and a skiing scenario's frames.
#pragma once

#include <vector>

#include "body/body_model.h"
#include "pipeline/ladder.h"
#include "pipeline/scenario_render.h"
#include "render/renderer.h"
#include "scenarios/generator.h"

namespace skiskill {

inline const BodyModel& BenchModel() {
  static const BodyModel model = LoadBodyModel(DefaultBodyModelPath());
  return model;
}

inline Scenario BenchScenario() {
  return LoadScenario(std::string(SKISKILL_SOURCE_DIR) + "/scenarios/paper/expert_a.yaml");
}

}  // namespace skiskill
