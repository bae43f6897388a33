#include "tracker/track_sequence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/error.h"
#include "common/files.h"

namespace skiskill {

TrackResult TrackFrames(const BodyModel& model, FrameSource* source, const DofVector& initial_pose,
                        const TrackerOptions& options, const TrackProgress& progress,
                        const TrackedFrameCallback& on_frame) {
  TrackResult result;
  cv::Mat grey;
  if (!source->Next(&grey)) throw InputError(source->origin(), "", "no frames to track");
  Tracker tracker(model, source->camera(), options);
  std::string unchecked;  // why the silhouette is not checked, when it is not
  if (options.use_foreground) {
    // A first pass over the clip for the background (docs/tracker.md).
    const std::unique_ptr<FrameSource> first_pass = source->ReopenWholeClip();
    BackgroundModel background = EstimateBackground(first_pass.get(), options.foreground);
    if (options.foreground.background_image.empty() &&
        background.frames_used < options.foreground.min_background_frames) {
      // The skier has not left the pixels in so few frames: the mode would be the skier.
      unchecked = "silhouette not checked: " + std::to_string(background.frames_used) +
                  " frames are too few for a background (at least " +
                  std::to_string(options.foreground.min_background_frames) +
                  "; supply a background image)";
    } else {
      tracker.SetBackground(std::move(background));
    }
  }
  std::vector<DofVector> poses;
  std::vector<std::array<double, kNumDofs>> errors;
  result.frames.push_back(tracker.Initialize(grey, initial_pose));
  if (!unchecked.empty()) result.frames.back().message += "; " + unchecked;
  poses.push_back(tracker.pose());
  errors.push_back(result.frames.back().standard_error);
  if (on_frame) on_frame(0, grey, &tracker);
  const int total = source->size();
  if (progress) progress(1, total);
  while (source->Next(&grey)) {
    const auto start = std::chrono::steady_clock::now();
    FrameSummary summary = tracker.Track(grey);
    result.track_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    result.frames.push_back(summary);
    if (summary.reacquired) result.reacquired_frames.push_back(summary.frame);
    if (summary.status == TrackStatus::kLost) {
      result.lost = true;
      result.message =
          "track lost at frame " + std::to_string(summary.frame) + ": " + summary.message;
      break;
    }
    poses.push_back(tracker.pose());
    errors.push_back(summary.standard_error);
    if (on_frame) on_frame(summary.frame, grey, &tracker);
    if (progress) progress(summary.frame + 1, total);
  }

  const int n = static_cast<int>(poses.size());
  const double dt = 1.0 / source->camera().fps;
  Eigen::MatrixXd q(n, kNumDofs), sigma(n, kNumDofs);
  for (int i = 0; i < n; ++i) {
    q.row(i) = poses[i].transpose();
    for (int d = 0; d < kNumDofs; ++d) sigma(i, d) = errors[i][d];
  }
  result.raw.values = q;
  for (int i = 0; i < n; ++i) result.raw.t_s.push_back(i * dt);
  result.position.t_s = result.velocity.t_s = result.raw.t_s;
  if (options.smooth && n >= 2) {
    std::vector<bool> translation(kNumDofs);
    for (int d = 0; d < kNumDofs; ++d) translation[d] = IsTranslationDof(d);
    SmoothTrajectory(dt, q, sigma, translation, options.smoother, &result.position.values,
                     &result.velocity.values);
  } else {
    result.position.values = q;
    result.velocity.values = Eigen::MatrixXd::Zero(n, kNumDofs);
    for (int i = 0; i < n && n >= 2; ++i) {
      const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
      result.velocity.values.row(i) = (q.row(b) - q.row(a)) / ((b - a) * dt);
    }
  }
  return result;
}

std::string DiagnosticsCsv(const std::vector<FrameSummary>& frames) {
  std::ostringstream out;
  out.precision(8);
  out << "frame,t,status,points,anchor_points,residual_rms,condition_number,rejected_steps,"
         "silhouette_iou,worst_part_foreground,worst_part,brightness_change,brightness_change_part,"
         "render_ms,solve_ms,message";
  for (std::string_view name : kDofNames) out << ",se." << name;
  out << "\n";
  for (const FrameSummary& f : frames) {
    std::string message = f.message;
    for (char& c : message) {
      if (c == ',' || c == '\n') c = ';';
    }
    out << f.frame << "," << f.t_s << "," << TrackStatusName(f.status) << "," << f.points_used
        << "," << f.anchor_points << "," << f.residual_rms << "," << f.condition_number << ","
        << f.rejected_steps << ",";
    if (f.silhouette_measured) {
      out << f.silhouette_iou << "," << f.worst_part_foreground << ","
          << (f.worst_part >= 0 ? kPartNames[f.worst_part] : std::string_view("-"));
    } else {
      out << ",,";
    }
    out << "," << f.brightness_change << ","
        << (f.brightness_change_part >= 0 ? kPartNames[f.brightness_change_part]
                                          : std::string_view("-"));
    out << "," << f.render_ms << "," << f.solve_ms << "," << message;
    for (double se : f.standard_error) out << "," << se;
    out << "\n";
  }
  return out.str();
}

namespace {

// One line of a diagnostics.csv, split at its commas (its messages have none: DiagnosticsCsv).
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  return cells;
}

}  // namespace

