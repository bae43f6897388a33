#include "pipeline/track.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/output_folder.h"
#include "render/sequence.h"

namespace fs = std::filesystem;

namespace skiskill {

DofVector InitialPose(const TrackRequest& request, const BodyModel& model) {
  std::string path = request.init_path;
  if (path.empty()) {
    path = (fs::path(request.input) / "truth.csv").string();
    if (!RegularFileProblem(path).empty()) {
      throw InputError(request.input, "",
                       "no --init POSE.csv given and no truth.csv to take the first pose from");
    }
  }
  const Trajectory pose = ReadTrajectoryCsv(path, 1);
  DofVector q = pose.values.row(0).transpose();
  if (request.init_path.empty() && request.init_perturb_rad != 0) {
    for (int d = 3; d < kNumDofs; ++d) q[d] += (d % 2 ? 1 : -1) * request.init_perturb_rad;
  }
  const int outside = FirstDofOutsideLimits(model, q, 1e-6);
  if (outside >= 0 && !request.init_path.empty()) {
    throw InputError(path, "column " + std::string(kDofNames[outside]),
                     "the first pose is outside the joint limits");
  }
  return ClampToLimits(model, q);
}

TrackResult RunTrack(const TrackRequest& request, ProgressReporter* progress) {
  if (request.out_dir.empty()) throw InputError("", "--out", "an output folder is required");
  const BodyModel model = LoadBodyModel(request.body_model_path);
  std::unique_ptr<FrameSource> source = SliceFrames(
      OpenFrames(request.input, request.camera_path), request.first_frame, request.frame_count);
  const DofVector initial = InitialPose(request, model);
  const std::vector<fs::path> inputs = {request.input, request.camera_path, request.init_path,
                                        request.body_model_path};
  StagedDirectory out(request.out_dir, {"track", inputs, request.force});
  if (request.overlay_every > 0) CreateDirectories(out.path() / "overlay");
  const std::string label =
      request.label.empty() ? fs::path(request.input).filename().string() : request.label;
  TrackResult result = TrackIntoFolder(
      model, source.get(), initial, request.options, out.path(),
      [&](int frame) { return request.overlay_every > 0 && frame % request.overlay_every == 0; },
      label, progress);
  WriteFileAtomically(out.path() / "camera.json", CameraToJson(source->camera()));
  out.Commit();  // a lost track keeps what was tracked, marked in diagnostics.csv
  return result;
}

TrackResult TrackIntoFolder(const BodyModel& model, FrameSource* source, const DofVector& initial,
                            const TrackerOptions& options, const fs::path& dir,
                            const std::function<bool(int frame)>& overlay_at,
                            const std::string& label, ProgressReporter* progress) {
  TrackResult result = TrackFrames(
      model, source, initial, options,
      [&](int done, int total) {
        if (progress) progress->Update(label, "track", done, total);
      },
      [&](int frame, const cv::Mat& grey, Tracker* tracker) {
        if (overlay_at(frame)) {
          WriteImageAtomically(dir / "overlay" / FrameFileName(frame, ".png"),
                               tracker->Overlay(grey));
        }
      });
  if (result.position.num_frames() > 0) {
    WriteTrajectoryCsv(dir / "track.csv", result.position);
    WriteTrajectoryCsv(dir / "velocity.csv", result.velocity);
    WriteTrajectoryCsv(dir / "track_raw.csv", result.raw);
  }
  WriteFileAtomically(dir / "diagnostics.csv", DiagnosticsCsv(result.frames));
  const nlohmann::ordered_json tracker = {
      {"options_not_as_calibrated", OptionsNotAsCalibrated(options)},
      {"note",
       "tracker options that differ from the defaults the scores' intervals were calibrated with "
       "(results/score_intervals); evaluate --track claims no measured coverage when any do"}};
  WriteFileAtomically(dir / "tracker.json", tracker.dump(2) + "\n");
  return result;
}

std::string TrackerNotAsCalibrated(const fs::path& track_dir) {
  const fs::path path = track_dir / "tracker.json";
  std::error_code error;
  if (!fs::is_regular_file(path, error))
    return "not known: no tracker.json in the track folder (written by an older skiskill)";
  const nlohmann::json json = nlohmann::json::parse(ReadFileOrThrow(path.string()), nullptr, false);
  if (!json.is_object() || !json.contains("options_not_as_calibrated") ||
      !json["options_not_as_calibrated"].is_array()) {
    throw InputError(path.string(), "options_not_as_calibrated", "missing or not a list");
  }
  std::vector<std::string> options;
  for (const nlohmann::json& item : json["options_not_as_calibrated"]) {
    if (!item.is_string())
      throw InputError(path.string(), "options_not_as_calibrated", "an entry is not a string");
    options.push_back(item.get<std::string>());
  }
  return JoinedOptions(options);
}

std::string FramesNotAsCalibrated(const BrightnessChangeSummary& brightness) {
  if (!brightness.recorded) {
    return "the parts' brightness change was not recorded (diagnostics.csv from an older "
           "skiskill): not known";
  }
  if (brightness.frames > 0 && brightness.frames_measured == 0) {
    return "no part had enough first-frame anchors in view to measure its brightness change: not "
           "known";
  }
  if (brightness.p90_abs <= kCalibratedBrightnessChange) return "";
  std::ostringstream out;
  out.precision(3);
  out << "a part's brightness moved from its first-frame appearance by over "
      << 100 * kCalibratedBrightnessChange
      << "% on more than a tenth of the frames (90th percentile " << 100 * brightness.p90_abs
      << "%; most " << brightness.largest_part << " at frame " << brightness.largest_frame << ", "
      << (brightness.largest > 0 ? "+" : "") << 100 * brightness.largest
      << "%): shading or exposure, under which the tracking noise's draws understate the "
         "error, or a part tracked off its place";
  return out.str();
}

std::string JoinedOptions(const std::vector<std::string>& options) {
  std::string joined;
  for (const std::string& option : options) joined += (joined.empty() ? "" : ", ") + option;
  return joined;
}

void AttachTrackingNoise(const Trajectory& raw, const Eigen::MatrixXd& standard_errors,
                         const SmootherOptions& smoother, NoiseDrawOptions draws,
                         SkierMotion* motion) {
  draws.seed = NoiseSeed(motion->name);
  VelocityGain gain;
  for (int j = 1; j <= kVelocityGainFrequencies; ++j)
    gain.cycles_per_frame.push_back(0.5 * j / kVelocityGainFrequencies);
  TrackNoise noise = NoiseOfTrack(raw, standard_errors, smoother, draws, gain.cycles_per_frame);
  motion->velocity_noise_draws = std::move(noise.velocity_draws);
  gain.gain = std::move(noise.velocity_gain);
  if (gain.gain.size() == 0) gain.cycles_per_frame.clear();
  motion->velocity_gain = std::move(gain);
}

}  // namespace skiskill
