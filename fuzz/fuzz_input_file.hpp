#pragma once
// FuzzInputFile: hands a fuzzer's input to a loader that takes a path. The bytes go into an anonymous
// in-memory file (memfd_create); path() is its /proc/self/fd name, which fopen (and so cv::FileStorage) opens
// like any file. Why not a temporary file: nothing on disk per input, nothing left behind by a crash, and no
// clash between fuzzers running side by side. Why not cv::FileStorage::MEMORY: the loaders take a path, and
// fuzzing them through that path tests the code the operator's file goes through.
#include <cstddef>
#include <cstdint>
#include <string>

namespace rsms::fuzz {

class FuzzInputFile {
 public:
  FuzzInputFile();
  ~FuzzInputFile();
  FuzzInputFile(const FuzzInputFile&) = delete;
  FuzzInputFile& operator=(const FuzzInputFile&) = delete;

  // Replaces the file's content with these bytes (aborts if the kernel refuses: that is not a finding).
  void write(const std::uint8_t* data, std::size_t size);
  // The file's content as it is now (what a save wrote there).
  std::string read() const;
  const std::string& path() const noexcept { return path_; }

 private:
  int fd_;
  std::string path_;
};

}  // namespace rsms::fuzz
