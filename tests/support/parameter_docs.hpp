#pragma once
// A configuration file's docs table tested equal to its parameter table: every row of the table in the docs
// section as parameter_docs_row writes it, and no other row there (a key the code does not have).
#include <gtest/gtest.h>

#include <span>
#include <string>

#include "platform/config/parameter_table.hpp"
#include "tests/support/text_files.hpp"

namespace rsms::test {

// The table under `heading` in the file `docs_path` (its first "| --- |" rule after the heading and the rows that
// follow it) holds exactly the rows of `table`.
inline void expect_docs_table_is_the_codes(const std::string& docs_path, const std::string& heading,
                                           std::span<const config::Parameter> table) {
  const std::string docs = read_text_file(docs_path);
  const std::size_t at_heading = docs.find(heading);
  ASSERT_NE(at_heading, std::string::npos) << docs_path << " lacks " << heading;
  const std::string section = docs.substr(at_heading);
  for (const auto& p : table) {
    const std::string row = config::parameter_docs_row(p);
    EXPECT_NE(section.find(row + "\n"), std::string::npos) << docs_path << " lacks the row\n" << row;
  }
  std::size_t docs_rows = 0;
  std::size_t at = section.find("| --- |");
  ASSERT_NE(at, std::string::npos) << docs_path;
  for (at = section.find('\n', at) + 1; section.compare(at, 2, "| ") == 0; at = section.find('\n', at) + 1) ++docs_rows;
  EXPECT_EQ(docs_rows, table.size()) << docs_path << ": rows under " << heading;
}

}  // namespace rsms::test
