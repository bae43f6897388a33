#include "tracker/foreground.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "body/image_io.h"
#include "common/error.h"
#include "tracker/solve_steps.h"

namespace skiskill {
namespace {

cv::Mat Blurred(const cv::Mat& image, double sigma_px) {
  cv::Mat out;
  image.convertTo(out, CV_32F);
  if (sigma_px > 0)
    cv::GaussianBlur(out, out, cv::Size(), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  return out;
}

// The median of a CV_32F image's values over the pixels where mask is set, every step-th pixel.
double MaskedMedian(const cv::Mat& values, const cv::Mat& mask, int step) {
  std::vector<double> samples;
  samples.reserve(values.total() / (step * step) + 1);
  for (int r = 0; r < values.rows; r += step) {
    const float* v = values.ptr<float>(r);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < values.cols; c += step) {
      if (m[c]) samples.push_back(v[c]);
    }
  }
  return Median(&samples);
}

}  // namespace

bool ForegroundOptions::Check(std::string* why) const {
  if (background_frames < 3 || background_frames > 1000)
    return *why = "background_frames must be in [3, 1000]", false;
  if (min_background_frames < 3 || min_background_frames > background_frames)
    return *why = "min_background_frames must be in [3, background_frames]", false;
  if (!(mode_share > 0.05 && mode_share <= 1))
    return *why = "mode_share must be in (0.05, 1]", false;
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 10))
    return *why = "blur_sigma_px must be in [0, 10]", false;
  if (!(noise_floor_grey > 0)) return *why = "noise_floor_grey must be positive", false;
  if (!(threshold_sigmas > 0)) return *why = "threshold_sigmas must be positive", false;
  if (!(min_threshold_grey >= 0)) return *why = "min_threshold_grey must be >= 0", false;
  if (!(max_background_spread_sigmas > 0))
    return *why = "max_background_spread_sigmas must be positive", false;
  if (close_px < 0 || close_px > 31) return *why = "close_px must be in [0, 31]", false;
  if (!(shadow_ratio == 0 || (shadow_ratio >= 0.2 && shadow_ratio < 1)))
    return *why = "shadow_ratio must be 0 (off) or in [0.2, 1)", false;
  return true;
}

BackgroundModel BackgroundFromFrames(const std::vector<cv::Mat>& frames,
                                     const ForegroundOptions& options) {
  BackgroundModel background;
  if (frames.empty()) return background;
  const int rows = frames[0].rows, cols = frames[0].cols, n = static_cast<int>(frames.size());
  const int h = std::clamp(static_cast<int>(std::lround(options.mode_share * n)), 1, n);
  cv::Mat mode(rows, cols, CV_32F), spread(rows, cols, CV_32F);
  std::vector<std::uint8_t> v(n);
  for (int r = 0; r < rows; ++r) {
    float* mode_row = mode.ptr<float>(r);
    float* spread_row = spread.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      for (int i = 0; i < n; ++i) v[i] = frames[i].ptr<std::uint8_t>(r)[c];
      std::sort(v.begin(), v.end());
      int best = 0;
      for (int i = 1; i + h <= n; ++i) {
        if (v[i + h - 1] - v[i] < v[best + h - 1] - v[best]) best = i;
      }
      double sum = 0;
      for (int i = best; i < best + h; ++i) sum += v[i];
      mode_row[c] = static_cast<float>(sum / h);
      spread_row[c] = 0.5f * (v[best + h - 1] - v[best]);
    }
  }
  background.grey = Blurred(mode, options.blur_sigma_px);
  background.spread = spread;
  // Most pixels never see the skier: their spread is the noise's. A pixel whose cluster is much
  // wider held the skier in most samples.
  const double typical = MaskedMedian(spread, cv::Mat(rows, cols, CV_8U, cv::Scalar(255)), 2);
  const double limit =
      std::max(options.max_background_spread_sigmas * typical, options.min_threshold_grey);
  background.trusted = spread <= limit;
  background.frames_used = n;
  return background;
}

