// 8.1 the decoding process of a stream, and 7.3.1-7.3.3 / 7.3.8 / 7.3.9 syntax.
#include "decoder.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <vector>

#include "bit_reader.h"
#include "coverage.h"
#include "i_mesh_decoder.h"
#include "p_mesh_decoder.h"
#include "syntax.h"
#include "tracer.h"

namespace d3dmc::dec {

namespace {

// 7.3.3: the sequence header payload, 41 bytes in version 1.0, 42 from version 1.1 on.
uint64_t sequence_header_bits(int version_minor) { return (version_minor >= 1 ? 42 : 41) * 8; }

class StreamDecoder {
 public:
  StreamDecoder(StreamSource& source, const DecoderOptions& options, const FrameSink& sink, const HeaderSink& on_header)
      : source_(source), options_(options), sink_(sink), on_header_(on_header), trace_(options.trace) {}

  SequenceHeader run() {
    while (step()) {
    }
    return sequence_;
  }

  // Reads and decodes the next unit (the stream header first); at the end of the data, makes
  // the end-of-stream checks. Returns false once the stream has ended and passed them.
  bool step() {
    if (finished_) return false;
    if (!started_) {
      started_ = true;
      read_stream_header();
      return true;
    }
    if (read_unit(unit_index_, offset_, ended_, &offset_, &ended_)) {
      ++unit_index_;
      return true;
    }
    finish(unit_index_, offset_, ended_);
    finished_ = true;
    return false;
  }

  bool have_sequence() const { return have_sequence_; }
  const SequenceHeader& sequence() const { return sequence_; }

 private:
  void finish(int64_t unit_index, uint64_t offset, bool ended) {
    if (!ended) {
      // 8.1.4: the missing end_of_stream unit is found before the frame count.
      if (options_.start_mesh_index == 0 && have_sequence_ && frames_output_ + (pending_ ? 1 : 0) != sequence_.frame_count)
        D3DMC_COVER("order:end_truncated_before_frame_count");
      throw DecodeError(ErrorClass::truncated, unit_index, 0, offset,
                        "the stream ends without an end_of_stream unit");
    }
    flush_pending(unit_index, offset, true);
    if (options_.start_mesh_index > 0 && frames_output_ == 0) {
      D3DMC_COVER("rule:no_i_mesh_at_start");
      throw DecodeError(ErrorClass::out_of_range, unit_index - 1, int(UnitType::end_of_stream), offset,
                        "no I-mesh has a mesh_index of " + std::to_string(options_.start_mesh_index) + " or more");
    }
    if (options_.start_mesh_index == 0 && frames_output_ != sequence_.frame_count)
      throw DecodeError(ErrorClass::out_of_range, unit_index - 1, int(UnitType::end_of_stream), offset,
                        "decoded " + std::to_string(frames_output_) + " frames, frame_count is " +
                            std::to_string(sequence_.frame_count));
    if (!have_sequence_)
      throw DecodeError(ErrorClass::unit_order, 0, 0, 6, "no sequence_header");
  }

