#pragma once
// Can this process use a serial device? Asked at load (HLR-DEP-001) so that a missing adapter, a wrong path or a
// missing dialout permission refuses the start with the key and the path, instead of a link that retries forever
// in the background while the processes report MISSING records.
#include <string>

namespace rsms::deployment {

// "" when `path` exists, is a terminal (a tty, a USB or RS-422 adapter, a pseudo-terminal) and opens for reading
// and writing without becoming the process's controlling terminal; otherwise what is wrong
// ("No such file or directory", "Permission denied", "is not a terminal"). Opens and closes it: no byte is read.
std::string serial_device_problem(const std::string& path);

// "" when `path` opens for reading; otherwise the system's reason.
std::string readable_file_problem(const std::string& path);

}  // namespace rsms::deployment
