/* d3dmc C API over the decoder: open a stream, read its header, pull frames.
 *
 *   d3dmc_decoder* dec;
 *   if (d3dmc_decoder_open_file("anim.d3dmc", &dec) != D3DMC_OK) { puts(d3dmc_last_error()); ... }
 *   const d3dmc_stream_info* info = d3dmc_decoder_info(dec);
 *   d3dmc_frame frame;
 *   while (d3dmc_decoder_next(dec, &frame) == D3DMC_FRAME) {
 *     d3dmc_frame_positions(dec, &frame, xyz);   // 3 * frame.vertex_count floats
 *   }
 *   d3dmc_decoder_close(dec);
 *
 * A frame's arrays stay valid until the next call of d3dmc_decoder_next or close. */
#ifndef D3DMC_D3DMC_H
#define D3DMC_D3DMC_H

#include <stddef.h>
#include <stdint.h>

#include "d3dmc/version.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  D3DMC_END = 0,    /* d3dmc_decoder_next: the stream ended and passed every check */
  D3DMC_OK = 0,
  D3DMC_FRAME = 1,  /* d3dmc_decoder_next: a frame was delivered */
  D3DMC_ERROR = -1  /* the stream does not decode, or a bad argument: see d3dmc_last_error */
};

typedef struct d3dmc_decoder d3dmc_decoder;

typedef struct d3dmc_stream_info {
  int version_major;
  int version_minor;
  uint32_t frame_count;
  int position_bits;
  double lattice_origin[3];
  double lattice_step;
  uint32_t time_scale;
} d3dmc_stream_info;

typedef struct d3dmc_frame {
  uint32_t index;
  uint32_t time;               /* ticks of time_scale */
  int intra;                   /* starts a group of meshes */
  uint32_t vertex_count;
  uint32_t face_count;
  const int32_t* lattice;      /* 3 * vertex_count lattice coordinates */
  const uint32_t* faces;       /* 3 * face_count vertex indices */
  int hash_checked;            /* the stream's frame_md5 matched */
} d3dmc_frame;

const char* d3dmc_version(void); /* the library version, e.g. "1.0" */

/* path "-" is standard input. On error *decoder is NULL and d3dmc_last_error says why. */
int d3dmc_decoder_open_file(const char* path, d3dmc_decoder** decoder);
int d3dmc_decoder_open_memory(const void* data, size_t size, d3dmc_decoder** decoder);
const d3dmc_stream_info* d3dmc_decoder_info(const d3dmc_decoder* decoder);
int d3dmc_decoder_next(d3dmc_decoder* decoder, d3dmc_frame* frame);
/* lattice_origin + lattice_step * lattice for every vertex: 3 * vertex_count floats. */
int d3dmc_frame_positions(const d3dmc_decoder* decoder, const d3dmc_frame* frame, float* xyz);
/* The last error of this thread ("" if none): what, and where in the stream. */
const char* d3dmc_last_error(void);
void d3dmc_decoder_close(d3dmc_decoder* decoder);

#ifdef __cplusplus
}
#endif

#endif