  // 7.3.1 d3dmc_stream( ): stream_magic, version_major, version_minor. The magic is checked as
  // soon as its 4 bytes are read.
  void read_stream_header() {
    uint8_t bytes[6];
    const size_t magic_bytes = source_.read(bytes, 4);
    BitReader magic_reader(bytes, magic_bytes);
    const uint64_t magic = magic_reader.read_bits(32);
    if (magic_reader.error() || magic != kStreamMagic) {
      if (magic_bytes < 4) D3DMC_COVER("order:magic_before_truncated");  // 10.3: fewer than 4 bytes
      throw DecodeError(ErrorClass::bad_magic, -1, 0, 0, "stream_magic is not \"D3MC\": not a d3dmc stream");
    }
    const size_t version_bytes = source_.read(bytes + 4, 2);
    BitReader reader(bytes, 4 + version_bytes);
    reader.read_bits(32);
    trace_.element(0, SyntaxElement::stream_magic, int64_t(magic));
    const uint64_t major = reader.read_bits(8);
    const uint64_t minor = reader.read_bits(8);
    if (reader.error()) {
      // 10.3: a stream of 4 or 5 bytes is truncated, whatever version_major it has.
      if (version_bytes == 1 && bytes[4] != kVersionMajor) D3DMC_COVER("order:truncated_before_version");
      throw DecodeError(ErrorClass::truncated, -1, 0, 4, "the stream ends inside its header");
    }
    trace_.element(32, SyntaxElement::version_major, int64_t(major));
    trace_.element(40, SyntaxElement::version_minor, int64_t(minor));
    if (major != uint64_t(kVersionMajor) || minor > uint64_t(info(SyntaxElement::version_minor).max))
      throw DecodeError(ErrorClass::unsupported_version, -1, 0, 4,
                        "version " + std::to_string(major) + "." + std::to_string(minor) +
                            "; this decoder implements " + std::to_string(kVersionMajor) + "." +
                            std::to_string(kVersionMinor));
    sequence_.version_minor = int(minor);
    D3DMC_COVER("version:1." + std::to_string(minor));
  }

  // Bytes left in the source after `already` read ones, counted without keeping them.
  uint64_t count_rest(uint64_t already) {
    if (source_.bytes_left() >= 0) return already + uint64_t(source_.bytes_left());
    uint8_t scratch[65536];
    for (size_t n; (n = source_.read(scratch, sizeof scratch)) > 0;) already += n;
    return already;
  }

  // Reads unit_size payload bytes and the CRC after the header in unit_; the buffer grows with
  // what actually arrives, so a unit_size beyond the data never allocates for what is not there.
  // Returns the number of bytes after the header that were available.
  size_t read_unit_body(uint64_t unit_size, size_t header) {
    const size_t need = size_t(unit_size) + kUnitTrailerBytes;
    size_t got = 0;
    while (got < need) {
      const size_t step = std::min(need - got, std::max<size_t>(got, size_t(1) << 16));
      unit_.resize(header + got + step);
      const size_t n = source_.read(unit_.data() + header + got, step);
      got += n;
      if (n < step) break;
    }
    unit_.resize(header + got);
    return got;
  }

