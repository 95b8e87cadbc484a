#include "stream_writer.h"

#include <zlib.h>

#include <ostream>

#include "bit_writer.h"

namespace d3dmc::enc {

StreamWriter::StreamWriter(Tracer& trace, int version_minor) : trace_(trace) {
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
  BitWriter header;
  header.write_bits(uint8_t(type), 8);
  header.write_bits(payload.size(), 32);
  bytes_.insert(bytes_.end(), header.bytes().begin(), header.bytes().end());
  bytes_.insert(bytes_.end(), payload.begin(), payload.end());
  const uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), bytes_.data() + at, uInt(bytes_.size() - at)));
  for (int i = 3; i >= 0; --i) bytes_.push_back(uint8_t(crc >> (8 * i)));
  if (trace_.on()) {
    trace_.comment("unit " + std::to_string(unit_index_) + " at byte " + std::to_string(offset));
    trace_.element(offset * 8, SyntaxElement::unit_type, int(type));
    trace_.element(offset * 8 + 8, SyntaxElement::unit_size, int64_t(payload.size()));
    trace_.raw(payload_trace);
    trace_.element((offset + kUnitHeaderBytes + payload.size()) * 8, SyntaxElement::unit_crc32, crc);
  }
  ++unit_index_;
}

}  // namespace d3dmc::enc
