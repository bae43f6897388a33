#include "tracker/foreground.h"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

using namespace skiskill;

namespace {

// A static background (a vertical ramp with a few blobs) and, per frame, a textured square that
// moves across it, with Gaussian noise of sigma_grey.
struct Scene {
  cv::Mat background;           // 8-bit, noise-free
  std::vector<cv::Mat> frames;  // 8-bit
  std::vector<cv::Rect> object;
};

Scene MakeScene(int frames, double sigma_grey, unsigned seed) {
  Scene scene;
  scene.background = cv::Mat(120, 160, CV_8U);
  for (int r = 0; r < 120; ++r)
    scene.background.row(r).setTo(20 + r / 2);  // darker than the object
  cv::circle(scene.background, {40, 40}, 10, cv::Scalar(200), -1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma_grey);
  std::uniform_int_distribution<int> texture(0, 255);
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame;
    scene.background.convertTo(frame, CV_32F);
    const cv::Rect square(10 + i * 120 / frames, 30, 30, 50);
    cv::Mat patch(square.size(), CV_32F);
    for (int r = 0; r < patch.rows; ++r)
      for (int c = 0; c < patch.cols; ++c) patch.at<float>(r, c) = texture(rng);
    cv::GaussianBlur(patch, patch, cv::Size(), 1.5);  // correlated texture, like a suit
    patch.copyTo(frame(square));
    for (int r = 0; r < frame.rows; ++r)
      for (int c = 0; c < frame.cols; ++c) frame.at<float>(r, c) += noise(rng);
    cv::Mat frame8;
    frame.convertTo(frame8, CV_8U);
    scene.frames.push_back(frame8);
    scene.object.push_back(square);
  }
  return scene;
}

double Iou(const cv::Mat& mask, const cv::Rect& rect) {
  cv::Mat truth = cv::Mat::zeros(mask.size(), CV_8U);
  truth(rect).setTo(255);
  const double inter = cv::countNonZero(mask & truth), uni = cv::countNonZero(mask | truth);
  return inter / uni;
}

}  // namespace

TEST_CASE("tracker/background_is_the_mode_of_the_samples_even_where_the_object_passes",
          "[tracker][foreground]") {
  const Scene scene = MakeScene(31, 3, 1);
  const BackgroundModel background = BackgroundFromFrames(scene.frames, ForegroundOptions());
  REQUIRE(background.frames_used == 31);
  cv::Mat truth;
  scene.background.convertTo(truth, CV_32F);
  cv::GaussianBlur(truth, truth, cv::Size(), ForegroundOptions().blur_sigma_px);
  cv::Mat error;
  cv::absdiff(background.grey, truth, error);
  // Every pixel (the object covers each for at most a third of the frames) within 3 noise sigmas.
  double worst = 0;
  cv::minMaxLoc(error(cv::Rect(2, 2, 156, 116)), nullptr, &worst);
  CHECK(worst < 9);
  CHECK(cv::countNonZero(background.trusted) == 160 * 120);
}

TEST_CASE("tracker/a_pixel_the_object_never_leaves_is_not_trusted", "[tracker][foreground]") {
  Scene scene = MakeScene(21, 2, 2);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> texture(0, 255);
  for (cv::Mat& frame : scene.frames) {  // a textured patch that stays in every frame
    for (int r = 90; r < 110; ++r)
      for (int c = 120; c < 150; ++c) frame.at<std::uint8_t>(r, c) = texture(rng);
  }
  const BackgroundModel background = BackgroundFromFrames(scene.frames, ForegroundOptions());
  const cv::Mat inside = background.trusted(cv::Rect(122, 92, 26, 16));
  const cv::Mat outside = background.trusted(cv::Rect(0, 0, 100, 20));
  CHECK(cv::countNonZero(inside) < 0.1 * inside.total());
  CHECK(cv::countNonZero(outside) == static_cast<int>(outside.total()));
}

TEST_CASE("tracker/foreground_mask_finds_the_object_under_noise", "[tracker][foreground]") {
  for (double sigma : {0.0, 3.0, 8.0}) {
    const Scene scene = MakeScene(25, sigma, 4);
    const ForegroundOptions options;
    const BackgroundModel background = BackgroundFromFrames(scene.frames, options);
    for (int i : {0, 12, 24}) {
      cv::Mat mask, probability;
      Foreground(scene.frames[i], background, options, &mask, &probability);
      INFO("noise " << sigma << ", frame " << i);
      CHECK(Iou(mask, scene.object[i]) > 0.85);
      // The probability is high inside and low far from the object.
      const cv::Rect core = scene.object[i] - cv::Point(-5, -5) - cv::Size(10, 10);
      CHECK(cv::mean(probability(core))[0] > 0.8);
      CHECK(cv::mean(probability(cv::Rect(0, 100, 160, 20)))[0] < 0.05);
    }
  }
}

