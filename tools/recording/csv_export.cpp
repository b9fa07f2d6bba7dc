#include "tools/recording/csv_export.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "tools/recording/recording_reader.hpp"
#include "tools/recording/text_format.hpp"

namespace rsms::recording {

std::string csv_field(const std::string& value) {
  if (value.find_first_of(",\"\r\n") == std::string::npos) return value;
  std::string out = "\"";
  for (const char c : value) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

ExportResult export_csv(const std::string& recording_path, const std::string& directory) {
  RecordingReader reader(recording_path);
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (!std::filesystem::is_directory(directory)) throw RecordingError(directory + ": cannot create the directory");

  ExportResult result;
  for (const Topic topic : kAllTopics) {
    const auto t = static_cast<std::size_t>(topic);
    const std::string file = (std::filesystem::path(directory) / (std::string(topic_name(topic)) + ".csv")).string();
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) throw RecordingError(file + ": cannot write");

    Statement q(reader.database(), "SELECT * FROM " + std::string(table_name(topic)) + " ORDER BY rec_seq");
    std::vector<int> columns;  // every column but the CDR bytes
    for (int c = 0; c < q.column_count(); ++c) {
      if (q.column_name(c) != "cdr") columns.push_back(c);
    }
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i == 0 ? "" : ",") << q.column_name(columns[i]);
    out << "\r\n";
    while (q.step()) {
      for (std::size_t i = 0; i < columns.size(); ++i) {
        const int c = columns[i];
        if (i != 0) out << ',';
        switch (q.column_type(c)) {
          case SQLITE_NULL:
            break;  // an empty field: NaN or an absent harmonic
          case SQLITE_INTEGER:
            out << q.column_int(c);
            break;
          case SQLITE_FLOAT:
            out << format_double(q.column_double(c));
            break;
          default:
            out << csv_field(q.column_text(c));
        }
      }
      out << "\r\n";
      ++result.rows[t];
    }
    out.close();
    if (!out) throw RecordingError(file + ": write failed");
    result.files[t] = file;
  }
  return result;
}

}  // namespace rsms::recording
