#include "tracker/frame_source.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>  // cv::IMREAD_GRAYSCALE
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>  // cv::CAP_PROP_FPS

#include "body/image_io.h"
#include "common/error.h"
#include "tracker/undistort.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

std::string FrameName(int index) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d.png", index);
  return name;
}

void CheckSize(const cv::Mat& grey, const Camera& camera, const std::string& name) {
  if (grey.cols != camera.width || grey.rows != camera.height) {
    throw InputError(name, "",
                     "frame is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                         ", the camera says " + std::to_string(camera.width) + "x" +
                         std::to_string(camera.height) + " (all frames must have one size)");
  }
}

class FolderSource final : public FrameSource {
 public:
  FolderSource(const fs::path& dir, std::vector<fs::path> files) : files_(std::move(files)) {
    origin_ = dir.string();
    camera_ = ReadCameraJson((dir / "camera.json").string());
  }
  bool Next(cv::Mat* grey) override {
    if (next_ >= files_.size()) return false;
    const std::string name = files_[next_++].string();
    *grey = ReadImage(name, cv::IMREAD_GRAYSCALE);
    if (grey->empty()) throw InputError(name, "", "cannot read the image");
    CheckSize(*grey, camera_, name);
    return true;
  }
  int size() const override { return static_cast<int>(files_.size()); }
  std::unique_ptr<FrameSource> Reopen() const override {
    auto copy = std::make_unique<FolderSource>(*this);
    copy->next_ = 0;
    return copy;
  }

 private:
  std::vector<fs::path> files_;
  size_t next_ = 0;
};

class VideoSource final : public FrameSource {
 public:
  VideoSource(const std::string& path, const Camera& camera) : capture_(path) {
    origin_ = path;
    camera_ = camera;
    if (!capture_.isOpened()) throw InputError(path, "", "cannot open the video");
    const double container_fps = capture_.get(cv::CAP_PROP_FPS);
    if (camera_.fps <= 0) {
      camera_.fps = container_fps;
    } else if (container_fps > 0 && std::abs(container_fps - camera_.fps) > 0.01 * camera_.fps) {
      // camera.json is what the user stated about this clip; containers often carry a nominal
      // or wrong rate. It wins, but never silently.
      std::fprintf(stderr,
                   "skiskill: warning: %s: the video says %g fps, the camera says %g fps; using "
                   "the camera's %g fps (frame i at t = i / %g)\n",
                   path.c_str(), container_fps, camera_.fps, camera_.fps, camera_.fps);
    }
    if (!(camera_.fps > 0))
      throw InputError(path, "", "the video has no frame rate; give it in camera.json");
  }
  bool Next(cv::Mat* grey) override {
    cv::Mat frame;
    if (!capture_.read(&frame) || frame.empty()) {
      if (read_ == 0) throw InputError(origin_, "", "the video holds no frames");
      return false;
    }
    if (frame.channels() == 3) {
      cv::cvtColor(frame, *grey, cv::COLOR_BGR2GRAY);
    } else {
      *grey = frame;
    }
    CheckSize(*grey, camera_, origin_ + " frame " + std::to_string(read_));
    ++read_;
    return true;
  }
  int size() const override { return -1; }
  // The camera's frame rate is settled by now: the reopened source says nothing new.
  std::unique_ptr<FrameSource> Reopen() const override {
    return std::make_unique<VideoSource>(origin_, camera_);
  }

 private:
  VideoReader capture_;
  int read_ = 0;
};

}  // namespace

namespace {

// The frame index of a file name NNNNNN.png (exactly six digits), or -1.
int FrameIndex(const std::string& name) {
  if (name.size() != 10 || name.compare(6, 4, ".png") != 0) return -1;
  int index = 0;
  for (int i = 0; i < 6; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    index = index * 10 + (name[i] - '0');
  }
  return index;
}

}  // namespace

