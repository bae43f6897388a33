#include "render/overlay.h"

#include <opencv2/imgproc.hpp>

namespace skiskill {

cv::Mat DrawModelOutline(const cv::Mat& grey, const cv::Mat& part_id) {
  static const cv::Vec3b kColours[10] = {
      {0, 0, 0},      {0, 255, 255}, {255, 64, 64},   {255, 160, 64}, {64, 64, 255},
      {64, 160, 255}, {255, 0, 255}, {255, 128, 255}, {0, 255, 0},    {128, 255, 128}};
  cv::Mat overlay;
  cv::cvtColor(grey, overlay, cv::COLOR_GRAY2BGR);
  for (int r = 0; r < part_id.rows; ++r) {
    for (int c = 0; c < part_id.cols; ++c) {
      const std::uint8_t id = part_id.at<std::uint8_t>(r, c);
      if (id == 0 || id > 9) continue;
      bool edge = r == 0 || c == 0 || r + 1 == part_id.rows || c + 1 == part_id.cols;
      edge = edge || part_id.at<std::uint8_t>(r - 1, c) != id ||
             part_id.at<std::uint8_t>(r + 1, c) != id || part_id.at<std::uint8_t>(r, c - 1) != id ||
             part_id.at<std::uint8_t>(r, c + 1) != id;
      if (edge) overlay.at<cv::Vec3b>(r, c) = kColours[id];
    }
  }
  return overlay;
}

}  // namespace skiskill