  // 7.3.2 unit( ). Returns false at the end of the data; else sets *next_offset past the unit.
  bool read_unit(int64_t unit_index, uint64_t offset, bool already_ended, uint64_t* next_offset, bool* ended) {
    // Version 1.6: unit_size takes 1 to 5 bytes, read one at a time after the first.
    const int minor = sequence_.version_minor;
    const size_t shortest = variable_unit_size(minor) ? 2 : size_t(kUnitHeaderBytes);
    unit_.resize(kMaxUnitHeaderBytes);
    size_t header_bytes = source_.read(unit_.data(), shortest);
    if (header_bytes == 0) return false;
    if (already_ended) {
      // 10.3: bytes after end_of_stream, before they are read as a unit (or the stream's end checks).
      if (header_bytes < shortest) D3DMC_COVER("order:trailing_before_unit_header");
      if (options_.start_mesh_index > 0 && frames_output_ == 0 && !pending_) D3DMC_COVER("order:trailing_before_start_check");
      throw DecodeError(ErrorClass::trailing_data, unit_index, 0, offset,
                        std::to_string(count_rest(header_bytes)) + " bytes after end_of_stream");
    }
    if (header_bytes < shortest)
      throw DecodeError(ErrorClass::truncated, unit_index, 0, offset, "the stream ends inside a unit header");
    const int unit_type = unit_[0];
    uint64_t unit_size = 0;
    int size_bytes = 0;
    UnitSizeCode code;
    while ((code = parse_unit_size(unit_.data() + 1, header_bytes - 1, minor, &unit_size, &size_bytes)) ==
           UnitSizeCode::incomplete) {
      if (source_.read(unit_.data() + header_bytes, 1) != 1) {
        D3DMC_COVER("unit:size_truncated");
        throw DecodeError(ErrorClass::truncated, unit_index, unit_type, offset, "the stream ends inside a unit header");
      }
      ++header_bytes;
    }
    if (code == UnitSizeCode::leading_zero) {
      D3DMC_COVER("unit:size_leading_zero");
      throw DecodeError(ErrorClass::out_of_range, unit_index, unit_type, offset,
                        "unit_size starts with a zero group (unit_size_more_flag 1, unit_size_bits 0)");
    }
    if (code == UnitSizeCode::too_long) {
      D3DMC_COVER("unit:size_too_long");
      throw DecodeError(ErrorClass::out_of_range, unit_index, unit_type, offset,
                        "unit_size takes more than " + std::to_string(kMaxUnitSizeBytes) + " bytes");
    }
    if (variable_unit_size(minor)) D3DMC_COVER("unit:size_bytes_" + std::to_string(size_bytes));
    const size_t header = header_bytes;
    auto runs_past = [&](uint64_t left) {
      return DecodeError(ErrorClass::truncated, unit_index, unit_type, offset,
                         "unit_size " + std::to_string(unit_size) + " runs past the end of the stream (" +
                             std::to_string(left) + " bytes left)");
    };
    const int64_t known_left = source_.bytes_left();
    if (unit_size > uint64_t(info(SyntaxElement::unit_size).max) ||
        (known_left >= 0 && unit_size + kUnitTrailerBytes > uint64_t(known_left)))
      throw runs_past(known_left >= 0 ? uint64_t(known_left) : count_rest(0));
    // 10.4: refused before anything is read or allocated for it.
    if (unit_size > options_.limits.max_unit_bytes)
      throw DecodeError(ErrorClass::limit_exceeded, unit_index, unit_type, offset,
                        "unit_size " + std::to_string(unit_size) + " exceeds the decoder's limit of " +
                            std::to_string(options_.limits.max_unit_bytes) + " bytes per unit (level " +
                            std::to_string(options_.limits.level) + ")");
    try {
      const size_t body_bytes = read_unit_body(unit_size, header);
      if (body_bytes < unit_size + kUnitTrailerBytes) throw runs_past(body_bytes);
    } catch (const std::bad_alloc&) {
      throw DecodeError(ErrorClass::limit_exceeded, unit_index, unit_type, offset,
                        "out of memory reading a unit of " + std::to_string(unit_size) + " bytes");
    }
    const uint8_t* payload = unit_.data() + header;
    const uint8_t* crc_bytes = payload + unit_size;
    const uint32_t stored_crc = uint32_t(crc_bytes[0]) << 24 | uint32_t(crc_bytes[1]) << 16 |
                                uint32_t(crc_bytes[2]) << 8 | uint32_t(crc_bytes[3]);
    const uint32_t computed_crc =
        uint32_t(crc32(crc32(0L, Z_NULL, 0), unit_.data(), uInt(header + unit_size)));
    if (trace_.on()) trace_.comment("unit " + std::to_string(unit_index) + " at byte " + std::to_string(offset));
    trace_.element(offset * 8, SyntaxElement::unit_type, unit_type);
    if (variable_unit_size(minor)) {
      for (int i = 0; i < size_bytes; ++i) {
        trace_.element((offset + 1 + i) * 8, SyntaxElement::unit_size_more_flag, unit_[1 + i] >> 7);
        trace_.element((offset + 1 + i) * 8 + 1, SyntaxElement::unit_size_bits, unit_[1 + i] & 0x7F);
      }
    } else {
      trace_.element(offset * 8 + 8, SyntaxElement::unit_size, int64_t(unit_size));
    }
    if (stored_crc != computed_crc) {
      // 10.3: the CRC is checked before the unit type is looked at.
      if (unit_type < info(SyntaxElement::unit_type).min || unit_type > info(SyntaxElement::unit_type).max ||
          (!have_sequence_ && unit_type != int(UnitType::sequence_header)) || (!in_gom_ && unit_type == int(UnitType::p_mesh)))
        D3DMC_COVER("order:crc_before_unit_type");
      char message[96];
      std::snprintf(message, sizeof message, "unit_crc32 is 0x%08x, the unit's CRC-32 is 0x%08x: the unit is corrupt",
                    stored_crc, computed_crc);
      throw DecodeError(ErrorClass::crc_mismatch, unit_index, unit_type, offset, message);
    }
    const UnitContext context{unit_index, unit_type, offset};
    const int64_t type_min = info(SyntaxElement::unit_type).min, type_max = info(SyntaxElement::unit_type).max;
    if (unit_type < type_min || unit_type > type_max) {
      if (!have_sequence_) D3DMC_COVER("order:reserved_type_before_unit_order");
      throw DecodeError(ErrorClass::out_of_range, unit_index, unit_type, offset,
                        "unit_type " + std::to_string(unit_type) + " is reserved");
    }
    BitReader reader(payload, size_t(unit_size), (offset + header) * 8);
    try {
      dispatch(UnitType(unit_type), reader, context, ended);
    } catch (const SyntaxFailure& failure) {
      throw DecodeError(failure.error_class, unit_index, unit_type, offset, failure.message);
    } catch (const std::bad_alloc&) {
      // Every allocation is bounded by the counts the stream declares; this is a decoder that
      // has less memory than they need.
      throw DecodeError(ErrorClass::limit_exceeded, unit_index, unit_type, offset,
                        "out of memory decoding the unit");
    } catch (const std::length_error&) {
      throw DecodeError(ErrorClass::limit_exceeded, unit_index, unit_type, offset,
                        "the unit needs an allocation larger than the decoder supports");
    }
    trace_.element((offset + header + unit_size) * 8, SyntaxElement::unit_crc32, stored_crc);
    *next_offset = offset + header + unit_size + kUnitTrailerBytes;
    return true;
  }

