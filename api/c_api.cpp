// The C API (include/d3dmc/d3dmc.h) over the public decoder.
#include "d3dmc/d3dmc.h"

#include <string>

#include "d3dmc/decoder.h"

struct d3dmc_decoder {
  d3dmc::Decoder decoder;
  d3dmc_stream_info info;
  d3dmc::Frame frame;
};

namespace {

thread_local std::string last_error;

int fail(const std::string& message) {
  last_error = message;
  return D3DMC_ERROR;
}

int open_with(d3dmc_decoder** out, d3dmc::Decoder (*open)(const void*, const void*), const void* a, const void* b) {
  if (!out) return fail("no place for the decoder given");
  *out = nullptr;
  try {
    d3dmc_decoder* handle = new d3dmc_decoder{open(a, b), {}, {}};
    const d3dmc::StreamInfo& info = handle->decoder.info();
    handle->info.version_major = info.version_major;
    handle->info.version_minor = info.version_minor;
    handle->info.frame_count = info.frame_count;
    handle->info.position_bits = info.position_bits;
    for (int c = 0; c < 3; ++c) handle->info.lattice_origin[c] = info.lattice_origin[c];
    handle->info.lattice_step = info.lattice_step;
    handle->info.time_scale = info.time_scale;
    *out = handle;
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

const d3dmc_stream_info* d3dmc_decoder_info(const d3dmc_decoder* decoder) { return decoder ? &decoder->info : nullptr; }

int d3dmc_decoder_next(d3dmc_decoder* decoder, d3dmc_frame* frame) {
  if (!decoder || !frame) return fail("d3dmc_decoder_next: a null argument");
  try {
    if (!decoder->decoder.next(&decoder->frame)) return D3DMC_END;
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

}  // extern "C"