BackgroundModel EstimateBackground(FrameSource* source, const ForegroundOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BackgroundModel background;
  if (!options.background_image.empty()) {
    const cv::Mat grey = ReadImage(options.background_image, cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw InputError(options.background_image, "", "cannot read the image");
    if (grey.cols != source->camera().width || grey.rows != source->camera().height) {
      throw InputError(options.background_image, "",
                       "the background is " + std::to_string(grey.cols) + "x" +
                           std::to_string(grey.rows) + ", the frames " +
                           std::to_string(source->camera().width) + "x" +
                           std::to_string(source->camera().height));
    }
    background.grey = Blurred(grey, options.blur_sigma_px);
    background.spread = cv::Mat::zeros(grey.size(), CV_32F);
    background.trusted = cv::Mat(grey.size(), CV_8U, cv::Scalar(255));
    background.frames_used = 0;
  } else {
    const size_t capacity = 2 * static_cast<size_t>(options.background_frames);
    std::vector<cv::Mat> kept;
    cv::Mat grey;
    int stride = 1;
    for (int index = 0; source->Next(&grey); ++index) {
      if (index % stride) continue;
      kept.push_back(grey.clone());
      if (kept.size() == capacity) {
        // Keep every other one: the kept frames stay evenly spread, at twice the stride.
        std::vector<cv::Mat> halved;
        for (size_t i = 0; i < kept.size(); i += 2) halved.push_back(kept[i]);
        kept = std::move(halved);
        stride *= 2;
      }
    }
    // At most background_frames of them, evenly spread.
    std::vector<cv::Mat> used;
    const size_t want = std::min(kept.size(), static_cast<size_t>(options.background_frames));
    for (size_t i = 0; i < want; ++i) used.push_back(kept[i * kept.size() / want]);
    background = BackgroundFromFrames(used, options);
  }
  background.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return background;
}

void Foreground(const cv::Mat& grey, const BackgroundModel& background,
                const ForegroundOptions& options, cv::Mat* mask, cv::Mat* probability) {
  const cv::Mat frame = Blurred(grey, options.blur_sigma_px);
  cv::Mat difference;
  cv::absdiff(frame, background.grey, difference);
  // The noise scale of the difference, from the (mostly background) trusted pixels.
  const double sigma =
      std::max(options.noise_floor_grey, 1.4826 * MaskedMedian(difference, background.trusted, 3));
  const double threshold = std::max(options.threshold_sigmas * sigma, options.min_threshold_grey);
  cv::Mat raw = (difference > threshold) & background.trusted;
  // Shadow: darker than the background by a factor of at least shadow_ratio (the grey levels are
  // at least 1 in the ratio's denominator: a black background has no shadow to show).
  cv::Mat ratio;
  if (options.shadow_ratio > 0) {
    cv::divide(frame, cv::max(background.grey, 1.0), ratio);
    raw &= ~((ratio >= options.shadow_ratio) & (ratio < 1.0));
  }
  if (options.close_px > 0) {
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(options.close_px, options.close_px));
    cv::morphologyEx(raw, *mask, cv::MORPH_CLOSE, kernel);
  } else {
    *mask = raw;
  }
  if (probability) {
    // A logistic ramp in the difference, centred on the threshold, a quarter-threshold wide.
    cv::Mat z = (difference - threshold) * (-4.0 / threshold);
    cv::exp(z, z);
    *probability = 1.0 / (1.0 + z);
    if (!ratio.empty()) {
      // Darker pixels: times a logistic ramp falling from 1 below shadow_ratio to 0 above it.
      cv::Mat w = (ratio - options.shadow_ratio) * (4.0 / kShadowRampRatio);
      cv::exp(w, w);
      cv::Mat in_shadow_ramp = 1.0 / (1.0 + w);
      in_shadow_ramp.setTo(1.0, ratio >= 1.0);
      cv::multiply(*probability, in_shadow_ramp, *probability);
    }
    probability->setTo(0.5, ~background.trusted);
  }
}

}  // namespace skiskill
