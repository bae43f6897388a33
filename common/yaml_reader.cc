#include "common/yaml_reader.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"

namespace fs = std::filesystem;

namespace skiskill {
namespace {

std::string Range(double lower, double upper) {
  std::ostringstream out;
  out << "[" << lower << ", " << upper << "]";
  return out.str();
}

std::string Line(const YAML::Node& node) {
  return node && node.Mark().line >= 0 ? "line " + std::to_string(node.Mark().line + 1) : "";
}

std::string LineAndField(const YAML::Node& node, const std::string& field) {
  const std::string line = Line(node);
  return (line.empty() ? "" : line + ", ") + "field " + field;
}

const char* KindName(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsNull()) return "nothing";
  return "text";
}

// Everything LoadYamlFile refuses after parsing: complex or repeated keys, deep nesting, alias
// bombs. `field` is the dotted name of `node` for messages.
class StructureCheck {
 public:
  explicit StructureCheck(const std::string& path) : path_(path) {}

  void Check(const YAML::Node& node, const std::string& field, int depth) {
    if (++visited_ > kMaxYamlNodes) {
      throw InputError(path_, Line(node),
                       "more than " + std::to_string(kMaxYamlNodes) +
                           " values (counting each use of an alias): refused");
    }
    if (depth > kMaxYamlDepth) {
      throw InputError(
          path_, Line(node),
          "maps and lists nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    }
    if (node.IsSequence()) {
      size_t index = 0;
      for (const YAML::Node& item : node)
        Check(item, field + "[" + std::to_string(index++) + "]", depth + 1);
    } else if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& entry : node) {
        if (!entry.first.IsScalar()) {
          throw InputError(path_, Line(entry.first),
                           std::string("a key must be plain text, found ") + KindName(entry.first) +
                               " (complex keys such as '? [a, b]')");
        }
        const std::string key = entry.first.Scalar();
        const std::string name = field.empty() ? key : field + "." + key;
        const int line = entry.first.Mark().line + 1;
        const auto [it, inserted] = first_line.emplace(key, line);
        if (!inserted) {
          throw InputError(
              path_, LineAndField(entry.first, name),
              "duplicate key '" + key + "' (first at line " + std::to_string(it->second) + ")");
        }
        Check(entry.second, name, depth + 1);
      }
    }
  }