namespace {

// A bright textured ground (grey 150, texture sigma 6) under a dark textured object (grey 40) that
// casts a shadow beside it: the ground there times `shadow_factor`; and a second object only a
// little darker than the ground (its grey / the ground's = `pale_factor`), as a pale suit on snow.
struct ShadowScene {
  std::vector<cv::Mat> frames;
  std::vector<cv::Rect> object, shadow, pale;
};

ShadowScene MakeShadowScene(int frames, double shadow_factor, double pale_factor) {
  ShadowScene scene;
  std::mt19937 rng(7);
  std::normal_distribution<double> texture(0, 6), noise(0, 2);
  cv::Mat ground(120, 200, CV_32F);
  for (int r = 0; r < ground.rows; ++r)
    for (int c = 0; c < ground.cols; ++c) ground.at<float>(r, c) = 150 + texture(rng);
  cv::GaussianBlur(ground, ground, cv::Size(), 1.0);
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame = ground.clone();
    const int x = 10 + i * 150 / frames;
    const cv::Rect object(x, 20, 16, 60), shadow(x, 80, 16, 25), pale(x + 20, 20, 16, 60);
    frame(shadow) *= shadow_factor;
    frame(pale) *= pale_factor;
    for (int r = object.y; r < object.br().y; ++r)
      for (int c = object.x; c < object.br().x; ++c) frame.at<float>(r, c) = 40 + texture(rng);
    for (int r = 0; r < frame.rows; ++r)
      for (int c = 0; c < frame.cols; ++c) frame.at<float>(r, c) += noise(rng);
    cv::Mat frame8;
    frame.convertTo(frame8, CV_8U);
    scene.frames.push_back(frame8);
    scene.object.push_back(object);
    scene.shadow.push_back(shadow);
    scene.pale.push_back(pale);
  }
  return scene;
}

double ShareOn(const cv::Mat& mask, const cv::Rect& rect) {
  return static_cast<double>(cv::countNonZero(mask(rect))) / rect.area();
}

}  // namespace

TEST_CASE("tracker/a_cast_shadow_is_background_only_with_shadow_ratio_set",
          "[tracker][foreground]") {
  const ShadowScene scene = MakeShadowScene(25, 0.8, 0.85);
  ForegroundOptions plain;
  const BackgroundModel background = BackgroundFromFrames(scene.frames, plain);
  ForegroundOptions shadows = plain;
  shadows.shadow_ratio = 0.7;
  std::string why;
  REQUIRE(shadows.Check(&why));
  for (int i : {0, 12, 24}) {
    INFO("frame " << i);
    const cv::Rect object = scene.object[i], shadow = scene.shadow[i], pale = scene.pale[i];
    const cv::Rect shadow_core(shadow.x + 3, shadow.y + 3, shadow.width - 6, shadow.height - 6);
    const cv::Rect object_core(object.x + 3, object.y + 3, object.width - 6, object.height - 6);
    cv::Mat mask, probability;
    // Off (the default): the shadow, 20% darker than the ground, is foreground, as is the pale
    // object.
    Foreground(scene.frames[i], background, plain, &mask, &probability);
    CHECK(ShareOn(mask, shadow) > 0.9);
    CHECK(ShareOn(mask, pale) > 0.9);
    // On: the shadow is background (mask and probability), the dark object is untouched, and the
    // pale object, darker than the ground by a factor a shadow could have, is lost with it.
    Foreground(scene.frames[i], background, shadows, &mask, &probability);
    // (Its first rows touch the object: the blur of 1 px and the closing of 5 px join 1-2 of its 25
    // rows to it.)
    CHECK(ShareOn(mask, shadow) < 0.08);
    CHECK(ShareOn(mask, shadow_core) == 0);
    CHECK(cv::mean(probability(shadow_core))[0] < 0.02);
    CHECK(Iou(mask, object) > 0.9);
    CHECK(cv::mean(probability(object_core))[0] > 0.95);
    CHECK(ShareOn(mask, pale) < 0.02);
  }
}

TEST_CASE("tracker/foreground_options_out_of_range_are_refused", "[tracker][foreground]") {
  ForegroundOptions options;
  options.mode_share = 0;
  std::string why;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("mode_share") != std::string::npos);
  options = ForegroundOptions();
  options.background_frames = 1;
  CHECK_FALSE(options.Check(&why));
  CHECK(why.find("background_frames") != std::string::npos);
  for (double ratio : {-0.1, 0.1, 1.0, 1.5}) {
    options = ForegroundOptions();
    options.shadow_ratio = ratio;
    INFO("shadow_ratio " << ratio);
    CHECK_FALSE(options.Check(&why));
    CHECK(why.find("shadow_ratio") != std::string::npos);
  }
  for (double ratio : {0.0, 0.2, 0.7, 0.95}) {
    options = ForegroundOptions();
    options.shadow_ratio = ratio;
    INFO("shadow_ratio " << ratio);
    CHECK(options.Check(&why));
  }
}
