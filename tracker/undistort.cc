#include "tracker/undistort.h"

#include <opencv2/imgproc.hpp>

namespace skiskill {
namespace {

class UndistortingSource : public FrameSource {
 public:
  explicit UndistortingSource(std::unique_ptr<FrameSource> source) : source_(std::move(source)) {
    const Camera& lens = source_->camera();
    // Each pinhole pixel reads the filmed frame where the lens put its ray (OpenCV's
    // initUndistortRectifyMap with the same intrinsics before and after).
    map_x_.create(lens.height, lens.width, CV_32F);
    map_y_.create(lens.height, lens.width, CV_32F);
    for (int v = 0; v < lens.height; ++v) {
      for (int u = 0; u < lens.width; ++u) {
        const Eigen::Vector2d xy((u - lens.cx) / lens.fx, (v - lens.cy) / lens.fy);
        const Eigen::Vector2d distorted = DistortNormalized(xy, lens.distortion);
        map_x_.at<float>(v, u) = static_cast<float>(lens.fx * distorted.x() + lens.cx);
        map_y_.at<float>(v, u) = static_cast<float>(lens.fy * distorted.y() + lens.cy);
      }
    }
    camera_ = lens;
    camera_.distortion = {};
    origin_ = source_->origin();
  }
  // Over `source` with maps already made (cv::Mat shares them: a reopened source builds none).
  UndistortingSource(std::unique_ptr<FrameSource> source, const UndistortingSource& maps_from)
      : source_(std::move(source)), map_x_(maps_from.map_x_), map_y_(maps_from.map_y_) {
    camera_ = maps_from.camera_;
    origin_ = maps_from.origin_;
  }

  bool Next(cv::Mat* grey) override {
    if (!source_->Next(&distorted_)) return false;
    cv::remap(distorted_, *grey, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    return true;
  }
  int size() const override { return source_->size(); }
  std::unique_ptr<FrameSource> Reopen() const override {
    return std::make_unique<UndistortingSource>(source_->Reopen(), *this);
  }

 private:
  std::unique_ptr<FrameSource> source_;
  cv::Mat map_x_, map_y_, distorted_;
};

}  // namespace

std::unique_ptr<FrameSource> Undistorted(std::unique_ptr<FrameSource> source) {
  if (!source->camera().HasDistortion()) return source;
  return std::make_unique<UndistortingSource>(std::move(source));
}

}  // namespace skiskill
