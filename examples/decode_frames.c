/* decode_frames_c STREAM: the C API; prints the header and one line per frame like
   decode_frames, without the MD5. */
#include <stdio.h>
#include <stdlib.h>

#include <d3dmc/d3dmc.h>

int main(int argc, char** argv) {
  d3dmc_decoder* decoder;
  const d3dmc_stream_info* info;
  d3dmc_frame frame;
  unsigned frames = 0;
  int status;
  if (argc != 2) {
    fprintf(stderr, "usage: decode_frames_c STREAM\n");
    return 2;
  }
  if (d3dmc_decoder_open_file(argv[1], &decoder) != D3DMC_OK) {
    fprintf(stderr, "decode_frames_c: %s: %s\n", argv[1], d3dmc_last_error());
    return 1;
  }
  info = d3dmc_decoder_info(decoder);
  printf("version %d.%d frames %u position_bits %d origin %.17g %.17g %.17g step %.17g time_scale %u\n",
         info->version_major, info->version_minor, info->frame_count, info->position_bits, info->lattice_origin[0],
         info->lattice_origin[1], info->lattice_origin[2], info->lattice_step, info->time_scale);
  while ((status = d3dmc_decoder_next(decoder, &frame)) == D3DMC_FRAME) {
    float* xyz = malloc(sizeof(float) * 3 * frame.vertex_count);
    d3dmc_frame_positions(decoder, &frame, xyz);
    printf("frame %u time %u %s vertices %u faces %u first %.6g %.6g %.6g\n", frame.index, frame.time,
           frame.intra ? "I" : "P", frame.vertex_count, frame.face_count, xyz[0], xyz[1], xyz[2]);
    free(xyz);
    ++frames;
  }
  if (status == D3DMC_ERROR) {
    fprintf(stderr, "decode_frames_c: %s: %s\n", argv[1], d3dmc_last_error());
    d3dmc_decoder_close(decoder);
    return 1;
  }
  printf("%u frames\n", frames);
  d3dmc_decoder_close(decoder);
  return 0;
}
