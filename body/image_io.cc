#include "body/image_io.h"

#include <dlfcn.h>

#include <mutex>
#include <new>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"

namespace skiskill {
namespace {

// The functions' types, checked against OpenCV's declarations (sizeof: unevaluated, so nothing
// here refers to the libraries' symbols, and the program does not link them).
using ImreadFunction = cv::Mat(const cv::String&, int);
using ImencodeFunction = bool(const cv::String&, cv::InputArray, std::vector<uchar>&,
                              const std::vector<int>&);
using ImdecodeFunction = cv::Mat(cv::InputArray, int);
using CaptureConstructor = void(cv::VideoCapture*, const cv::String&, int);
static_assert(sizeof(static_cast<ImreadFunction*>(&cv::imread)) > 0);
static_assert(sizeof(static_cast<ImencodeFunction*>(&cv::imencode)) > 0);
static_assert(sizeof(static_cast<ImdecodeFunction*>(&cv::imdecode)) > 0);

// A library loaded once, and its symbols; throws RunError naming what is missing.
class LoadedLibrary {
 public:
  explicit LoadedLibrary(const char* soname) : soname_(soname) {}
  template <typename Function>
  Function* Symbol(const char* mangled_name) {
    std::call_once(loaded_, [this] { handle_ = dlopen(soname_, RTLD_NOW | RTLD_LOCAL); });
    if (!handle_) {
      throw RunError(std::string("cannot load OpenCV's ") + soname_ +
                     ", which skiskill reads and writes images and videos with: " + Error());
    }
    void* address = dlsym(handle_, mangled_name);
    if (!address) {
      throw RunError(std::string("OpenCV's ") + soname_ + " has no " + mangled_name +
                     " (another OpenCV than the one skiskill was built with?): " + Error());
    }
    return reinterpret_cast<Function*>(address);
  }

 private:
  static std::string Error() {
    const char* message = dlerror();
    return message ? message : "no reason given";
  }
  const char* soname_;
  std::once_flag loaded_;
  void* handle_ = nullptr;
};

LoadedLibrary& Codecs() {
  static LoadedLibrary library(SKISKILL_IMGCODECS_SONAME);
  return library;
}

LoadedLibrary& Video() {
  static LoadedLibrary library(SKISKILL_VIDEOIO_SONAME);
  return library;
}

// The Itanium C++ ABI names of the functions above, as OpenCV 4.6 exports them (cv::String is
// std::string).
constexpr const char* kImread =
    "_ZN2cv6imreadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi";
constexpr const char* kImencode =
    "_ZN2cv8imencodeERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERKNS_11_InputArrayERSt6"
    "vectorIhSaIhEERKSB_IiSaIiEE";
constexpr const char* kImdecode = "_ZN2cv8imdecodeERKNS_11_InputArrayEi";
constexpr const char* kCaptureConstructor =
    "_ZN2cv12VideoCaptureC1ERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi";

}  // namespace

const char* ImageCodecsLibrary() { return SKISKILL_IMGCODECS_SONAME; }
const char* VideoLibrary() { return SKISKILL_VIDEOIO_SONAME; }

cv::Mat ReadImage(const std::string& path, int flags) {
  static ImreadFunction* const imread = Codecs().Symbol<ImreadFunction>(kImread);
  return imread(path, flags);
}

bool EncodeImage(const std::string& extension, const cv::Mat& image, std::vector<uchar>* bytes,
                 const std::vector<int>& params) {
  static ImencodeFunction* const imencode = Codecs().Symbol<ImencodeFunction>(kImencode);
  return imencode(extension, image, *bytes, params);
}

cv::Mat DecodeImage(const std::vector<uchar>& bytes, int flags) {
  static ImdecodeFunction* const imdecode = Codecs().Symbol<ImdecodeFunction>(kImdecode);
  return imdecode(bytes, flags);
}

// The capture is made by videoio's own constructor in storage of its size; everything after that
// goes through its virtual functions (isOpened, get, read and the destructor are virtual in
// OpenCV 4), so no symbol of videoio is referred to but the constructor's.
// UndefinedBehaviorSanitizer's check of virtual calls (-fsanitize=vptr) would refer to the class's
// typeinfo, which is in videoio: it is off for these few functions (NotVptrChecked).
#if defined(__clang__) || defined(__GNUC__)
#define NotVptrChecked __attribute__((no_sanitize("vptr")))
#else
#define NotVptrChecked
#endif

VideoReader::VideoReader(const std::string& path) {
  static CaptureConstructor* const construct =
      Video().Symbol<CaptureConstructor>(kCaptureConstructor);
  void* storage =
      ::operator new(sizeof(cv::VideoCapture), std::align_val_t(alignof(cv::VideoCapture)));
  // A file no backend can read makes each backend OpenCV tries log its own failure (GStreamer's
  // pipeline, the image-sequence reader's pattern) before the caller can say what is wrong; the
  // caller's message (isOpened() false) is the one a user needs. OpenCV's log level is global:
  // the opens are serialised so that each restores the level it found.
  static std::mutex open_mutex;
  std::lock_guard<std::mutex> lock(open_mutex);
  const cv::utils::logging::LogLevel level =
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    construct(static_cast<cv::VideoCapture*>(storage), path, cv::CAP_ANY);
  } catch (...) {
    cv::utils::logging::setLogLevel(level);
    ::operator delete(storage, std::align_val_t(alignof(cv::VideoCapture)));
    throw;
  }
  cv::utils::logging::setLogLevel(level);
  capture_ = static_cast<cv::VideoCapture*>(storage);
}

NotVptrChecked VideoReader::~VideoReader() {
  capture_->~VideoCapture();
  ::operator delete(capture_, std::align_val_t(alignof(cv::VideoCapture)));
}

NotVptrChecked bool VideoReader::isOpened() const { return capture_->isOpened(); }
NotVptrChecked double VideoReader::get(int property) const { return capture_->get(property); }
NotVptrChecked bool VideoReader::read(cv::Mat* frame) { return capture_->read(*frame); }

}  // namespace skiskill
