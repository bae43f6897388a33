// Renders a whole trajectory into docs/contracts.md's frames folder: frames/, parts/, depth/,
// flow/, camera.json, truth.csv (and overlay/ when asked).
//
// File formats (frame i is at t = i / fps; names are %06d):
//   frames/i.png   8-bit grey
//   parts/i.png    8-bit, 0 background, 1..9 = kPartNames order
//   depth/i.tiff   32-bit float, z in the camera frame in metres (not range); 0 background
//   flow/i.flo     Middlebury .flo (float32 dx, dy), pixels from frame i to frame i+1; 0 on the
//                  background; none for the last frame
#pragma once

#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>

#include "body/body_model.h"
#include "body/camera.h"
#include "common/trajectory.h"
#include "render/renderer.h"

namespace skiskill {

struct SequenceOptions {
  bool ground_truth = true;       // write parts/, depth/, flow/
  int overlay_every = 0;          // write overlay/i.png every this many frames; 0: none
  int motion_blur_samples = 1;    // poses averaged per frame across the shutter; 1: no motion blur
  double shutter_fraction = 0.5;  // open shutter as a share of the frame interval, (0, 1]

  bool Check(std::string* why) const;
};

// The pose at any time (seconds), for sub-frame motion blur; frames use truth's rows.
using PoseAt = std::function<DofVector(double t_s)>;
// Changes a rendered frame on its way to disk (noise, blur, compression); frame index given.
using FrameHook = std::function<void(int frame, cv::Mat* grey)>;
// Called after each frame with (frames done, frames in all).
using Progress = std::function<void(int done, int total)>;

struct SequenceSummary {
  int frames = 0;
  double render_ms = 0;  // total time in Renderer::Render
  double write_ms = 0;   // total time encoding and writing files
};

// Checks that t is i / fps for every row (to 1e-6 s) and returns fps; throws InputError naming
// `path` otherwise.
double FpsOfUniformTrajectory(const Trajectory& trajectory, const std::string& path);

// How far (metres, radians) pose_at(t_i) may be from truth's row i.
inline constexpr double kPoseAtTolerance = 1e-6;

// Renders every row of `truth` (its pose at t = i / camera.fps) into `out_dir`, which must exist.
// pose_at may be empty when motion_blur_samples is 1; when given, it must be the truth at each
// frame's time (within kPoseAtTolerance: RunError otherwise), since the blurred frames are drawn
// from it and truth.csv from `truth`.
SequenceSummary RenderSequence(const BodyModel& model, const Camera& camera,
                               const RenderOptions& render_options, const Trajectory& truth,
                               const PoseAt& pose_at, const SequenceOptions& options,
                               const FrameHook& degrade, const std::filesystem::path& out_dir,
                               const Progress& progress = {});

// Linear interpolation of a trajectory at t (clamped to its ends).
DofVector InterpolateTrajectory(const Trajectory& trajectory, double t_s);

// Encodes `image` by `path`'s extension (.png, .tiff, .jpg) and writes it whole or not at all.
// Throws RunError naming the file when it cannot be encoded or written (a full disk).
void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image);

// Name of frame i's file, e.g. FrameFileName(7, ".png") == "000007.png".
std::string FrameFileName(int frame, const char* extension);

}  // namespace skiskill
