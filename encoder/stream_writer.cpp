#include "stream_writer.h"

#include <zlib.h>

#include <cinttypes>
#include <cstdio>
#include <ostream>

#include "bit_writer.h"

namespace d3dmc::enc {

namespace {

// The trace lines with the stream positions of every element but the ae(v) ones (whose positions
// count bins) moved by `bits`.
std::string moved_trace(const std::string& text, uint64_t bits) {
  if (bits == 0) return text;
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    end = end == std::string::npos ? text.size() : end + 1;
    std::string line = text.substr(start, end - start);
    start = end;
    if (line.size() > 10 && line[0] != '#' && line.find(" ae(v) ") == std::string::npos) {
      char position[32];
      std::snprintf(position, sizeof position, "%10" PRIu64, uint64_t(std::stoull(line.substr(0, 10))) + bits);
      line = position + line.substr(10);
    }
    out += line;
  }
  return out;
}

}  // namespace

StreamWriter::StreamWriter(Tracer& trace, int version_minor) : trace_(trace), version_minor_(version_minor) {
  BitWriter header;
  header.write_bits(kStreamMagic, 32);
  header.write_bits(kVersionMajor, 8);
  header.write_bits(uint64_t(version_minor), 8);
  bytes_ = header.bytes();
  trace_.element(0, SyntaxElement::stream_magic, kStreamMagic);
  trace_.element(32, SyntaxElement::version_major, kVersionMajor);
  trace_.element(40, SyntaxElement::version_minor, version_minor);
}

void StreamWriter::add_unit(UnitType type, const std::vector<uint8_t>& payload, const std::string& payload_trace) {
  const uint64_t offset = size();
  const size_t at = bytes_.size();
  bytes_.push_back(uint8_t(type));
  const std::string size_code = unit_size_code(version_minor_, payload.size());
  bytes_.insert(bytes_.end(), size_code.begin(), size_code.end());
  const uint64_t header_bytes = 1 + size_code.size();
  bytes_.insert(bytes_.end(), payload.begin(), payload.end());
  const uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), bytes_.data() + at, uInt(bytes_.size() - at)));
  for (int i = 3; i >= 0; --i) bytes_.push_back(uint8_t(crc >> (8 * i)));
  if (trace_.on()) {
    trace_.comment("unit " + std::to_string(unit_index_) + " at byte " + std::to_string(offset));
    trace_.element(offset * 8, SyntaxElement::unit_type, int(type));
    if (variable_unit_size(version_minor_)) {
      for (size_t i = 0; i < size_code.size(); ++i) {
        const uint8_t b = uint8_t(size_code[i]);
        trace_.element((offset + 1 + i) * 8, SyntaxElement::unit_size_more_flag, b >> 7);
        trace_.element((offset + 1 + i) * 8 + 1, SyntaxElement::unit_size_bits, b & 0x7F);
      }
    } else {
      trace_.element(offset * 8 + 8, SyntaxElement::unit_size, int64_t(payload.size()));
    }
    trace_.raw(moved_trace(payload_trace, 8 * (header_bytes - uint64_t(unit_header_bytes(version_minor_, 0)))));
    trace_.element((offset + header_bytes + payload.size()) * 8, SyntaxElement::unit_crc32, crc);
  }
  ++unit_index_;
}

}  // namespace d3dmc::enc
