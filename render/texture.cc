#include "render/texture.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <vector>

#include "body/image_io.h"
#include "common/error.h"

namespace skiskill {
namespace {

// Gaussian blur along rows with wrap-around (the texture is periodic).
cv::Mat BlurRowsPeriodic(const cv::Mat& in, double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> kernel(2 * radius + 1);
  float sum = 0;
  for (int k = -radius; k <= radius; ++k)
    sum += kernel[k + radius] = std::exp(-0.5f * k * k / float(sigma * sigma));
  for (float& w : kernel) w /= sum;
  cv::Mat out(in.size(), CV_32F);
  const int cols = in.cols;
  for (int r = 0; r < in.rows; ++r) {
    const float* src = in.ptr<float>(r);
    float* dst = out.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      float acc = 0;
      for (int k = -radius; k <= radius; ++k)
        acc += kernel[k + radius] * src[((c + k) % cols + cols) % cols];
      dst[c] = acc;
    }
  }
  return out;
}

}  // namespace

bool TextureOptions::Check(std::string* why) const {
  if (!(mean_grey >= 0 && mean_grey <= 255)) return *why = "mean_grey must be in [0, 255]", false;
  if (!(contrast_grey >= 0 && contrast_grey <= 128))
    return *why = "contrast_grey must be in [0, 128]", false;
  if (!(feature_size_m >= 0.002 && feature_size_m <= 1.0))
    return *why = "feature_size_m must be in [0.002, 1] m", false;
  return true;
}

cv::Mat MakeNoiseTexture(const TextureOptions& options, double extent_u_m, double extent_v_m,
                         unsigned seed) {
  const double texel_m = options.feature_size_m / 3.0;
  auto texels = [&](double extent) {
    return std::clamp(static_cast<int>(std::lround(extent / texel_m)), 8, 1024);
  };
  const int width = texels(extent_u_m), height = texels(extent_v_m);
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.f, 1.f);
  cv::Mat noise(height, width, CV_32F);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) noise.at<float>(r, c) = normal(rng);
  }
  // sigma in texels along each axis: the feature size over that axis's texel size.
  const double sigma_u = options.feature_size_m / (extent_u_m / width) / 2.0;
  const double sigma_v = options.feature_size_m / (extent_v_m / height) / 2.0;
  cv::Mat blurred = BlurRowsPeriodic(noise, sigma_u);
  blurred = BlurRowsPeriodic(blurred.t(), sigma_v).t();
  cv::Scalar mean, stddev;
  cv::meanStdDev(blurred, mean, stddev);
  cv::Mat grey;
  blurred.convertTo(
      grey, CV_8U, options.contrast_grey / std::max(1e-9, stddev[0]),
      options.mean_grey - mean[0] * options.contrast_grey / std::max(1e-9, stddev[0]));
  return grey;
}

cv::Mat LoadTextureImage(const std::string& path) {
  cv::Mat image = ReadImage(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw InputError(path, "", "cannot read the texture image");
  return image;
}

}  // namespace skiskill
