// Strict reading of YAML configuration (scenarios, ladders, sweeps, body models): every key must be
// known and appear once, every value of the right type and within range; errors name the file, the
// line and what is allowed. Callers read values only through YamlMap's typed accessors (never
// yaml-cpp's as<>()), so no input can surface as a raw "bad conversion".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace skiskill {

// YAML input files larger than this are refused before parsing (a configuration file is a few
// kilobytes; this bounds parse time and memory).
inline constexpr std::uintmax_t kMaxYamlFileBytes = 16u << 20;  // 16 MiB
// Maps and lists nested deeper than this are refused (the deepest file skiskill reads has 4).
inline constexpr int kMaxYamlDepth = 64;
// Nodes visited (aliases counted each time they are used) before a file is refused: bounds the
// cost of alias expansion ("billion laughs").
inline constexpr int kMaxYamlNodes = 1000000;

class YamlMap {
 public:
  // node must be a map (or null/absent: then every Get returns its default). `path` is the file
  // for messages, `prefix` the dotted name of this map ("slalom", "render.texture").
  YamlMap(YAML::Node node, std::string path, std::string prefix);

  // Throws InputError for any key not in `allowed`.
  void AllowOnly(std::initializer_list<const char*> allowed) const;
  // Throws InputError ("missing") for any of `keys` that is absent or null.
  void Require(std::initializer_list<const char*> keys) const;

  bool Has(const char* key) const;
  // Each typed accessor returns `fallback` when the key is absent or null, and throws InputError
  // naming the file, the line and the field for a value of the wrong type or out of range.
  double Number(const char* key, double fallback, double lower, double upper) const;
  int Integer(const char* key, int fallback, int lower, int upper) const;
  bool Boolean(const char* key, bool fallback) const;
  // A scalar (text, or a number read as its text).
  std::string String(const char* key, const std::string& fallback) const;
  // One of `choices`.
  std::string Choice(const char* key, const std::string& fallback,
                     std::initializer_list<const char*> choices) const;
  // A list of `size` numbers (any number of them when size is 0), each finite and in
  // [lower, upper]; a bad item is named by its own line and index ("field key[2]").
  std::vector<double> Numbers(const char* key, std::vector<double> fallback, size_t size,
                              double lower, double upper) const;
  // A list of scalars (absent: empty); a map or list as an item is named by its line and index.
  std::vector<std::string> StringList(const char* key) const;
  // "line N, field prefix.key[index]" for messages about one item of the list at key.
  std::string ItemWhere(const char* key, size_t index) const;
  YamlMap Map(const char* key) const;
  // A list of maps (absent: empty).
  std::vector<YamlMap> MapList(const char* key) const;
  // The keys in file order (LoadYamlFile has made sure each is plain text and appears once).
  std::vector<std::string> Keys() const;
  YAML::Node node() const { return node_; }
  const std::string& path() const { return path_; }
  // "line N, field prefix.key" for messages about key.
  std::string Where(const char* key) const;

 private:
  std::string Field(const char* key) const;

  YAML::Node node_;
  std::string path_;
  std::string prefix_;
};

// Loads a YAML file whose top level is a map. Throws InputError naming the file (and the line
// where there is one) for: an unreadable file, one larger than kMaxYamlFileBytes, invalid YAML,
// more than one document, a key that is not plain text (`? [a, b]`), a key repeated in one map
// (YAML would keep the first silently), nesting deeper than kMaxYamlDepth, alias expansion past
// kMaxYamlNodes, or a top level that is not a map.
YAML::Node LoadYamlFile(const std::string& path);

}  // namespace skiskill
