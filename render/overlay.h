// The model's outline drawn over a frame, as in the paper's Figs. 5-8.
#pragma once

#include <opencv2/core.hpp>

namespace skiskill {

// A BGR copy of `grey` with the boundary pixels of each part of `part_id` (CV_8UC1, 0 background)
// painted in that part's colour.
cv::Mat DrawModelOutline(const cv::Mat& grey, const cv::Mat& part_id);

}  // namespace skiskill
