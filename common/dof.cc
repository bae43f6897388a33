#include "common/dof.h"

#include <stdexcept>

namespace skiskill {

std::optional<int> DofIndex(std::string_view name) {
  for (int i = 0; i < kNumDofs; ++i) {
    if (kDofNames[i] == name) return i;
  }
  return std::nullopt;
}

int DofIndexOrDie(std::string_view name) {
  const std::optional<int> index = DofIndex(name);
  if (!index) throw std::out_of_range("not a DOF name: " + std::string(name));
  return *index;
}

}  // namespace skiskill
