#pragma once
// Where RSMS finds the data files it ships (QoS profiles, default configurations, fault plans): relative to the
// running executable, never a path of the machine that built it. An installed tree is <prefix>/bin/rsms beside
// <prefix>/share/rsms/...; the build tree has the same layout (build/bin/rsms, build/share/rsms/..., staged at
// configure time by cmake/RsmsInstall.cmake), so one rule serves an installed package, a copy of it at any
// path and the build folder. Test executables sit deeper in the build tree (build/tests/<area>/), hence the
// search up a few parent folders rather than one fixed "../share".
#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

namespace rsms::platform {

// The data folder below a prefix: <prefix>/share/rsms.
inline constexpr std::string_view kDataSubdirectory = "share/rsms";
// How many folders above the executable's own folder are searched: bin/ -> prefix is 1; the deepest test
// executable (build/tests/integration/<name>/) is 3 below the build folder.
inline constexpr int kDataSearchLevels = 4;

// The places `relative` (e.g. "dds/rsms_dds_profiles.xml") is looked for, nearest first:
// <exe_dir>/share/rsms/<relative>, <exe_dir>/../share/rsms/<relative>, ... up kDataSearchLevels folders (fewer
// at the file system's root). Pure: no file system access. `exe_dir` must be absolute and normal.
std::vector<std::filesystem::path> data_file_candidates(const std::filesystem::path& exe_dir,
                                                        const std::filesystem::path& relative);

// The first candidate for which `exists` is true; when none is, the installed layout's place
// (<exe_dir>/../share/rsms/<relative>), so that the reader that opens it names where the file was expected.
std::filesystem::path choose_data_file(const std::filesystem::path& exe_dir, const std::filesystem::path& relative,
                                       const std::function<bool(const std::filesystem::path&)>& exists);

// The folder of the running executable (/proc/self/exe resolved). Throws std::runtime_error naming
// /proc/self/exe and the reason when it cannot be read.
std::filesystem::path executable_directory();

// The shipped data file `relative` for this executable: choose_data_file on executable_directory() and the
// file system.
std::filesystem::path data_file(const std::filesystem::path& relative);

}  // namespace rsms::platform
