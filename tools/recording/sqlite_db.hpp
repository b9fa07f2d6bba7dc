#pragma once
// A thin RAII layer over the SQLite C API for the recorder: one connection, prepared statements, and errors
// that name the file and the SQL that failed. Nothing recorder-specific lives here.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace rsms::recording {

// A recording file could not be created, opened, written or read; the message names the file.
struct RecordingError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Statement;

class Database {
 public:
  enum class Mode { kCreate, kReadOnly };
  // kCreate: the file must not exist yet (callers decide about overwriting); kReadOnly: it must exist.
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Runs one or more statements without results (DDL, PRAGMA, BEGIN/COMMIT).
  void exec(std::string_view sql);
  // The first column of the first row of `sql` as text ("" when there is no row).
  std::string query_text(std::string_view sql);

  const std::string& path() const { return path_; }
  sqlite3* native() { return db_; }

  // "FILE: what: sqlite message" — every error of this layer is built with it.
  [[noreturn]] void fail(std::string_view what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

// One prepared statement, reused row after row (bind, step, reset).
class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are numbered from 1, as in SQLite.
  void bind(int index, std::int64_t value);
  void bind(int index, double value);
  void bind(int index, std::string_view text);
  void bind_blob(int index, std::span<const std::uint8_t> bytes);
  void bind_null(int index);

  // True while a row is available; false at the end. Throws on errors.
  bool step();
  // Runs a statement without results to completion and makes it ready for the next bind.
  void run();
  void reset();

  // Columns are numbered from 0, as in SQLite.
  std::int64_t column_int(int index);
  double column_double(int index);
  std::string column_text(int index);
  std::span<const std::uint8_t> column_blob(int index);  // valid until the next step or reset
  int column_type(int index);                            // SQLITE_INTEGER, SQLITE_FLOAT, ...
  int column_count();
  std::string column_name(int index);

 private:
  Database& db_;
  std::string sql_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace rsms::recording
