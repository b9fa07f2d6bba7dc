#include "platform/config/yaml_file.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "platform/config/config_error.hpp"

namespace rsms::config {

struct YamlValue {
  YamlNode::Kind kind = YamlNode::Kind::null;
  std::string scalar;
  std::string tag;
  int line = 0;
  int column = 0;
  std::vector<std::string> keys;  // a map's keys, keys[i] for items[i]
  std::vector<YamlValue> items;   // a sequence's elements or a map's values
};

namespace {

constexpr std::string_view kProblem = "is not in the YAML that RSMS reads";
constexpr std::string_view kMatrixTag = "tag:yaml.org,2002:opencv-matrix";

// Where the text leaves what YamlFile reads (1-based line and column).
struct Outside {
  int line;
  int column;
  std::string problem;
  std::string expected;
};

[[noreturn]] void refuse(const std::string& path, const Outside& o) {
  throw ConfigError(path, "", std::string(kProblem),
                    "line " + std::to_string(o.line) + ", column " + std::to_string(o.column) + ": " + o.problem,
                    o.expected);
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A plain scalar as OpenCV's reader types it: integer, real (with '.', an exponent, .inf or .nan) or text.
void type_plain_scalar(YamlValue& v) {
  std::string_view s = v.scalar;
  const bool negative = !s.empty() && s.front() == '-';
  std::string_view body = (!s.empty() && (s.front() == '-' || s.front() == '+')) ? s.substr(1) : s;
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    v.kind = YamlNode::Kind::real;
    return;
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == ".Nan") {
    v.kind = YamlNode::Kind::real;
    return;
  }
  if (all_digits(body)) {
    long long i = 0;
    const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), i);
    v.kind = ec == std::errc() && end == body.data() + body.size() ? YamlNode::Kind::integer : YamlNode::Kind::real;
    (void)negative;
    return;
  }
  // [digits][.digits][e[+-]digits] with a digit before or after the point and a point or an exponent.
  const std::size_t e = body.find_first_of("eE");
  const std::string_view mantissa = body.substr(0, e);
  const std::size_t point = mantissa.find('.');
  const std::string_view whole = mantissa.substr(0, point);
  const std::string_view fraction = point == std::string_view::npos ? std::string_view() : mantissa.substr(point + 1);
  const bool mantissa_ok = (whole.empty() || all_digits(whole)) && (fraction.empty() || all_digits(fraction)) &&
                           (!whole.empty() || !fraction.empty());
  bool exponent_ok = true;
  if (e != std::string_view::npos) {
    std::string_view exponent = body.substr(e + 1);
    if (!exponent.empty() && (exponent.front() == '-' || exponent.front() == '+')) exponent.remove_prefix(1);
    exponent_ok = all_digits(exponent);
  }
  const bool real = mantissa_ok && exponent_ok && (point != std::string_view::npos || e != std::string_view::npos);
  v.kind = real ? YamlNode::Kind::real : YamlNode::Kind::text;
}

double scalar_number(const YamlValue& v) {
  std::string_view s = v.scalar;
  const bool negative = !s.empty() && s.front() == '-';
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  double magnitude = 0.0;
  if (s.size() == 4 && (s[1] == 'i' || s[1] == 'I')) {
    magnitude = std::numeric_limits<double>::infinity();
  } else if (s.size() == 4 && (s[1] == 'n' || s[1] == 'N')) {
    return std::numeric_limits<double>::quiet_NaN();
  } else {
    std::from_chars(s.data(), s.data() + s.size(), magnitude);  // out of range: +-inf or 0, as strtod
    if (magnitude == 0.0 && s.find_first_of("123456789") != std::string_view::npos) {
      // from_chars leaves the value unset on overflow or underflow: decide which by the exponent's sign
      const std::size_t e = s.find_first_of("eE");
      const bool tiny = e != std::string_view::npos && s.substr(e + 1, 1) == "-";
      magnitude = tiny ? 0.0 : std::numeric_limits<double>::infinity();
    }
  }
  return negative ? -magnitude : magnitude;
}

