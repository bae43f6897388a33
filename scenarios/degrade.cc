#include "scenarios/degrade.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "body/image_io.h"

namespace skiskill {

bool DegradesFrames(const DegradeOptions& o) {
  return o.noise_sigma_grey > 0 || o.poisson_gain > 0 || o.blur_sigma_px > 0 || o.jpeg_quality > 0;
}

void DegradeFrame(const DegradeOptions& o, int frame, cv::Mat* grey) {
  if (!DegradesFrames(o)) return;
  cv::Mat image;
  grey->convertTo(image, CV_32F);
  if (o.blur_sigma_px > 0)
    cv::GaussianBlur(image, image, cv::Size(0, 0), o.blur_sigma_px, o.blur_sigma_px,
                     cv::BORDER_REFLECT);
  if (o.noise_sigma_grey > 0 || o.poisson_gain > 0) {
    cv::RNG rng(static_cast<std::uint64_t>(o.seed) * 1000003ull +
                static_cast<std::uint64_t>(frame) + 1);
    cv::Mat unit(image.size(), CV_32F);
    rng.fill(unit, cv::RNG::NORMAL, 0.0, 1.0);
    cv::Mat variance(image.size(), CV_32F, cv::Scalar(o.noise_sigma_grey * o.noise_sigma_grey));
    if (o.poisson_gain > 0) variance += cv::max(image, 0.0) / o.poisson_gain;
    cv::Mat sigma;
    cv::sqrt(variance, sigma);
    image += unit.mul(sigma);
  }
  image.convertTo(*grey, CV_8U);  // rounds and saturates to 0..255
  if (o.jpeg_quality > 0) {
    std::vector<std::uint8_t> bytes;
    EncodeImage(".jpg", *grey, &bytes, {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality});
    *grey = DecodeImage(bytes, cv::IMREAD_GRAYSCALE);
  }
}

}  // namespace skiskill
