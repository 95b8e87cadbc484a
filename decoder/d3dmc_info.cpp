// d3dmc-info: what a stream holds, read from its units and headers alone (no mesh is decoded):
// the sequence header, the GOMs, the units and their sizes, and the bits per mesh by kind.
#include <zlib.h>

#include <algorithm>
#include <cinttypes>
#include <memory>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bit_reader.h"
#include "stream_source.h"
#include "syntax.h"
#include "version.h"

namespace {

using namespace d3dmc;
using dec::BitReader;

const char* kUsage =
    "usage: d3dmc-info STREAM [options]\n"
    "  STREAM       a d3dmc stream file, or - for standard input\n"
    "  --units      list every unit: index, byte offset, type, size and mesh\n"
    "  --version    print the version and the stream versions it reads\n"
    "Prints the stream's version and sequence header, its groups of meshes (GOMs) with their\n"
    "vertex and face counts, the units by type, and the bits per mesh of I-meshes and P-meshes\n"
    "(with their frame_hash units). Positions are not reconstructed: the CRC of every unit and\n"
    "the headers are checked, the mesh payloads are not (d3dmc-dec --verify checks everything).\n"
    "Exit status: 0 read, 1 the stream's structure is broken (named with its unit and offset),\n"
    "2 usage error or a file that cannot be read.\n";

struct StructureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void broken(int64_t unit, uint64_t offset, const std::string& what) {
  throw StructureError("unit " + std::to_string(unit) + " at byte " + std::to_string(offset) + ": " + what);
}

struct Gom {
  uint32_t first_mesh = 0;
  uint32_t meshes = 0;
  uint32_t vertices = 0;
  uint32_t faces = 0;
  int order_mode = 0;
  uint64_t draco_bytes = 0;
  uint64_t bytes = 0;  // mesh units and their frame_hash units
};

struct Kind {
  uint64_t meshes = 0;
  uint64_t bytes = 0;          // mesh units, headers and CRCs included
  uint64_t hash_bytes = 0;     // their frame_hash units
  double vertex_frames = 0;    // for bits per vertex
};

uint64_t read_field(BitReader& reader, SyntaxElement se, int64_t unit, uint64_t offset) {
  const SyntaxElementInfo& element = info(se);
  const uint64_t value = reader.read_bits(element.bits);
  if (reader.error()) broken(unit, offset, std::string("the unit ends inside ") + element.name);
  if (int64_t(value) < element.min || int64_t(value) > element.max)
    broken(unit, offset, std::string(element.name) + " = " + std::to_string(value) + " is outside [" +
                             std::to_string(element.min) + ", " + std::to_string(element.max) + "]");
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  bool list_units = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--version") {
      cli::print_version("d3dmc-info", "reads", kVersionMinor);
      return 0;
    } else if (arg == "--units") {
      list_units = true;
    } else if (arg.size() > 1 && arg[0] == '-') {
      std::fprintf(stderr, "d3dmc-info: unknown option %s\n%s", arg.c_str(), kUsage);
      return 2;
    } else if (path.empty()) {
      path = arg;
    } else {
      std::fprintf(stderr, "d3dmc-info: more than one stream given\n%s", kUsage);
      return 2;
    }
  }
  if (path.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::unique_ptr<dec::FileSource> source;
  try {
    source = std::make_unique<dec::FileSource>(path);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-info: %s\n", error.what());
    return 2;
  }
  try {
    uint8_t head[6];
    const size_t got = source->read(head, 6);
    BitReader stream_header(head, got);
    if (got < 4 || stream_header.read_bits(32) != kStreamMagic)
      throw StructureError("stream_magic is not \"D3MC\": not a d3dmc stream");
    if (got < 6) throw StructureError("the stream ends inside its header");
    const int stream_major = int(stream_header.read_bits(8)), stream_minor = int(stream_header.read_bits(8));
    if (stream_major != kVersionMajor || stream_minor > kVersionMinor)
      throw StructureError("version " + std::to_string(stream_major) + "." + std::to_string(stream_minor) + "; this tool reads 1.0 to 1." +
                           std::to_string(kVersionMinor));
    std::printf("stream:          %s, version %d.%d\n", path.c_str(), stream_major, stream_minor);

    uint64_t offset = 6;
    int64_t unit = 0;
    bool have_sequence = false, spatial = false, temporal = false, mesh_lattice = false, texcoords = false, ended = false;
    uint32_t frame_count = 0;
    std::vector<Gom> goms;
    Kind kinds[2];  // I, P
    int last_mesh_kind = -1;
    std::map<int, std::pair<uint64_t, uint64_t>> by_type;  // unit_type: count, bytes
    uint32_t mesh_counter = 0;
    std::vector<uint8_t> buffer;
    if (list_units) std::printf("units:\n  %6s %12s  %-16s %10s  %s\n", "unit", "offset", "type", "bytes", "mesh");
    for (;; ++unit) {
      // unit_type, then unit_size: u(32), or 1 to 5 bytes in version 1.6 (read one at a time).
      uint8_t header[kMaxUnitHeaderBytes];
      const size_t shortest = variable_unit_size(stream_minor) ? 2 : size_t(kUnitHeaderBytes);
      size_t n = source->read(header, shortest);
      if (n == 0) break;
      if (ended) broken(unit, offset, "data after end_of_stream");
      if (n < shortest) broken(unit, offset, "the stream ends inside a unit header");
      const int type = header[0];
      uint64_t size = 0;
      int size_bytes = 0;
      UnitSizeCode code;
      while ((code = parse_unit_size(header + 1, n - 1, stream_minor, &size, &size_bytes)) == UnitSizeCode::incomplete) {
        if (source->read(header + n, 1) != 1) broken(unit, offset, "the stream ends inside a unit header");
        ++n;
      }
      if (code != UnitSizeCode::ok) broken(unit, offset, "unit_size is not a conforming code");
      const size_t header_bytes = n;
      if (size > uint64_t(info(SyntaxElement::unit_size).max)) broken(unit, offset, "unit_size out of range");
      const int64_t left = source->bytes_left();
      if (left >= 0 && uint64_t(left) < size + kUnitTrailerBytes)
        broken(unit, offset, "unit_size " + std::to_string(size) + " runs past the end of the stream");
      buffer.resize(header_bytes + size_t(size) + kUnitTrailerBytes);
      std::copy(header, header + header_bytes, buffer.begin());
      if (source->read(buffer.data() + header_bytes, size_t(size) + kUnitTrailerBytes) != size + kUnitTrailerBytes)
        broken(unit, offset, "unit_size " + std::to_string(size) + " runs past the end of the stream");
      const uint8_t* crc = buffer.data() + header_bytes + size;
      const uint32_t stored = uint32_t(crc[0]) << 24 | uint32_t(crc[1]) << 16 | uint32_t(crc[2]) << 8 | crc[3];
      const uint32_t computed = uint32_t(crc32(crc32(0L, Z_NULL, 0), buffer.data(), uInt(header_bytes + size)));
      if (stored != computed) broken(unit, offset, "unit_crc32 does not match: the unit is corrupt");
      const uint64_t unit_bytes = header_bytes + size + kUnitTrailerBytes;
      BitReader payload(buffer.data() + header_bytes, size_t(size));
      if (type < 1 || type > 5) broken(unit, offset, "unit_type " + std::to_string(type) + " is reserved");
      if (!have_sequence && type != int(UnitType::sequence_header))
        broken(unit, offset, "the first unit must be a sequence_header");
      by_type[type].first += 1;
      by_type[type].second += unit_bytes;
      std::string mesh_text;
      switch (UnitType(type)) {
        case UnitType::sequence_header: {
          if (have_sequence) broken(unit, offset, "a second sequence_header");
          have_sequence = true;
          frame_count = uint32_t(read_field(payload, SyntaxElement::frame_count, unit, offset));
          const int position_bits = int(read_field(payload, SyntaxElement::position_bits, unit, offset));
          double origin[3];
          for (double& o : origin) o = payload.read_f64();
          const double step = payload.read_f64();
          const uint32_t time_scale = uint32_t(read_field(payload, SyntaxElement::time_scale, unit, offset));
          if (stream_minor >= 1) {
            spatial = payload.read_bits(1);
            temporal = payload.read_bits(1);
            if (stream_minor >= 2) mesh_lattice = payload.read_bits(1);
            // 7.3.3: the residual, affine and key geometry flags, then texcoord_enabled_flag (1.8).
            if (stream_minor >= kTexCoordVersionMinor) texcoords = (payload.read_bits(5) & 1) != 0;
          }
          if (payload.error()) broken(unit, offset, "the sequence_header is too short");
          std::printf("frames:          %u\n", frame_count);
          std::printf("lattice:         %d position bits, origin %.17g %.17g %.17g, step %.17g\n", position_bits, origin[0],
                      origin[1], origin[2], step);
          std::printf("time scale:      %u ticks per second\n", time_scale);
          std::printf("tools:           spatial prediction %s, temporal prediction %s, mesh lattice %s\n",
                      spatial ? "on" : "off", temporal ? "on" : "off", mesh_lattice ? "on" : "off");
          if (stream_minor >= kTexCoordVersionMinor)
            std::printf("texture coords:  %s\n", texcoords ? "per face corner with every I-mesh (version 1.8)" : "none");
          break;
        }
        case UnitType::i_mesh: {
          Gom gom;
          gom.first_mesh = uint32_t(read_field(payload, SyntaxElement::mesh_index, unit, offset));
          read_field(payload, SyntaxElement::mesh_time, unit, offset);
          gom.vertices = uint32_t(read_field(payload, SyntaxElement::vertex_count, unit, offset));
          gom.faces = uint32_t(read_field(payload, SyntaxElement::face_count, unit, offset));
          if (stream_minor >= 1) read_field(payload, SyntaxElement::intra_lattice_shift, unit, offset);
          gom.order_mode = int(read_field(payload, SyntaxElement::intra_order_mode, unit, offset));
          gom.draco_bytes = read_field(payload, SyntaxElement::draco_size, unit, offset);
          gom.meshes = 1;
          gom.bytes = unit_bytes;
          mesh_counter = gom.first_mesh;
          goms.push_back(gom);
          kinds[0].meshes += 1;
          kinds[0].bytes += unit_bytes;
          kinds[0].vertex_frames += gom.vertices;
          last_mesh_kind = 0;
          mesh_text = std::to_string(gom.first_mesh) + " (I)";
          break;
        }
        case UnitType::p_mesh:
          if (goms.empty()) broken(unit, offset, "a p_mesh before the first i_mesh");
          ++mesh_counter;
          goms.back().meshes += 1;
          goms.back().bytes += unit_bytes;
          kinds[1].meshes += 1;
          kinds[1].bytes += unit_bytes;
          kinds[1].vertex_frames += goms.back().vertices;
          last_mesh_kind = 1;
          mesh_text = std::to_string(mesh_counter) + " (P)";
          break;
        case UnitType::frame_hash:
          if (last_mesh_kind < 0) broken(unit, offset, "a frame_hash that does not follow a mesh");
          kinds[last_mesh_kind].hash_bytes += unit_bytes;
          goms.back().bytes += unit_bytes;
          last_mesh_kind = -1;
          break;
        case UnitType::end_of_stream:
          ended = true;
          break;
      }
      if (list_units)
        std::printf("  %6" PRId64 " %12" PRIu64 "  %-16s %10" PRIu64 "  %s\n", unit, offset, unit_type_name(type), unit_bytes,
                    mesh_text.c_str());
      offset += unit_bytes;
    }
    if (!ended) broken(unit, offset, "the stream ends without an end_of_stream unit");
    std::printf("size:            %" PRIu64 " bytes in %" PRId64 " units\n", offset, unit);
    for (const auto& [type, count_bytes] : by_type)
      std::printf("  %-16s %6" PRIu64 " units %12" PRIu64 " bytes\n", unit_type_name(type), count_bytes.first,
                  count_bytes.second);
    std::printf("GOMs:            %zu\n", goms.size());
    for (size_t g = 0; g < goms.size(); ++g) {
      const Gom& gom = goms[g];
      std::printf("  GOM %zu: meshes %u-%u (%u), %u vertices, %u faces, %s, Draco %" PRIu64 " bytes, %" PRIu64 " bytes\n", g,
                  gom.first_mesh, gom.first_mesh + gom.meshes - 1, gom.meshes, gom.vertices, gom.faces,
                  intra_order_mode_name(IntraOrderMode(gom.order_mode)), gom.draco_bytes, gom.bytes);
    }
    std::printf("bits per mesh (with its frame_hash):\n");
    const char* names[2] = {"I-meshes", "P-meshes"};
    for (int k = 0; k < 2; ++k) {
      const Kind& kind = kinds[k];
      if (kind.meshes == 0) continue;
      const double bits = 8.0 * double(kind.bytes + kind.hash_bytes);
      std::printf("  %s: %" PRIu64 ", %.1f bits each, %.3f bits per vertex (frame_hash %" PRIu64 " bytes)\n", names[k],
                  kind.meshes, bits / double(kind.meshes), bits / kind.vertex_frames, kind.hash_bytes);
    }
    const double vertex_frames = kinds[0].vertex_frames + kinds[1].vertex_frames;
    if (vertex_frames > 0) std::printf("  all:      %.3f bits per vertex per frame (the whole stream)\n", 8.0 * double(offset) / vertex_frames);
    if (kinds[0].meshes + kinds[1].meshes != frame_count)
      std::printf("note: %" PRIu64 " meshes, frame_count is %u\n", kinds[0].meshes + kinds[1].meshes, frame_count);
    if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write standard output");
    return 0;
  } catch (const StructureError& error) {
    std::fflush(stdout);
    std::fprintf(stderr, "d3dmc-info: %s: %s\n", path.c_str(), error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fflush(stdout);
    std::fprintf(stderr, "d3dmc-info: %s: %s\n", path.c_str(), error.what());
    return 2;
  }
}
