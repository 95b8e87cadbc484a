// d3dmc-dec: the normative decoder's command line.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "coverage.h"
#include "decoder.h"
#include "mesh_io.h"

namespace {

namespace fs = std::filesystem;
using namespace d3dmc;

const char* kUsage =
    "usage: d3dmc-dec STREAM [options]\n"
    "  -o, --output PATTERN   write frames as OBJ or PLY, e.g. out/frame_%04d.obj\n"
    "  --canonical FILE       write the canonical output of clause 8.6 (all frame records)\n"
    "  --verify               fail unless every frame matches its frame_md5\n"
    "  --trace FILE           print every syntax element to FILE ('-' for stdout)\n"
    "  --start N              start at the first I-mesh whose mesh_index is N or more\n"
    "  -q, --quiet            print no per-frame lines; no frame or stream hash is computed\n"
    "                         (frame hashes still are with --verify)\n"
    "  --coverage FILE        (coverage builds) add the coverage points reached to FILE\n"
    "Prints one line per frame: index, time, MD5 of its canonical record, hash check, and the\n"
    "stream MD5 (of the canonical output) after the last frame.\n"
    "Exit status: 0 decoded, 1 the stream is not conforming, 2 usage or file error.\n";

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("cannot read " + path);
  return data;
}

// Files are written under a temporary name and renamed once all are complete.
struct PendingOutputs {
  std::vector<std::pair<fs::path, fs::path>> files;
  ~PendingOutputs() {
    std::error_code ignored;
    for (auto& [temporary, final_path] : files) fs::remove(temporary, ignored);
  }
  // frame_0001.obj is written as frame_0001.partial.obj, keeping the extension that names the format.
  fs::path add(const fs::path& final_path) {
    fs::path temporary = final_path;
    temporary.replace_extension(".partial" + final_path.extension().string());
    files.emplace_back(temporary, final_path);
    return temporary;
  }
  void commit() {
    for (auto& [temporary, final_path] : files) fs::rename(temporary, final_path);
    files.clear();
  }
};

meshio::Mesh to_mesh(const LatticeFrame& frame, const dec::SequenceHeader& sequence) {
  meshio::Mesh mesh;
  mesh.positions.resize(frame.positions.size());
  for (size_t i = 0; i < frame.positions.size(); ++i)
    for (int c = 0; c < 3; ++c)
      mesh.positions[i][c] = sequence.lattice_origin[c] + sequence.lattice_step * frame.positions[i][c];
  if (frame.faces) mesh.faces.assign(frame.faces->begin(), frame.faces->end());
  return mesh;
}

}  // namespace

int main(int argc, char** argv) {
  std::string stream_path, output_pattern, canonical_path, trace_path, coverage_path;
  dec::DecoderOptions options;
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
    } else if (!arg.empty() && arg[0] == '-') {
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
  // Hashes are computed only for what is printed or verified.
  options.check_hashes = !quiet;
  options.compute_md5 = !quiet;
  try {
    const std::vector<uint8_t> stream = read_file(stream_path);
    std::ofstream trace_file;
    if (trace_path == "-") options.trace = &std::cout;
    else if (!trace_path.empty()) {
      trace_file.open(trace_path);
      if (!trace_file) throw std::runtime_error("cannot create " + trace_path);
      options.trace = &trace_file;
    }
    std::vector<dec::DecodedFrame> frames;
    dec::SequenceHeader sequence;
    // Points reached are added to the file, so that one file can collect a whole suite.
    struct CoverageFile {
      std::string path;
      ~CoverageFile() {
        if (path.empty()) return;
        std::ofstream out(path, std::ios::app);
        for (const std::string& point : dec::coverage::reached()) out << point << "\n";
      }
    } coverage_file{coverage_path};
    try {
      sequence = dec::decode_stream(stream.data(), stream.size(), options,
                                    [&](const dec::DecodedFrame& frame) { frames.push_back(frame); });
    } catch (const dec::DecodeError& error) {
      std::fprintf(stderr, "d3dmc-dec: %s: %s\n", stream_path.c_str(), error.what());
      std::fprintf(stderr, "d3dmc-dec: %zu frames decoded before the error; no output written\n", frames.size());
      return 1;
    }
    size_t mismatches = 0;
    for (const dec::DecodedFrame& f : frames) {
      mismatches += f.hash == dec::HashCheck::mismatch;
      if (!quiet)
        std::printf("frame %6u  time %10u  md5 %s  %s\n", f.frame.mesh_index, f.frame.mesh_time,
                    to_hex(f.md5).c_str(),
                    f.hash == dec::HashCheck::match ? "hash ok" : f.hash == dec::HashCheck::mismatch ? "HASH MISMATCH" : "no hash");
    }
    Md5 stream_hash;
    PendingOutputs outputs;
    std::ofstream canonical;
    if (!canonical_path.empty()) {
      if (fs::exists(canonical_path) && fs::equivalent(canonical_path, stream_path))
        throw std::runtime_error("--canonical would overwrite the input stream");
      canonical.open(outputs.add(canonical_path), std::ios::binary);
      if (!canonical) throw std::runtime_error("cannot create " + canonical_path);
    }
    for (const dec::DecodedFrame& f : frames) {
      if (!quiet) hash_record(f.frame, &stream_hash);
      if (canonical.is_open()) {
        const std::vector<uint8_t> record = canonical_record(f.frame);
        canonical.write(reinterpret_cast<const char*>(record.data()), std::streamsize(record.size()));
      }
      if (!output_pattern.empty()) {
        const fs::path path = meshio::format_pattern(output_pattern, int(f.frame.mesh_index));
        if (path.has_parent_path()) fs::create_directories(path.parent_path());
        if (fs::exists(path) && fs::equivalent(path, stream_path))
          throw std::runtime_error("output " + path.string() + " would overwrite the input stream");
        meshio::write_mesh(outputs.add(path).string(), to_mesh(f.frame, sequence));
      }
    }
    if (canonical.is_open()) {
      canonical.close();
      if (!canonical) throw std::runtime_error("cannot write " + canonical_path);
    }
    outputs.commit();
    if (quiet) std::printf("%zu frames%s\n", frames.size(), mismatches ? ", HASH MISMATCHES" : "");
    else
      std::printf("%zu frames, stream md5 %s%s\n", frames.size(), to_hex(stream_hash.finish()).c_str(),
                  mismatches ? ", HASH MISMATCHES" : "");
    return mismatches ? 1 : 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-dec: %s\n", error.what());
    return 2;
  }
}
