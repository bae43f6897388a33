// Strict reading of YAML configuration (scenarios, ladders, sweeps): every key must be known,
// every value of the right type and within range; errors name the file, the line and what is
// allowed.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

namespace skiskill {

class YamlMap {
 public:
  // node must be a map (or null/absent: then every Get returns its default). `path` is the file
  // for messages, `prefix` the dotted name of this map ("slalom", "render.texture").
  YamlMap(YAML::Node node, std::string path, std::string prefix);

  // Throws InputError for any key not in `allowed`.
  void AllowOnly(std::initializer_list<const char*> allowed) const;

  bool Has(const char* key) const;
  double Number(const char* key, double fallback, double lower, double upper) const;
  int Integer(const char* key, int fallback, int lower, int upper) const;
  bool Boolean(const char* key, bool fallback) const;
  std::string String(const char* key, const std::string& fallback) const;
  // One of `choices`.
  std::string Choice(const char* key, const std::string& fallback,
                     std::initializer_list<const char*> choices) const;
  std::vector<double> Numbers(const char* key, std::vector<double> fallback, size_t size,
                              double lower, double upper) const;
  YamlMap Map(const char* key) const;
  // A list of maps (absent: empty).
  std::vector<YamlMap> MapList(const char* key) const;
  std::vector<std::string> Keys() const;
  YAML::Node node() const { return node_; }
  const std::string& path() const { return path_; }
  // "line N, field prefix.key" for messages about key.
  std::string Where(const char* key) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::string prefix_;
};

// Loads a YAML file whose top level is a map; throws InputError naming the file for an unreadable
// file or invalid YAML.
YAML::Node LoadYamlFile(const std::string& path);

}  // namespace skiskill
