// The C API (include/d3dmc/d3dmc.h) over the public decoder.
#include "d3dmc/d3dmc.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "d3dmc/decoder.h"
#include "d3dmc/encoder.h"

struct d3dmc_decoder {
  std::optional<d3dmc::Decoder> decoder;      // pulling from a file or memory
  std::unique_ptr<d3dmc::PushDecoder> push;   // or fed bytes
  d3dmc_stream_info info;
  bool have_info = false;
  d3dmc::Frame frame;
};

struct d3dmc_encoder {
  d3dmc::Encoder encoder;
  std::vector<uint8_t> output;
};

namespace {

thread_local std::string last_error;

int fail(const std::string& message) {
  last_error = message;
  return D3DMC_ERROR;
}

void set_info(d3dmc_decoder* handle, const d3dmc::StreamInfo& info) {
  handle->info.version_major = info.version_major;
  handle->info.version_minor = info.version_minor;
  handle->info.frame_count = info.frame_count;
  handle->info.position_bits = info.position_bits;
  for (int c = 0; c < 3; ++c) handle->info.lattice_origin[c] = info.lattice_origin[c];
  handle->info.lattice_step = info.lattice_step;
  handle->info.time_scale = info.time_scale;
  handle->info.spatial_prediction = info.spatial_prediction;
  handle->info.temporal_prediction = info.temporal_prediction;
  handle->info.mesh_lattice = info.mesh_lattice;
  handle->info.residual_contexts = info.residual_contexts;
  handle->info.residual_prediction = info.residual_prediction;
  handle->info.affine_prediction = info.affine_prediction;
  handle->info.affine_key_geometry = info.affine_key_geometry;
  handle->info.texcoords = info.texcoords;
  handle->have_info = true;
}

// Push decoding: the info once the header's bytes are fed.
void update_info(d3dmc_decoder* handle) {
  if (handle->have_info || !handle->push) return;
  if (const d3dmc::StreamInfo* info = handle->push->info()) set_info(handle, *info);
}

int open_with(d3dmc_decoder** out, d3dmc::Decoder (*open)(const void*, const void*), const void* a, const void* b) {
  if (!out) return fail("no place for the decoder given");
  *out = nullptr;
  try {
    std::unique_ptr<d3dmc_decoder> handle(new d3dmc_decoder{});
    handle->decoder.emplace(open(a, b));
    set_info(handle.get(), handle->decoder->info());
    *out = handle.release();
    last_error.clear();
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

}  // namespace

extern "C" {

const char* d3dmc_version(void) { return d3dmc::library_version(); }

int d3dmc_decoder_open_file(const char* path, d3dmc_decoder** decoder) {
  if (!path) return fail("no path given");
  return open_with(
      decoder, [](const void* p, const void*) { return d3dmc::Decoder::open_file(static_cast<const char*>(p)); }, path,
      nullptr);
}

int d3dmc_decoder_open_memory(const void* data, size_t size, d3dmc_decoder** decoder) {
  if (!data && size > 0) return fail("no data given");
  return open_with(
      decoder,
      [](const void* p, const void* n) { return d3dmc::Decoder::open_memory(p, *static_cast<const size_t*>(n)); }, data,
      &size);
}

const d3dmc_stream_info* d3dmc_decoder_info(const d3dmc_decoder* decoder) {
  if (!decoder) return nullptr;
  if (!decoder->have_info) {
    try {
      update_info(const_cast<d3dmc_decoder*>(decoder));
    } catch (const std::exception& error) {
      fail(error.what());
    }
  }
  return decoder->have_info ? &decoder->info : nullptr;
}

int d3dmc_decoder_next(d3dmc_decoder* decoder, d3dmc_frame* frame) {
  if (!decoder || !frame) return fail("d3dmc_decoder_next: a null argument");
  try {
    if (decoder->push) {
      const d3dmc::PushDecoder::Status status = decoder->push->next(&decoder->frame);
      update_info(decoder);
      if (status == d3dmc::PushDecoder::Status::end) return D3DMC_END;
      if (status == d3dmc::PushDecoder::Status::need_data) return D3DMC_NEED_DATA;
    } else if (!decoder->decoder->next(&decoder->frame)) {
      return D3DMC_END;
    }
  } catch (const std::exception& error) {
    return fail(error.what());
  }
  const d3dmc::Frame& f = decoder->frame;
  frame->index = f.index;
  frame->time = f.time;
  frame->intra = f.intra;
  frame->vertex_count = uint32_t(f.vertex_count());
  frame->face_count = uint32_t(f.face_count());
  frame->lattice = f.lattice.empty() ? nullptr : f.lattice[0].data();
  frame->faces = f.face_count() == 0 ? nullptr : (*f.faces)[0].data();
  frame->hash_checked = f.hash_checked;
  const bool uv = f.texcoords && !f.texcoords->uv.empty();
  frame->texcoord_count = uv ? uint32_t(f.texcoords->uv.size()) : 0;
  frame->texcoords = uv ? f.texcoords->uv[0].data() : nullptr;
  frame->texcoord_corners = uv && !f.texcoords->corners.empty() ? f.texcoords->corners[0].data() : nullptr;
  return D3DMC_FRAME;
}

int d3dmc_frame_positions(const d3dmc_decoder* decoder, const d3dmc_frame* frame, float* xyz) {
  if (!decoder || !frame || (!xyz && frame->vertex_count > 0)) return fail("d3dmc_frame_positions: a null argument");
  const d3dmc_stream_info& info = decoder->info;
  for (uint32_t i = 0; i < 3 * frame->vertex_count; ++i)
    xyz[i] = float(info.lattice_origin[i % 3] + info.lattice_step * frame->lattice[i]);
  return D3DMC_OK;
}

const char* d3dmc_last_error(void) { return last_error.c_str(); }

void d3dmc_decoder_close(d3dmc_decoder* decoder) { delete decoder; }

int d3dmc_decoder_open_push(d3dmc_decoder** out) {
  if (!out) return fail("no place for the decoder given");
  *out = nullptr;
  try {
    std::unique_ptr<d3dmc_decoder> handle(new d3dmc_decoder{});
    handle->push = std::make_unique<d3dmc::PushDecoder>();
    *out = handle.release();
    last_error.clear();
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

int d3dmc_decoder_feed(d3dmc_decoder* decoder, const void* data, size_t size) {
  if (!decoder || !decoder->push) return fail("d3dmc_decoder_feed: not a push decoder");
  try {
    decoder->push->feed(data, size);
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

int d3dmc_decoder_feed_end(d3dmc_decoder* decoder) {
  if (!decoder || !decoder->push) return fail("d3dmc_decoder_feed_end: not a push decoder");
  decoder->push->end_of_input();
  return D3DMC_OK;
}

void d3dmc_encoder_default_settings(d3dmc_encoder_settings* settings) {
  if (!settings) return;
  static const d3dmc::EncoderSettings defaults;
  settings->mode = "rdo";
  settings->tools = "all";
  settings->lambda = defaults.lambda;
  settings->position_bits = defaults.position_bits;
  settings->motion_bits = defaults.motion_bits;
  settings->gom_length = defaults.gom_length;
  settings->intra_switch = defaults.intra_switch;
  settings->preserve_order = defaults.preserve_order;
  settings->time_scale = defaults.time_scale;
  settings->frame_hash = defaults.frame_hash;
  settings->threads = defaults.threads;
}

int d3dmc_encoder_create(const d3dmc_encoder_settings* settings, d3dmc_encoder** out) {
  if (!out) return fail("no place for the encoder given");
  *out = nullptr;
  d3dmc_encoder_settings given;
  if (settings) given = *settings;
  else d3dmc_encoder_default_settings(&given);
  try {
    d3dmc::EncoderSettings s;
    if (given.mode) s.mode = given.mode;
    if (given.tools) s.tools = given.tools;
    s.lambda = given.lambda;
    s.position_bits = given.position_bits;
    s.motion_bits = given.motion_bits;
    s.gom_length = given.gom_length;
    s.intra_switch = given.intra_switch != 0;
    s.preserve_order = given.preserve_order != 0;
    s.time_scale = given.time_scale;
    s.frame_hash = given.frame_hash != 0;
    s.threads = given.threads;
    *out = new d3dmc_encoder{d3dmc::Encoder(s), {}};
    last_error.clear();
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

int d3dmc_encoder_begin(d3dmc_encoder* encoder, uint32_t frame_count, const double* box_min, const double* box_max) {
  if (!encoder || !box_min || !box_max) return fail("d3dmc_encoder_begin: a null argument");
  try {
    encoder->encoder.begin(frame_count, box_min, box_max);
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

int d3dmc_encoder_add_frame(d3dmc_encoder* encoder, const float* xyz, uint32_t vertex_count, const uint32_t* triangles,
                            uint32_t triangle_count) {
  if (!encoder) return fail("d3dmc_encoder_add_frame: no encoder");
  try {
    encoder->encoder.add_frame(xyz, vertex_count, triangles, triangle_count);
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

int d3dmc_encoder_add_frame_double(d3dmc_encoder* encoder, const double* xyz, uint32_t vertex_count,
                                   const uint32_t* triangles, uint32_t triangle_count) {
  if (!encoder) return fail("d3dmc_encoder_add_frame_double: no encoder");
  try {
    encoder->encoder.add_frame(xyz, vertex_count, triangles, triangle_count);
    return D3DMC_OK;
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}

int d3dmc_encoder_output(d3dmc_encoder* encoder, const uint8_t** data, size_t* size) {
  if (!encoder || !data || !size) return fail("d3dmc_encoder_output: a null argument");
  encoder->output = encoder->encoder.take_output();
  *data = encoder->output.data();
  *size = encoder->output.size();
  return D3DMC_OK;
}

int d3dmc_encoder_finish(d3dmc_encoder* encoder, const uint8_t** data, size_t* size) {
  if (!encoder || !data || !size) return fail("d3dmc_encoder_finish: a null argument");
  try {
    encoder->output = encoder->encoder.finish();
  } catch (const std::exception& error) {
    return fail(error.what());
  }
  *data = encoder->output.data();
  *size = encoder->output.size();
  return D3DMC_OK;
}

void d3dmc_encoder_close(d3dmc_encoder* encoder) { delete encoder; }

}  // extern "C"
