// A whole field as a finite number, for the small text formats the CLI reads (markers.csv, the
// fit page's poses): nullopt when the field is empty, has anything after the number, or is not
// finite.
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace skiskill {

inline std::optional<double> ParseFiniteNumber(const std::string& field) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(field, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != field.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace skiskill
