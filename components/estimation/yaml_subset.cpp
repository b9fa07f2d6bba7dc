#include "components/estimation/yaml_subset.hpp"

#include <cstdio>
#include <vector>

namespace rsms::estimation {
namespace {

constexpr std::size_t kMaxLineBytes = 4096;
constexpr std::size_t kMaxIndent = 64;
constexpr std::size_t kMaxFlowDepth = 8;
constexpr std::size_t kMaxKeyBytes = 255;
constexpr std::string_view kMatrixTag = "!!opencv-matrix";

// Where a line leaves the subset (column 0-based); thrown inside the checker, caught by its one caller.
struct Failure {
  std::size_t column;
  std::string problem;
  std::string expected;
};

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_identifier_start(char c) { return is_letter(c) || c == '_'; }
bool is_identifier_char(char c) { return is_identifier_start(c) || is_digit(c); }
bool is_one_of(char c, std::string_view set) { return set.find(c) != std::string_view::npos; }
bool is_flow_plain_char(char c) { return is_letter(c) || is_digit(c) || is_one_of(c, "_.+-/"); }
bool is_block_plain_char(char c) { return is_flow_plain_char(c) || is_one_of(c, " ()="); }

std::string describe(char c) {
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x21 && byte <= 0x7e) return std::string("'") + c + "'";
  if (c == ' ') return "a space";
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "byte 0x%02x", byte);
  return buffer;
}

// The length of the well-formed UTF-8 sequence at text[at] (1 for ASCII), 0 when there is none.
std::size_t utf8_length(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned code = 0;
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
    code = lead & 0x1fu;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
    code = lead & 0x0fu;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
    code = lead & 0x07u;
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  for (std::size_t i = 1; i < length; ++i) {
    const auto next = static_cast<unsigned char>(text[at + i]);
    if ((next & 0xc0u) != 0x80u) return 0;
    code = (code << 6) | (next & 0x3fu);
  }
  const bool overlong = (length == 3 && code < 0x800) || (length == 4 && code < 0x10000);
  const bool surrogate = code >= 0xd800 && code <= 0xdfff;
  return overlong || surrogate || code > 0x10ffff ? 0 : length;
}

// Checks one line at a time; holds what spans lines (the open flow collections).
class Checker {
 public:
  void check(int number, std::string_view line) {
    line_ = line;
    number_ = number;
    check_bytes();
    if (number == 1) return check_header();
    if (number == 2 && line == "---") return;
    if (!flow_.empty()) {
      std::size_t at = 0;
      flow(at);
      if (flow_.empty()) end_of_line(at);
      return;
    }
    block();
  }

  bool flow_open() const { return !flow_.empty(); }
  int flow_line() const { return flow_.front().line; }
  std::size_t flow_column() const { return flow_.front().column; }

 private:
  struct Level {
    std::size_t indent;
    bool entry;  // a list ("- " lines); else a map (key lines)
  };
  struct Opened {
    char bracket;
    int line;
    std::size_t column;
  };

  [[noreturn]] void fail(std::size_t at, std::string problem, std::string expected) const {
    throw Failure{at, std::move(problem), std::move(expected)};
  }

  char at_or_end(std::size_t at) const { return at < line_.size() ? line_[at] : '\0'; }

  void check_bytes() const {
    if (line_.size() > kMaxLineBytes) {
      fail(kMaxLineBytes, "a line of " + std::to_string(line_.size()) + " bytes",
           "at most " + std::to_string(kMaxLineBytes) + " bytes per line");
    }
    for (std::size_t at = 0; at < line_.size(); ++at) {
      const auto byte = static_cast<unsigned char>(line_[at]);
      if (byte == '\t') fail(at, "a tab", "spaces");
      if (byte == '\r') fail(at, "a carriage return inside a line", "LF or CRLF line ends");
      if (byte < 0x20 || byte == 0x7f) fail(at, "a control character (" + describe(line_[at]) + ")", "text");
    }
  }

  void check_header() const {
    if (line_ != "%YAML:1.0" && line_ != "%YAML 1.0") {
      fail(0, "a first line \"" + std::string(line_.substr(0, 24)) + (line_.size() > 24 ? "...\"" : "\""),
           "%YAML:1.0 (an OpenCV YAML file)");
    }
  }

  std::size_t skip_spaces(std::size_t at) const {
    while (at < line_.size() && line_[at] == ' ') ++at;
    return at;
  }

