#include "pipeline/evaluate.h"

#include <algorithm>
#include <filesystem>

#include "common/error.h"
#include "evaluator/weights_file.h"
#include "pipeline/ladder.h"
#include "pipeline/track.h"
#include "tracker/track_sequence.h"

namespace fs = std::filesystem;

namespace skiskill {

namespace {

// velocity.csv against the raw track smoothed again: a difference larger than this share of the
// largest velocity (plus 1, in m/s or rad/s) means another smoother made it. The files' 8-9
// significant digits leave about 1e-7.
constexpr double kSmootherTolerance = 1e-4;

}  // namespace

EvaluationReport RunEvaluate(const EvaluateRequest& request) {
  std::string why;
  if (!request.smoother.Check(&why)) throw InputError("", "smoother options", why);
  if (!request.noise.Check(&why)) throw InputError("", "noise draw options", why);
  std::vector<SkierMotion> motions;
  std::vector<bool> mismatched;  // per --track input without resmooth, in order
  std::vector<std::string> expected = request.expected_order;
  if (!request.ladder_path.empty()) {
    const Ladder ladder = LoadLadder(request.ladder_path);
    for (const LadderSkier& skier : ladder.skiers)  // each with its own body, when it has one
      motions.push_back(TrueMotion(skier, LoadBodyModel(SkierBodyPath(skier, ""))));
    if (expected.empty()) expected = ladder.expected_order;
  }
  for (const EvaluateInput& input : request.inputs) {
    const std::string name = !input.name.empty()     ? input.name
                             : input.is_track_folder ? fs::path(input.path).filename().string()
                                                     : fs::path(input.path).stem().string();
    if (input.is_track_folder) {
      const fs::path folder(input.path);
      const Trajectory raw = ReadTrajectoryCsv((folder / "track_raw.csv").string());
      const Eigen::MatrixXd standard_errors =
          ReadStandardErrors((folder / "diagnostics.csv").string(), raw.num_frames());
      if (raw.num_frames() < 2)
        throw InputError((folder / "track_raw.csv").string(), "", "fewer than 2 frames");
      // The raw track smoothed with the smoother the draws will be smoothed with.
      std::vector<bool> translation(kNumDofs);
      for (int d = 0; d < kNumDofs; ++d) translation[d] = IsTranslationDof(d);
      const double dt = (raw.t_s.back() - raw.t_s.front()) / (raw.num_frames() - 1);
      Eigen::MatrixXd position, velocity;
      SmoothTrajectory(dt, raw.values, standard_errors, translation, request.smoother, &position,
                       &velocity);
      SkierMotion motion;
      if (request.resmooth) {
        motion = MotionFromVelocity(raw.t_s, velocity, name, (folder / "track_raw.csv").string());
      } else {
        motion = MotionFromVelocityCsv((folder / "velocity.csv").string(), name);
        mismatched.push_back(motion.velocity.rows() != velocity.rows() ||
                             (motion.velocity - velocity).cwiseAbs().maxCoeff() >
                                 kSmootherTolerance * (1 + velocity.cwiseAbs().maxCoeff()));
      }
      // A lost track is refused: its scores would be of the frames before the loss alone. A track
      // with weak frames: its intervals and orders are not calibrated ones.
      const std::string diagnostics = (folder / "diagnostics.csv").string();
      const FrameStatusCounts statuses = CountFrameStatuses(diagnostics);
      if (statuses.lost > 0) {
        throw InputError(
            diagnostics, "line " + std::to_string(statuses.first_lost_line),
            "the track was lost at frame " + std::to_string(statuses.first_lost_frame) +
                ": scores from it would be of the frames before the loss and say nothing of the "
                "rest of the clip. Track it again (track --max-reacquisitions, a better hand "
                "fit), or score the frames before the loss knowingly as a trajectory (evaluate "
                "--trajectory " +
                (folder / "track.csv").string() + ")");
      }
      motion.weak_track = statuses.weak > 0;
      motion.tracker_not_as_calibrated = TrackerNotAsCalibrated(folder);
      motion.frames_not_as_calibrated = FramesNotAsCalibrated(ReadBrightnessChange(diagnostics));
      AttachTrackingNoise(raw, standard_errors, request.smoother, request.noise, &motion);
      motions.push_back(std::move(motion));
      continue;
    }
    motions.push_back(input.is_trajectory ? MotionFromTrajectoryCsv(input.path, name)
                                          : MotionFromVelocityCsv(input.path, name));
  }
  if (motions.empty())
    throw InputError("", "arguments",
                     "nothing to evaluate: give --velocity, --trajectory, --track or --ladder");
  std::optional<Weights> weights;
  if (!request.weights_path.empty()) weights = ReadWeightsFile(request.weights_path);
  EvaluationOptions options = request.options;
  const SmootherOptions default_smoother;
  if (request.noise.se_scale != NoiseDrawOptions().se_scale ||
      request.noise.error_correlation != NoiseDrawOptions().error_correlation ||
      request.smoother.noise != default_smoother.noise ||
      request.smoother.estimate_measurement_scale != default_smoother.estimate_measurement_scale ||
      request.smoother.accel_sigma_rad != default_smoother.accel_sigma_rad ||
      request.smoother.accel_sigma_m != default_smoother.accel_sigma_m ||
      request.smoother.strength != default_smoother.strength) {
    // The intervals' coverage was measured at the default noise level and smoother only.
    options.uncertainty.measured_coverage.clear();
  }
  if (std::find(mismatched.begin(), mismatched.end(), true) != mismatched.end()) {
    // The draws would not be smoothed as the velocity scored was: no coverage holds.
    options.uncertainty.measured_coverage.clear();
  }
  EvaluationReport report = Evaluate(motions, options, expected, weights);
  {
    size_t track = 0;
    const size_t first_input = report.skiers.size() - request.inputs.size();
    for (size_t i = 0; i < request.inputs.size(); ++i) {
      if (!request.inputs[i].is_track_folder || request.resmooth) continue;
      if (mismatched[track++]) {
        report.skiers[first_input + i].warnings.push_back(
            "velocity.csv is not track_raw.csv smoothed with the smoother given (--smoother-noise "
            "and the track's options): the noise draws are not smoothed as the velocity was, so "
            "the intervals' measured coverage does not apply (give the options the track was made "
            "with, or --resmooth)");
      }
    }
  }
  // Central differences of positions rate a skier smoother than a tracker's velocity estimate
  // (about +0.03 combined on the tracked paper ladder, evaluator/README.md): one ranking of both
  // kinds of input is flagged on every skier read from a file.
  const bool any_trajectory = std::any_of(request.inputs.begin(), request.inputs.end(),
                                          [](const EvaluateInput&i) { return i.is_trajectory; }),
             any_velocity = std::any_of(request.inputs.begin(), request.inputs.end(),
                                        [](const EvaluateInput&i) { return !i.is_trajectory; });
  if (any_trajectory && any_velocity) {
    const size_t first_input = report.skiers.size() - request.inputs.size();
    for (size_t i = 0; i < request.inputs.size(); ++i) {
      report.skiers[first_input + i].warnings.push_back(
          std::string("velocities ") +
          (request.inputs[i].is_trajectory ? "by central differences of positions (--trajectory)"
                                           : "as given (--velocity)") +
          ", ranked beside skiers from the other route: the routes' scores differ (central "
          "differences damp noise near Nyquist; evaluator/README.md)");
    }
  }
  return report;
}

}  // namespace skiskill
