// d3dmc-dec: the normative decoder's command line.
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "coverage.h"
#include "animation_io.h"
#include "decoder.h"
#include "mesh_io.h"
#include "output_files.h"
#include "syntax.h"
#include "version.h"

namespace {

namespace fs = std::filesystem;
using namespace d3dmc;

const char* kUsage =
    "usage: d3dmc-dec STREAM [options]\n"
    "  STREAM                 a d3dmc stream file, or - for standard input\n"
    "  -o, --output OUT       by its extension: frames as OBJ or PLY under a pattern such as\n"
    "                         out/frame_%04d.obj, or one file of all frames: .glb/.gltf (glTF 2.0,\n"
    "                         the first frame and the others as morph targets, float positions),\n"
    "                         .pc2 or .mdd (point caches, float positions, no faces), .wrl (VRML97,\n"
    "                         an IndexedFaceSet and a CoordinateInterpolator, a key per frame)\n"
    "                         Texture coordinates (version 1.8): OBJ vt with f v/vt, glTF TEXCOORD_0\n"
    "                         (a vertex on a seam split), PLY s t where no vertex is on a seam\n"
    "  --ply ENCODING         PLY frames: double (default; binary, exact), float (binary), ascii\n"
    "  --normals              add vertex normals computed from the faces (OBJ, PLY, glTF)\n"
    "  --unweld MAP           write frames over the original vertices and faces of a welded input,\n"
    "                         from the map d3dmc-enc --weld-map wrote\n"
    "  --canonical FILE       write the canonical output of clause 8.6 (all frame records)\n"
    "  --verify               fail unless every frame has a frame_md5 and matches it\n"
    "  --trace FILE           print every syntax element to FILE ('-' for stdout)\n"
    "  --start N              start at the first I-mesh whose mesh_index is N or more\n"
    "  --level N              refuse streams beyond level N of clause 10.4 (1, 2 or 3, the default)\n"
    "  -y                     overwrite existing outputs (and remove stale frames of the pattern)\n"
    "  -n                     never overwrite existing outputs (the default without a terminal)\n"
    "  -q, --quiet            print nothing but errors; no frame or stream hash is computed\n"
    "                         (frame hashes still are with --verify, -o or --canonical)\n"
    "  --version              print the decoder's version and the stream versions it reads\n"
    "  --coverage FILE        (coverage builds) add the coverage points reached to FILE\n"
    "Prints one line per frame: index, time, MD5 of its canonical record, hash check, and the\n"
    "stream MD5 (of the canonical output) after the last frame (on stderr when an output is\n"
    "standard output). Outputs are written only when the whole stream decodes and\n"
    "every frame_md5 matches: all of them, or none (to temporary files, put in place at the end).\n"
    "The stream is read unit by unit and each frame written (OBJ, PLY, --canonical) as it is\n"
    "decoded and then freed, so memory does not grow with the number of frames; one file of all\n"
    "frames (.glb, .gltf, .pc2, .mdd, .wrl) keeps them until the last is decoded.\n"
    "Every option is checked before the stream is read.\n"
    "Exit status: 0 decoded, 1 the stream is not conforming (or beyond --level), 2 usage error\n"
    "(an unknown option, a bad or out-of-range value) or a file that cannot be read or written.\n";

// A frame pattern is refused before any decoding: it must number the frames and name a format.
std::string pattern_problem(const std::string& pattern) {
  if (pattern == "-" || cli::is_stdout_path(pattern))
    return "frames cannot be written to standard output; give a file pattern such as out/frame_%04d.obj";
  if (meshio::is_animation_output(pattern)) return "";
  try {
    const std::string first = meshio::format_pattern(pattern, 0);
    if (first == meshio::format_pattern(pattern, 1)) return "'" + pattern + "' does not number the frames";
    std::string extension = fs::path(first).extension().string();
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (extension != ".obj" && extension != ".ply")
      return "'" + pattern + "': frames are written as .obj or .ply (or all in one .glb, .gltf, .pc2, .mdd or .wrl), not '" +
             extension + "'";
  } catch (const std::exception& error) {
    return error.what();
  }
  return "";
}

meshio::Mesh to_mesh(const LatticeFrame& frame, const dec::SequenceHeader& sequence) {
  meshio::Mesh mesh;
  mesh.positions.resize(frame.positions.size());
  for (size_t i = 0; i < frame.positions.size(); ++i)
    for (int c = 0; c < 3; ++c)
      mesh.positions[i][c] = sequence.lattice_origin[c] + sequence.lattice_step * frame.positions[i][c];
  if (frame.faces) mesh.faces.assign(frame.faces->begin(), frame.faces->end());
  if (frame.texcoords) {  // 8.3.5: each value on its lattice
    const TexCoordSet& t = *frame.texcoords;
    mesh.texcoords.resize(t.values.size());
    for (size_t i = 0; i < t.values.size(); ++i)
      for (int c = 0; c < 2; ++c) mesh.texcoords[i][c] = t.origin[c] + t.step * t.values[i][c];
    mesh.face_texcoords.assign(t.corners.begin(), t.corners.end());
  }
  return mesh;
}

}  // namespace