  // A line of block context: indentation, at most one "- " entry, then `key:` and a value, or a value after the
  // entry. The indentation must follow the structure (place()): OpenCV's parser never returns on some files whose
  // indentation does not (found by fuzz/).
  void block() {
    std::size_t at = skip_spaces(0);
    if (at > kMaxIndent) {
      fail(at, "an indentation of " + std::to_string(at) + " spaces", "at most " + std::to_string(kMaxIndent));
    }
    if (at == line_.size()) return;
    if (line_[at] == '#') return comment(at);
    const std::size_t indent = at;
    const bool entry = starts_entry(at);
    place(indent, entry);
    if (entry) {
      at = skip_spaces(at + 1);
      if (starts_entry(at)) fail(at, "a second \"- \" on one line", "one list entry per line");
      if (ends_opening_a_node(at)) return;
    }
    if (const std::size_t after = key_end(at); after != 0) {
      if (entry) levels_.push_back({at, false});  // "- key: value": a map inside the entry, at the key's column
      at = skip_spaces(after);
      if (ends_opening_a_node(at)) return;
    } else if (!entry) {
      fail(at, "a line that is not `key: value` (" + describe(line_[at]) + ")",
           "`key: value`, `key:`, a \"- \" entry, a comment, or the inside of [ ] or { }");
    }
    if (line_.substr(at, kMatrixTag.size()) == kMatrixTag) expect_child();  // its rows, cols, dt and data follow
    value(at);
  }

  bool starts_entry(std::size_t at) const {
    return at_or_end(at) == '-' && (at + 1 == line_.size() || line_[at + 1] == ' ');
  }

  void expect_child() { child_expected_ = true; }

  // Nothing but an optional comment from `at` on: the line opened a node (`key:`, a lone "-") whose content, if
  // any, follows on deeper lines.
  bool ends_opening_a_node(std::size_t at) {
    if (at < line_.size() && line_[at] != '#') return false;
    expect_child();
    if (at < line_.size()) comment(at);
    return true;
  }

  // Where a line at `indent` (a list entry or a key) stands in the block structure: at the indentation of an
  // open level and of the same kind (entries among entries, keys among keys), or deeper than the line above
  // when that line opened a node (`key:`, `key: !!opencv-matrix`, a lone "-"). The first line is at column 1.
  void place(std::size_t indent, bool entry) {
    while (!levels_.empty() && levels_.back().indent > indent) levels_.pop_back();
    const bool deeper = levels_.empty() || levels_.back().indent < indent;
    const bool child_expected = child_expected_;
    child_expected_ = false;
    if (levels_.empty() && indent != 0) fail(indent, "a first line indented", "the first key at column 1");
    if (deeper) {
      if (!child_expected) {
        fail(indent, "an indentation of " + std::to_string(indent) + " spaces",
             "the indentation of a line above (" + std::to_string(levels_.back().indent) +
                 "), deeper only under `key:` or a lone \"-\"");
      }
      levels_.push_back({indent, entry});
      return;
    }
    if (levels_.back().entry != entry) {
      fail(indent, entry ? "a list entry among keys" : "a key among list entries",
           "one kind of line at one indentation");
    }
  }

  // When a key ("name:" followed by a space or the end of the line) starts at `at`, the index after its colon;
  // else 0.
  std::size_t key_end(std::size_t at) const {
    if (!is_identifier_start(at_or_end(at))) return 0;
    std::size_t end = at;
    while (is_identifier_char(at_or_end(end))) ++end;
    if (at_or_end(end) != ':') return 0;
    if (end + 1 < line_.size() && line_[end + 1] != ' ') return 0;
    if (end - at > kMaxKeyBytes)
      fail(at, "a key of " + std::to_string(end - at) + " bytes", "at most " + std::to_string(kMaxKeyBytes));
    return end + 1;
  }

  void value(std::size_t at) {
    const char c = line_[at];
    if (c == '!') {
      if (line_.substr(at, kMatrixTag.size()) != kMatrixTag) fail(at, "a tag", std::string(kMatrixTag));
      return end_of_line(at + kMatrixTag.size());
    }
    if (c == '"') return end_of_line(quoted(at));
    if (c == '[' || c == '{') {
      flow(at);
      if (flow_.empty()) end_of_line(at);
      return;
    }
    if (!is_block_plain_char(c)) {
      fail(at, describe(c), "a value: a plain scalar, a double-quoted string, [ ], { } or !!opencv-matrix");
    }
    minus_starts_a_number(at);
    for (; at < line_.size(); ++at) {
      if (line_[at] == '#' && line_[at - 1] == ' ') return comment(at);
      if (!is_block_plain_char(line_[at])) {
        fail(at, describe(line_[at]) + " in a plain value",
             "letters, digits, spaces and _ . + - / ( ) = (put other text in double quotes)");
      }
    }
  }

