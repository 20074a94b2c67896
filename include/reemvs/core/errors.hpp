#pragma once
// Errors at the boundaries (files, YAML, MJCF).  Expected run-time outcomes
// (a marker lost, a joint in its limit zone) are status values, not these.
#include <stdexcept>
#include <string>

namespace reemvs {

// Bad user input: a scenario or model file that cannot be used.
// Carries the file, the key path and the line (1-based, 0 if unknown);
// the CLI turns it into exit code 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, int line, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  int line() const { return line_; }
  const std::string& detail() const { return detail_; }  // the message without file, line and key

 private:
  std::string file_, key_;
  int line_;
  std::string detail_;
};

// A MuJoCo model that fails to compile or misses what reemvs needs.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output that could not be written (a full disk, a read-only directory):
// the run directory then stays marked INCOMPLETE (exit code 3).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace reemvs