  struct UnitContext {
    int64_t unit_index;
    int unit_type;
    uint64_t offset;
  };

  [[noreturn]] void order_error(const UnitContext& unit, const std::string& message) {
    throw DecodeError(ErrorClass::unit_order, unit.unit_index, unit.unit_type, unit.offset, message);
  }

  // 7.4.2: the order of units.
  void dispatch(UnitType type, BitReader& reader, const UnitContext& unit, bool* ended) {
    if (!have_sequence_ && type != UnitType::sequence_header)
      order_error(unit, "the first unit must be a sequence_header");
    switch (type) {
      case UnitType::sequence_header:
        if (have_sequence_) {
          D3DMC_COVER("rule:second_sequence_header");
          // 10.3: found before its payload is parsed.
          if (reader.bits_left() != sequence_header_bits(sequence_.version_minor))
            D3DMC_COVER("order:second_sequence_header_before_payload");
          order_error(unit, "a second sequence_header");
        }
        read_sequence_header(reader);
        have_sequence_ = true;
        if (on_header_) on_header_(sequence_);
        break;
      case UnitType::i_mesh: {
        flush_pending(unit.unit_index, unit.offset);
        LatticeFrame frame;
        frame.mesh_index = frames_output_;
        frame.mesh_time = have_mesh_time_ ? last_mesh_time_ + 1 : 0;
        try {
          decode_i_mesh(reader, sequence_, options_.limits, trace_, &frame);
        } catch (const SyntaxFailure&) {
          // 10.3: the mesh_index and mesh_time checks of 8.1.3 follow the I-mesh's own.
          if ((options_.start_mesh_index == 0 && frame.mesh_index != frames_output_) ||
              (have_mesh_time_ && frame.mesh_time <= last_mesh_time_))
            D3DMC_COVER("order:i_mesh_index_and_time_after_payload");
          throw;
        }
        if (options_.start_mesh_index == 0 && frame.mesh_index != frames_output_)
          throw SyntaxFailure{ErrorClass::out_of_range, "mesh_index is " + std::to_string(frame.mesh_index) +
                                                            ", the mesh's index in the stream is " +
                                                            std::to_string(frames_output_)};
        if (have_mesh_time_ && frame.mesh_time <= last_mesh_time_) {
          D3DMC_COVER("rule:i_mesh_time");
          throw SyntaxFailure{ErrorClass::out_of_range, "mesh_time " + std::to_string(frame.mesh_time) +
                                                            " does not follow the previous mesh time " +
                                                            std::to_string(last_mesh_time_)};
        }
        have_mesh_time_ = true;
        last_mesh_time_ = frame.mesh_time;
        if (frame.mesh_index >= sequence_.frame_count)
          throw SyntaxFailure{ErrorClass::out_of_range, "mesh_index " + std::to_string(frame.mesh_index) +
                                                            " is not below frame_count"};
        if (!decoding_ && frame.mesh_index >= options_.start_mesh_index) decoding_ = true;
        if (in_gom_ && decoding_) D3DMC_COVER("gom:restart");
        meshes_in_gom_ = 0;
        contexts_ = initial_contexts();  // 9.3.1.2
        header_history_ = PHeaderHistory{};  // 8.4.1: nothing to inherit from before the I-mesh
        hasher_.set_connectivity(uint32_t(frame.positions.size()), frame.faces.get(), frame.texcoords.get());
        if (sequence_.spatial_prediction_enabled) {  // 8.4.7, once per GOM
          topology_ = build_prediction_topology(uint32_t(frame.positions.size()), *frame.faces);
          if (sequence_.affine_prediction_enabled && sequence_.affine_key_geometry) {
            if (!affine_key_.key.empty()) D3DMC_COVER("affine_key:later_gom");
            set_affine_key_geometry(topology_, frame.positions, &affine_key_);  // 8.4.7.1: KeyPos
          }
        }
        before_reference_.clear();
        in_gom_ = true;
        gom_start_index_ = frame.mesh_index;
        if (decoding_) pending_ = std::move(frame);
        else reference_ = std::move(frame);
        break;
      }
      case UnitType::p_mesh: {
        if (!in_gom_) order_error(unit, "a p_mesh before the first i_mesh");
        flush_pending(unit.unit_index, unit.offset);
        if (!decoding_) {
          // Before the starting I-mesh the unit is checked (CRC) but not decoded.
          D3DMC_COVER("stream:start_later");
          ++reference_.mesh_index;
          break;
        }
        if (++meshes_in_gom_ >= 10) D3DMC_COVER("gom:contexts_carried_10");
        LatticeFrame frame;
        frame.positions = std::move(spare_positions_);  // overwritten whole: no allocation per mesh
        PMeshReferences references{reference_};
        // Temporal prediction needs the frame before the reference once the reference is a P-mesh.
        if (reference_.mesh_index != gom_start_index_) references.before_reference = &before_reference_;
        if (sequence_.spatial_prediction_enabled) references.topology = &topology_;
        if (sequence_.affine_prediction_enabled && sequence_.affine_key_geometry) references.affine_key = &affine_key_;
        references.bin_count = options_.bin_count;
        references.octree_leaves = options_.octree_leaves;
        references.header_history = &header_history_;
        try {
          decode_p_mesh(reader, sequence_, contexts_, trace_, references, &frame);
        } catch (const SyntaxFailure&) {
          // 10.3: the mesh_index of a P-mesh is checked after its payload.
          if (uint64_t(reference_.mesh_index) + 1 >= sequence_.frame_count) D3DMC_COVER("order:p_mesh_index_after_payload");
          throw;
        }
        frame.texcoords = reference_.texcoords;  // 8.3.5: static over the GOM
        last_mesh_time_ = frame.mesh_time;
        if (frame.mesh_index >= sequence_.frame_count)
          throw SyntaxFailure{ErrorClass::out_of_range, "more meshes than frame_count"};
        pending_ = std::move(frame);
        break;
      }
      case UnitType::frame_hash: {
        if (!last_was_mesh_) order_error(unit, "a frame_hash that does not follow an i_mesh or p_mesh");
        Md5Digest stored;
        for (int i = 0; i < kFrameMd5Bytes; ++i) {
          const uint64_t position = reader.stream_position();
          stored[i] = uint8_t(reader.read_bits(8));
          if (trace_.on()) trace_.element(position, SyntaxElement::frame_md5, stored[i], "[" + std::to_string(i) + "]");
        }
        if (reader.error()) throw SyntaxFailure{ErrorClass::truncated, "frame_hash payload shorter than 16 bytes"};
        if (reader.bits_left() != 0) throw SyntaxFailure{ErrorClass::trailing_data, "frame_hash payload longer than 16 bytes"};
        D3DMC_COVER("frame_hash:present");
        if (pending_ && !(options_.check_hashes || options_.verify)) {
          pending_hash_ = HashCheck::unchecked;
        } else if (pending_) {
          pending_md5_ = hasher_.frame_md5(*pending_);
          // 8.6.3: a decoder that compares the hashes rejects a mismatch, verifying or not.
          if (pending_md5_ != stored) {
            D3DMC_COVER("order:hash_mismatch_at_frame_hash_unit");
            throw SyntaxFailure{ErrorClass::hash_mismatch, "frame " + std::to_string(pending_->mesh_index) +
                                                               ": decoded MD5 " + to_hex(pending_md5_) +
                                                               ", frame_md5 " + to_hex(stored)};
          }
          pending_hash_ = HashCheck::match;
        }
        last_was_mesh_ = false;
        return;
      }
      case UnitType::end_of_stream:
        if (reader.bits_left() != 0) {
          if (!in_gom_) D3DMC_COVER("order:end_of_stream_payload_before_unit_order");
          throw SyntaxFailure{ErrorClass::trailing_data, "end_of_stream has a payload"};
        }
        if (!in_gom_) {
          D3DMC_COVER("rule:end_of_stream_before_i_mesh");
          order_error(unit, "end_of_stream before any mesh");
        }
        *ended = true;
        break;
    }
    last_was_mesh_ = type == UnitType::i_mesh || type == UnitType::p_mesh;
  }

