#include "crownsph/io/file.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "crownsph/error.hpp"

namespace crownsph {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw SystemError("cannot " + what + " " + path + ": " + std::strerror(err));
}

// Writes all of `bytes` to fd; returns 0 or the errno of the failure.
int write_all(int fd, std::string_view bytes) {
  if (const int e = injected_write_error()) return e;
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

}  // namespace

int injected_write_error() {
  static const long fail_at = [] {
    const char* v = std::getenv("CROWNSPH_FAIL_WRITE");
    return v ? std::atol(v) : 0L;
  }();
  static std::atomic<long> writes{0};
  if (fail_at <= 0) return 0;
  return ++writes >= fail_at ? ENOSPC : 0;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("write", tmp, errno);
  int err = write_all(fd, bytes);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());  // frees what it held; `path` keeps its last complete content
    fail("write", tmp, err);
  }
}

AppendFile::AppendFile(const std::string& path, bool truncate) : path_(path) {
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
  if (fd < 0 || ::close(fd) != 0) fail("write", path, errno);
}

void AppendFile::append(std::string_view record) const {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) fail("write", path_, errno);
  const off_t before = ::lseek(fd, 0, SEEK_END);
  int err = write_all(fd, record);
  if (err != 0) {
    // Cut off what part of the record got through; should that fail too, the error below still
    // stops the run, and a resume rewrites the file from its complete rows.
    [[maybe_unused]] const int cut = before >= 0 ? ::ftruncate(fd, before) : -1;
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) fail("write", path_, err);
}

double free_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return -1;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

}  // namespace crownsph
