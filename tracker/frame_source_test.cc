#include "tracker/frame_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "body/camera.h"
#include "common/error.h"
#include "common/files.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

Camera SmallCamera() {
  Camera camera = DefaultCamera().Scaled(0.1);  // 64x48
  camera.fps = 30;
  return camera;
}

// A frames folder with the given frame file names, frame k filled with grey 10 k.
fs::path WriteFolder(const std::string& test, const std::vector<std::string>& names) {
  const fs::path dir = FreshTestDir(test);
  fs::create_directories(dir / "frames");
  WriteFileAtomically(dir / "camera.json", CameraToJson(SmallCamera()));
  for (size_t k = 0; k < names.size(); ++k) {
    cv::imwrite((dir / "frames" / names[k]).string(),
                cv::Mat(48, 64, CV_8U, cv::Scalar(static_cast<double>(10 * k))));
  }
  return dir;
}

void ExpectOpenError(const fs::path& dir, const std::string& file, const std::string& fragment) {
  try {
    OpenFramesFolder(dir.string());
    FAIL("expected an InputError containing '" << fragment << "'");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.file() == file);
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
  }
}

// Runs `body` with stderr redirected to a file; returns what it wrote.
template <typename Body>
std::string CaptureStderr(const fs::path& file, Body body) {
  std::fflush(stderr);
  const int saved = dup(2);
  const int fd = open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(fd, 2);
  close(fd);
  try {
    body();
  } catch (...) {
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    throw;
  }
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("a frames folder of consecutive zero-padded frames reads in order", "[tracker]") {
  const fs::path dir = WriteFolder("frames_ok", {"000000.png", "000001.png", "000002.png"});
  std::ofstream(dir / "frames" / ".DS_Store") << "hidden entries are ignored";
  auto source = OpenFramesFolder(dir.string());
  CHECK(source->size() == 3);
  CHECK(source->camera().fps == 30);
  cv::Mat grey;
  for (int k = 0; k < 3; ++k) {
    REQUIRE(source->Next(&grey));
    CHECK(grey.at<uint8_t>(5, 5) == 10 * k);
  }
  CHECK_FALSE(source->Next(&grey));
}

TEST_CASE("a missing frame is refused naming the first one missing", "[tracker]") {
  const fs::path gap = WriteFolder(
      "frames_gap", {"000000.png", "000001.png", "000002.png", "000004.png", "000005.png"});
  ExpectOpenError(gap, (gap / "frames" / "000003.png").string(),
                  "missing: frames must be consecutive from 000000.png (5 frames found, the last "
                  "000005.png)");
  const fs::path first = WriteFolder("frames_no_first", {"000001.png", "000002.png"});
  ExpectOpenError(first, (first / "frames" / "000000.png").string(), "missing");
}

TEST_CASE("frame names off the NNNNNN.png contract are refused naming the file", "[tracker]") {
  // Unpadded names sort as text (0, 1, 10, 11, ..., 2): refused rather than read out of order.
  std::vector<std::string> unpadded;
  for (int i = 0; i < 16; ++i) unpadded.push_back(std::to_string(i) + ".png");
  const fs::path dir = WriteFolder("frames_unpadded", unpadded);
  ExpectOpenError(dir, (dir / "frames" / "0.png").string(),
                  "not a frame name: frames are frames/NNNNNN.png, six digits, zero-padded");
  const fs::path jpg = WriteFolder("frames_jpg", {"000000.png", "000001.jpg"});
  ExpectOpenError(jpg, (jpg / "frames" / "000001.jpg").string(), "not a frame name");
  const fs::path long_name = WriteFolder("frames_seven_digits", {"000000.png", "0000001.png"});
  ExpectOpenError(long_name, (long_name / "frames" / "0000001.png").string(), "not a frame name");
  const fs::path sub = WriteFolder("frames_subfolder", {"000000.png"});
  fs::create_directories(sub / "frames" / "000001.png");
  ExpectOpenError(sub, (sub / "frames" / "000001.png").string(), "not a readable file");
}

TEST_CASE("a link loop or unreadable entry in a frames folder is an input error", "[tracker]") {
  const fs::path loop = WriteFolder("frames_link_loop", {"000000.png"});
  fs::create_symlink("000001.png", loop / "frames" / "000001.png");  // points at itself
  ExpectOpenError(loop, (loop / "frames" / "000001.png").string(), "not a readable file (");
  const fs::path broken = WriteFolder("frames_broken_link", {"000000.png"});
  fs::create_symlink(broken / "nowhere.png", broken / "frames" / "000001.png");
  ExpectOpenError(broken, (broken / "frames" / "000001.png").string(), "not a readable file");
  const fs::path looped_dir = WriteFolder("frames_dir_loop", {});
  fs::remove_all(looped_dir / "frames");
  fs::create_directory_symlink("frames", looped_dir / "frames");
  ExpectOpenError(looped_dir, looped_dir.string(), "no frames/ folder");
  if (geteuid() != 0) {  // root reads any folder
    const fs::path locked = WriteFolder("frames_unlistable", {"000000.png"});
    fs::permissions(locked / "frames", fs::perms::none);
    ExpectOpenError(locked, (locked / "frames").string(), "cannot list the frames folder");
    fs::permissions(locked / "frames", fs::perms::owner_all);
  }
}

TEST_CASE("a video's frame rate: the camera's, with a warning when the container disagrees",
          "[tracker]") {
  const fs::path dir = WriteFolder("frames_video_fps", {});
  const fs::path video = dir / "clip.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25,
                           cv::Size(64, 48), false);
    REQUIRE(writer.isOpened());
    for (int i = 0; i < 3; ++i) writer.write(cv::Mat(48, 64, CV_8U, cv::Scalar(100)));
  }
  std::unique_ptr<FrameSource> source;
  const std::string warning = CaptureStderr(dir / "stderr.txt", [&] {
    source = OpenFrames(video.string(), (dir / "camera.json").string());
  });
  CHECK(source->camera().fps == 30);
  CHECK_THAT(warning, Catch::Contains("the video says 25 fps, the camera says 30 fps; using the "
                                      "camera's 30 fps"));
  // Within 1%: no warning.
  Camera agreeing = SmallCamera();
  agreeing.fps = 25.1;
  const std::string quiet =
      CaptureStderr(dir / "stderr2.txt", [&] { source = OpenVideo(video.string(), agreeing); });
  CHECK(quiet.empty());
  CHECK(source->camera().fps == 25.1);
  // A camera with no rate takes the container's.
  Camera unknown = SmallCamera();
  unknown.fps = 0;
  CHECK(OpenVideo(video.string(), unknown)->camera().fps == Approx(25).margin(1e-9));
}

