#include "tracker/frame_source.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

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
    *grey = cv::imread(name, cv::IMREAD_GRAYSCALE);
    if (grey->empty()) throw InputError(name, "", "cannot read the image");
    CheckSize(*grey, camera_, name);
    return true;
  }
  int size() const override { return static_cast<int>(files_.size()); }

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
    if (camera_.fps <= 0) camera_.fps = capture_.get(cv::CAP_PROP_FPS);
    if (!(camera_.fps > 0))
      throw InputError(path, "", "the video has no frame rate; give it in camera.json");
  }
  bool Next(cv::Mat* grey) override {
    cv::Mat frame;
    if (!capture_.read(frame) || frame.empty()) {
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

 private:
  cv::VideoCapture capture_;
  int read_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenFramesFolder(const std::string& dir_name) {
  const fs::path dir(dir_name);
  if (!fs::is_regular_file(dir / "camera.json"))
    throw InputError(dir_name, "", "no camera.json in the frames folder");
  if (!fs::is_directory(dir / "frames")) throw InputError(dir_name, "", "no frames/ folder");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir / "frames")) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && entry.path().filename().string()[0] != '.' &&
        (extension == ".png" || extension == ".jpg" || extension == ".jpeg" ||
         extension == ".tif" || extension == ".tiff")) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError((dir / "frames").string(), "", "the frames folder is empty");
  return std::make_unique<FolderSource>(dir, std::move(files));
}

std::unique_ptr<FrameSource> OpenVideo(const std::string& path, const Camera& camera) {
  return std::make_unique<VideoSource>(path, camera);
}

std::unique_ptr<FrameSource> OpenFrames(const std::string& path, const std::string& camera_path) {
  if (fs::is_directory(path)) return OpenFramesFolder(path);
  if (!fs::exists(path)) throw InputError(path, "", "no such frames folder or video file");
  std::string camera_file = camera_path;
  if (camera_file.empty()) camera_file = (fs::path(path).parent_path() / "camera.json").string();
  if (!fs::exists(camera_file))
    throw InputError(path, "", "a video needs a camera: --camera camera.json");
  return OpenVideo(path, ReadCameraJson(camera_file));
}

}  // namespace skiskill
