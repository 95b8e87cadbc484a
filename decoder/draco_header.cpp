#include "draco_header.h"

#include <cstring>

namespace d3dmc::dec {

namespace {

// A bounded cursor over the payload: every read checks what is left.
class Cursor {
 public:
  Cursor(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool byte(uint8_t* value) {
    if (at_ >= size_) return false;
    *value = data_[at_++];
    return true;
  }
  bool skip(uint64_t count) {
    if (count > size_ - at_) return false;
    at_ += size_t(count);
    return true;
  }
  bool le32(uint32_t* value) {
    if (size_ - at_ < 4) return false;
    *value = uint32_t(data_[at_]) | uint32_t(data_[at_ + 1]) << 8 | uint32_t(data_[at_ + 2]) << 16 |
             uint32_t(data_[at_ + 3]) << 24;
    at_ += 4;
    return true;
  }
  // Draco's unsigned varint: 7 bits per byte, least significant first, at most 5 bytes.
  bool varint(uint32_t* value) {
    uint64_t result = 0;
    for (int i = 0; i < 5; ++i) {
      uint8_t b;
      if (!byte(&b)) return false;
      result |= uint64_t(b & 0x7F) << (7 * i);
      if ((b & 0x80) == 0) {
        if (result > 0xFFFFFFFFull) return false;
        *value = uint32_t(result);
        return true;
      }
    }
    return false;
  }
  size_t left() const { return size_ - at_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

bool skip_name(Cursor& in) {
  uint8_t length;
  return in.byte(&length) && in.skip(length);
}

// Skips one metadata tree: entries (a name and a non-empty value) and named sub-trees. Every
// block consumes bytes, so the loop is bounded by the payload's size.
bool skip_metadata_tree(Cursor& in) {
  uint64_t pending = 1;
  bool top = true;
  while (pending > 0) {
    --pending;
    if (!top && !skip_name(in)) return false;
    top = false;
    uint32_t entries;
    if (!in.varint(&entries)) return false;
    for (uint32_t i = 0; i < entries; ++i) {
      uint32_t value_size;
      if (!skip_name(in) || !in.varint(&value_size) || value_size == 0 || !in.skip(value_size)) return false;
    }
    uint32_t children;
    if (!in.varint(&children) || children > in.left()) return false;
    pending += children;
  }
  return true;
}

// Geometry metadata: attribute metadata trees, each after its attribute's id, then the geometry's.
bool skip_metadata(Cursor& in) {
  uint32_t attributes;
  if (!in.varint(&attributes)) return false;
  for (uint32_t i = 0; i < attributes; ++i) {
    uint32_t unique_id;
    if (!in.varint(&unique_id) || !skip_metadata_tree(in)) return false;
  }
  return skip_metadata_tree(in);
}

}  // namespace

std::string read_draco_header(const uint8_t* data, size_t size, DracoHeaderCounts* counts) {
  Cursor in(data, size);
  if (size < 5 || std::memcmp(data, "DRACO", 5) != 0) return "the payload does not start with \"DRACO\"";
  in.skip(5);
  uint8_t major = 0, minor = 0, type = 0, method = 0, flags_low = 0, flags_high = 0;
  if (!in.byte(&major) || !in.byte(&minor) || !in.byte(&type) || !in.byte(&method) || !in.byte(&flags_low) ||
      !in.byte(&flags_high))
    return "the payload ends inside the Draco header";
  *counts = DracoHeaderCounts{};
  counts->mesh = type == 1;
  if (type > 1) return "Draco encoder type " + std::to_string(type) + " is neither a point cloud nor a triangular mesh";
  // 8.3.1: Draco 1.5's bitstream versions, mesh 2.2 and point cloud 2.3.
  const int expected_minor = counts->mesh ? 2 : 3;
  if (major != 2 || minor != expected_minor)
    return "Draco bitstream version " + std::to_string(major) + "." + std::to_string(minor) + " is not " +
           (counts->mesh ? "2.2" : "2.3");
  if (flags_high & 0x80) {
    if (!skip_metadata(in)) return "the Draco metadata is malformed";
  }
  if (!counts->mesh) {
    // Sequential (0) and kd-tree (1) point clouds start with the number of points as int32.
    if (method > 1) return "Draco point cloud method " + std::to_string(method) + " is unknown";
    if (!in.le32(&counts->points) || counts->points > 0x7FFFFFFFu) return "the Draco point count is malformed";
    return "";
  }
  if (method == 0) {
    if (!in.varint(&counts->faces) || !in.varint(&counts->points)) return "the Draco connectivity header is malformed";
    return "";
  }
  if (method != 1) return "Draco mesh method " + std::to_string(method) + " is unknown";
  counts->edgebreaker = true;
  uint8_t traversal, attribute_data;
  uint32_t symbols;
  if (!in.byte(&traversal) || !in.varint(&counts->points) || !in.varint(&counts->faces) || !in.byte(&attribute_data) ||
      !in.varint(&symbols) || !in.varint(&counts->split_symbols))
    return "the Draco edgebreaker header is malformed";
  if (counts->split_symbols > symbols) return "the Draco edgebreaker header has more split symbols than symbols";
  return "";
}

}  // namespace d3dmc::dec
