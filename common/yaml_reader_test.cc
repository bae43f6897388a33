#include "common/yaml_reader.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "tests/temp_folder.h"

namespace fs = std::filesystem;
using namespace skiskill;

namespace {

std::string Write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// Loads `text` as a file and reads it with `read`; requires an InputError that names the file and
// contains `fragment`.
template <typename Read>
void ExpectError(const fs::path& dir, const std::string& text, const std::string& fragment,
                 Read read) {
  const std::string path = Write(dir, "input.yaml", text);
  try {
    read(YamlMap(LoadYamlFile(path), path, ""));
    FAIL("expected an InputError containing '" << fragment << "'");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.file() == path);
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
  }
}

void ExpectLoadError(const fs::path& dir, const std::string& text, const std::string& fragment) {
  ExpectError(dir, text, fragment, [](const YamlMap&) {});
}

}  // namespace

TEST_CASE("repeated keys are refused with the file, the line and the key", "[common]") {
  const fs::path dir = FreshTestDir("yaml_duplicates");
  ExpectLoadError(dir, "fps: 30\nseed: 1\nfps: 60\n",
                  "line 3, field fps: duplicate key 'fps' (first at line 1)");
  ExpectLoadError(dir, "render:\n  width: 320\n  texture: {seed: 1, seed: 2}\n",
                  "line 3, field render.texture.seed: duplicate key 'seed'");
  ExpectLoadError(dir, "cells:\n  - {fps: 1}\n  - {fps: 2, fps: 3}\n",
                  "line 3, field cells[1].fps: duplicate key");
  // The same key in two different maps is fine.
  const std::string path = Write(dir, "ok.yaml", "a: {x: 1}\nb: {x: 2}\n");
  const YamlMap root(LoadYamlFile(path), path, "");
  CHECK(root.Map("a").Number("x", 0, 0, 10) == 1);
  CHECK(root.Map("b").Number("x", 0, 0, 10) == 2);
}

TEST_CASE("a file of several YAML documents is refused", "[common]") {
  const fs::path dir = FreshTestDir("yaml_documents");
  ExpectLoadError(dir, "fps: 30\n---\nfps: 60\n", "holds 2 YAML documents");
  // One document with an explicit start marker is one document.
  const std::string path = Write(dir, "one.yaml", "---\nfps: 30\n");
  CHECK(YamlMap(LoadYamlFile(path), path, "").Number("fps", 0, 1, 100) == 30);
}

TEST_CASE("complex keys, deep nesting and oversized files are refused by what they are",
          "[common]") {
  const fs::path dir = FreshTestDir("yaml_structure");
  ExpectLoadError(dir, "fps: 1\n? [a, b]\n: 1\n", "line 2: a key must be plain text, found a list");
  std::string deep_list = "a: " + std::string(40, '[') + std::string(40, ']') + "\n";
  ExpectLoadError(dir, "a: " + std::string(100, '[') + std::string(100, ']') + "\n",
                  "nested deeper than 64 levels");
  // Deep enough for yaml-cpp's own guard (which says "bad file"): still named as nesting.
  ExpectLoadError(dir, "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n",
                  "nested deeper than 64 levels");
  const std::string ok = Write(dir, "ok.yaml", deep_list);
  CHECK_NOTHROW(LoadYamlFile(ok));
  // Alias expansion: 10 levels of 10 uses each is 10^10 values.
  std::string bomb = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    bomb += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 10; ++k) bomb += ", " + prev;
    bomb += "]\n";
  }
  ExpectLoadError(dir, bomb, "counting each use of an alias");
  // A 17 MiB list is refused by its size, before parsing.
  const std::string big_path = (dir / "big.yaml").string();
  {
    std::ofstream big(big_path, std::ios::binary);
    big << "items:\n";
    const std::string line = "  - 0.123456789012345678\n";
    for (std::uintmax_t written = 0; written <= kMaxYamlFileBytes; written += line.size())
      big << line;
  }
  try {
    LoadYamlFile(big_path);
    FAIL("a file over the size limit was parsed");
  } catch (const InputError& e) {
    CHECK(e.file() == big_path);
    CHECK_THAT(e.what(), Catch::Contains("YAML input is limited to 16 MiB"));
  }
  ExpectLoadError(dir, "- 1\n- 2\n", "expected a YAML map at the top level");
  ExpectLoadError(dir, "", "expected a YAML map at the top level");
  CHECK_THROWS_WITH(LoadYamlFile((dir / "absent.yaml").string()),
                    Catch::Contains("absent.yaml") && Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(LoadYamlFile(dir.string()), Catch::Contains("cannot open"));
}

