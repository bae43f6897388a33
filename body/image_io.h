// OpenCV's image codecs (libopencv_imgcodecs) and video reader (libopencv_videoio), loaded the
// first time one is called instead of when the program starts.
//
// Linked directly, the two bring about 210 shared libraries (GDAL, FFmpeg, GStreamer and theirs)
// whose loading and symbol binding took about 0.3 s of every skiskill process's start on the
// 2-core machine, `skiskill --version` and a command refused for bad input included (`--version`:
// 250-365 ms with them linked, 50-67 ms without, the machine busy alike). Loaded on first use they
// cost that once, and only in a process that reads or writes an image. They are here, in the
// lowest layer that render, scenarios and tracker share: every library of skiskill reads and
// writes images through these, never through cv::imread and its kin (a test, `layers/`, says so).
//
// Each function behaves as the OpenCV function it names. When a library cannot be loaded they
// throw RunError naming it and the loader's message.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace cv {
class VideoCapture;
}

namespace skiskill {

// cv::imread(path, flags).
cv::Mat ReadImage(const std::string& path, int flags);
// cv::imencode(extension, image, bytes, params): false when OpenCV cannot encode it.
bool EncodeImage(const std::string& extension, const cv::Mat& image, std::vector<uchar>* bytes,
                 const std::vector<int>& params = {});
// cv::imdecode(bytes, flags).
cv::Mat DecodeImage(const std::vector<uchar>& bytes, int flags);

// cv::VideoCapture over a file, its videoio library loaded on first use.
class VideoReader {
 public:
  explicit VideoReader(const std::string& path);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  bool isOpened() const;
  double get(int property) const;  // cv::CAP_PROP_*
  bool read(cv::Mat* frame);

 private:
  cv::VideoCapture* capture_;  // made by the library's own constructor, in storage it allocated
};

// The names under which the libraries are loaded (their sonames, "libopencv_imgcodecs.so.406").
const char* ImageCodecsLibrary();
const char* VideoLibrary();

}  // namespace skiskill