  // 7.3.3 sequence_header( ).
  void read_sequence_header(BitReader& reader) {
    // 10.3: element by element; a payload too short is found only where an element runs past it.
    const bool short_payload = reader.bits_left() < sequence_header_bits(sequence_.version_minor);
    auto range_failure = [&](const std::string& message) {
      if (short_payload) D3DMC_COVER("order:sequence_header_elements_before_size");
      return SyntaxFailure{ErrorClass::out_of_range, message};
    };
    auto read_u = [&](SyntaxElement se) {
      const SyntaxElementInfo& element = info(se);
      const uint64_t position = reader.stream_position();
      const uint64_t value = reader.read_bits(element.bits);
      if (reader.error()) throw SyntaxFailure{ErrorClass::truncated, std::string("unit ends inside ") + element.name};
      trace_.element(position, se, int64_t(value));
      if (int64_t(value) < element.min || int64_t(value) > element.max)
        throw range_failure(std::string(element.name) + " = " + std::to_string(value) + " is outside [" +
                            std::to_string(element.min) + ", " + std::to_string(element.max) + "]");
      return value;
    };
    auto read_f64 = [&](SyntaxElement se, const std::string& indices) {
      const uint64_t position = reader.stream_position();
      const double value = reader.read_f64();
      if (reader.error()) throw SyntaxFailure{ErrorClass::truncated, "unit ends inside " + std::string(info(se).name)};
      if (trace_.on()) {
        uint64_t bits;
        std::memcpy(&bits, &value, sizeof bits);
        trace_.element(position, se, int64_t(bits), indices);
      }
      if (!std::isfinite(value)) throw range_failure(std::string(info(se).name) + indices + " is not finite");
      return value;
    };
    sequence_.frame_count = uint32_t(read_u(SyntaxElement::frame_count));
    if (sequence_.frame_count > options_.limits.max_frames) {
      D3DMC_COVER("order:level_frame_count_at_read");  // 10.3: right after its range, before the header's end
      throw SyntaxFailure{ErrorClass::limit_exceeded, "frame_count " + std::to_string(sequence_.frame_count) +
                                                          " exceeds the decoder's limit of " +
                                                          std::to_string(options_.limits.max_frames) + " frames (level " +
                                                          std::to_string(options_.limits.level) + ")"};
    }
    sequence_.position_bits = int(read_u(SyntaxElement::position_bits));
    D3DMC_COVER("position_bits:" + std::to_string(sequence_.position_bits));
    for (int c = 0; c < 3; ++c)
      sequence_.lattice_origin[c] = read_f64(SyntaxElement::lattice_origin, "[" + std::to_string(c) + "]");
    sequence_.lattice_step = read_f64(SyntaxElement::lattice_step, "");
    if (!(sequence_.lattice_step > 0)) throw range_failure("lattice_step is not positive");
    sequence_.time_scale = uint32_t(read_u(SyntaxElement::time_scale));
    if (sequence_.version_minor >= 1) {
      sequence_.spatial_prediction_enabled = read_u(SyntaxElement::spatial_prediction_enabled_flag) != 0;
      sequence_.temporal_prediction_enabled = read_u(SyntaxElement::temporal_prediction_enabled_flag) != 0;
      if (sequence_.version_minor >= 2) {
        sequence_.mesh_lattice_enabled = read_u(SyntaxElement::mesh_lattice_enabled_flag) != 0;
        if (sequence_.version_minor >= 3) {
          sequence_.residual_context_enabled = read_u(SyntaxElement::residual_context_enabled_flag) != 0;
          sequence_.residual_prediction_enabled = read_u(SyntaxElement::residual_prediction_enabled_flag) != 0;
          if (sequence_.version_minor >= 4) {
            sequence_.affine_prediction_enabled = read_u(SyntaxElement::affine_prediction_enabled_flag) != 0;
            if (sequence_.version_minor >= kAffineKeyGeometryVersionMinor) {
              sequence_.affine_key_geometry = read_u(SyntaxElement::affine_key_geometry_flag) != 0;
              if (sequence_.version_minor >= kTexCoordVersionMinor) {
                sequence_.texcoord_enabled = read_u(SyntaxElement::texcoord_enabled_flag) != 0;
                D3DMC_COVER(std::string("tools:texcoord_") + (sequence_.texcoord_enabled ? "on" : "off"));
              } else {
                read_u(SyntaxElement::reserved_zero_1bit);
              }
              D3DMC_COVER(std::string("tools:affine_key_geometry_") + (sequence_.affine_key_geometry ? "on" : "off"));
            } else {
              read_u(SyntaxElement::reserved_zero_2bits);
            }
            D3DMC_COVER(std::string("tools:affine_prediction_") + (sequence_.affine_prediction_enabled ? "on" : "off"));
          } else {
            read_u(SyntaxElement::reserved_zero_3bits);
          }
          D3DMC_COVER(std::string("tools:residual_context_") + (sequence_.residual_context_enabled ? "on" : "off"));
          D3DMC_COVER(std::string("tools:residual_prediction_") + (sequence_.residual_prediction_enabled ? "on" : "off"));
        } else {
          read_u(SyntaxElement::reserved_zero_5bits);
        }
        D3DMC_COVER(std::string("tools:mesh_lattice_") + (sequence_.mesh_lattice_enabled ? "on" : "off"));
      } else {
        read_u(SyntaxElement::reserved_zero_6bits);
      }
      D3DMC_COVER(std::string("tools:spatial_") + (sequence_.spatial_prediction_enabled ? "on" : "off"));
      D3DMC_COVER(std::string("tools:temporal_") + (sequence_.temporal_prediction_enabled ? "on" : "off"));
    }
    if (reader.bits_left() != 0)
      throw SyntaxFailure{ErrorClass::trailing_data, std::to_string(reader.bits_left() / 8) + " bytes after the sequence header"};
  }

