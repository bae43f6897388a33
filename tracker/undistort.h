// Frames of a real lens made pinhole: a camera with lens distortion (camera.json "model": "opencv")
// has every frame remapped through OpenCV's undistortion maps, so that the tracker, which projects
// with the pinhole, sees straight lines straight. The intrinsics are kept (the same fx, fy, cx, cy:
// the corners' few pixels that fall outside are filled from the nearest edge).
#pragma once

#include <memory>

#include "tracker/frame_source.h"

namespace skiskill {

// `source` unchanged when its camera has no distortion; else a source whose frames are undistorted
// and whose camera is the same pinhole without distortion.
std::unique_ptr<FrameSource> Undistorted(std::unique_ptr<FrameSource> source);

}  // namespace skiskill
