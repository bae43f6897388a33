// camera.json reader (CameraFromJsonText, what ReadCameraJson does after reading the file).
// Property: a camera that reads, written with CameraToJson and read again, is bit-identical (size,
// intrinsics, fps and every entry of cam_from_world).
//
// Open finding (fuzz/regressions/README.md): the translation of cam_from_world is recomputed
// through two inversions and comes back a few ulp off for a rotated camera. Under
// SKISKILL_FUZZ_TOLERATE_OPEN=1 the translation need only agree to 1e-5 relative (the reader accepts rotations 1e-6 off
// orthonormal, which the inversions then spread into the translation). And a whole width or
// height beyond INT_MAX reaches static_cast<int> (undefined behaviour): skipped. And a number
// too large for a double (1e4002) escapes the parse as nlohmann::json::out_of_range: expected.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <climits>
#include <nlohmann/json.hpp>

#include "body/camera.h"
#include "fuzz/fuzz_support.h"

using namespace skiskill;

namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(fuzz::AsText(data, size));
  if (fuzz::TolerateOpenFindings()) {
    const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
    if (json.is_object()) {
      for (const char* key : {"width", "height"}) {
        if (json.contains(key) && json[key].is_number() &&
            std::abs(json[key].get<double>()) > static_cast<double>(INT_MAX))
          return 0;
      }
    }
  }
  Camera first;
  try {
    if (!fuzz::Expected([&] { first = CameraFromJsonText(text, "camera.json"); })) return 0;
  } catch (const nlohmann::json::out_of_range&) {  // open: a number too large to parse (1e4002)
    if (!fuzz::TolerateOpenFindings()) throw;
    return 0;
  }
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
      if (c == 3 && r < 3 && fuzz::TolerateOpenFindings() &&
          std::abs(a(r, c) - b(r, c)) <= 1e-5 * std::max({1.0, std::abs(a(r, c)), std::abs(b(r, c))}))
        continue;
      if (!SameBits(a(r, c), b(r, c))) {
        char message[200];
        std::snprintf(message, sizeof(message),
                      "camera round trip: cam_from_world(%d, %d) %.17g became %.17g", r, c,
                      a(r, c), b(r, c));
        fuzz::Fail(message + ("\n" + written));
      }
    }
  }
  return 0;
}
