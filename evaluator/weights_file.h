// Eq. 12 weights from a file, for `evaluate --weights` and the Python module. Apart from the
// evaluator (target skiskill_evaluator_io) because it reads YAML: the evaluator itself needs Eigen
// alone.
#pragma once

#include <string>

#include "evaluator/evaluator.h"

namespace skiskill {

// A weights file (YAML or JSON): {alpha: {edging: ..}, beta: {trunk.rz: ..}}; absent terms are 0.
// Throws InputError naming the file, the line and the key for an unknown motion or a bad value,
// and naming the file when every weight is 0 (a score of nothing ranks by name alone).
Weights ReadWeightsFile(const std::string& path);

}  // namespace skiskill
