// Bit reader for u(n), ue(v) and f(n) (clause 7.2), most significant bit first, with a sticky
// error: reading past the end returns zeros and sets error(), which the caller checks once per
// syntax structure.
#pragma once

#include <cstddef>
#include <cstdint>

namespace d3dmc::dec {

class BitReader {
 public:
  BitReader(const uint8_t* data, size_t size_bytes, uint64_t base_bit_position = 0)
      : data_(data), size_bits_(uint64_t(size_bytes) * 8), base_(base_bit_position) {}

  uint32_t read_bit() {
    if (position_ >= size_bits_) {
      error_ = true;
      return 0;
    }
    const uint32_t bit = (data_[position_ >> 3] >> (7 - (position_ & 7))) & 1;
    ++position_;
    return bit;
  }

  // u(n), 0 <= n <= 64.
  uint64_t read_bits(int n);
  // ue(v), 9.1: at most 32 leading zero bits; a longer prefix sets the error.
  uint64_t read_ue();
  // se(v), 9.1.1: ue(v) code k mapped to (-1)^(k+1) * Ceil( k / 2 ).
  int64_t read_se() {
    const uint64_t k = read_ue();
    return (k & 1) ? int64_t((k + 1) / 2) : -int64_t(k / 2);
  }
  // f(64) read as the IEEE 754 binary64 whose bit pattern it is.
  double read_f64();

  // u(n) for lookahead, n <= 32: bits past the end read as zeros without setting the error
  // (the caller decides later whether it really consumed them).
  uint32_t read_bits_padded(int n) {
    if (position_ + uint64_t(n) <= size_bits_) return uint32_t(read_bits(n));
    uint32_t value = 0;
    for (int i = 0; i < n; ++i) {
      const uint32_t bit = position_ < size_bits_ ? (data_[position_ >> 3] >> (7 - (position_ & 7))) & 1 : 0;
      value = (value << 1) | bit;
      ++position_;
    }
    return value;
  }
  // Moves the read position back to a bit already read; reading past the end is then detected
  // again from there.
  void rewind_to(uint64_t position) {
    position_ = position;
    error_ = position_ > size_bits_;
  }

  bool error() const { return error_; }
  const uint8_t* data() const { return data_; }
  uint64_t size_bits() const { return size_bits_; }
  bool byte_aligned() const { return (position_ & 7) == 0; }
  uint64_t bits_left() const { return position_ >= size_bits_ ? 0 : size_bits_ - position_; }
  // Bits consumed within this reader's data.
  uint64_t position() const { return position_; }
  // Position in the whole stream, for traces and error messages.
  uint64_t stream_position() const { return base_ + position_; }

 private:
  const uint8_t* data_;
  uint64_t size_bits_;
  uint64_t base_;
  uint64_t position_ = 0;
  bool error_ = false;
};

}  // namespace d3dmc::dec
