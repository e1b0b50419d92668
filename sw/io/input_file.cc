// ReadInputFile: stat() first, then open(O_NONBLOCK), fstat() and read() (input_file.h).
#include "sw/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

namespace kpa::io {
namespace {

// What a stat()ed file is when it is not a regular file, as the messages say it.
std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a named pipe (FIFO)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string Errno(int e) {
  return e == ENOENT || e == ENOTDIR ? "no such file"
                                     : "cannot be read: " + std::string(std::strerror(e));
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string CheckInputFile(const std::string& path, const std::string& expected) {
  if (path.empty()) return "no such file (an empty name)";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Errno(errno);
  if (!S_ISREG(st.st_mode)) return "is " + KindOf(st.st_mode) + ", expected " + expected;
  return {};
}

std::string ReadInputFile(const std::string& path, size_t max_bytes, const std::string& expected,
                          std::vector<unsigned char>* bytes) {
  bytes->clear();
  if (path.empty()) return "no such file (an empty name)";
  struct stat before {};
  if (::stat(path.c_str(), &before) != 0) return Errno(errno);
  if (!S_ISREG(before.st_mode)) return "is " + KindOf(before.st_mode) + ", expected " + expected;
  if (static_cast<unsigned long long>(before.st_size) > max_bytes)
    return "is " + std::to_string(before.st_size) + " bytes, more than the " +
           std::to_string(max_bytes) + " allowed for " + expected;
  // O_NONBLOCK: should a named pipe have replaced the file since stat(), open() returns at once
  // instead of waiting for a writer; fstat() below then refuses it.
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) return Errno(errno);
  struct stat after {};
  if (::fstat(fd.get(), &after) != 0) return Errno(errno);
  if (!S_ISREG(after.st_mode) || after.st_dev != before.st_dev || after.st_ino != before.st_ino)
    return "changed while it was being opened (now " +
           (S_ISREG(after.st_mode) ? std::string("another file") : KindOf(after.st_mode)) + ")";
  if (static_cast<unsigned long long>(after.st_size) > max_bytes)
    return "is " + std::to_string(after.st_size) + " bytes, more than the " +
           std::to_string(max_bytes) + " allowed for " + expected;
  // Read to the end, at most max_bytes + 1 bytes (to see a file that grew past the limit).
  const size_t cap = max_bytes < SIZE_MAX ? max_bytes + 1 : max_bytes;
  bytes->resize(static_cast<size_t>(after.st_size));
  size_t got = 0;
  for (;;) {
    if (got == bytes->size()) {
      if (bytes->size() >= cap) break;
      bytes->resize(std::min(cap, bytes->size() + (size_t{1} << 16)));
    }
    const ssize_t n = ::read(fd.get(), bytes->data() + got, bytes->size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      bytes->clear();
      return Errno(e);
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  bytes->resize(got);
  if (got > max_bytes) {
    bytes->clear();
    return "grew past the " + std::to_string(max_bytes) + " bytes allowed for " + expected +
           " while it was being read";
  }
  return {};
}

}  // namespace kpa::io
