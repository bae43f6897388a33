// Where the tracker's frames come from: a frames folder (DESIGN.md) or a video file. Frames are
// streamed one at a time, 8-bit grey, so memory does not grow with the sequence.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "body/camera.h"

namespace skiskill {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame as 8-bit grey; false at the end. Throws InputError for an unreadable frame or
  // one whose size differs from the camera's.
  virtual bool Next(cv::Mat* grey) = 0;
  // Frames in all when known (a folder), else -1.
  virtual int size() const = 0;
  const Camera& camera() const { return camera_; }
  // Where the frames come from, for messages.
  const std::string& origin() const { return origin_; }

 protected:
  Camera camera_;
  std::string origin_;
};

// DIR/frames/*.png (sorted by name) with DIR/camera.json. Throws InputError for a missing
// camera.json, an empty or missing frames/ folder.
std::unique_ptr<FrameSource> OpenFramesFolder(const std::string& dir);

// A video file OpenCV can read, with the given camera (its fps is used when the camera's is 0).
// Throws InputError for an unreadable or empty video.
std::unique_ptr<FrameSource> OpenVideo(const std::string& path, const Camera& camera);

// A folder or a video, by what `path` is. For a video, camera_path (or camera.json beside the
// video) gives the camera.
std::unique_ptr<FrameSource> OpenFrames(const std::string& path, const std::string& camera_path);

}  // namespace skiskill