TEST_CASE("a camera file that cannot be read is named as such", "[tracker]") {
  const fs::path dir = WriteFolder("frames_video_camera", {});
  const fs::path video = dir / "clip.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30,
                           cv::Size(64, 48), false);
    REQUIRE(writer.isOpened());
    writer.write(cv::Mat(48, 64, CV_8U, cv::Scalar(100)));
  }
  try {
    OpenFrames(video.string(), "/nonexistent/camera.json");
    FAIL("a missing --camera file was accepted");
  } catch (const InputError& e) {
    CHECK(e.file() == "/nonexistent/camera.json");
    CHECK_THAT(e.what(), Catch::Contains("cannot read the camera file"));
  }
  // A frames folder is read with its own camera.json: another named beside it is refused, not
  // ignored.
  try {
    OpenFrames(dir.string(), (dir / "camera.json").string());
    FAIL("--camera with a frames folder was accepted");
  } catch (const InputError& e) {
    CHECK(e.file() == (dir / "camera.json").string());
    CHECK_THAT(e.what(), Catch::Contains("is for a video"));
  }
  fs::remove(dir / "camera.json");
  CHECK_THROWS_WITH(OpenFrames(video.string(), ""), Catch::Contains("a video needs a camera"));
}

TEST_CASE("a span of a clip reads its frames from the first asked, and reopens whole or as a span",
          "[tracker]") {
  const fs::path dir = WriteFolder("frames_span", {"000000.png", "000001.png", "000002.png",
                                                   "000003.png", "000004.png", "000005.png"});
  auto span = SliceFrames(OpenFramesFolder(dir.string()), 2, 3);
  CHECK(span->size() == 3);
  cv::Mat grey;
  for (int k = 2; k < 5; ++k) {
    REQUIRE(span->Next(&grey));
    CHECK(grey.at<uint8_t>(5, 5) == 10 * k);
  }
  CHECK_FALSE(span->Next(&grey));
  auto again = span->Reopen();
  REQUIRE(again->Next(&grey));
  CHECK(grey.at<uint8_t>(5, 5) == 20);
  auto whole = span->ReopenWholeClip();  // for the background: all of the clip
  CHECK(whole->size() == 6);
  REQUIRE(whole->Next(&grey));
  CHECK(grey.at<uint8_t>(5, 5) == 0);
  // To the end, and past it.
  CHECK(SliceFrames(OpenFramesFolder(dir.string()), 4, -1)->size() == 2);
  CHECK(SliceFrames(OpenFramesFolder(dir.string()), 4, 10)->size() == 2);
  // A span that starts past the clip's end, or asks for nothing, is refused by name.
  auto past = SliceFrames(OpenFramesFolder(dir.string()), 9, -1);
  CHECK(past->size() == 0);
  CHECK_THROWS_WITH(past->Next(&grey), Catch::Contains("--first-frame") &&
                                           Catch::Contains("the clip has 6 frames"));
  CHECK_THROWS_WITH(SliceFrames(OpenFramesFolder(dir.string()), -1, 2),
                    Catch::Contains("--first-frame"));
  CHECK_THROWS_WITH(SliceFrames(OpenFramesFolder(dir.string()), 0, 0),
                    Catch::Contains("--frame-count"));
}
