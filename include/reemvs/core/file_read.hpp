#pragma once
// Reading a file that a user names, safely: opened without blocking (a FIFO
// or a device never stalls the reader), checked to be a regular file on the
// descriptor itself (no window between the check and the read), and read to
// at most a cap (a /proc file that says 0 bytes is read as far as the cap).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace reemvs {

struct FileRead {
  enum class Status { Ok, Missing, NotRegular, TooLarge, Unreadable } status = Status::Ok;
  std::string text;   // when Ok
  std::string error;  // what went wrong, for a message
};

// The file's bytes, or why not.  Symbolic links are followed (a loop is Unreadable).
FileRead readRegularFile(const std::filesystem::path& file, std::uintmax_t max_bytes);

}  // namespace reemvs
