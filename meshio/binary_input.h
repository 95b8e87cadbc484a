// Reading binary formats (MD2, PC2, MDD, glTF buffers): bounds-checked little- and big-endian
// fields, each failure naming the file and the byte offset. Internal to meshio.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "meshio_internal.h"

namespace d3dmc::meshio::detail {

class BinaryInput {
 public:
  BinaryInput(const std::string& path, const std::string& data) : path_(path), data_(data) {}

  size_t size() const { return data_.size(); }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail_at(uint64_t offset, const std::string& what) const {
    fail(path_ + ": byte offset " + std::to_string(offset) + ": " + what);
  }

  // Fails unless `count` items of `item_size` bytes from `offset` lie inside the file.
  void need(uint64_t offset, uint64_t count, uint64_t item_size, const std::string& what) const {
    const uint64_t size = data_.size();
    if (offset > size || (item_size != 0 && count > (size - offset) / item_size))
      fail_at(offset, what + " (" + std::to_string(count) + " x " + std::to_string(item_size) +
                          " bytes) reaches past the end of the file (" + std::to_string(size) + " bytes)");
  }

  uint32_t u32le(uint64_t offset) const { return uint32_t(bytes(offset, 4, false)); }
  int32_t i32le(uint64_t offset) const { return int32_t(u32le(offset)); }
  uint16_t u16le(uint64_t offset) const { return uint16_t(bytes(offset, 2, false)); }
  uint8_t u8(uint64_t offset) const { return uint8_t(bytes(offset, 1, false)); }
  float f32le(uint64_t offset) const { return as_float(u32le(offset)); }
  uint32_t u32be(uint64_t offset) const { return uint32_t(bytes(offset, 4, true)); }
  float f32be(uint64_t offset) const { return as_float(u32be(offset)); }

 private:
  uint64_t bytes(uint64_t offset, int count, bool big_endian) const {
    need(offset, 1, uint64_t(count), "a field");
    uint64_t value = 0;
    for (int i = 0; i < count; ++i) {
      const uint64_t byte = static_cast<unsigned char>(data_[offset + uint64_t(i)]);
      value |= byte << (8 * (big_endian ? count - 1 - i : i));
    }
    return value;
  }
  static float as_float(uint32_t bits) {
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

  const std::string& path_;
  const std::string& data_;
};

// A whole binary file, refused above the limit before it is read.
std::string read_binary_file(const std::string& path, const ReadOptions& options);

}  // namespace d3dmc::meshio::detail
