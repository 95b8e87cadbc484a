// decode_frames STREAM: prints a stream's header, then one line per frame (index, time,
// vertex and face counts, the MD5 of its canonical record, the first vertex's position).
#include <cstdio>

#include <d3dmc/decoder.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: decode_frames STREAM\n");
    return 2;
  }
  try {
    d3dmc::DecoderOptions options;
    options.compute_md5 = true;
    d3dmc::Decoder decoder = d3dmc::Decoder::open_file(argv[1], options);
    const d3dmc::StreamInfo& info = decoder.info();
    std::printf("version %d.%d frames %u position_bits %d origin %.17g %.17g %.17g step %.17g time_scale %u\n",
                info.version_major, info.version_minor, info.frame_count, info.position_bits, info.lattice_origin[0],
                info.lattice_origin[1], info.lattice_origin[2], info.lattice_step, info.time_scale);
    d3dmc::Frame frame;
    while (decoder.next(&frame)) {
      const std::vector<float> xyz = decoder.positions_float(frame);
      std::printf("frame %u time %u %s vertices %zu faces %zu md5 %s first %.6g %.6g %.6g\n", frame.index, frame.time,
                  frame.intra ? "I" : "P", frame.vertex_count(), frame.face_count(), frame.md5_hex().c_str(), xyz[0],
                  xyz[1], xyz[2]);
    }
    std::printf("%zu frames\n", decoder.frames_decoded());
  } catch (const d3dmc::Error& error) {
    std::fprintf(stderr, "decode_frames: %s: %s (%s)\n", argv[1], error.what(), error.kind().c_str());
    return 1;
  }
  return 0;
}
