// How much of the body the tracker's foreground finds, against the renderer's part ids.
//
//   foreground_study [--every N] [--close PX] [--sigmas K] [--min-grey G] [--picture PNG] CLIP...
//
// CLIP is a frames folder written by `skiskill render` (frames/ and parts/). For every N-th frame
// (default 10) it prints, over those frames: the body's pixels the mask misses (in all, in the
// body's upper third, per part), the mask's pixels off the body (as a share of the body's), and
// the mask's IoU with the body, and the mean foreground probability on the body's upper third and
// the rest; --picture writes frame 0 cropped round the body, its missed pixels red and the mask's
// pixels off it blue. A study tool, not a test: docs/tracker.md quotes it.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "body/body_model.h"
#include "render/sequence.h"
#include "tracker/foreground.h"
#include "tracker/frame_source.h"

using namespace skiskill;

namespace {

struct Counts {
  double body = 0, missed = 0, extra = 0, upper = 0, upper_missed = 0;
  double part[kNumParts] = {}, part_missed[kNumParts] = {};
  double p_upper = 0, p_lower = 0, lower = 0;  // summed foreground probability on the body
};

void Study(const std::string& clip, const ForegroundOptions& options, int every,
           const std::string& picture) {
  std::unique_ptr<FrameSource> source = OpenFramesFolder(clip);
  const BackgroundModel background = EstimateBackground(source.get(), options);
  Counts n;
  for (int i = 0; i < source->size(); i += every) {
    const std::filesystem::path dir(clip);
    const cv::Mat grey =
        cv::imread((dir / "frames" / FrameFileName(i, ".png")).string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat parts =
        cv::imread((dir / "parts" / FrameFileName(i, ".png")).string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty() || parts.empty()) {
      std::fprintf(stderr, "%s: frame %d or its parts image is unreadable\n", clip.c_str(), i);
      std::exit(2);
    }
    cv::Mat mask;
    cv::Mat probability;
    Foreground(grey, background, options, &mask, &probability);
    const cv::Rect box = cv::boundingRect(parts > 0);
    if (!picture.empty() && i == 0) {  // frame 0, red: body missed, blue: mask off the body
      cv::Mat out;
      cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
      out.setTo(cv::Scalar(0, 0, 255), (parts > 0) & (mask == 0));
      out.setTo(cv::Scalar(255, 0, 0), (parts == 0) & (mask > 0));
      const cv::Rect around =
          (box + cv::Size(40, 40) - cv::Point(20, 20)) & cv::Rect(0, 0, out.cols, out.rows);
      cv::imwrite(picture, out(around));
    }
    for (int r = 0; r < grey.rows; ++r) {
      for (int c = 0; c < grey.cols; ++c) {
        const int id = parts.at<std::uint8_t>(r, c);
        const bool fg = mask.at<std::uint8_t>(r, c) != 0;
        if (id == 0) {
          n.extra += fg;
          continue;
        }
        n.body += 1;
        n.missed += !fg;
        n.part[id - 1] += 1;
        n.part_missed[id - 1] += !fg;
        const double p = probability.at<float>(r, c);
        if (r >= box.y + box.height / 3) {
          n.lower += 1;
          n.p_lower += p;
        }
        if (r < box.y + box.height / 3) {
          n.p_upper += p;
          n.upper += 1;
          n.upper_missed += !fg;
        }
      }
    }
  }
  std::printf(
      "%s\n  missed %.1f%% (upper third %.1f%%), extra %.1f%%, IoU %.3f, mean foreground "
      "probability on the body: upper third %.2f, the rest %.2f\n  per part:",
      clip.c_str(), 100 * n.missed / n.body, 100 * n.upper_missed / n.upper, 100 * n.extra / n.body,
      (n.body - n.missed) / (n.body + n.extra), n.p_upper / n.upper, n.p_lower / n.lower);
  for (int p = 0; p < kNumParts; ++p)
    if (n.part[p] > 0)
      std::printf(" %.*s %.0f%%", static_cast<int>(kPartNames[p].size()), kPartNames[p].data(),
                  100 * n.part_missed[p] / n.part[p]);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  ForegroundOptions options;
  int every = 10;
  std::string picture;  // frame 0 of the last clip, the misses and extras painted
  std::vector<std::string> clips;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--every" && has_value) {
      every = std::atoi(argv[++a]);
    } else if (arg == "--close" && has_value) {
      options.close_px = std::atoi(argv[++a]);
    } else if (arg == "--sigmas" && has_value) {
      options.threshold_sigmas = std::atof(argv[++a]);
    } else if (arg == "--picture" && has_value) {
      picture = argv[++a];
    } else if (arg == "--min-grey" && has_value) {
      options.min_threshold_grey = std::atof(argv[++a]);
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "foreground_study: unknown option %s\n", arg.c_str());
      return 2;
    } else {
      clips.push_back(arg);
    }
  }
  std::string why;
  if (clips.empty() || every < 1 || !options.Check(&why)) {
    std::fprintf(stderr,
                 "usage: foreground_study [--every N] [--close PX] [--sigmas K] "
                 "[--min-grey G] [--picture PNG] CLIP...  %s\n",
                 why.c_str());
    return 2;
  }
  for (const std::string& clip : clips) Study(clip, options, every, picture);
  return 0;
}
