// blob_width VIDEO FIRST COUNT U V: the width and height of one walker's foreground blob in each
// of COUNT frames from FIRST, as CSV (frame,width_px,height_px,u,v) on stdout.
//
// Independent of skiskill's tracker and of its foreground code: the background is the per-pixel
// median of every 5th frame of the whole clip, a pixel is foreground where it differs from it by
// more than 20 grey (after a 5 px Gaussian blur of the difference), a 5 px closing joins the
// blob, and the blob followed is the connected component (>= 300 px) whose box centre is nearest
// the previous frame's (U, V at FIRST), within 40 px. A frame with no such blob ends the output
// with exit status 1. Used by examples/vtest/check.py for the step period the track must agree
// with (examples/vtest/README.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: blob_width VIDEO FIRST COUNT U V\n");
    return 2;
  }
  cv::VideoCapture capture(argv[1]);
  if (!capture.isOpened()) {
    std::fprintf(stderr, "blob_width: cannot open %s\n", argv[1]);
    return 2;
  }
  const int first = std::atoi(argv[2]), count = std::atoi(argv[3]);
  double u = std::atof(argv[4]), v = std::atof(argv[5]);
  std::vector<cv::Mat> frames;
  cv::Mat frame;
  while (capture.read(frame)) {
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    frames.push_back(grey);
  }
  if (frames.empty() || first + count > static_cast<int>(frames.size())) {
    std::fprintf(stderr, "blob_width: the clip has %zu frames\n", frames.size());
    return 2;
  }
  const int rows = frames[0].rows, cols = frames[0].cols;
  cv::Mat background(rows, cols, CV_8U);
  std::vector<uchar> samples;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      samples.clear();
      for (size_t i = 0; i < frames.size(); i += 5) samples.push_back(frames[i].at<uchar>(y, x));
      std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
      background.at<uchar>(y, x) = samples[samples.size() / 2];
    }
  }
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  std::printf("frame,width_px,height_px,u,v\n");
  for (int i = first; i < first + count; ++i) {
    cv::Mat difference;
    cv::absdiff(frames[i], background, difference);
    cv::GaussianBlur(difference, difference, cv::Size(5, 5), 1);
    cv::Mat mask = difference > 20;
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, disc);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids);
    int best = -1;
    double best_distance = 40;
    for (int k = 1; k < n; ++k) {
      if (stats.at<int>(k, cv::CC_STAT_AREA) < 300) continue;
      const double cu =
          stats.at<int>(k, cv::CC_STAT_LEFT) + stats.at<int>(k, cv::CC_STAT_WIDTH) / 2.0;
      const double cv_ =
          stats.at<int>(k, cv::CC_STAT_TOP) + stats.at<int>(k, cv::CC_STAT_HEIGHT) / 2.0;
      const double distance = std::hypot(cu - u, cv_ - v);
      if (distance < best_distance) best_distance = distance, best = k;
    }
    if (best < 0) {
      std::fprintf(stderr, "blob_width: no blob near (%.0f, %.0f) at frame %d\n", u, v, i);
      return 1;
    }
    const int w = stats.at<int>(best, cv::CC_STAT_WIDTH),
              h = stats.at<int>(best, cv::CC_STAT_HEIGHT);
    u = stats.at<int>(best, cv::CC_STAT_LEFT) + w / 2.0;
    v = stats.at<int>(best, cv::CC_STAT_TOP) + h / 2.0;
    std::printf("%d,%d,%d,%.1f,%.1f\n", i - first, w, h, u, v);
  }
  return 0;
}
