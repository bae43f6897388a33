// `skiskill evaluate`: scores and ranks skiers from velocity or trajectory files, or a ladder's
// ground truth.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "evaluator/evaluator.h"
#include "tracker/smoother.h"

namespace skiskill {

struct EvaluateInput {
  std::string path;
  bool is_trajectory = false;  // positions, differentiated; else velocities
  std::string name;            // default: the file's stem
  // A track folder (velocity.csv, track_raw.csv, diagnostics.csv): its velocity.csv (or, with
  // EvaluateRequest::resmooth, its raw track smoothed again), with draws of its tracking noise
  // (AttachTrackingNoise with EvaluateRequest::smoother: draws and the smoother's gain) for
  // intervals; name: the folder's.
  bool is_track_folder = false;
};

struct EvaluateRequest {
  std::vector<EvaluateInput> inputs;
  std::string ladder_path;                  // or a ladder: its skiers' true motion
  std::vector<std::string> expected_order;  // optional (a ladder brings its own)
  std::string weights_path;                 // custom eq. 12 weights
  EvaluationOptions options;
  NoiseDrawOptions noise;  // --track inputs' noise draws (the seed: NoiseSeed of the name)
  // --track inputs: the smoother their velocity.csv was made with (the draws are smoothed alike:
  // the track command's options, the defaults unless it was given others; when velocity.csv is
  // not track_raw.csv smoothed with it, the skier gets a warning and no coverage is claimed)...
  SmootherOptions smoother;
  // ... or, when true, the velocity scored is track_raw.csv smoothed again with `smoother` (its
  // standard errors from diagnostics.csv), not velocity.csv: to compare smoothers on one track.
  bool resmooth = false;
};

// The ladder's skiers (true motion) first, then the inputs in order. When the inputs mix
// --velocity and --trajectory files, each input skier carries a warning that the two routes' scores
// differ (evaluator/README.md: --velocity is the reference).
EvaluationReport RunEvaluate(const EvaluateRequest& request);

}  // namespace skiskill
