#include "evaluator/weights_file.h"

#include "common/dof.h"
#include "common/error.h"
#include "common/yaml_reader.h"

namespace skiskill {

Weights ReadWeightsFile(const std::string& path) {
  const YamlMap root(LoadYamlFile(path), path, "");
  root.AllowOnly({"alpha", "beta"});
  Weights w;
  const YamlMap alpha = root.Map("alpha");
  for (const std::string& key : alpha.Keys()) {
    int index = -1;
    for (int i = 0; i < 4; ++i) {
      if (kLegPairs[i].motion == key) index = i;
    }
    if (index < 0)
      throw InputError(path, alpha.Where(key.c_str()),
                       "unknown motion (edging, hip_flexion, hip_twist, knee_flexion)");
    w.alpha[index] = alpha.Number(key.c_str(), 0, -100, 100);
  }
  const YamlMap beta = root.Map("beta");
  for (const std::string& key : beta.Keys()) {
    int index = -1;
    for (int i = 0; i < 11; ++i) {
      if (kSmoothnessMotions[i] == key) index = i;
    }
    if (index < 0)
      throw InputError(path, beta.Where(key.c_str()), "not one of the 11 smoothness motions");
    w.beta[index] = beta.Number(key.c_str(), 0, -100, 100);
  }
  // A score that weighs nothing is 0 for everyone, and its ranking mere name order.
  bool any = false;
  for (double a : w.alpha) any = any || a != 0;
  for (double b : w.beta) any = any || b != 0;
  if (!any) {
    throw InputError(path, "",
                     "every weight is 0 or absent: the score would be 0 for every skier and its "
                     "ranking mere name order; give at least one weight under alpha or beta");
  }
  return w;
}

}  // namespace skiskill
