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
  std::string message;  // why it was lost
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

}  // namespace skiskill
