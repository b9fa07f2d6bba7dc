#include "platform/runtime/data_paths.hpp"

#include <stdexcept>
#include <system_error>

namespace rsms::platform {

namespace fs = std::filesystem;

std::vector<fs::path> data_file_candidates(const fs::path& exe_dir, const fs::path& relative) {
  std::vector<fs::path> out;
  fs::path dir = exe_dir;
  for (int level = 0; level <= kDataSearchLevels; ++level) {
    out.push_back(dir / kDataSubdirectory / relative);
    if (!dir.has_relative_path()) break;  // the root: no folder above it
    dir = dir.parent_path();
  }
  return out;
}

fs::path choose_data_file(const fs::path& exe_dir, const fs::path& relative,
                          const std::function<bool(const fs::path&)>& exists) {
  const auto candidates = data_file_candidates(exe_dir, relative);
  for (const auto& candidate : candidates) {
    if (exists(candidate)) return candidate;
  }
  return candidates.size() > 1 ? candidates[1] : candidates.front();
}

fs::path executable_directory() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("/proc/self/exe: cannot read the executable's path: " + error.message());
  return exe.parent_path();
}

fs::path data_file(const fs::path& relative) {
  return choose_data_file(executable_directory(), relative, [](const fs::path& p) {
    std::error_code ignored;  // unreadable counts as absent: the next candidate, or the expected place
    return fs::is_regular_file(p, ignored);
  });
}

}  // namespace rsms::platform
