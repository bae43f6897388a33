// Foreground from a fixed camera: a background image estimated robustly from frames sampled across
// the clip (or supplied), and per frame a foreground mask and a per-pixel foreground probability.
// The tracker compares the model's rendered silhouette with the mask (silhouette agreement in
// diagnostics.csv); docs/tracker.md says what this assumes and what a moving camera does to it.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tracker/frame_source.h"

namespace skiskill {

struct ForegroundOptions {
  int background_frames = 31;  // frames sampled evenly across the clip for the background, count
  // A clip of fewer frames has no background estimate (the skier cannot have left the pixels):
  // the silhouette is not checked, and frame 0's message says so.
  int min_background_frames = 10;
  // The background value of a pixel is the mode of its samples: the mean of the tightest cluster
  // holding this share of them. The skier must leave each pixel free in at least this share of
  // the sampled frames; a textured body rarely forms so tight a cluster even where it stays.
  double mode_share = 0.3;
  double blur_sigma_px = 1.0;     // Gaussian pre-filter of frame and background (noise, JPEG), px
  double noise_floor_grey = 1.5;  // least noise scale of the frame-background difference, grey
  double threshold_sigmas = 4;    // difference above this many noise scales: foreground
  double min_threshold_grey = 6;  // ... and above this many grey levels (quantisation, JPEG)
  // A pixel whose samples spread more than this many noise scales around the mode has no reliable
  // background (the skier stood there in most sampled frames): it is neither fore- nor background.
  double max_background_spread_sigmas = 6;
  int close_px = 5;  // morphological closing of the mask: fills texture that matches the background
  // Cast shadows (0: off, the default). A shadow darkens the background it falls on by a factor,
  // so a pixel darker than the background with frame / background at least this ratio (and under
  // 1) is shadow, not foreground. In daylight footage the soft shadow round a walker's feet is
  // foreground by the difference alone, several times the body's own area (OpenCV's vtest.avi,
  // pedestrians on asphalt and grass; 0.7 leaves the body's outline). Off for rendered clips: they
  // have no shadows, and a suit a little darker than the snow would be lost (test).
  double shadow_ratio = 0;
  std::string background_image;  // a supplied background (8-bit grey, the frames' size) instead

  bool Check(std::string* why) const;
};

// What the first pass over the clip leaves: the background and where it can be trusted.
struct BackgroundModel {
  cv::Mat grey;     // CV_32F, grey levels
  cv::Mat spread;   // CV_32F, half-width of the mode's cluster, grey levels
  cv::Mat trusted;  // CV_8U, 255 where the background is known
  int frames_used = 0;
  double seconds = 0;  // time of the first pass
};

// The background from `frames` (8-bit grey, one size): per pixel, the mean of the tightest
// `mode_share` of the samples.
BackgroundModel BackgroundFromFrames(const std::vector<cv::Mat>& frames,
                                     const ForegroundOptions& options);

// Reads the whole of `source` once, keeping at most 2 x background_frames frames spread evenly
// (when the buffer is full every other frame is dropped and the stride doubles: memory stays
// 2 x background_frames x width x height bytes for any length), then BackgroundFromFrames. With
// options.background_image set, reads that instead (InputError when unreadable or of another
// size).
BackgroundModel EstimateBackground(FrameSource* source, const ForegroundOptions& options);

// Per frame: mask (CV_8U, 255 foreground) and probability (CV_32F in [0, 1], 0.5 where the
// background is not trusted). With options.shadow_ratio set, a pixel in shadow (see there) is
// background in the mask, and its probability falls by a logistic ramp in the ratio, centred on
// shadow_ratio and kShadowRampRatio wide.
inline constexpr double kShadowRampRatio = 0.05;  // ratio units, the probability's ramp width

void Foreground(const cv::Mat& grey, const BackgroundModel& background,
                const ForegroundOptions& options, cv::Mat* mask, cv::Mat* probability);

}  // namespace skiskill
