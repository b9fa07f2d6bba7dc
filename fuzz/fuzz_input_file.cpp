#include "fuzz/fuzz_input_file.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace rsms::fuzz {

namespace {
[[noreturn]] void fail(const char* what) {
  std::perror(what);
  std::abort();
}
}  // namespace

FuzzInputFile::FuzzInputFile() : fd_(memfd_create("rsms-fuzz-input", MFD_CLOEXEC)) {
  if (fd_ < 0) fail("memfd_create");
  path_ = "/proc/self/fd/" + std::to_string(fd_);
}

FuzzInputFile::~FuzzInputFile() { close(fd_); }

void FuzzInputFile::write(const std::uint8_t* data, std::size_t size) {
  if (ftruncate(fd_, 0) != 0) fail("ftruncate");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
    if (n <= 0) fail("pwrite");
    done += static_cast<std::size_t>(n);
  }
}

std::string FuzzInputFile::read() const {
  std::string out;
  char buffer[4096];
  for (off_t at = 0;;) {
    const ssize_t n = pread(fd_, buffer, sizeof buffer, at);
    if (n < 0) fail("pread");
    if (n == 0) return out;
    out.append(buffer, static_cast<std::size_t>(n));
    at += n;
  }
}

}  // namespace rsms::fuzz