// Builds the tree from yaml-cpp's events, refusing what YamlFile does not read at its line and column.
class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(YamlValue& root, std::string_view text) : root_(&root), text_(text) {}

  bool document_seen() const { return documents_ > 0; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) fail(mark, "a second YAML document", "one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    no_anchor(mark, anchor);
    YamlValue v;
    v.kind = YamlNode::Kind::null;
    add(mark, std::move(v));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    fail(mark, "an alias", "no anchors or aliases (write the value out)");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    no_anchor(mark, anchor);
    YamlValue v;
    v.scalar = value;
    if (tag == "?") {
      type_plain_scalar(v);
    } else if (tag == "!" || tag == "tag:yaml.org,2002:str") {
      closes_on_its_line(mark);
      v.kind = YamlNode::Kind::text;
    } else {
      fail(mark, "a tag " + tag + " on a scalar", "no tag (quotes make text)");
    }
    add(mark, std::move(v));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, YamlNode::Kind::sequence);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, YamlNode::Kind::map);
  }
  void OnMapEnd() override {
    if (open_.back().pending_key) open_.back().pending_key = false;  // unreachable: yaml-cpp pairs keys and values
    close();
  }

 private:
  struct Open {
    YamlValue value;
    bool pending_key = false;  // a map whose next event is a value (the key came)
  };

  [[noreturn]] static void fail(const YAML::Mark& mark, std::string problem, std::string expected) {
    throw Outside{mark.line + 1, mark.column + 1, std::move(problem), std::move(expected)};
  }

  // yaml-cpp 0.7 reads a quoted scalar that is never closed up to the end of the file, so that the keys after it
  // vanish into its text ("a: \"open" ... "b: 2" reads a = "open b: 2"; YamlFile.AQuotedStringNotClosedOnItsLine...):
  // a quoted scalar must close on the line it opens on, as every file the project writes has it.
  void closes_on_its_line(const YAML::Mark& mark) const {
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_.size()) return;
    const char quote = text_[static_cast<std::size_t>(mark.pos)];
    if (quote != '"' && quote != '\'') return;  // a block scalar (| or >): its lines are its own
    for (std::size_t at = static_cast<std::size_t>(mark.pos) + 1; at < text_.size() && text_[at] != '\n'; ++at) {
      if (quote == '"' && text_[at] == '\\') {
        ++at;
      } else if (text_[at] == quote) {
        if (quote == '\'' && at + 1 < text_.size() && text_[at + 1] == '\'') {
          ++at;
        } else {
          return;
        }
      }
    }
    fail(mark, "a quoted string not closed on its line", "its closing quote on the same line");
  }

  static void no_anchor(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) fail(mark, "an anchor", "no anchors or aliases (write the value out)");
  }

  void open(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, YamlNode::Kind kind) {
    no_anchor(mark, anchor);
    if (static_cast<int>(open_.size()) >= kMaxYamlDepth) {
      fail(mark, "a collection nested " + std::to_string(open_.size() + 1) + " deep",
           "at most " + std::to_string(kMaxYamlDepth));
    }
    if (!open_.empty() && open_.back().value.kind == YamlNode::Kind::map && !open_.back().pending_key)
      fail(mark, "a key that is a collection", "a scalar key");
    Open o;
    o.value.kind = kind;
    o.value.line = mark.line + 1;
    o.value.column = mark.column + 1;
    if (tag == std::string(kMatrixTag) && kind == YamlNode::Kind::map) {
      o.value.tag = "opencv-matrix";
    } else if (tag != "?" && tag != "!" && !tag.empty()) {
      fail(mark, "a tag " + tag, "no tag but !!opencv-matrix on a map");
    }
    open_.push_back(std::move(o));
  }

  void close() {
    YamlValue done = std::move(open_.back().value);
    open_.pop_back();
    place(std::move(done));
  }

  void add(const YAML::Mark& mark, YamlValue v) {
    v.line = mark.line + 1;
    v.column = mark.column + 1;
    if (!open_.empty() && open_.back().value.kind == YamlNode::Kind::map && !open_.back().pending_key) {
      if (v.kind == YamlNode::Kind::null) fail(mark, "an empty key", "a key");
      auto& keys = open_.back().value.keys;
      if (std::find(keys.begin(), keys.end(), v.scalar) != keys.end())
        fail(mark, "the key " + v.scalar + " a second time in one map", "each key once");
      keys.push_back(v.scalar);
      open_.back().pending_key = true;
      return;
    }
    place(std::move(v));
  }

  void place(YamlValue v) {
    if (open_.empty()) {
      *root_ = std::move(v);
      return;
    }
    Open& parent = open_.back();
    parent.value.items.push_back(std::move(v));
    parent.pending_key = false;
  }

  YamlValue* root_;
  std::string_view text_;  // what yaml-cpp reads (marks are offsets into it)
  std::vector<Open> open_;
  int documents_ = 0;
};