 private:
  const std::string& path_;
  int visited_ = 0;
};

// Counts the parser's events and gives up past a limit: yaml-cpp 0.7 loops for ever, making nodes,
// on some malformed documents (found by fuzzing), and a document can hold no more nodes than it
// has bytes.
class BoundedEvents : public YAML::EventHandler {
 public:
  struct TooMany {
    YAML::Mark mark;
  };
  explicit BoundedEvents(size_t limit) : limit_(limit) {}
  void OnDocumentStart(const YAML::Mark& mark) override { Count(mark); }
  void OnDocumentEnd() override { Count(last_); }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Count(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Count(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Count(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Count(mark);
  }
  void OnSequenceEnd() override { Count(last_); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Count(mark);
  }
  void OnMapEnd() override { Count(last_); }

 private:
  void Count(const YAML::Mark& mark) {
    last_ = mark;
    if (++events_ > limit_) throw TooMany{mark};
  }
  size_t limit_, events_ = 0;
  YAML::Mark last_;
};

// The line (from 1) of a ',' that yaml-cpp 0.7 may never return from (found by fuzzing), or 0: a
// ',' outside any [list] or {map}, outside quotes, comments and block scalars, that begins a line
// or follows a closing quote or bracket. It is never valid YAML there, and the files skiskill
// reads never need it.
int LineOfStrayComma(const std::string& text) {
  int line = 1, depth = 0;
  char quote = 0;            // inside '...' or "..."
  bool line_start = true;    // only blanks so far on this line
  bool after_close = false;  // a closing quote or bracket, then only blanks
  int block_indent = -1;     // inside a block scalar (| or >): its key's indentation
  int indent = 0;
  char last_token_char = 0;  // the last character outside blanks, quotes and comments
  for (size_t at = 0; at < text.size(); ++at) {
    const char c = text[at];
    if (c == '\n') {
      ++line, line_start = true, after_close = false, indent = 0;
      continue;
    }
    if (block_indent >= 0) {  // a block scalar's lines are text, up to a line indented no deeper
      if (line_start && c == ' ') {
        ++indent;
        continue;
      }
      if (line_start && c != '\r' && c != '\t' && indent <= block_indent) {
        block_indent = -1;
      } else {
        line_start = false;
        continue;
      }
    }
    if (quote) {
      if (c == quote && !(quote == '"' && text[at - 1] == '\\'))
        quote = 0, after_close = depth == 0;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      if (line_start && c == ' ') ++indent;
      continue;
    }
    const bool first = line_start;
    line_start = false;
    if (c == '#' && (first || at == 0 || text[at - 1] == ' ' || text[at - 1] == '\t')) {
      at = std::min(text.size(), text.find('\n', at)) - 1;
      continue;
    }
    if (c == ',' && depth == 0 && (first || after_close)) return line;
    after_close = false;
    // A document marker, an anchor or a tag: a ',' right after one is stray too.
    if (depth == 0 && first &&
        (text.compare(at, 3, "---") == 0 || text.compare(at, 3, "...") == 0)) {
      at += 2;
      after_close = true;
      continue;
    }
    if ((c == '&' || c == '!') && (first || text[at - 1] == ' ' || text[at - 1] == '\t')) {
      while (at + 1 < text.size() && !strchr(" \t\r\n", text[at + 1])) ++at;
      after_close = depth == 0;
      continue;
    }
    const char previous = last_token_char;
    last_token_char = c;
    if ((c == '\'' || c == '"') && (first || strchr("[{,", previous) ||
                                    (strchr(":-?", previous) && strchr(" \t", text[at - 1])))) {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
      after_close = depth == 0;
    } else if ((c == '|' || c == '>') && depth == 0 && at > 0 && text[at - 1] == ' ') {
      // A block scalar when nothing but indicators and a comment follow on the line.
      size_t end = at + 1;
      while (end < text.size() && strchr("+-0123456789", text[end])) ++end;
      while (end < text.size() && (text[end] == ' ' || text[end] == '\t')) ++end;
      if (end >= text.size() || text[end] == '\n' || text[end] == '\r' || text[end] == '#')
        block_indent = indent;
    }
  }
  return 0;
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  std::error_code error;
  const bool regular = fs::is_regular_file(path, error);
  if (error || !regular) throw InputError(path, "", "cannot open the file");
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw InputError(path, "", "cannot open the file");
  if (bytes > kMaxYamlFileBytes) {
    throw InputError(path, "",
                     "the file has " + std::to_string(bytes) + " bytes; YAML input is limited to " +
                         std::to_string(kMaxYamlFileBytes >> 20) + " MiB");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, "", "cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path, "", "cannot read the file");
  // yaml-cpp 0.7 never returns from some documents with a stray ',' (found by fuzzing): refused
  // before they are parsed.
  if (const int line = LineOfStrayComma(text.str()); line > 0) {
    throw InputError(path, "line " + std::to_string(line),
                     "not valid YAML: a ',' outside a [list] or {map} (it separates their items)");
  }
  // A first pass that only counts events, so that a document yaml-cpp would never finish is
  // refused instead of hanging.
  try {
    std::istringstream in(text.str());
    YAML::Parser parser(in);
    BoundedEvents events(2 * text.str().size() + 64);
    while (parser.HandleNextDocument(events)) {
    }
  } catch (const BoundedEvents::TooMany& e) {
    throw InputError(path, "line " + std::to_string(e.mark.line + 1),
                     "not valid YAML: the parser does not come to an end here (a malformed "
                     "document)");
  } catch (const YAML::Exception&) {
    // Reported with its line by the real parse below.
  }
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text.str());
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(
        path, "line " + std::to_string(e.mark.line + 1),
        "maps and lists nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  } catch (const YAML::Exception& e) {
    throw InputError(path, "line " + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  if (documents.size() > 1) {
    throw InputError(path, Line(documents[1]),
                     "holds " + std::to_string(documents.size()) +
                         " YAML documents (separated by ---); expected one");
  }
  const YAML::Node root = documents.empty() ? YAML::Node() : documents[0];
  if (!root.IsMap()) throw InputError(path, "", "expected a YAML map at the top level");
  StructureCheck(path).Check(root, "", 0);
  return root;
}

YamlMap::YamlMap(YAML::Node node, std::string path, std::string prefix)
    : node_(std::move(node)), path_(std::move(path)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(path_, LineAndField(node_, prefix_),
                     std::string("expected a map of keys, found ") + KindName(node_));
  }
}

std::string YamlMap::Field(const char* key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

std::string YamlMap::Where(const char* key) const {
  const YAML::Node value = node_ && node_.IsMap() ? node_[key] : YAML::Node();
  const YAML::Mark mark = value ? value.Mark() : (node_ ? node_.Mark() : YAML::Mark());
  return (mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ", " : "") + "field " +
         Field(key);
}

std::string YamlMap::ItemWhere(const char* key, size_t index) const {
  const YAML::Node list = node_ && node_.IsMap() ? node_[key] : YAML::Node();
  const std::string field = Field(key) + "[" + std::to_string(index) + "]";
  if (!list || !list.IsSequence() || index >= list.size())
    return Where(key) + "[" + std::to_string(index) + "]";
  return LineAndField(list[index], field);
}

void YamlMap::AllowOnly(std::initializer_list<const char*> allowed) const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      throw InputError(path_, Line(entry.first), "a key must be plain text");
    }
    const std::string key = entry.first.Scalar();
    bool known = false;
    std::string list;
    for (const char* name : allowed) {
      known = known || key == name;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    if (!known) {
      throw InputError(path_, LineAndField(entry.first, Field(key.c_str())),
                       "unknown key (allowed here: " + list + ")");
    }
  }
}

void YamlMap::Require(std::initializer_list<const char*> keys) const {
  for (const char* key : keys) {
    if (!Has(key)) throw InputError(path_, Where(key), "missing");
  }
}

bool YamlMap::Has(const char* key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  if (node_ && node_.IsMap()) {
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar())
        throw InputError(path_, Line(entry.first), "a key must be plain text");
      keys.push_back(entry.first.Scalar());
    }
  }
  return keys;
}

double YamlMap::Number(const char* key, double fallback, double lower, double upper) const {
  if (!Has(key)) return fallback;
  const YAML::Node value = node_[key];
  double number = 0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, number)) {
    throw InputError(path_, Where(key),
                     "expected a number in " + Range(lower, upper) + ", found " +
                         (value.IsScalar() ? "'" + value.Scalar() + "'" : KindName(value)));
  }
  if (!std::isfinite(number) || number < lower || number > upper) {
    throw InputError(path_, Where(key),
                     "expected a number in " + Range(lower, upper) + ", found " + value.Scalar());
  }
  return number;
}

