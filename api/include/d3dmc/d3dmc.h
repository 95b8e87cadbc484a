/* d3dmc C API: open a stream, read its header, pull frames (or push bytes); encode.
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
 * A frame's arrays stay valid until the next call of d3dmc_decoder_next or close.
 *
 * Push decoding, for bytes the caller receives in pieces: d3dmc_decoder_open_push, then
 * d3dmc_decoder_feed as they arrive and d3dmc_decoder_next until it returns D3DMC_NEED_DATA;
 * d3dmc_decoder_feed_end after the last byte, and d3dmc_decoder_next until D3DMC_END. The info
 * is NULL until the bytes of the header are fed.
 *
 * Encoding frame by frame (the frame count and a box holding every vertex known beforehand):
 *
 *   d3dmc_encoder* enc;
 *   d3dmc_encoder_create(NULL, &enc);                       // the default settings
 *   d3dmc_encoder_begin(enc, frame_count, box_min, box_max);
 *   for (each frame) {
 *     d3dmc_encoder_add_frame(enc, xyz, vertex_count, triangles, triangle_count);
 *     d3dmc_encoder_output(enc, &bytes, &size);            // the units completed so far
 *   }
 *   d3dmc_encoder_finish(enc, &bytes, &size);              // the rest
 *   d3dmc_encoder_close(enc);
 *
 * Without d3dmc_encoder_begin the frames are kept and d3dmc_encoder_finish gives the whole
 * stream (the lattice fitted to the sequence's bounding box). */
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
  D3DMC_NEED_DATA = 2,  /* d3dmc_decoder_next, push decoding: no frame until more bytes are fed */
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
  /* The coding tools the sequence header enables, 0 or 1 (versions 1.1 to 1.4 and 1.7; 1.5 and 1.6 add none). */
  int spatial_prediction;
  int temporal_prediction;
  int mesh_lattice;
  int residual_contexts;
  int residual_prediction;
  int affine_prediction;
  int affine_key_geometry; /* version 1.7: the affine fits on the positions of the GOM's I-mesh */
  int texcoords;           /* version 1.8: the I-meshes carry texture coordinates per face corner */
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
  /* Version 1.8: corner k of face f has the texture coordinate texcoords[ 2 * texcoord_corners[ 3 f + k ] ] (u, then v);
   * texcoord_count 0 and both NULL where the frame's GOM carries none. */
  uint32_t texcoord_count;
  const double* texcoords;          /* 2 * texcoord_count */
  const uint32_t* texcoord_corners; /* 3 * face_count */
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

/* Push decoding: a decoder that is fed bytes. */
int d3dmc_decoder_open_push(d3dmc_decoder** decoder);
int d3dmc_decoder_feed(d3dmc_decoder* decoder, const void* data, size_t size);
int d3dmc_decoder_feed_end(d3dmc_decoder* decoder);

typedef struct d3dmc_encoder d3dmc_encoder;

typedef struct d3dmc_encoder_settings {
  const char* mode;    /* "rdo" (default), "rdo-ti", "rdo-ti-direct", "fixed" or "direct" */
  const char* tools;   /* "all" (default), "paper" or a list such as "all,-temporal" */
  double lambda;       /* RD trade-off of the rdo modes, default 2e-5 */
  int position_bits;   /* 1..24; 0 (default): from lambda */
  int motion_bits;     /* 0 (default): searched (rdo) or 8 */
  int gom_length;      /* 0 (default): no limit */
  int intra_switch;    /* default 1 */
  int preserve_order;  /* default 1 */
  uint32_t time_scale; /* ticks per second, default 30 */
  int frame_hash;      /* default 1 */
  int threads;         /* 0 (default): every core */
} d3dmc_encoder_settings;

void d3dmc_encoder_default_settings(d3dmc_encoder_settings* settings);
/* settings NULL: the defaults. On error *encoder is NULL. */
int d3dmc_encoder_create(const d3dmc_encoder_settings* settings, d3dmc_encoder** encoder);
/* Frame by frame: before the first frame. box_min, box_max: 3 doubles each. */
int d3dmc_encoder_begin(d3dmc_encoder* encoder, uint32_t frame_count, const double* box_min, const double* box_max);
/* xyz: 3 * vertex_count floats (or doubles); triangles: 3 * triangle_count vertex indices. */
int d3dmc_encoder_add_frame(d3dmc_encoder* encoder, const float* xyz, uint32_t vertex_count, const uint32_t* triangles,
                            uint32_t triangle_count);
int d3dmc_encoder_add_frame_double(d3dmc_encoder* encoder, const double* xyz, uint32_t vertex_count,
                                   const uint32_t* triangles, uint32_t triangle_count);
/* The stream bytes completed since the last call (frame by frame); valid until the next call on
 * the encoder. */
int d3dmc_encoder_output(d3dmc_encoder* encoder, const uint8_t** data, size_t* size);
/* Codes what is left; *data, *size: the bytes not yet taken (the whole stream without begin). */
int d3dmc_encoder_finish(d3dmc_encoder* encoder, const uint8_t** data, size_t* size);
void d3dmc_encoder_close(d3dmc_encoder* encoder);

#ifdef __cplusplus
}
#endif

#endif
