// Assembles a stream (7.3.1, 7.3.2): the stream header, then units with their CRC-32.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "syntax.h"
#include "trace_format.h"

namespace d3dmc::enc {

class StreamWriter {
 public:
  // version_minor: 0 for a stream of the 1.0 subset, 1 when it uses a 1.1 tool.
  StreamWriter(Tracer& trace, int version_minor);

  // Stream bit position of the first payload bit of the next unit, for its trace. In version 1.6
  // the unit_size of a payload not yet coded is taken to fit one byte; add_unit moves the payload's
  // trace positions where it takes more.
  uint64_t next_payload_bit() const { return (size() + unit_header_bytes(version_minor_, 0)) * 8; }

  // payload_trace: the payload's trace lines, printed after the unit header as the decoder does.
  void add_unit(UnitType type, const std::vector<uint8_t>& payload, const std::string& payload_trace);

  // Bytes of the stream so far, those taken included.
  uint64_t size() const { return taken_ + bytes_.size(); }
  // The bytes written since the last take (whole units), which the writer no longer holds.
  std::vector<uint8_t> take() {
    taken_ += bytes_.size();
    std::vector<uint8_t> out;
    out.swap(bytes_);
    return out;
  }

 private:
  Tracer& trace_;
  int version_minor_;
  std::vector<uint8_t> bytes_;
  uint64_t taken_ = 0;
  int64_t unit_index_ = 0;
};

}  // namespace d3dmc::enc
