// Edits of a generated stream for the reject cases: finding a unit, replacing its payload (unit_size
// and CRC-32 made right), and insisting that the reference decoder rejects the result.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "conformance_case.h"
#include "decode_error.h"
#include "syntax.h"

namespace d3dmc::conformance {

// The byte offset of the nth unit of a type in a stream (its unit_type byte).
size_t unit_at(const std::vector<uint8_t>& s, UnitType type, int nth = 0);
// The payload of the unit at `at`.
std::vector<uint8_t> payload_at(const std::vector<uint8_t>& s, size_t at);
// The stream with the payload of the unit at `at` replaced, its unit_size and CRC-32 made right.
std::vector<uint8_t> with_payload(const std::vector<uint8_t>& s, size_t at, const std::vector<uint8_t>& payload);
// Throws unless the reference decoder rejects the stream with the class and a message naming the check.
void expect_rejected(const std::string& name, const std::vector<uint8_t>& s, dec::ErrorClass error_class,
                     const std::string& message);
// A reject case made by editing the stream `base` describes.
Case edited_reject(const std::string& name, dec::ErrorClass error_class, const std::string& description,
                   const std::vector<uint8_t>& stream, const std::string& base, const std::string& edit);

}  // namespace d3dmc::conformance
