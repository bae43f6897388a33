#include "common/yaml_reader.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace skiskill {
namespace {

std::string Range(double lower, double upper) {
  std::ostringstream out;
  out << "[" << lower << ", " << upper << "]";
  return out.str();
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw InputError(path, "line " + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path, "", "expected a YAML map at the top level");
  return root;
}

YamlMap::YamlMap(YAML::Node node, std::string path, std::string prefix)
    : node_(std::move(node)), path_(std::move(path)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(path_, "line " + std::to_string(node_.Mark().line + 1) + ", field " + prefix_,
                     "expected a map of keys");
  }
}

std::string YamlMap::Where(const char* key) const {
  const YAML::Node value = node_ && node_.IsMap() ? node_[key] : YAML::Node();
  const YAML::Mark mark = value ? value.Mark() : (node_ ? node_.Mark() : YAML::Mark());
  const std::string field = prefix_.empty() ? key : prefix_ + "." + key;
  return (mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ", " : "") + "field " + field;
}

void YamlMap::AllowOnly(std::initializer_list<const char*> allowed) const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    bool known = false;
    std::string list;
    for (const char* name : allowed) {
      known = known || key == name;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    if (!known) {
      const std::string field = prefix_.empty() ? key : prefix_ + "." + key;
      throw InputError(path_,
                       "line " + std::to_string(entry.first.Mark().line + 1) + ", field " + field,
                       "unknown key (allowed here: " + list + ")");
    }
  }
}

bool YamlMap::Has(const char* key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  if (node_ && node_.IsMap()) {
    for (const auto& entry : node_) keys.push_back(entry.first.as<std::string>());
  }
  return keys;
}

double YamlMap::Number(const char* key, double fallback, double lower, double upper) const {
  if (!Has(key)) return fallback;
  double value = 0;
  try {
    value = node_[key].as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(path_, Where(key), "expected a number in " + Range(lower, upper));
  }
  if (!std::isfinite(value) || value < lower || value > upper) {
    throw InputError(
        path_, Where(key),
        "expected a number in " + Range(lower, upper) + ", found " + node_[key].as<std::string>());
  }
  return value;
}

int YamlMap::Integer(const char* key, int fallback, int lower, int upper) const {
  if (!Has(key)) return fallback;
  int value = 0;
  try {
    value = node_[key].as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(path_, Where(key), "expected a whole number in " + Range(lower, upper));
  }
  if (value < lower || value > upper) {
    throw InputError(
        path_, Where(key),
        "expected a whole number in " + Range(lower, upper) + ", found " + std::to_string(value));
  }
  return value;
}

bool YamlMap::Boolean(const char* key, bool fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError(path_, Where(key), "expected true or false");
  }
}

std::string YamlMap::String(const char* key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  if (!node_[key].IsScalar()) throw InputError(path_, Where(key), "expected a text value");
  return node_[key].as<std::string>();
}

std::string YamlMap::Choice(const char* key, const std::string& fallback,
                            std::initializer_list<const char*> choices) const {
  const std::string value = String(key, fallback);
  std::string list;
  for (const char* choice : choices) {
    if (value == choice) return value;
    list += (list.empty() ? "" : ", ") + std::string(choice);
  }
  throw InputError(path_, Where(key), "expected one of " + list + ", found '" + value + "'");
}

std::vector<double> YamlMap::Numbers(const char* key, std::vector<double> fallback, size_t size,
                                     double lower, double upper) const {
  if (!Has(key)) return fallback;
  const YAML::Node list = node_[key];
  if (!list.IsSequence() || (size > 0 && list.size() != size)) {
    throw InputError(path_, Where(key),
                     "expected a list of " + (size > 0 ? std::to_string(size) + " " : "") +
                         "numbers in " + Range(lower, upper));
  }
  std::vector<double> values;
  for (const YAML::Node& item : list) {
    double value = 0;
    try {
      value = item.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(path_, Where(key), "expected numbers in " + Range(lower, upper));
    }
    if (!std::isfinite(value) || value < lower || value > upper) {
      throw InputError(path_, Where(key), "expected numbers in " + Range(lower, upper));
    }
    values.push_back(value);
  }
  return values;
}

YamlMap YamlMap::Map(const char* key) const {
  return YamlMap(Has(key) ? node_[key] : YAML::Node(), path_,
                 prefix_.empty() ? key : prefix_ + "." + key);
}

std::vector<YamlMap> YamlMap::MapList(const char* key) const {
  std::vector<YamlMap> maps;
  if (!Has(key)) return maps;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) throw InputError(path_, Where(key), "expected a list");
  const std::string field = prefix_.empty() ? key : prefix_ + "." + key;
  for (size_t i = 0; i < list.size(); ++i)
    maps.emplace_back(list[i], path_, field + "[" + std::to_string(i) + "]");
  return maps;
}

}  // namespace skiskill
