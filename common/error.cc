#include "common/error.h"

namespace skiskill {
namespace {

std::string Compose(const std::string& file, const std::string& where, const std::string& what) {
  std::string message;
  for (const std::string* piece : {&file, &where}) {
    if (piece->empty()) continue;
    message.append(*piece);
    message.append(": ");
  }
  message.append(what);
  return message;
}

}  // namespace

InputError::InputError(std::string file, std::string where, const std::string& what)
    : std::runtime_error(Compose(file, where, what)),
      file_(std::move(file)),
      where_(std::move(where)) {}

}  // namespace skiskill