TEST_CASE("a value of the wrong shape names the file and line, never a bad conversion",
          "[common]") {
  const fs::path dir = FreshTestDir("yaml_shapes");
  ExpectError(dir, "a: 1\nfps: {x: 1}\n", "line 2, field fps: expected a number in [1, 100]",
              [](const YamlMap& m) { m.Number("fps", 0, 1, 100); });
  ExpectError(dir, "fps: [1, 2]\n", "expected a number in [1, 100], found a list",
              [](const YamlMap& m) { m.Number("fps", 0, 1, 100); });
  ExpectError(dir, "fps: fast\n", "found 'fast'",
              [](const YamlMap& m) { m.Number("fps", 0, 1, 100); });
  ExpectError(dir, "n: {x: 1}\n", "line 1, field n: expected a whole number",
              [](const YamlMap& m) { m.Integer("n", 0, 1, 100); });
  ExpectError(dir, "n: 99999999999999999999\n", "expected a whole number in [1, 100]",
              [](const YamlMap& m) { m.Integer("n", 0, 1, 100); });
  ExpectError(dir, "n: 2.5\n", "found '2.5'", [](const YamlMap& m) { m.Integer("n", 0, 1, 100); });
  ExpectError(dir, "b: [true]\n", "line 1, field b: expected true or false",
              [](const YamlMap& m) { m.Boolean("b", false); });
  ExpectError(dir, "s: {x: 1}\n", "line 1, field s: expected a text value, found a map",
              [](const YamlMap& m) { m.String("s", ""); });
  ExpectError(dir, "m: 3\n", "line 1, field m: expected a map of keys, found text",
              [](const YamlMap& m) { m.Map("m"); });
  ExpectError(dir, "v:\n  - 1\n  - {x: 2}\n  - 3\n", "line 3, field v[1]: expected a number",
              [](const YamlMap& m) { m.Numbers("v", {}, 3, 0, 10); });
  ExpectError(dir, "v: [1, 2, 30]\n", "field v[2]: expected a number in [0, 10], found 30",
              [](const YamlMap& m) { m.Numbers("v", {}, 3, 0, 10); });
  ExpectError(dir, "v: [1, .nan, 3]\n", "field v[1]",
              [](const YamlMap& m) { m.Numbers("v", {}, 3, 0, 10); });
  ExpectError(dir, "v: [1, 2]\n", "expected a list of 3 numbers in [0, 10], found 2",
              [](const YamlMap& m) { m.Numbers("v", {}, 3, 0, 10); });
  ExpectError(dir, "a: 1\n", "field b: missing", [](const YamlMap& m) { m.Require({"a", "b"}); });
}

TEST_CASE("a list of names is read item by item, a bad item named by its line", "[common]") {
  const fs::path dir = FreshTestDir("yaml_string_list");
  const std::string path = Write(dir, "ok.yaml", "order: [b, a, 3]\nempty: []\n");
  const YamlMap root(LoadYamlFile(path), path, "");
  CHECK(root.StringList("order") == std::vector<std::string>{"b", "a", "3"});
  CHECK(root.StringList("empty").empty());
  CHECK(root.StringList("absent").empty());
  CHECK(root.ItemWhere("order", 1) == "line 1, field order[1]");
  ExpectError(dir, "order:\n  - a\n  - [b, c]\n", "line 3, field order[1]: expected a text value",
              [](const YamlMap& m) { m.StringList("order"); });
  ExpectError(dir, "order: a\n", "line 1, field order: expected a list of text values",
              [](const YamlMap& m) { m.StringList("order"); });
}

TEST_CASE("a stray ',' that yaml-cpp would never return from is refused by line", "[common]") {
  const fs::path dir = FreshTestDir("yaml_stray_comma");
  // Each of these hangs yaml-cpp 0.7's parser (found by fuzzing).
  for (const char* text : {",", "  ,", "# c\n,name: x\n", "---\n,", "--- ,", "&a ,", "!!map ,",
                           "\"x\"\n,", "[1]\n,", "'x'\n,", "name: r\n adder 'x', y\n,  z: {t"}) {
    INFO(text);
    ExpectLoadError(dir, text, "a ',' outside a [list] or {map}");
  }
  // Commas where YAML allows them still read.
  const std::string path = Write(dir, "ok.yaml",
                                 "name: say 'hi', then go\nlist: [1, 2]\nmap: {a: 1, b: 2}\n"
                                 "text: |\n  one\n  , two\nquoted: \"a, b\"\n");
  const YamlMap root(LoadYamlFile(path), path, "");
  CHECK(root.String("name", "") == "say 'hi', then go");
  CHECK(root.String("quoted", "") == "a, b");
}
