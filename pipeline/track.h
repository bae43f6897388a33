// `skiskill track`: track.csv, velocity.csv, the per-frame diagnostics and overlays from a frames
// folder or a video file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "evaluator/evaluator.h"
#include "pipeline/progress.h"
#include "tracker/track_sequence.h"

namespace skiskill {

struct TrackRequest {
  std::string input;            // a frames folder or a video file
  std::string camera_path;      // for a video: camera.json (default: beside the video)
  std::string init_path;        // POSE.csv: the trajectory header and one row
  double init_perturb_rad = 0;  // without --init: truth.csv's first row, every angle off by this
  std::string out_dir;
  std::string body_model_path = DefaultBodyModelPath();
  int overlay_every = 0;  // overlay/ every N frames; 0 none
  // The span tracked: the clip's frames first_frame .. first_frame + frame_count - 1 (-1: to the
  // end), numbered from 0 in the outputs; --init is the pose at first_frame. The background is
  // learnt from the whole clip.
  int first_frame = 0;
  int frame_count = -1;
  TrackerOptions options;
  std::string label;   // for progress lines
  bool force = false;  // --force: write into a folder holding other files (keeping them)
};

// The first pose: --init, or the first row of DIR/truth.csv (synthetic frames only) with every
// angle off by init_perturb_rad (alternating signs per DOF). Throws InputError for a pose file with
// the wrong columns or no row.
DofVector InitialPose(const TrackRequest& request, const BodyModel& model);

// Tracks into request.out_dir (whole or nothing for bad input; a lost track keeps and marks what
// was tracked and returns with result.lost).
TrackResult RunTrack(const TrackRequest& request, ProgressReporter* progress);

// The tracking stage of `track` and of `run`'s skiers: tracks `source` from `initial` into `dir`:
// track.csv, velocity.csv and track_raw.csv (when a frame was tracked), diagnostics.csv,
// tracker.json (`options_not_as_calibrated`: OptionsNotAsCalibrated(options)), and
// overlay/NNNNNN.png for each frame `overlay_at` picks (the caller makes overlay/). A lost track
// keeps what was tracked, marked in diagnostics.csv. `label` names the progress lines.
TrackResult TrackIntoFolder(const BodyModel& model, FrameSource* source, const DofVector& initial,
                            const TrackerOptions& options, const std::filesystem::path& dir,
                            const std::function<bool(int frame)>& overlay_at,
                            const std::string& label, ProgressReporter* progress);

// What a track folder's tracker.json says of the options it was made with, for
// SkierMotion::tracker_not_as_calibrated: "" when they are the defaults the intervals were
// calibrated with; the differing options joined by ", "; or why it is not known (no tracker.json:
// a folder written before it was). Throws InputError naming the file when it is malformed.
std::string TrackerNotAsCalibrated(const std::filesystem::path& track_dir);
// The largest 90th percentile over a track's frames of the parts' brightness change
// (BrightnessChangeSummary::p90_abs, a share) that its intervals' calibration holds for: between
// the largest measured without shading and the smallest with it (docs/tracker.md, "Brightness
// change"; 8 s clips of the paper and smoothness ladders): noise-free as the coverage was measured
// 0.007-0.009, a plain suit 0.002-0.004, the real camera's blur, noise and JPEG 0.022-0.042;
// under shading (`render.lighting`) 0.117-0.130, and with a plain suit 0.092-0.107, where the
// tracking noise's draws understate the error about twofold.
inline constexpr double kCalibratedBrightnessChange = 0.06;

// For SkierMotion::frames_not_as_calibrated: "" when the track's brightness change is within
// kCalibratedBrightnessChange; else what it was, in words; or that it was not recorded (a
// diagnostics.csv written before the column was) or could not be measured (no part had enough
// first-frame anchors in view).
std::string FramesNotAsCalibrated(const BrightnessChangeSummary& brightness);

// OptionsNotAsCalibrated's list as TrackerNotAsCalibrated gives it: joined by ", ".
std::string JoinedOptions(const std::vector<std::string>& options);

// How many frequencies AttachTrackingNoise measures the smoother's gain at, uniformly in
// (0, 0.5] cycles per frame.
inline constexpr int kVelocityGainFrequencies = 32;

// What the evaluator needs to know of a track's noise (evaluator/README.md): `motion`'s velocity
// noise draws (seeded by NoiseSeed(motion->name)) and its smoother's velocity gain at
// kVelocityGainFrequencies frequencies (NoiseOfTrack). `raw` is the track's raw solves,
// `standard_errors` theirs (frames x kNumDofs), `smoother` what its velocity was smoothed with.
void AttachTrackingNoise(const Trajectory& raw, const Eigen::MatrixXd& standard_errors,
                         const SmootherOptions& smoother, NoiseDrawOptions draws,
                         SkierMotion* motion);

}  // namespace skiskill
