#include "tracker/undistort.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

using namespace skiskill;

namespace {

// Frames from memory, with the camera they were filmed with.
class MemorySource : public FrameSource {
 public:
  MemorySource(const Camera& camera, std::vector<cv::Mat> frames) : frames_(std::move(frames)) {
    camera_ = camera;
    origin_ = "memory";
  }
  bool Next(cv::Mat* grey) override {
    if (next_ >= frames_.size()) return false;
    *grey = frames_[next_++];
    return true;
  }
  int size() const override { return static_cast<int>(frames_.size()); }
  std::unique_ptr<FrameSource> Reopen() const override {
    return std::make_unique<MemorySource>(camera_, frames_);
  }

 private:
  std::vector<cv::Mat> frames_;
  size_t next_ = 0;
};

// A smooth pattern of lines, as a pinhole camera sees it.
cv::Mat PinholeImage(const Camera& camera) {
  cv::Mat image(camera.height, camera.width, CV_8U);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      image.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(
          128 + 60 * std::sin(u / 9.0) + 50 * std::cos(v / 13.0 + u / 40.0));
    }
  }
  return image;
}

// What the lens films: each filmed pixel shows the pinhole point its ray came from.
cv::Mat DistortedImage(const cv::Mat& pinhole, const Camera& lens) {
  cv::Mat map_x(pinhole.size(), CV_32F), map_y(pinhole.size(), CV_32F);
  for (int v = 0; v < pinhole.rows; ++v) {
    for (int u = 0; u < pinhole.cols; ++u) {
      const Eigen::Vector2d xy =
          UndistortNormalized({(u - lens.cx) / lens.fx, (v - lens.cy) / lens.fy}, lens.distortion);
      map_x.at<float>(v, u) = static_cast<float>(lens.fx * xy.x() + lens.cx);
      map_y.at<float>(v, u) = static_cast<float>(lens.fy * xy.y() + lens.cy);
    }
  }
  cv::Mat distorted;
  cv::remap(pinhole, distorted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return distorted;
}

}  // namespace

TEST_CASE("frames of a distorting lens are undistorted back to the pinhole's", "[tracker]") {
  Camera lens = DefaultCamera();
  lens.fx = lens.fy = 500;  // a wide lens, where distortion shows
  lens.distortion = {-0.25, 0.08, 0.001, -0.001, 0};
  const cv::Mat pinhole = PinholeImage(lens);
  const cv::Mat filmed = DistortedImage(pinhole, lens);
  const cv::Rect inner(40, 40, lens.width - 80, lens.height - 80);
  const double distorted_error = cv::mean(cv::abs(filmed(inner) - pinhole(inner)))[0];

  auto source = Undistorted(std::make_unique<MemorySource>(lens, std::vector<cv::Mat>{filmed}));
  CHECK_FALSE(source->camera().HasDistortion());
  CHECK(source->camera().fx == lens.fx);
  CHECK(source->camera().cx == lens.cx);
  CHECK(source->size() == 1);
  cv::Mat undistorted;
  REQUIRE(source->Next(&undistorted));
  const cv::Mat undistorted_first = undistorted.clone();
  cv::Mat difference;
  cv::absdiff(undistorted(inner), pinhole(inner), difference);
  const double error = cv::mean(difference)[0];
  INFO("mean |filmed - pinhole| " << distorted_error << ", after undistortion " << error);
  CHECK(distorted_error > 20);  // the lens moved the pattern a lot ...
  CHECK(error < 0.5);           // ... and undistortion brings it back (0.09 measured)
  CHECK_FALSE(source->Next(&undistorted));
  // Reopened, it undistorts again from the first frame.
  auto again = source->Reopen();
  CHECK_FALSE(again->camera().HasDistortion());
  cv::Mat first;
  REQUIRE(again->Next(&first));
  CHECK(cv::norm(first, undistorted_first, cv::NORM_INF) == 0);
}

TEST_CASE("a source without distortion is passed through as it is", "[tracker]") {
  const Camera camera = DefaultCamera();
  auto memory = std::make_unique<MemorySource>(camera, std::vector<cv::Mat>{PinholeImage(camera)});
  const FrameSource* raw = memory.get();
  auto source = Undistorted(std::move(memory));
  CHECK(source.get() == raw);
}
