// A whole sequence through the tracker: frame by frame (streamed), then the Kalman / RTS smoother,
// with a summary per frame. A lost track stops cleanly: what was tracked is kept and marked.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/trajectory.h"
#include "tracker/frame_source.h"
#include "tracker/tracker.h"

namespace skiskill {

struct TrackResult {
  Trajectory raw;                    // the per-frame solves
  Trajectory position;               // smoothed: track.csv
  Trajectory velocity;               // velocity.csv
  std::vector<FrameSummary> frames;  // one per frame read, the lost one included
  bool lost = false;
  std::string message;                 // why it was lost
  std::vector<int> reacquired_frames;  // lost there and re-acquired (FrameSummary::reacquired)
  double track_ms = 0;  // time in Tracker::Track (rendering and solving), all frames
};

// Called after every frame with the frame and the tracker at that frame's pose (for overlays).
using TrackedFrameCallback = std::function<void(int frame, const cv::Mat& grey, Tracker* tracker)>;
using TrackProgress = std::function<void(int done, int total)>;

TrackResult TrackFrames(const BodyModel& model, FrameSource* source, const DofVector& initial_pose,
                        const TrackerOptions& options, const TrackProgress& progress = {},
                        const TrackedFrameCallback& on_frame = {});

// diagnostics.csv: frame, t, status, points, anchors, residual, condition, ms, then se.<DOF>.
std::string DiagnosticsCsv(const std::vector<FrameSummary>& frames);
// The se.<DOF> columns of a diagnostics.csv (frames x kNumDofs, kDofNames order), its first
// `frames` rows (the frames tracked: a lost frame's row is last). Throws InputError naming the file
// and line for a missing column, a short file or a value that is not a finite number >= 0.
Eigen::MatrixXd ReadStandardErrors(const std::string& path, int frames);
// The statuses of a diagnostics.csv's rows. Throws InputError naming the file for a missing
// status column or an unknown status.
struct FrameStatusCounts {
  int weak = 0, lost = 0;
  int first_lost_frame = -1;  // the frame column of the first lost row; -1: none
  int first_lost_line = -1;   // its line in the file (the header is line 1)
};
FrameStatusCounts CountFrameStatuses(const std::string& path);
// How many rows have a status other than "ok" (weak or lost).
int CountFramesNotOk(const std::string& path);
// How far the parts' brightness moved from their first-frame appearance over a track
// (FrameSummary::brightness_change, diagnostics.csv `brightness_change`): shading or a change of
// exposure, which brightness constancy and the tracking noise's calibration leave out.
struct BrightnessChangeSummary {
  bool recorded = false;    // false: a diagnostics.csv written before the column was
  int frames = 0;           // frames read
  int frames_measured = 0;  // of them, frames with a part that had enough anchors in view
  double p90_abs = 0;       // 90th percentile of |change| over those frames (share, 0-1)
  double largest = 0;       // the change of largest magnitude (signed share)
  int largest_frame = -1;   // its frame
  std::string largest_part;
};
BrightnessChangeSummary SummarizeBrightnessChange(const std::vector<FrameSummary>& frames);
// The same from a diagnostics.csv. A file without the column (written before it was) gives
// recorded false. Throws InputError naming the file and line for a value that is not a finite
// number in [-1, 1e3], or a part that is none of kPartNames.
BrightnessChangeSummary ReadBrightnessChange(const std::string& path);
// The same from the frames' summaries (the first `frames`).
Eigen::MatrixXd StandardErrors(const std::vector<FrameSummary>& summaries, int frames);

// What the evaluator needs of a track's noise, from its raw solves' times (uniform), the solve's
// standard errors (frames x kNumDofs) and the smoother options it was smoothed with; the smoother's
// noise is estimated from the raw solves once (when the smoother estimates it), so that each draw
// and each sinusoid is smoothed as the track was.
struct TrackNoise {
  // DrawVelocityNoise: none under 2 frames.
  std::vector<Eigen::MatrixXd> velocity_draws;
  // SmoothedVelocityGain at each of `cycles_per_frame` (frequency / the frame rate, in (0, 0.5]),
  // rows, per DOF, columns: what the smoothed velocity keeps of a motion there. Empty under 8
  // frames.
  Eigen::MatrixXd velocity_gain;
};
TrackNoise NoiseOfTrack(const Trajectory& raw, const Eigen::MatrixXd& standard_errors,
                        const SmootherOptions& smoother, const NoiseDrawOptions& options,
                        const std::vector<double>& cycles_per_frame);

}  // namespace skiskill
