#pragma once
// Errors that crownsph reports to its user. Each kind maps to one exit status (docs/running.md).
#include <stdexcept>
#include <string>

namespace crownsph {

// Bad scene input: names the file, the line and the key ("FILE:LINE: KEY: what"). Exit status
// 2. Input that has no line (a command-line option about a folder, a file that cannot be opened)
// passes line 0 and reads "PLACE: KEY: what".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& key, const std::string& what)
      : std::runtime_error(message(file, line, key, what)) {}

 private:
  static std::string message(const std::string& file, int line, const std::string& key,
                             const std::string& what) {
    std::string m = file;
    if (line > 0) m.append(":").append(std::to_string(line));
    m.append(": ").append(key).append(": ").append(what);
    return one_line(std::move(m));
  }
  // One line, of bounded length, whatever the input quoted in it (found by fuzzing).
  static std::string one_line(std::string s) {
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    if (s.size() > 300) s = s.substr(0, 297) + "...";
    return s;
  }
};

// A run that went unstable (non-finite values, density out of bounds, particle out of the
// domain) or an integrator that failed. Exit status 3.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Failure of a library call (HDF5, SUNDIALS, the file system). Exit status 4.
class SystemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace crownsph
