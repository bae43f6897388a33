// Shared by the tests: the default body model, loaded once per test binary.
#pragma once

#include "body/body_model.h"

namespace skiskill {

inline const BodyModel& DefaultModelForTests() {
  static const BodyModel model = LoadBodyModel(DefaultBodyModelPath());
  return model;
}

}  // namespace skiskill
