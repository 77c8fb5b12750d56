#pragma once
// Every byte crownsph writes goes through here, so that every write failure (ENOSPC, EDQUOT, EIO,
// a folder removed or made read-only) becomes one SystemError naming the file and the system's
// reason, and no file is ever left torn (docs/running.md, "Faults").
#include <cstdint>
#include <string>
#include <string_view>

namespace crownsph {

// Writes `bytes` to `path` through PATH.tmp, fsync and a rename: `path` holds either its old
// content or the new one, never a part. On failure the temporary file is removed.
void write_file_atomically(const std::string& path, std::string_view bytes);

// A file that grows by whole records (diagnostics.csv): a record that cannot be written whole
// is cut off again, so the file ends with the last complete record. The file is opened for each
// record, not held open: a folder removed or remounted read-only under a run is noticed at the
// next record, not written into an unlinked file.
class AppendFile {
 public:
  AppendFile() = default;
  AppendFile(const std::string& path, bool truncate);
  void append(std::string_view record) const;

 private:
  std::string path_;
};

// Bytes free to an unprivileged user on the file system holding `dir` (statvfs); -1 if unknown.
double free_bytes(const std::string& dir);

// Test hook: with CROWNSPH_FAIL_WRITE=N in the environment, the N-th write (counted from 1 over
// the process) fails with ENOSPC, as on a full disk.
int injected_write_error();

}  // namespace crownsph
