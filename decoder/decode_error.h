// Errors a conforming decoder reports (clause 10): each names its class, the unit and the byte.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace d3dmc::dec {

enum class ErrorClass {
  bad_magic,            // not a d3dmc stream
  unsupported_version,  // version_major / version_minor this decoder does not implement
  truncated,            // the data ends inside a unit or before end_of_stream
  crc_mismatch,         // unit_crc32 differs from the CRC-32 of the unit
  unit_order,           // a unit where clause 7.4.2 does not allow it
  out_of_range,         // a syntax element outside its range, or an inconsistent count
  intra_payload,        // the Draco payload of an I-mesh does not decode as clause 8.3 requires
  trailing_data,        // bits after the end of a syntax structure within its unit
  hash_mismatch,        // a frame_md5 differs from the decoded frame (--verify)
  limit_exceeded,       // the stream needs more than the decoder's level or its memory allows (10.4)
};

const char* error_class_name(ErrorClass error_class);

class DecodeError : public std::runtime_error {
 public:
  DecodeError(ErrorClass error_class, int64_t unit_index, int unit_type, uint64_t byte_offset,
              const std::string& message);
  ErrorClass error_class() const { return error_class_; }
  int64_t unit_index() const { return unit_index_; }  // -1 before the first unit
  int unit_type() const { return unit_type_; }
  uint64_t byte_offset() const { return byte_offset_; }

 private:
  ErrorClass error_class_;
  int64_t unit_index_;
  int unit_type_;
  uint64_t byte_offset_;
};

}  // namespace d3dmc::dec
