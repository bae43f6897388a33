#include "render/sequence.h"

#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>

#include "body/image_io.h"
#include "common/elapsed.h"
#include "common/error.h"
#include "common/files.h"
#include "render/overlay.h"

namespace fs = std::filesystem;

namespace skiskill {

void WriteImageAtomically(const fs::path& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  bool encoded = false;
  try {
    encoded = EncodeImage(path.extension().string(), image, &bytes);
  } catch (const cv::Exception& e) {
    throw RunError("cannot encode " + path.string() + ": " + e.what());
  }
  if (!encoded) throw RunError("cannot encode " + path.string());
  // Encoded in memory, then written through a temporary file whose every write is checked (a full
  // disk fails here, naming the file, instead of leaving a truncated image).
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

bool SequenceOptions::Check(std::string* why) const {
  if (overlay_every < 0) return *why = "overlay_every must be >= 0", false;
  if (motion_blur_samples < 1 || motion_blur_samples > 64)
    return *why = "motion_blur_samples must be in [1, 64]", false;
  if (!(shutter_fraction > 0 && shutter_fraction <= 1))
    return *why = "shutter_fraction must be in (0, 1]", false;
  return true;
}

std::string FrameFileName(int frame, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d%s", frame, extension);
  return name;
}

double FpsOfUniformTrajectory(const Trajectory& trajectory, const std::string& path) {
  const int n = trajectory.num_frames();
  if (n < 2) throw InputError(path, "", "expected at least 2 rows");
  const double fps = (n - 1) / (trajectory.t_s[n - 1] - trajectory.t_s[0]);
  for (int i = 0; i < n; ++i) {
    if (std::abs(trajectory.t_s[i] - i / fps) > 1e-6) {
      throw InputError(
          path, "line " + std::to_string(i + 2),
          "frames must be uniformly spaced from t = 0 (frame i at t = i / fps); found t = " +
              std::to_string(trajectory.t_s[i]) + ", expected " + std::to_string(i / fps));
    }
  }
  return fps;
}

DofVector InterpolateTrajectory(const Trajectory& trajectory, double t_s) {
  const std::vector<double>& t = trajectory.t_s;
  if (t_s <= t.front()) return trajectory.values.row(0).transpose();
  if (t_s >= t.back()) return trajectory.values.row(trajectory.num_frames() - 1).transpose();
  const auto upper = std::upper_bound(t.begin(), t.end(), t_s);
  const int i = static_cast<int>(upper - t.begin()) - 1;
  const double w = (t_s - t[i]) / (t[i + 1] - t[i]);
  return ((1 - w) * trajectory.values.row(i) + w * trajectory.values.row(i + 1)).transpose();
}

SequenceSummary RenderSequence(const BodyModel& model, const Camera& camera,
                               const RenderOptions& render_options, const Trajectory& truth,
                               const PoseAt& pose_at, const SequenceOptions& options,
                               const FrameHook& degrade, const fs::path& out_dir,
                               const Progress& progress) {
  std::string why;
  if (!options.Check(&why)) throw InputError("", "sequence options", why);
  const int n = truth.num_frames();
  for (const char* folder : {"frames", "parts", "depth", "flow", "overlay"}) {
    const bool wanted = std::string(folder) == "frames" ||
                        (options.ground_truth && std::string(folder) != "overlay") ||
                        (std::string(folder) == "overlay" && options.overlay_every > 0);
    if (wanted) CreateDirectories(out_dir / folder);
  }
  WriteFileAtomically(out_dir / "camera.json", CameraToJson(camera));
  WriteTrajectoryCsv(out_dir / "truth.csv", truth);

  Renderer renderer(model, render_options);
  SequenceSummary summary;
  BodyData pose, next_pose, blur_pose;
  RenderedFrame frame, blur_frame;
  const PoseAt sample =
      pose_at ? pose_at : PoseAt([&](double t) { return InterpolateTrajectory(truth, t); });
  for (int i = 0; i < n; ++i) {
    const auto render_start = std::chrono::steady_clock::now();
    ForwardKinematics(model, truth.values.row(i).transpose(), &pose);
    const bool has_next = i + 1 < n;
    if (has_next) ForwardKinematics(model, truth.values.row(i + 1).transpose(), &next_pose);
    renderer.Render(camera, pose, has_next ? &next_pose : nullptr, options.ground_truth, &frame);
    if (options.motion_blur_samples > 1) {
      // The blurred frame must show the truth: at the frame's own time the poses agree (a pose
      // function that missed the scenario's ground lift had drawn every blurred skier 10 cm low).
      const DofVector at_frame = sample(truth.t_s[i]);
      Eigen::Index worst = 0;
      const double off = (at_frame - truth.values.row(i).transpose()).cwiseAbs().maxCoeff(&worst);
      if (!(off <= kPoseAtTolerance)) {
        throw RunError("motion blur: the pose function gives " + std::string(kDofNames[worst]) +
                       " " + std::to_string(at_frame[worst]) + " at frame " + std::to_string(i) +
                       ", truth.csv " + std::to_string(truth.values(i, worst)) +
                       ": the blurred frames would not show the truth");
      }
      // The shutter is centred on the frame time; each sample is one pose of the open shutter.
      cv::Mat accumulated;
      frame.grey.convertTo(accumulated, CV_32F);
      accumulated = 0;
      const double open_s = options.shutter_fraction / camera.fps;
      for (int s = 0; s < options.motion_blur_samples; ++s) {
        const double t = truth.t_s[i] + open_s * ((s + 0.5) / options.motion_blur_samples - 0.5);
        ForwardKinematics(model, sample(t), &blur_pose);
        renderer.Render(camera, blur_pose, nullptr, false, &blur_frame);
        cv::accumulate(blur_frame.grey, accumulated);
      }
      accumulated.convertTo(frame.grey, CV_8U, 1.0 / options.motion_blur_samples);
    }
    summary.render_ms += MsSince(render_start);

    const auto write_start = std::chrono::steady_clock::now();
    if (degrade) degrade(i, &frame.grey);
    WriteImageAtomically(out_dir / "frames" / FrameFileName(i, ".png"), frame.grey);
    if (options.ground_truth) {
      WriteImageAtomically(out_dir / "parts" / FrameFileName(i, ".png"), frame.part_id);
      WriteImageAtomically(out_dir / "depth" / FrameFileName(i, ".tiff"), frame.depth_m);
      if (has_next) {
        const fs::path flow_path = out_dir / "flow" / FrameFileName(i, ".flo");
        const fs::path temporary = out_dir / "flow" / (".tmp-" + FrameFileName(i, ".flo"));
        if (!cv::writeOpticalFlow(temporary.string(), frame.flow_px))
          throw RunError("cannot write " + flow_path.string());
        fs::rename(temporary, flow_path);
      }
    }
    if (options.overlay_every > 0 && i % options.overlay_every == 0) {
      // The outline over the frame as written (degraded, if it was).
      if (!options.ground_truth) renderer.Render(camera, pose, nullptr, true, &blur_frame);
      const cv::Mat& ids = options.ground_truth ? frame.part_id : blur_frame.part_id;
      WriteImageAtomically(out_dir / "overlay" / FrameFileName(i, ".png"),
                           DrawModelOutline(frame.grey, ids));
    }
    summary.write_ms += MsSince(write_start);
    ++summary.frames;
    if (progress) progress(i + 1, n);
  }
  return summary;
}

}  // namespace skiskill
