#include "body/image_io.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

// A grey ramp with a square in it: something every codec keeps apart from its neighbours.
cv::Mat TestImage() {
  cv::Mat image(48, 64, CV_8UC1);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) image.at<uchar>(y, x) = static_cast<uchar>(3 * x + y);
  }
  image(cv::Rect(20, 10, 16, 16)).setTo(250);
  return image;
}

}  // namespace

// This test links OpenCV's codecs and video reader directly: each lazily loaded function must do
// what the one it names does, byte for byte.
TEST_CASE("body/image_io_reads_encodes_and_decodes_as_opencv_does", "[body]") {
  const fs::path dir = FreshTestDir("image_io");
  const cv::Mat image = TestImage();
  std::vector<uchar> ours, theirs;
  REQUIRE(EncodeImage(".png", image, &ours, {cv::IMWRITE_PNG_COMPRESSION, 1}));
  REQUIRE(cv::imencode(".png", image, theirs, {cv::IMWRITE_PNG_COMPRESSION, 1}));
  CHECK(ours == theirs);
  REQUIRE(EncodeImage(".jpg", image, &ours, {cv::IMWRITE_JPEG_QUALITY, 40}));
  REQUIRE(cv::imencode(".jpg", image, theirs, {cv::IMWRITE_JPEG_QUALITY, 40}));
  CHECK(ours == theirs);
  const cv::Mat decoded = DecodeImage(ours, cv::IMREAD_GRAYSCALE);
  REQUIRE(decoded.size() == image.size());
  CHECK(cv::norm(decoded, cv::imdecode(theirs, cv::IMREAD_GRAYSCALE), cv::NORM_INF) == 0);
  CHECK(cv::norm(decoded, image, cv::NORM_INF) > 0);  // JPEG at 40 is lossy: a real decode

  const fs::path png = dir / "image.png";
  REQUIRE(cv::imwrite(png.string(), image));
  CHECK(cv::norm(ReadImage(png.string(), cv::IMREAD_GRAYSCALE), image, cv::NORM_INF) == 0);
  CHECK(ReadImage((dir / "missing.png").string(), cv::IMREAD_GRAYSCALE).empty());
  std::vector<uchar> unused;
  CHECK_THROWS_AS(EncodeImage(".nosuchformat", image, &unused), cv::Exception);
  fs::remove_all(dir);
}

TEST_CASE("body/video_reader_reads_a_clip_as_opencv's_capture_does", "[body]") {
  const fs::path dir = FreshTestDir("video_reader");
  const fs::path video = dir / "clip.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25,
                           cv::Size(64, 48), false);
    REQUIRE(writer.isOpened());
    for (int i = 0; i < 7; ++i) {
      cv::Mat frame = TestImage();
      frame(cv::Rect(2 * i, 0, 4, 4)).setTo(0);
      writer.write(frame);
    }
  }
  VideoReader ours(video.string());
  cv::VideoCapture theirs(video.string());
  REQUIRE(ours.isOpened());
  REQUIRE(theirs.isOpened());
  CHECK(ours.get(cv::CAP_PROP_FPS) == Approx(25).margin(1e-9));
  CHECK(ours.get(cv::CAP_PROP_FRAME_WIDTH) == 64);
  int frames = 0;
  cv::Mat mine, reference;
  while (ours.read(&mine)) {
    REQUIRE(theirs.read(reference));
    CHECK(cv::norm(mine, reference, cv::NORM_INF) == 0);
    ++frames;
  }
  CHECK_FALSE(theirs.read(reference));
  CHECK(frames == 7);
  // Not asked here: a file that does not exist. OpenCV then tries every backend, and one of them
  // leaks 22 KB inside libusb (LeakSanitizer fails the ASan job on it). A file that is not a video
  // is tested by the CLI's bad-input table (tests/bad_input_test.cc, outside the ASan job):
  // "cannot open the video", naming the file, exit 2.
  fs::remove_all(dir);
}

TEST_CASE("body/the_libraries_are_named_by_their_sonames", "[body]") {
  CHECK(std::string(ImageCodecsLibrary()).starts_with("libopencv_imgcodecs.so."));
  CHECK(std::string(VideoLibrary()).starts_with("libopencv_videoio.so."));
}
