// Body model reader (LoadBodyModel): the YAML part. The input is written in body/model/ of the
// workspace, where meshes/ links to the source tree's meshes, so a model naming meshes/*.obj loads
// them with assimp like the real one. Mesh paths that leave that folder for devices or /proc are
// skipped (a read of /dev/zero never ends; that is not the YAML reader's business).
// Anything but InputError or RunError escaping LoadBodyModel is a finding (yaml-cpp's own
// exceptions did: fuzz/regressions/body_model/).
#include "body/body_model.h"
#include "fuzz/fuzz_support.h"

using namespace skiskill;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = fuzz::AsText(data, size);
  if (text.find("/dev") != text.npos || text.find("/proc") != text.npos ||
      text.find("/sys") != text.npos)
    return 0;
  const std::string path = fuzz::WriteInput("body/model/fuzz_model.yaml", text);
  BodyModel model;
  if (!fuzz::Expected([&] { model = LoadBodyModel(path); })) return 0;
  for (int i = 0; i < kNumParts; ++i) {
    if (i > 0 && (model.parts[i].parent < 0 || model.parts[i].parent >= i))
      fuzz::Fail("LoadBodyModel: a parent does not precede its child");
  }
  for (const JointLimit& limit : model.limits) {
    if (!(limit.lower <= limit.upper)) fuzz::Fail("LoadBodyModel: a limit with lower > upper");
  }
  return 0;
}