  // A decoded mesh is delivered once the unit after it shows whether a frame_hash follows.
  void flush_pending(int64_t unit_index, uint64_t offset, bool at_end = false) {
    if (!pending_) return;
    DecodedFrame out;
    out.frame = std::move(*pending_);
    pending_.reset();
    if (pending_hash_ == HashCheck::absent) D3DMC_COVER("frame_hash:absent");
    if (pending_hash_ == HashCheck::match) out.md5 = pending_md5_;
    else if (options_.compute_md5) out.md5 = hasher_.frame_md5(out.frame);
    else out.md5 = Md5Digest{};
    out.hash = pending_hash_;
    pending_hash_ = HashCheck::absent;
    if (options_.verify && out.hash == HashCheck::absent) {
      D3DMC_COVER("rule:verify_missing_hash");
      // 10.3: found at the unit after the frame, before any check of the end of the stream.
      if (!at_end) D3DMC_COVER("order:missing_hash_at_next_mesh");
      throw DecodeError(ErrorClass::hash_mismatch, unit_index, 0, offset,
                        "--verify: frame " + std::to_string(out.frame.mesh_index) + " has no frame_hash unit");
    }
    sink_(out);
    ++frames_output_;
    // The positions no longer predicted from are kept for the next P-mesh to decode into.
    if (sequence_.temporal_prediction_enabled) std::swap(before_reference_, reference_.positions);
    spare_positions_ = std::move(reference_.positions);
    reference_ = std::move(out.frame);
  }

