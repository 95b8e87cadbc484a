// gzip and xz input: a frame file named NAME.obj.gz, NAME.ply.xz, ... is decompressed whole in
// memory, its size held to the same limit as an uncompressed frame (a small file that expands
// without bound is refused, not read). Every error names the file and the byte offset in the
// compressed data.
#include "meshio_internal.h"

#include <lzma.h>
#include <zlib.h>

namespace d3dmc::meshio::detail {
namespace {

std::string offset_text(uint64_t offset) { return "byte offset " + std::to_string(offset); }

[[noreturn]] void fail_expanded(const std::string& path, uint64_t limit) {
  fail(path + ": decompresses to more than " + std::to_string(limit) +
       " bytes, above the limit for one mesh file (--max-frame-size raises it)");
}

std::string gunzip(const std::string& path, const std::string& data, uint64_t limit) {
  if (data.size() < 2 || static_cast<unsigned char>(data[0]) != 0x1f || static_cast<unsigned char>(data[1]) != 0x8b)
    fail(path + ": not gzip data (no gzip magic at byte offset 0)");
  z_stream stream{};
  if (inflateInit2(&stream, 15 + 16) != Z_OK) fail(path + ": cannot start the gzip decoder");
  std::string out;
  char buffer[1 << 16];
  size_t used = 0;  // input bytes consumed so far
  auto finish = [&] { inflateEnd(&stream); };
  while (true) {
    stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + used));
    const size_t available = std::min<size_t>(data.size() - used, 1u << 30);
    stream.avail_in = static_cast<uInt>(available);
    stream.next_out = reinterpret_cast<Bytef*>(buffer);
    stream.avail_out = sizeof buffer;
    const int status = inflate(&stream, Z_NO_FLUSH);
    used += available - stream.avail_in;
    out.append(buffer, sizeof buffer - stream.avail_out);
    if (out.size() > limit) {
      finish();
      fail_expanded(path, limit);
    }
    if (status == Z_STREAM_END) {
      // Concatenated gzip members are one file (as gzip -d reads them); anything else after the
      // end is an error.
      if (used == data.size()) break;
      if (data.size() - used >= 2 && static_cast<unsigned char>(data[used]) == 0x1f &&
          static_cast<unsigned char>(data[used + 1]) == 0x8b) {
        inflateReset(&stream);
        continue;
      }
      finish();
      fail(path + ": " + std::to_string(data.size() - used) + " bytes of trailing data after the gzip stream at " +
           offset_text(used));
    }
    if (status == Z_BUF_ERROR && used == data.size()) {
      finish();
      fail(path + ": gzip data truncated at " + offset_text(used) + " (the stream does not end)");
    }
    if (status != Z_OK && status != Z_BUF_ERROR) {
      const std::string message = stream.msg ? stream.msg : "error " + std::to_string(status);
      finish();
      fail(path + ": corrupt gzip data near " + offset_text(used) + ": " + message);
    }
  }
  finish();
  return out;
}

std::string unxz(const std::string& path, const std::string& data, uint64_t limit) {
  lzma_stream stream = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&stream, UINT64_MAX, LZMA_CONCATENATED) != LZMA_OK) fail(path + ": cannot start the xz decoder");
  std::string out;
  uint8_t buffer[1 << 16];
  stream.next_in = reinterpret_cast<const uint8_t*>(data.data());
  stream.avail_in = data.size();
  while (true) {
    stream.next_out = buffer;
    stream.avail_out = sizeof buffer;
    const lzma_ret status = lzma_code(&stream, LZMA_FINISH);
    out.append(reinterpret_cast<const char*>(buffer), sizeof buffer - stream.avail_out);
    const uint64_t used = data.size() - stream.avail_in;
    if (out.size() > limit) {
      lzma_end(&stream);
      fail_expanded(path, limit);
    }
    if (status == LZMA_STREAM_END) break;
    if (status == LZMA_OK) continue;
    lzma_end(&stream);
    switch (status) {
      case LZMA_FORMAT_ERROR: fail(path + ": not xz data (no xz magic at byte offset 0)");
      case LZMA_BUF_ERROR: fail(path + ": xz data truncated at " + offset_text(used) + " (the stream does not end)");
      case LZMA_DATA_ERROR: fail(path + ": corrupt xz data near " + offset_text(used));
      case LZMA_OPTIONS_ERROR: fail(path + ": unsupported xz options near " + offset_text(used));
      case LZMA_MEM_ERROR: fail(path + ": out of memory decompressing xz data");
      default: fail(path + ": xz decoder error " + std::to_string(int(status)) + " near " + offset_text(used));
    }
  }
  lzma_end(&stream);
  return out;
}

}  // namespace

Compression compression_of(const fs::path& path) {
  const std::string extension = lowercase(path.extension().string());
  if (extension == ".gz") return Compression::gzip;
  if (extension == ".xz") return Compression::xz;
  return Compression::none;
}

std::string decompress(const std::string& path, const std::string& data, Compression compression, uint64_t limit) {
  switch (compression) {
    case Compression::none: return data;
    case Compression::gzip: return gunzip(path, data, limit);
    case Compression::xz: return unxz(path, data, limit);
  }
  return data;
}

}  // namespace d3dmc::meshio::detail
