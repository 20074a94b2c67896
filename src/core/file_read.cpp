#include "reemvs/core/file_read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace reemvs {

FileRead readRegularFile(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  FileRead r;
  const int fd = open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    r.status = errno == ENOENT || errno == ENOTDIR ? FileRead::Status::Missing : FileRead::Status::Unreadable;
    r.error = std::strerror(errno);
    return r;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    r.status = FileRead::Status::NotRegular;
    r.error = "not a regular file (a directory, FIFO or device)";
    close(fd);
    return r;
  }
  char buf[65536];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      r.status = FileRead::Status::Unreadable;
      r.error = std::strerror(errno);
      break;
    }
    if (n == 0) break;
    r.text.append(buf, static_cast<size_t>(n));
    if (r.text.size() > max_bytes) {
      r.status = FileRead::Status::TooLarge;
      r.error = "larger than " + std::to_string(max_bytes) + " bytes";
      break;
    }
  }
  close(fd);
  if (r.status != FileRead::Status::Ok) r.text.clear();
  return r;
}

}  // namespace reemvs