  StreamSource& source_;
  bool started_ = false;
  bool finished_ = false;
  uint64_t offset_ = 6;  // after stream_magic, version_major, version_minor
  int64_t unit_index_ = 0;
  bool ended_ = false;
  std::vector<uint8_t> unit_;  // the unit being decoded: header, payload, CRC
  const DecoderOptions options_;
  const FrameSink sink_;
  const HeaderSink on_header_;
  Tracer trace_;
  SequenceHeader sequence_;
  bool have_sequence_ = false;
  bool in_gom_ = false;
  bool decoding_ = false;
  bool last_was_mesh_ = false;
  ContextTable contexts_ = initial_contexts();
  PHeaderHistory header_history_;  // 8.4.1, version 1.6
  LatticeFrame reference_;
  std::vector<LatticePoint> before_reference_;  // the frame decoded before reference_
  std::vector<LatticePoint> spare_positions_;  // a released frame's storage
  uint32_t gom_start_index_ = 0;  // mesh_index of the GOM's I-mesh
  PredictionTopology topology_;
  AffineKeyGeometry affine_key_;  // 8.4.7.1, version 1.7: KeyPos of the GOM and the kept fits
  std::optional<LatticeFrame> pending_;
  Md5Digest pending_md5_{};
  HashCheck pending_hash_ = HashCheck::absent;
  uint32_t frames_output_ = 0;
  uint32_t meshes_in_gom_ = 0;
  bool have_mesh_time_ = false;
  uint32_t last_mesh_time_ = 0;
  FrameHasher hasher_;
};

}  // namespace

SequenceHeader decode_stream(StreamSource& source, const DecoderOptions& options, const FrameSink& sink,
                             const HeaderSink& on_header) {
  return StreamDecoder(source, options, sink, on_header).run();
}

struct IncrementalDecoder::State {
  StreamDecoder decoder;
};

IncrementalDecoder::IncrementalDecoder(StreamSource& source, const DecoderOptions& options, FrameSink sink,
                                       HeaderSink on_header)
    : state_(new State{StreamDecoder(source, options, sink, on_header)}) {}

IncrementalDecoder::~IncrementalDecoder() = default;

bool IncrementalDecoder::step() { return state_->decoder.step(); }

const SequenceHeader* IncrementalDecoder::header() const {
  return state_->decoder.have_sequence() ? &state_->decoder.sequence() : nullptr;
}

SequenceHeader decode_stream(const uint8_t* data, size_t size, const DecoderOptions& options, const FrameSink& sink) {
  MemorySource source(data, size);
  return decode_stream(source, options, sink);
}

}  // namespace d3dmc::dec
