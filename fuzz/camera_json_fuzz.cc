// camera.json reader (CameraFromJsonText, what ReadCameraJson does after reading the file).
// Property: a camera that reads, written with CameraToJson and read again, is the same camera:
// size, intrinsics and fps bit-identical, and every entry of cam_from_world equal to 1e-12
// relative. (The file holds world_from_cam, the program cam_from_world: the translation passes
// through two inversions and may come back a few ulp off, which no bit-exact test can demand. The
// reader used to keep a rotation up to 1e-6 off orthonormal, so that the inversions moved the
// camera centre by up to 1e-6 relative:
// fuzz/regressions/camera_json/rotated-translation-drifts.json. It now uses the nearest rotation.)
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "body/camera.h"
#include "fuzz/fuzz_support.h"

using namespace skiskill;

namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(fuzz::AsText(data, size));
  Camera first;
  if (!fuzz::Expected([&] { first = CameraFromJsonText(text, "camera.json"); })) return 0;
  const std::string written = CameraToJson(first);
  Camera second;
  try {
    second = CameraFromJsonText(written, "camera.json (written)");
  } catch (const InputError& e) {
    fuzz::Fail(std::string("CameraToJson's output does not read again: ") + e.what() + "\n" +
               written);
  }
  if (first.width != second.width || first.height != second.height ||
      !SameBits(first.fx, second.fx) || !SameBits(first.fy, second.fy) ||
      !SameBits(first.cx, second.cx) || !SameBits(first.cy, second.cy) ||
      !SameBits(first.fps, second.fps))
    fuzz::Fail("camera round trip: size, intrinsics or fps differ\n" + written);
  const Eigen::Matrix4d a = first.cam_from_world.matrix(), b = second.cam_from_world.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!(std::abs(a(r, c) - b(r, c)) <=
            1e-12 * std::max({1.0, std::abs(a(r, c)), std::abs(b(r, c))}))) {
        char message[200];
        std::snprintf(message, sizeof(message),
                      "camera round trip: cam_from_world(%d, %d) %.17g became %.17g", r, c, a(r, c),
                      b(r, c));
        fuzz::Fail(message + ("\n" + written));
      }
    }
  }
  return 0;
}
