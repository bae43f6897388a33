// Where the tracker's frames come from: a frames folder (docs/contracts.md) or a video file. Frames
// are streamed one at a time, 8-bit grey, so memory does not grow with the sequence. A camera with
// lens distortion has its frames undistorted on the way (tracker/undistort.h): camera() is then
// the pinhole the tracker projects with.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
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
  // A new source over the same frames, from the first (for a first pass, such as the background
  // estimate, before tracking).
  virtual std::unique_ptr<FrameSource> Reopen() const = 0;
  // A new source over the whole clip, from its first frame: Reopen, except for a span of a clip
  // (SliceFrames), whose background is best learnt from all of the clip.
  virtual std::unique_ptr<FrameSource> ReopenWholeClip() const { return Reopen(); }
  const Camera& camera() const { return camera_; }
  // Where the frames come from, for messages.
  const std::string& origin() const { return origin_; }

 protected:
  Camera camera_;
  std::string origin_;
};

// DIR/frames/NNNNNN.png with DIR/camera.json. The contract: six-digit zero-padded names,
// consecutive from 000000.png; frame i is at t = i / camera.fps. Hidden entries (a leading '.')
// are ignored. Throws InputError naming the folder or the first offending file for: a missing
// camera.json, an empty or missing frames/ folder, a folder that cannot be listed, any other name
// (0.png, 000003.jpg, a subfolder), an entry that is not a readable file (a broken link, a link
// loop), or a missing frame (naming the first one missing).
std::unique_ptr<FrameSource> OpenFramesFolder(const std::string& dir);

// A video file OpenCV can read, with the given camera. The frame rate: the camera's (camera.json is
// what the user states about the clip; containers often carry a nominal rate) and, only when the
// camera's is 0, the container's. When both are known and differ by more than 1%, a warning on
// stderr names both and says the camera's is used. Throws InputError for an unreadable or empty
// video, or one with no frame rate from either.
std::unique_ptr<FrameSource> OpenVideo(const std::string& path, const Camera& camera);

// A folder or a video, by what `path` is. For a video, camera_path (or camera.json beside the
// video) gives the camera; a camera_path that cannot be read is an InputError naming it. A folder
// is read with its own camera.json: a camera_path with a folder is an InputError, not ignored.
std::unique_ptr<FrameSource> OpenFrames(const std::string& path, const std::string& camera_path);
// The camera.json OpenFrames reads for `path`: a folder's own, else camera_path when given, else
// the one beside the video (whether or not it exists).
std::string CameraFileOfClip(const std::string& path, const std::string& camera_path);

// Frames first .. first + count - 1 of `source` (count -1: to its end), numbered from 0: frame 0
// of the span, at t = 0, is the clip's frame `first`. Reopen gives the span again, ReopenWholeClip
// the whole clip. Next throws InputError (naming the clip and "--first-frame") when the clip ends
// before frame `first`; a span past the clip's end just ends with it.
std::unique_ptr<FrameSource> SliceFrames(std::unique_ptr<FrameSource> source, int first,
                                         int count);

}  // namespace skiskill
