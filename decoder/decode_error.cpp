#include "decode_error.h"

#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

const char* error_class_name(ErrorClass error_class) {
  switch (error_class) {
    case ErrorClass::bad_magic: return "bad_magic";
    case ErrorClass::unsupported_version: return "unsupported_version";
    case ErrorClass::truncated: return "truncated";
    case ErrorClass::crc_mismatch: return "crc_mismatch";
    case ErrorClass::unit_order: return "unit_order";
    case ErrorClass::out_of_range: return "out_of_range";
    case ErrorClass::intra_payload: return "intra_payload";
    case ErrorClass::trailing_data: return "trailing_data";
    case ErrorClass::hash_mismatch: return "hash_mismatch";
    case ErrorClass::limit_exceeded: return "limit_exceeded";
  }
  return "unknown";
}

namespace {
std::string describe(ErrorClass error_class, int64_t unit_index, int unit_type, uint64_t byte_offset,
                     const std::string& message) {
  std::string where;
  if (unit_index >= 0)
    where = "unit " + std::to_string(unit_index) + " (" + unit_type_name(unit_type) + ", at byte " +
            std::to_string(byte_offset) + ")";
  else
    where = "stream header (at byte " + std::to_string(byte_offset) + ")";
  return where + ": " + error_class_name(error_class) + ": " + message;
}
}  // namespace

DecodeError::DecodeError(ErrorClass error_class, int64_t unit_index, int unit_type, uint64_t byte_offset,
                         const std::string& message)
    : std::runtime_error(describe(error_class, unit_index, unit_type, byte_offset, message)),
      error_class_(error_class),
      unit_index_(unit_index),
      unit_type_(unit_type),
      byte_offset_(byte_offset) {
  D3DMC_COVER(std::string("error:") + error_class_name(error_class));
}

}  // namespace d3dmc::dec
