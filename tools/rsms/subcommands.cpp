// The subcommand table: one line per subcommand, each implemented in its own cmd_<name>.cpp.
#include "tools/rsms/command_line.hpp"

namespace rsms::cli {

std::span<const Subcommand> subcommands() {
  static const Subcommand table[] = {
      {"help", "show the list of commands, or the help of one: rsms help CMD", run_help},
  };
  return table;
}

}  // namespace rsms::cli