int main(int argc, char** argv) {
  std::string stream_path, output_pattern, canonical_path, trace_path, coverage_path, unweld_path;
  meshio::WriteOptions write_options;
  bool ply_given = false;
  dec::DecoderOptions options;
  cli::Overwrite overwrite = cli::Overwrite::ask;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "d3dmc-dec: %s needs a value\n%s", arg.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "-o" || arg == "--output") output_pattern = value();
    else if (arg == "--canonical") canonical_path = value();
    else if (arg == "--ply") {
      const std::string encoding = value();
      ply_given = true;
      if (encoding == "double") write_options.ply = meshio::PlyEncoding::binary_double;
      else if (encoding == "float") write_options.ply = meshio::PlyEncoding::binary_float;
      else if (encoding == "ascii") write_options.ply = meshio::PlyEncoding::ascii;
      else {
        std::fprintf(stderr, "d3dmc-dec: --ply is double, float or ascii, not '%s'\n", encoding.c_str());
        return 2;
      }
    }
    else if (arg == "--normals") write_options.normals = true;
    else if (arg == "--unweld") unweld_path = value();
    else if (arg == "--verify") options.verify = true;
    else if (arg == "--trace") trace_path = value();
    else if (arg == "--start") {
      const std::string text = value();
      if (text.empty() || text.size() > 10 || text.find_first_not_of("0123456789") != std::string::npos ||
          std::stoull(text) > 0xFFFFFFFFull) {
        std::fprintf(stderr, "d3dmc-dec: --start needs a mesh index, not '%s'\n", text.c_str());
        return 2;
      }
      options.start_mesh_index = uint32_t(std::stoull(text));
    }
    else if (arg == "--level") {
      const std::string text = value();
      const DecoderLimits* limits = text.size() == 1 ? level_limits(text[0] - '0') : nullptr;
      if (!limits) {
        std::fprintf(stderr, "d3dmc-dec: --level is 1 to %d, not '%s'\n", kLevelCount, text.c_str());
        return 2;
      }
      options.limits = *limits;
    }
    else if (arg == "-y") overwrite = cli::Overwrite::yes;
    else if (arg == "-n") overwrite = cli::Overwrite::no;
    else if (arg == "-q" || arg == "--quiet") quiet = true;
    else if (arg == "--coverage") {
      coverage_path = value();
      if (!dec::coverage::kEnabled) {
        std::fprintf(stderr, "d3dmc-dec: --coverage needs the coverage build, d3dmc-dec-coverage\n");
        return 2;
      }
    }
    else if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--version") {
      cli::print_version("d3dmc-dec", "reads", kVersionMinor);
      return 0;
    } else if (arg.size() > 1 && arg[0] == '-') {
      std::fprintf(stderr, "d3dmc-dec: unknown option %s\n%s", arg.c_str(), kUsage);
      return 2;
    } else if (stream_path.empty()) stream_path = arg;
    else {
      std::fprintf(stderr, "d3dmc-dec: more than one stream given\n%s", kUsage);
      return 2;
    }
  }
  if (stream_path.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (!output_pattern.empty()) {
    const std::string problem = pattern_problem(output_pattern);
    if (!problem.empty()) {
      std::fprintf(stderr, "d3dmc-dec: -o: %s\n", problem.c_str());
      return 2;
    }
  }
  const bool one_file = !output_pattern.empty() && meshio::is_animation_output(output_pattern);
  {
    std::string extension = fs::path(output_pattern).extension().string();
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    const char* problem = nullptr;
    if (ply_given && extension != ".ply") problem = "--ply is for PLY frames (-o out/frame_%04d.ply)";
    else if (write_options.normals && (extension == ".pc2" || extension == ".mdd" || output_pattern.empty()))
      problem = "--normals is for OBJ, PLY or glTF output";
    else if (!unweld_path.empty() && output_pattern.empty()) problem = "--unweld needs -o";
    if (problem) {
      std::fprintf(stderr, "d3dmc-dec: %s\n", problem);
      return 2;
    }
  }
  cli::install_signal_cleanup();
  try {
    dec::FileSource source(stream_path);
    std::vector<std::string> inputs{stream_path};
    if (!unweld_path.empty()) inputs.push_back(unweld_path);
    cli::OutputSet outputs(overwrite, inputs);
    const meshio::WeldMap weld = unweld_path.empty() ? meshio::WeldMap{} : meshio::read_weld_map(unweld_path);
    // One file of all frames is written when the last is decoded; frames are kept until then.
    const std::string one_file_target = one_file ? outputs.add(output_pattern, true) : "";
    std::vector<meshio::Mesh> kept_frames;
    std::vector<double> kept_times;
    std::ofstream trace_file, canonical_file;
    std::ostream* canonical = nullptr;
    if (!trace_path.empty()) {
      const std::string target = outputs.add(trace_path);
      if (target == "-") {
        options.trace = &std::cout;
      } else {
        trace_file.open(target, std::ios::binary | std::ios::trunc);
        if (!trace_file) throw std::runtime_error("cannot create " + trace_path + ": " + std::strerror(errno));
        options.trace = &trace_file;
      }
    }
    if (!canonical_path.empty()) {
      const std::string target = outputs.add(canonical_path);
      if (target == "-") {
        canonical = &std::cout;
      } else {
        canonical_file.open(target, std::ios::binary | std::ios::trunc);
        if (!canonical_file) throw std::runtime_error("cannot create " + canonical_path + ": " + std::strerror(errno));
        canonical = &canonical_file;
      }
    }
    // Frame lines keep out of an output written to standard output.
    FILE* lines = outputs.uses_stdout() ? stderr : stdout;
    // Points reached are added to the file, so that one file can collect a whole suite.
    struct CoverageFile {
      std::string path;
      ~CoverageFile() {
        if (path.empty()) return;
        std::ofstream out(path, std::ios::app);
        for (const std::string& point : dec::coverage::reached()) out << point << "\n";
      }
    } coverage_file{coverage_path};
    // Hashes are computed only for what is printed, verified or written: no output is written
    // from frames that differ from their frame_md5.
    const bool writing = !output_pattern.empty() || !canonical_path.empty();
    options.check_hashes = !quiet || writing;
    options.compute_md5 = !quiet;
    dec::SequenceHeader sequence;
    size_t frames = 0;
    Md5 stream_hash;
    // Each frame goes to its outputs as it is decoded and is not kept: memory does not grow with
    // the number of frames.
    const dec::HeaderSink on_header = [&](const dec::SequenceHeader& header) {
      sequence = header;
      if (!output_pattern.empty() && !one_file) outputs.add_pattern(output_pattern);
    };
    const dec::FrameSink on_frame = [&](const dec::DecodedFrame& f) {
      ++frames;
      if (!quiet)
        std::fprintf(lines, "frame %6u  time %10u  md5 %s  %s\n", f.frame.mesh_index, f.frame.mesh_time,
                     to_hex(f.md5).c_str(),
                     f.hash == dec::HashCheck::match ? "hash ok" : "no hash");
      if (!quiet) hash_record(f.frame, &stream_hash);
      if (canonical) {
        const std::vector<uint8_t> record = canonical_record(f.frame);
        canonical->write(reinterpret_cast<const char*>(record.data()), std::streamsize(record.size()));
        if (!*canonical) throw std::runtime_error("cannot write " + canonical_path + ": " + std::strerror(errno));
      }
      if (!output_pattern.empty()) {
        meshio::Mesh mesh = to_mesh(f.frame, sequence);
        if (!weld.empty()) mesh = meshio::unweld(mesh, weld);
        if (one_file) {
          kept_frames.push_back(std::move(mesh));
          kept_times.push_back(double(f.frame.mesh_time) / double(sequence.time_scale));
        } else {
          const std::string path = meshio::format_pattern(output_pattern, int(f.frame.mesh_index));
          const std::string target = outputs.add(path, true);
          if (target == "-") throw std::runtime_error("frames cannot be written to standard output; give a file pattern");
          meshio::write_mesh(target, mesh, write_options);
        }
      }
    };
    try {
      sequence = dec::decode_stream(source, options, on_frame, on_header);
    } catch (const dec::DecodeError& error) {
      std::fprintf(stderr, "d3dmc-dec: %s: %s\n", meshio::printable(stream_path).c_str(),
                   meshio::printable(error.what()).c_str());
      std::fprintf(stderr, "d3dmc-dec: %zu frames decoded before the error; no output written\n", frames);
      return 1;
    }
    // Every write is checked, the last ones when the files are closed.
    auto finish = [](std::ostream* out, std::ofstream& file, const std::string& path) {
      if (!out) return;
      out->flush();
      bool ok = bool(*out);
      if (out == &file) {
        file.close();
        ok = ok && !file.fail();
      }
      if (!ok) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    };
    if (one_file) meshio::write_animation(one_file_target, kept_frames, kept_times, write_options);
    finish(options.trace, trace_file, trace_path);
    finish(canonical, canonical_file, canonical_path);
    outputs.commit();
    // Said even with -q: files were removed.
    for (const std::string& stale : outputs.removed_stale())
      std::fprintf(stderr, "d3dmc-dec: removed %s, a frame of an earlier output that this stream does not have\n",
                   stale.c_str());
    if (!quiet) std::fprintf(lines, "%zu frames, stream md5 %s\n", frames, to_hex(stream_hash.finish()).c_str());
    std::fflush(lines);
    if (std::ferror(stdout) || std::fflush(stdout) != 0) throw std::runtime_error("cannot write standard output");
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-dec: %s\n", meshio::printable(error.what()).c_str());
    return 2;
  }
}