std::string read_limited(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot be opened", "", "a readable YAML file");
  std::string text;  // up to one byte more than allowed: a longer file is refused
  char chunk[4096];
  while (text.size() <= kMaxYamlFileBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxYamlFileBytes) text.resize(kMaxYamlFileBytes + 1);
  if (in.bad()) throw ConfigError(path, "", "cannot be read", "", "a readable YAML file");
  return text;
}

// The size and line limits and OpenCV's first line, checked on the text before yaml-cpp reads it; returns the text
// yaml-cpp reads (the first line emptied, so that lines and columns stay the file's).
std::string checked_text(const std::string& path, std::string_view text) {
  if (text.size() > kMaxYamlFileBytes) {
    refuse(path, {1, 1, "a file of " + std::to_string(text.size()) + " bytes",
                  "at most " + std::to_string(kMaxYamlFileBytes) + " bytes"});
  }
  int number = 0;
  std::size_t first_end = 0;
  for (std::size_t start = 0; start <= text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number;
    if (line.size() > kMaxYamlLineBytes) {
      refuse(path,
             {number, static_cast<int>(kMaxYamlLineBytes) + 1, "a line of " + std::to_string(line.size()) + " bytes",
              "at most " + std::to_string(kMaxYamlLineBytes) + " bytes per line"});
    }
    if (number == 1) {
      if (line != "%YAML:1.0" && line != "%YAML 1.0") {
        refuse(path, {1, 1,
                      text.empty()
                          ? std::string("an empty file")
                          : "a first line \"" + std::string(line.substr(0, 24)) + (line.size() > 24 ? "...\"" : "\""),
                      "%YAML:1.0 (an OpenCV YAML file)"});
      }
      first_end = end;
    }
    start = end + 1;
  }
  return std::string(text.substr(first_end));
}

YamlValue parse(const std::string& path, std::string_view text) {
  const std::string checked = checked_text(path, text);
  std::istringstream in(checked);
  YamlValue root;
  TreeBuilder builder(root, checked);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const Outside& o) {
    refuse(path, o);
  } catch (const YAML::Exception& e) {  // ParserException (DeepRecursion included), and any other of yaml-cpp's
    if (e.mark.is_null()) throw ConfigError(path, "", std::string(kProblem), e.msg, "");
    refuse(path, {e.mark.line + 1, e.mark.column + 1, e.msg, ""});
  }
  return root;
}

const std::string& empty_string() {
  static const std::string empty;
  return empty;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// YamlNode

YamlNode::Kind YamlNode::kind() const noexcept { return value_ == nullptr ? Kind::absent : value_->kind; }
int YamlNode::line() const noexcept { return value_ == nullptr ? 0 : value_->line; }
int YamlNode::column() const noexcept { return value_ == nullptr ? 0 : value_->column; }

double YamlNode::number() const { return is_number() ? scalar_number(*value_) : 0.0; }

long long YamlNode::integer() const {
  if (!is_integer()) return 0;
  std::string_view s = value_->scalar;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long i = 0;
  std::from_chars(s.data(), s.data() + s.size(), i);
  return i;
}

const std::string& YamlNode::text() const { return value_ == nullptr ? empty_string() : value_->scalar; }
const std::string& YamlNode::tag() const { return value_ == nullptr ? empty_string() : value_->tag; }

std::size_t YamlNode::size() const noexcept { return is_sequence() || is_map() ? value_->items.size() : 0; }

YamlNode YamlNode::operator[](std::size_t index) const {
  const std::string name = name_ + "[" + std::to_string(index) + "]";
  if (!is_sequence() || index >= value_->items.size()) return YamlNode(tree_, nullptr, name);
  return YamlNode(tree_, &value_->items[index], name);
}

YamlNode YamlNode::operator[](std::string_view key) const {
  const std::string name = name_.empty() ? std::string(key) : name_ + "." + std::string(key);
  if (!is_map()) return YamlNode(tree_, nullptr, name);
  const auto found = std::find(value_->keys.begin(), value_->keys.end(), key);
  if (found == value_->keys.end()) return YamlNode(tree_, nullptr, name);
  return YamlNode(tree_, &value_->items[static_cast<std::size_t>(found - value_->keys.begin())], name);
}

std::vector<std::string> YamlNode::keys() const { return is_map() ? value_->keys : std::vector<std::string>{}; }

// ---------------------------------------------------------------------------------------------------------------
// YamlFile

YamlFile::YamlFile(std::string path) : YamlFile(path, read_limited(path)) {}

YamlFile::YamlFile(std::string path, std::string_view text) : path_(std::move(path)), root_(nullptr, nullptr, "") {
  auto tree = std::make_shared<YamlValue>(parse(path_, text));
  const YamlValue* value = tree.get();
  root_ = YamlNode(std::move(tree), value, "");
}

std::vector<std::string> YamlFile::keys(std::string_view what) const {
  if (root_.is_null()) return {};
  if (!root_.is_map()) {
    throw ConfigError(path_, "", "is not a map of keys", "", what.empty() ? "" : "a map of " + std::string(what));
  }
  return root_.keys();
}

void YamlFile::reject_unknown_keys(std::initializer_list<std::string_view> allowed) const {
  for (const std::string& name : keys()) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw ConfigError(path_, name, "is not a known key", "", "one of " + list);
    }
  }
}

