#include "reference.h"

#include "decoder.h"
#include "levels.h"
#include "md5.h"

namespace d3dmc::conformance {

ReferenceDecode reference_decode(const std::vector<uint8_t>& stream, uint32_t start_mesh_index, bool verify,
                                 int level) {
  ReferenceDecode result;
  dec::DecoderOptions options;
  if (level > 0) options.limits = *level_limits(level);
  options.start_mesh_index = start_mesh_index;
  options.verify = verify;
  options.compute_md5 = true;
  Md5 stream_hash;
  try {
    dec::decode_stream(stream.data(), stream.size(), options, [&](const dec::DecodedFrame& decoded) {
      result.frames.push_back(decoded.frame);
      result.frame_md5.push_back(to_hex(decoded.md5));
      hash_record(decoded.frame, &stream_hash);
    });
  } catch (const dec::DecodeError& error) {
    result.rejected = true;
    result.error_class = dec::error_class_name(error.error_class());
    result.error_message = error.what();
    result.frames.clear();
    result.frame_md5.clear();
    return result;
  }
  result.stream_md5 = to_hex(stream_hash.finish());
  return result;
}

}  // namespace d3dmc::conformance