int YamlMap::Integer(const char* key, int fallback, int lower, int upper) const {
  if (!Has(key)) return fallback;
  const YAML::Node value = node_[key];
  long long number = 0;
  if (!value.IsScalar() || !YAML::convert<long long>::decode(value, number)) {
    throw InputError(path_, Where(key),
                     "expected a whole number in " + Range(lower, upper) + ", found " +
                         (value.IsScalar() ? "'" + value.Scalar() + "'" : KindName(value)));
  }
  if (number < lower || number > upper) {
    throw InputError(
        path_, Where(key),
        "expected a whole number in " + Range(lower, upper) + ", found " + std::to_string(number));
  }
  return static_cast<int>(number);
}

bool YamlMap::Boolean(const char* key, bool fallback) const {
  if (!Has(key)) return fallback;
  bool value = false;
  if (!node_[key].IsScalar() || !YAML::convert<bool>::decode(node_[key], value)) {
    throw InputError(path_, Where(key), "expected true or false");
  }
  return value;
}

// Why `text` is not a one-line UTF-8 text (a control character, a malformed sequence), or "".
static std::string TextProblem(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f)
      return "contains a control character (code " + std::to_string(c) + ")";
    int extra = c < 0x80           ? 0
                : (c >> 5) == 0x6  ? 1
                : (c >> 4) == 0xe  ? 2
                : (c >> 3) == 0x1e ? 3
                                   : -1;
    if (extra < 0 || (extra > 0 && (c == 0xc0 || c == 0xc1 || c > 0xf4)))
      return "is not valid UTF-8 (byte " + std::to_string(i) + ")";
    uint32_t code = extra == 0 ? c : c & (0x3f >> extra);
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= text.size() || (static_cast<unsigned char>(text[i + k]) >> 6) != 0x2)
        return "is not valid UTF-8 (byte " + std::to_string(i) + ")";
      code = (code << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3f);
    }
    const uint32_t smallest[] = {0, 0x80, 0x800, 0x10000};
    if (code < smallest[extra] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff))
      return "is not valid UTF-8 (byte " + std::to_string(i) + ")";
    i += extra + 1;
  }
  return "";
}