YamlNode YamlFile::node(std::string_view key) const {
  YamlNode n = root_[key];
  if (n.absent() || n.is_null()) throw ConfigError(path_, std::string(key), "is missing", "", "");
  return n;
}

int YamlFile::read_int(std::string_view key) const {
  const YamlNode n = node(key);
  const long long v = n.integer();
  if (!n.is_integer() || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw ConfigError(path_, std::string(key), "is not an integer", "", "an integer");
  return static_cast<int>(v);
}

double YamlFile::read_finite_double(std::string_view key) const {
  const YamlNode n = node(key);
  if (!n.is_number()) throw ConfigError(path_, std::string(key), "is not a number", "", "a finite number");
  const double value = n.number();
  if (!std::isfinite(value))
    throw ConfigError(path_, std::string(key), "is not finite", format_number(value), "a finite number");
  return value;
}

std::string YamlFile::read_string(std::string_view key) const {
  const YamlNode n = node(key);
  if (!n.is_text()) throw ConfigError(path_, std::string(key), "is not a string", "", "a string");
  return n.text();
}

Matrix YamlFile::read_matrix(std::string_view key, int rows, int cols) const {
  return read_matrix(node(key), rows, cols);
}

Matrix YamlFile::read_matrix(const YamlNode& n, int rows, int cols) const {
  const std::string& key = n.name();
  if (n.absent() || n.is_null()) throw ConfigError(path_, key, "is missing", "", "");
  const std::string size = std::to_string(rows) + "x" + std::to_string(cols);
  const std::string expected = size + " opencv-matrix";
  // The declared size is checked before the data is read: a damaged size must be an error naming the key.
  if (!n.is_map()) throw ConfigError(path_, key, "is not a matrix", "", expected);
  const YamlNode declared_rows = n["rows"];
  const YamlNode declared_cols = n["cols"];
  if (!declared_rows.is_integer() || !declared_cols.is_integer())
    throw ConfigError(path_, key, "is not a matrix", "", expected);
  if (declared_rows.integer() != rows || declared_cols.integer() != cols) {
    throw ConfigError(path_, key, "has the wrong size",
                      std::to_string(declared_rows.integer()) + "x" + std::to_string(declared_cols.integer()), size);
  }
  // dt: one channel of OpenCV's element types (u c w s i f d); the data is rounded to that type as OpenCV reads it.
  const std::string& dt = n["dt"].text();
  if (!n["dt"].is_text() || dt.size() != 1 || std::string_view("ucwsifd").find(dt[0]) == std::string_view::npos)
    throw ConfigError(path_, key, "is not a matrix", "", expected);
  const YamlNode data = n["data"];
  if (!data.is_sequence() || data.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
    throw ConfigError(path_, key, "is not a matrix", "", expected);
  Matrix m{rows, cols, {}};
  m.data.reserve(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const YamlNode element = data[i];
    if (!element.is_number()) throw ConfigError(path_, key, "is not a matrix", "", expected);
    double v = element.number();
    if (dt[0] == 'f') {
      v = static_cast<double>(static_cast<float>(v));
    } else if (dt[0] != 'd' && std::isfinite(v)) {
      v = std::nearbyint(v);
    }
    if (!std::isfinite(v)) {
      const int r = static_cast<int>(i) / cols;
      const int c = static_cast<int>(i) % cols;
      throw ConfigError(path_, key, "is not finite",
                        "element (" + std::to_string(r) + "," + std::to_string(c) + ") = " + format_number(v),
                        "finite numbers");
    }
    m.data.push_back(v);
  }
  return m;
}

YamlFile read_map_file(const std::string& path, std::string_view keys) {
  YamlFile file(path);
  file.keys(keys);
  return file;
}

}  // namespace rsms::config
