// Surface textures: band-limited procedural noise with a physical feature size, or an image file.
// The spatio-temporal gradient method needs texture; brightness constancy needs it to stay put on
// the surface, which a UV-mapped texture does.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace skiskill {

struct TextureOptions {
  double mean_grey = 128;        // grey level, 0..255
  double contrast_grey = 40;     // standard deviation of the noise, grey levels
  double feature_size_m = 0.03;  // correlation length of the noise, metres of surface
  unsigned seed = 1;             // noise seed (each part adds its index)
  std::string image_path;        // when set, this image (8-bit, any size) instead of noise

  bool Check(std::string* why) const;
};

// A periodic noise texture covering a surface of extent_u_m x extent_v_m metres (u and v wrap), as
// 8-bit grey. Texel size is feature_size_m / 3, at most 1024 texels a side. Deterministic in seed.
cv::Mat MakeNoiseTexture(const TextureOptions& options, double extent_u_m, double extent_v_m,
                         unsigned seed);

// The options' image file as 8-bit grey; throws InputError naming the file when unreadable.
cv::Mat LoadTextureImage(const std::string& path);

}  // namespace skiskill