std::unique_ptr<FrameSource> OpenFramesFolder(const std::string& dir_name) {
  const fs::path dir(dir_name);
  const fs::path frames_dir = dir / "frames";
  std::error_code error;
  if (!fs::is_regular_file(dir / "camera.json", error))
    throw InputError(dir_name, "", "no camera.json in the frames folder");
  if (!fs::is_directory(frames_dir, error)) throw InputError(dir_name, "", "no frames/ folder");
  // Every entry but hidden ones must be a frame; names sort as numbers only when zero-padded, and
  // frame i is at t = i / fps, so a gap or a stray name would give frames the wrong time.
  std::vector<std::string> names;
  fs::directory_iterator it(frames_dir, error), end;
  if (error) {
    throw InputError(frames_dir.string(), "", "cannot list the frames folder: " + error.message());
  }
  for (; it != end; it.increment(error)) {
    if (error) break;
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    names.push_back(name);
  }
  if (error) {
    throw InputError(frames_dir.string(), "", "cannot list the frames folder: " + error.message());
  }
  std::sort(names.begin(), names.end());
  std::vector<int> indices;
  for (const std::string& name : names) {
    const fs::path file = frames_dir / name;
    const int index = FrameIndex(name);
    if (index < 0) {
      throw InputError(file.string(), "",
                       "not a frame name: frames are frames/NNNNNN.png, six digits, zero-padded, "
                       "consecutive from 000000.png");
    }
    std::error_code status_error;
    const bool regular = fs::is_regular_file(file, status_error);
    if (status_error || !regular) {
      throw InputError(file.string(), "",
                       "not a readable file" +
                           (status_error ? " (" + status_error.message() + ")" : std::string()));
    }
    indices.push_back(index);
  }
  if (indices.empty()) throw InputError(frames_dir.string(), "", "the frames folder is empty");
  // Sorted zero-padded names are sorted indices: the first gap is the first missing frame.
  for (size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] != static_cast<int>(i)) {
      throw InputError((frames_dir / FrameName(static_cast<int>(i))).string(), "",
                       "missing: frames must be consecutive from 000000.png (" +
                           std::to_string(indices.size()) + " frames found, the last " +
                           FrameName(indices.back()) + ")");
    }
  }
  std::vector<fs::path> files;
  for (const std::string& name : names) files.push_back(frames_dir / name);
  return Undistorted(std::make_unique<FolderSource>(dir, std::move(files)));
}

std::unique_ptr<FrameSource> OpenVideo(const std::string& path, const Camera& camera) {
  return Undistorted(std::make_unique<VideoSource>(path, camera));
}

std::string CameraFileOfClip(const std::string& path, const std::string& camera_path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return (fs::path(path) / "camera.json").string();
  if (!camera_path.empty()) return camera_path;
  return (fs::path(path).parent_path() / "camera.json").string();
}

std::unique_ptr<FrameSource> OpenFrames(const std::string& path, const std::string& camera_path) {
  std::error_code error;
  if (fs::is_directory(path, error)) {
    if (!camera_path.empty()) {
      throw InputError(camera_path, "--camera",
                       "is for a video: the frames folder " + path +
                           " is read with its own camera.json (replace that file to use another)");
    }
    return OpenFramesFolder(path);
  }
  if (!fs::exists(path, error)) {
    throw InputError(path, "",
                     error ? "cannot read: " + error.message()
                           : std::string("no such frames folder or video file"));
  }
  if (!camera_path.empty()) {
    // A camera the user named must be there: say so, rather than that a video needs one.
    if (!fs::is_regular_file(camera_path, error))
      throw InputError(camera_path, "", "cannot read the camera file (--camera)");
    return OpenVideo(path, ReadCameraJson(camera_path));
  }
  const std::string beside = CameraFileOfClip(path, "");
  if (!fs::is_regular_file(beside, error)) {
    throw InputError(path, "",
                     "a video needs a camera: --camera camera.json (none at " + beside + ")");
  }
  return OpenVideo(path, ReadCameraJson(beside));
}

namespace {

class SliceSource final : public FrameSource {
 public:
  SliceSource(std::unique_ptr<FrameSource> source, int first, int count)
      : source_(std::move(source)), first_(first), count_(count) {
    camera_ = source_->camera();
    origin_ = source_->origin();
  }
  bool Next(cv::Mat* grey) override {
    for (; skipped_ < first_; ++skipped_) {
      if (!source_->Next(grey)) {
        throw InputError(origin_, "--first-frame",
                         "the clip has " + std::to_string(skipped_) + " frames, none from frame " +
                             std::to_string(first_) + " on");
      }
    }
    if (count_ >= 0 && read_ >= count_) return false;
    if (!source_->Next(grey)) return false;
    ++read_;
    return true;
  }
  int size() const override {
    if (source_->size() < 0) return -1;
    const int rest = std::max(0, source_->size() - first_);
    return count_ >= 0 ? std::min(count_, rest) : rest;
  }
  std::unique_ptr<FrameSource> Reopen() const override {
    return std::make_unique<SliceSource>(source_->Reopen(), first_, count_);
  }
  std::unique_ptr<FrameSource> ReopenWholeClip() const override {
    return source_->ReopenWholeClip();
  }

 private:
  std::unique_ptr<FrameSource> source_;
  int first_ = 0, count_ = -1;
  int skipped_ = 0, read_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> SliceFrames(std::unique_ptr<FrameSource> source, int first,
                                         int count) {
  if (first < 0) throw InputError(source->origin(), "--first-frame", "a frame index is >= 0");
  if (count < -1 || count == 0)
    throw InputError(source->origin(), "--frame-count", "at least 1 frame (-1: to the end)");
  if (first == 0 && count == -1) return source;
  return std::make_unique<SliceSource>(std::move(source), first, count);
}

}  // namespace skiskill
