#pragma once
// YamlFile: one configuration, calibration or target file read with yaml-cpp into a small tree of typed values,
// and the typed reads every loader uses, each turning a failure into a ConfigError that names the file and the key
// (HLR-CFG-001). What it reads:
//   - the first line is OpenCV's "%YAML:1.0" (or "%YAML 1.0"): every file the project writes starts so, and
//     yaml-cpp takes neither spelling as a directive of its own, so the line is checked here and then skipped;
//   - one YAML document, at most 1 MiB, lines of at most 4096 bytes, collections at most 32 deep;
//   - no anchors or aliases (a file is read as written; an alias could make a small file a huge tree), no key twice
//     in one map (the second would be silently ignored), no tag but !!opencv-matrix;
//   - a plain scalar is an integer ("-12"), a real ("1.", "-2.5e-07", ".Inf", ".nan") or text, as OpenCV's reader
//     types it; a quoted scalar is always text;
//   - `key: !!opencv-matrix` maps with rows, cols, dt and data, as OpenCV's FileStorage writes them.
// A file outside this is refused with its line and column ("is not in the YAML that RSMS reads (line 3, column 5:
// ...)"), yaml-cpp's own parse errors included. Why yaml-cpp and not cv::FileStorage: Debian 12's OpenCV 4.6 parser
// hangs or crashes on some damaged files (fuzz/README.md, LLR-BLD-007), and configuration needs no OpenCV.
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace rsms::config {

inline constexpr std::size_t kMaxYamlFileBytes = 1 << 20;
inline constexpr std::size_t kMaxYamlLineBytes = 4096;
inline constexpr int kMaxYamlDepth = 32;

// A rows x cols matrix of an !!opencv-matrix map, row-major, as doubles.
struct Matrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> data;
  double at(int r, int c) const { return data[static_cast<std::size_t>(r * cols + c)]; }
};

struct YamlValue;  // the parsed tree (yaml_file.cpp)

// One value of a parsed file, or the absence of one, with where it stands ("faults[2].kind") for messages.
class YamlNode {
 public:
  enum class Kind { absent, null, integer, real, text, sequence, map };

  Kind kind() const noexcept;
  bool absent() const noexcept { return kind() == Kind::absent; }
  bool is_null() const noexcept { return kind() == Kind::null; }  // `key:` with nothing after it
  bool is_integer() const noexcept { return kind() == Kind::integer; }
  bool is_number() const noexcept { return kind() == Kind::integer || kind() == Kind::real; }
  bool is_text() const noexcept { return kind() == Kind::text; }
  bool is_sequence() const noexcept { return kind() == Kind::sequence; }
  bool is_map() const noexcept { return kind() == Kind::map; }

  // The key path of this value from the file's top level: "image_width", "faults[2].kind".
  const std::string& name() const noexcept { return name_; }
  // 1-based line and column of the value in the file (0 when absent).
  int line() const noexcept;
  int column() const noexcept;

  double number() const;            // an integer or a real; 0 otherwise
  long long integer() const;        // an integer; 0 otherwise
  const std::string& text() const;  // the text of any scalar ("" for collections and absent values)
  const std::string& tag() const;   // "opencv-matrix" for !!opencv-matrix, else ""

  std::size_t size() const noexcept;                // elements of a sequence or entries of a map, else 0
  YamlNode operator[](std::size_t index) const;     // a sequence's element (absent past the end)
  YamlNode operator[](std::string_view key) const;  // a map's value (absent when not there or not a map)
  std::vector<std::string> keys() const;            // a map's keys in file order

 private:
  friend class YamlFile;
  YamlNode(std::shared_ptr<const YamlValue> tree, const YamlValue* value, std::string name)
      : tree_(std::move(tree)), value_(value), name_(std::move(name)) {}

  std::shared_ptr<const YamlValue> tree_;
  const YamlValue* value_ = nullptr;  // null: absent
  std::string name_;
};

class YamlFile {
 public:
  // Reads and parses `path`; throws ConfigError naming the file when it cannot be read or is not in the YAML above.
  explicit YamlFile(std::string path);
  // Parses `text` as the content of `path` (no file is read).
  YamlFile(std::string path, std::string_view text);

  const std::string& path() const noexcept { return path_; }
  const YamlNode& root() const noexcept { return root_; }

  // The top-level keys in file order. A file of its first line only is an empty map; a top level that is not a map
  // throws ConfigError ("is not a map of keys", expected `what`).
  std::vector<std::string> keys(std::string_view what = "") const;
  // Throws ConfigError for any top-level key not in `allowed` (a misspelt key is a mistake, not an extra).
  void reject_unknown_keys(std::initializer_list<std::string_view> allowed) const;

  // The value of a top-level key, absent when not there (no throw).
  YamlNode operator[](std::string_view key) const { return root_[key]; }
  // The value of a top-level key; throws ConfigError "is missing" when absent or empty (`key:`).
  YamlNode node(std::string_view key) const;

  int read_int(std::string_view key) const;
  double read_finite_double(std::string_view key) const;
  std::string read_string(std::string_view key) const;
  // A rows x cols matrix of finite numbers (an !!opencv-matrix map whose rows and cols are checked before its data).
  Matrix read_matrix(std::string_view key, int rows, int cols) const;
  Matrix read_matrix(const YamlNode& node, int rows, int cols) const;

 private:
  std::string path_;
  YamlNode root_;
};

// Reads `path` for a loader that walks the top-level keys itself: throws ConfigError naming the file when it cannot
// be read or parsed, or when its top level is neither a map nor empty. `keys`: what the map should hold, for the
// message.
YamlFile read_map_file(const std::string& path, std::string_view keys);

}  // namespace rsms::config