  // OpenCV reads a plain value starting with '-' as a sequence ("a: -x" is a list), so '-' may only start a
  // negative number.
  void minus_starts_a_number(std::size_t at) const {
    const char next = at_or_end(at + 1);
    if (line_[at] == '-' && !is_digit(next) && next != '.')
      fail(at, "a '-' that does not start a number", "a negative number (put other text in double quotes)");
  }

  // After a complete value: spaces, then the end of the line or a comment.
  void end_of_line(std::size_t at) const {
    const std::size_t next = skip_spaces(at);
    if (next == line_.size()) return;
    if (line_[next] == '#' && next > at) return comment(next);
    fail(next, describe(line_[next]) + " after a value", "the end of the line, or a comment after a space");
  }

  void comment(std::size_t at) const {
    for (++at; at < line_.size();) {
      const std::size_t length = utf8_length(line_, at);
      if (length == 0) fail(at, "a byte that is not UTF-8 (" + describe(line_[at]) + ")", "UTF-8 text");
      at += length;
    }
  }

  // A double-quoted string starting at `at`; returns the index after its closing quote.
  std::size_t quoted(std::size_t at) const {
    const std::size_t opened = at;
    for (++at; at < line_.size();) {
      const char c = line_[at];
      if (c == '"') return at + 1;
      if (c == '\\') {
        if (at_or_end(at + 1) != '"' && at_or_end(at + 1) != '\\')
          fail(at, "an escape \\" + std::string(1, at_or_end(at + 1)), "\\\" or \\\\");
        at += 2;
        continue;
      }
      const std::size_t length = utf8_length(line_, at);
      if (length == 0) fail(at, "a byte that is not UTF-8 (" + describe(c) + ")", "UTF-8 text");
      at += length;
    }
    fail(opened, "a double-quoted string not closed on its line", "its closing \" on the same line");
  }

  // Inside [ ] or { }, from `at` until the outermost one closes (at is then just after it) or the line ends.
  void flow(std::size_t& at) {
    while (at < line_.size()) {
      const char c = line_[at];
      if (c == ' ' || c == ',') {
        ++at;
      } else if (c == '[' || c == '{') {
        if (flow_.size() == kMaxFlowDepth)
          fail(at, "a ninth nested " + describe(c), "at most " + std::to_string(kMaxFlowDepth) + " nested");
        flow_.push_back({c, number_, at});
        ++at;
      } else if (c == ']' || c == '}') {
        const char opener = c == ']' ? '[' : '{';
        if (flow_.empty() || flow_.back().bracket != opener) {
          fail(at,
               describe(c) +
                   (flow_.empty() ? " without its opening one" : " closing a " + describe(flow_.back().bracket)),
               flow_.empty() ? std::string("a matching ") + opener : describe(flow_.back().bracket == '[' ? ']' : '}'));
        }
        flow_.pop_back();
        ++at;
        if (flow_.empty()) return;
      } else if (c == '"') {
        at = quoted(at);
      } else if (c == '#' && at > 0 && line_[at - 1] == ' ') {
        comment(at);
        at = line_.size();
      } else if (const std::size_t after = flow_.back().bracket == '{' ? key_end(at) : 0; after != 0) {
        at = after;
      } else if (is_flow_plain_char(c)) {
        minus_starts_a_number(at);
        while (is_flow_plain_char(at_or_end(at))) ++at;
      } else {
        fail(at, describe(c) + " inside " + describe(flow_.back().bracket),
             "numbers, plain words, double-quoted strings, `key: value` and commas");
      }
    }
  }

  std::string_view line_;
  int number_ = 0;
  std::vector<Opened> flow_;
  std::vector<Level> levels_;
  bool child_expected_ = true;  // the top level is the first line's
};

}  // namespace

std::optional<YamlSubsetViolation> find_yaml_subset_violation(std::string_view text) {
  if (text.size() > kMaxYamlFileBytes) {
    return YamlSubsetViolation{1, 1, "a file of " + std::to_string(text.size()) + " bytes",
                               "at most " + std::to_string(kMaxYamlFileBytes) + " bytes"};
  }
  if (text.empty()) return YamlSubsetViolation{1, 1, "an empty file", "a first line %YAML:1.0"};
  Checker checker;
  int number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number;
    try {
      checker.check(number, line);
    } catch (const Failure& f) {
      return YamlSubsetViolation{number, static_cast<int>(f.column) + 1, f.problem, f.expected};
    }
    start = end + 1;
  }
  if (checker.flow_open()) {
    return YamlSubsetViolation{checker.flow_line(), static_cast<int>(checker.flow_column()) + 1,
                               "a [ or { never closed", "its ] or } before the end of the file"};
  }
  return std::nullopt;
}

}  // namespace rsms::estimation
