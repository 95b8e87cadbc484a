// Where the decoder reads a stream from, a piece at a time (clause 8.1 reads it unit by unit),
// so that a stream is never held whole and a wrong magic or an oversized unit fails at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace d3dmc::dec {

class StreamSource {
 public:
  virtual ~StreamSource() = default;
  // Copies up to `size` next bytes of the stream to `buffer` and returns how many; fewer than
  // `size` only at the end of the stream. Throws std::runtime_error on a read error.
  virtual size_t read(uint8_t* buffer, size_t size) = 0;
  // How many bytes are left, when that is known in advance (a buffer, a regular file); else -1.
  virtual int64_t bytes_left() const { return -1; }
};

// A stream in memory.
class MemorySource : public StreamSource {
 public:
  MemorySource(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t read(uint8_t* buffer, size_t size) override;
  int64_t bytes_left() const override { return int64_t(size_ - at_); }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

// A file, a pipe or a device, read with read(2); "-" is standard input.
class FileSource : public StreamSource {
 public:
  explicit FileSource(const std::string& path);  // throws std::runtime_error naming the file
  ~FileSource() override;
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  size_t read(uint8_t* buffer, size_t size) override;
  int64_t bytes_left() const override { return size_ < 0 ? -1 : size_ - at_; }

 private:
  std::string path_;
  int fd_ = -1;
  int64_t size_ = -1;  // regular files only
  int64_t at_ = 0;
};

}  // namespace d3dmc::dec