Eigen::MatrixXd ReadStandardErrors(const std::string& path, int frames) {
  std::istringstream in(ReadFileOrThrow(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  std::vector<size_t> columns;
  for (std::string_view name : kDofNames) {
    const auto it = std::find(header.begin(), header.end(), "se." + std::string(name));
    if (it == header.end()) throw InputError(path, "line 1", "no column se." + std::string(name));
    columns.push_back(it - header.begin());
  }
  Eigen::MatrixXd errors(frames, kNumDofs);
  for (int i = 0; i < frames; ++i) {
    const std::string where = "line " + std::to_string(i + 2);
    if (!std::getline(in, line))
      throw InputError(path, where, "fewer rows than the " + std::to_string(frames) + " frames");
    const std::vector<std::string> cells = SplitCsvLine(line);
    for (int d = 0; d < kNumDofs; ++d) {
      const size_t column = columns[d];
      char* end = nullptr;
      const double value = column < cells.size() ? std::strtod(cells[column].c_str(), &end) : -1;
      if (column >= cells.size() || end == cells[column].c_str() || *end != '\0' ||
          !std::isfinite(value) || value < 0) {
        throw InputError(path, where,
                         "se." + std::string(kDofNames[d]) + " is not a finite number >= 0");
      }
      errors(i, d) = value;
    }
  }
  return errors;
}

namespace {

struct BrightnessSample {
  int frame;
  double change;
  std::string part;
};

BrightnessChangeSummary Summarize(const std::vector<BrightnessSample>& samples) {
  BrightnessChangeSummary summary;
  summary.recorded = true;
  summary.frames = static_cast<int>(samples.size());
  std::vector<double> magnitudes;
  for (const BrightnessSample& sample : samples) {
    if (sample.part.empty()) continue;  // no part had enough anchors in view
    magnitudes.push_back(std::abs(sample.change));
    if (summary.largest_frame < 0 || std::abs(sample.change) > std::abs(summary.largest)) {
      summary.largest = sample.change;
      summary.largest_frame = sample.frame;
      summary.largest_part = sample.part;
    }
  }
  summary.frames_measured = static_cast<int>(magnitudes.size());
  if (!magnitudes.empty()) {
    // The nearest-rank 90th percentile: a few frames (an arm over a leg) do not set it.
    const size_t rank = static_cast<size_t>(std::ceil(0.9 * magnitudes.size())) - 1;
    std::nth_element(magnitudes.begin(), magnitudes.begin() + rank, magnitudes.end());
    summary.p90_abs = magnitudes[rank];
  }
  return summary;
}

}  // namespace

BrightnessChangeSummary SummarizeBrightnessChange(const std::vector<FrameSummary>& frames) {
  std::vector<BrightnessSample> samples;
  for (const FrameSummary& f : frames) {
    samples.push_back({f.frame, f.brightness_change,
                       f.brightness_change_part >= 0
                           ? std::string(kPartNames[f.brightness_change_part])
                           : std::string()});
  }
  return Summarize(samples);
}

BrightnessChangeSummary ReadBrightnessChange(const std::string& path) {
  std::istringstream in(ReadFileOrThrow(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  const auto find = [&header](const char* name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t change_column = find("brightness_change"),
               part_column = find("brightness_change_part");
  const size_t frame_column = find("frame");
  if (change_column >= header.size() || part_column >= header.size()) return {};
  std::vector<BrightnessSample> samples;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    const std::string where = "line " + std::to_string(row);
    BrightnessSample sample{row - 2, 0, ""};
    if (frame_column < cells.size()) {
      char* end = nullptr;
      const long frame = std::strtol(cells[frame_column].c_str(), &end, 10);
      if (end != cells[frame_column].c_str() && *end == '\0')
        sample.frame = static_cast<int>(frame);
    }
    const std::string part = part_column < cells.size() ? cells[part_column] : "";
    if (part != "-") {
      if (std::find(kPartNames.begin(), kPartNames.end(), part) == kPartNames.end())
        throw InputError(path, where, "brightness_change_part '" + part + "' is no part's name");
      sample.part = part;
    }
    char* end = nullptr;
    const std::string& cell = change_column < cells.size() ? cells[change_column] : "";
    sample.change = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !std::isfinite(sample.change) || sample.change < -1 ||
        sample.change > 1e3) {
      throw InputError(path, where,
                       "brightness_change '" + cell + "' is not a finite share in [-1, 1000]");
    }
    samples.push_back(sample);
  }
  return Summarize(samples);
}

FrameStatusCounts CountFrameStatuses(const std::string& path) {
  std::istringstream in(ReadFileOrThrow(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  const auto it = std::find(header.begin(), header.end(), "status");
  if (it == header.end()) throw InputError(path, "line 1", "no column status");
  const size_t column = it - header.begin();
  const auto frame_it = std::find(header.begin(), header.end(), "frame");
  FrameStatusCounts counts;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    const std::string status = column < cells.size() ? cells[column] : "";
    if (status != "ok" && status != "weak" && status != "lost") {
      throw InputError(path, "line " + std::to_string(row),
                       "status '" + status + "' is not ok, weak or lost");
    }
    counts.weak += status == "weak";
    if (status == "lost") {
      if (counts.lost++ == 0) {
        counts.first_lost_line = row;
        const size_t f = frame_it - header.begin();
        int frame = row - 2;  // without a frame column, the row's place
        if (frame_it != header.end() && f < cells.size()) {
          try {
            frame = std::stoi(cells[f]);
          } catch (const std::exception&) {
            throw InputError(path, "line " + std::to_string(row),
                             "frame '" + cells[f] + "' is not a whole number");
          }
        }
        counts.first_lost_frame = frame;
      }
    }
  }
  return counts;
}

int CountFramesNotOk(const std::string& path) {
  const FrameStatusCounts counts = CountFrameStatuses(path);
  return counts.weak + counts.lost;
}

Eigen::MatrixXd StandardErrors(const std::vector<FrameSummary>& summaries, int frames) {
  Eigen::MatrixXd errors(frames, kNumDofs);
  for (int i = 0; i < frames; ++i) {
    for (int d = 0; d < kNumDofs; ++d) errors(i, d) = summaries[i].standard_error[d];
  }
  return errors;
}

TrackNoise NoiseOfTrack(const Trajectory& raw, const Eigen::MatrixXd& standard_errors,
                        const SmootherOptions& smoother, const NoiseDrawOptions& options,
                        const std::vector<double>& cycles_per_frame) {
  const int n = raw.num_frames();
  TrackNoise result;
  if (n < 2) return result;
  std::vector<bool> translation(kNumDofs);
  for (int d = 0; d < kNumDofs; ++d) translation[d] = IsTranslationDof(d);
  const double dt = (raw.t_s.back() - raw.t_s.front()) / (n - 1);
  const std::vector<DofNoise> noise =
      EstimateSmootherNoise(dt, raw.values, standard_errors, translation, smoother);
  result.velocity_draws =
      DrawVelocityNoise(dt, standard_errors, translation, smoother, noise, options);
  std::vector<double> frequencies_hz;
  for (double f : cycles_per_frame) frequencies_hz.push_back(f / dt);
  result.velocity_gain =
      SmoothedVelocityGain(dt, standard_errors, translation, smoother, noise, frequencies_hz);
  return result;
}

}  // namespace skiskill
