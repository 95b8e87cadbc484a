#include "stream_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace d3dmc::dec {

size_t MemorySource::read(uint8_t* buffer, size_t size) {
  const size_t n = std::min(size, size_ - at_);
  if (n > 0) std::memcpy(buffer, data_ + at_, n);
  at_ += n;
  return n;
}

FileSource::FileSource(const std::string& path) : path_(path) {
  fd_ = path == "-" ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  struct stat info;
  if (::fstat(fd_, &info) != 0) {
    const int error = errno;
    if (fd_ != STDIN_FILENO) ::close(fd_);
    throw std::runtime_error("cannot read " + path + ": " + std::strerror(error));
  }
  if (S_ISDIR(info.st_mode)) {
    if (fd_ != STDIN_FILENO) ::close(fd_);
    throw std::runtime_error("cannot read " + path + ": it is a directory");
  }
  if (S_ISREG(info.st_mode)) {
    size_ = int64_t(info.st_size);
    const off_t at = ::lseek(fd_, 0, SEEK_CUR);
    at_ = at > 0 ? int64_t(at) : 0;
  }
}

FileSource::~FileSource() {
  if (fd_ >= 0 && fd_ != STDIN_FILENO) ::close(fd_);
}

size_t FileSource::read(uint8_t* buffer, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd_, buffer + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot read " + path_ + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    done += size_t(n);
  }
  at_ += int64_t(done);
  if (size_ >= 0 && at_ > size_) size_ = at_;  // a file that grows while it is read
  return done;
}

}  // namespace d3dmc::dec