std::string YamlMap::String(const char* key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  if (!node_[key].IsScalar()) {
    throw InputError(path_, Where(key),
                     std::string("expected a text value, found ") + KindName(node_[key]));
  }
  // Names and paths end up in file names, comments and messages: one line of UTF-8.
  const std::string value = node_[key].Scalar();
  if (const std::string problem = TextProblem(value); !problem.empty())
    throw InputError(path_, Where(key), "the text " + problem);
  return value;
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
  const std::string expected = "expected a list of " +
                               (size > 0 ? std::to_string(size) + " " : "") + "numbers in " +
                               Range(lower, upper);
  if (!list.IsSequence()) throw InputError(path_, Where(key), expected);
  if (size > 0 && list.size() != size) {
    throw InputError(path_, Where(key), expected + ", found " + std::to_string(list.size()));
  }
  std::vector<double> values;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    double value = 0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, value) || !std::isfinite(value) ||
        value < lower || value > upper) {
      throw InputError(path_, ItemWhere(key, i),
                       "expected a number in " + Range(lower, upper) + ", found " +
                           (item.IsScalar() ? item.Scalar() : std::string(KindName(item))));
    }
    values.push_back(value);
  }
  return values;
}

std::vector<std::string> YamlMap::StringList(const char* key) const {
  std::vector<std::string> values;
  if (!Has(key)) return values;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) {
    throw InputError(path_, Where(key),
                     std::string("expected a list of text values, found ") + KindName(list));
  }
  for (size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar()) {
      throw InputError(path_, ItemWhere(key, i),
                       std::string("expected a text value, found ") + KindName(list[i]));
    }
    values.push_back(list[i].Scalar());
  }
  return values;
}

YamlMap YamlMap::Map(const char* key) const {
  return YamlMap(Has(key) ? node_[key] : YAML::Node(), path_, Field(key));
}

std::vector<YamlMap> YamlMap::MapList(const char* key) const {
  std::vector<YamlMap> maps;
  if (!Has(key)) return maps;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) {
    throw InputError(path_, Where(key), std::string("expected a list, found ") + KindName(list));
  }
  const std::string field = Field(key);
  for (size_t i = 0; i < list.size(); ++i)
    maps.emplace_back(list[i], path_, field + "[" + std::to_string(i) + "]");
  return maps;
}

}  // namespace skiskill
