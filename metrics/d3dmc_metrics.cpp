// d3dmc-metrics: distortion and rate of a reconstructed mesh sequence against its original.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "mesh_io.h"
#include "metrics.h"
#include "version.h"

namespace {

namespace fs = std::filesystem;
using namespace d3dmc;

const char* kUsage =
    "usage: d3dmc-metrics ORIGINAL RECONSTRUCTED [options]\n"
    "  ORIGINAL, RECONSTRUCTED  folders of .obj/.ply frames, or patterns like walk/frame_%04d.obj\n"
    "  --fps N          frames per second, the time scale (default 30)\n"
    "  --times FILE     one mesh time per frame, in ticks of the time scale (uneven timing)\n"
    "  --bytes N        coded size in bytes, for the rate figures\n"
    "  --stream FILE    take the coded size from this file instead\n"
    "  --json FILE      also write the results as JSON ('-' for stdout)\n"
    "  --per-frame      add the per-frame values to the summary and the JSON\n"
    "  --allow-gaps     a frame number missing from a sequence is not an error\n"
    "  --max-frame-size MIB  refuse frame files larger than this (default 512 MiB)\n"
    "  --version        print the version\n"
    "Both sequences must keep the same vertex order (vertex i is compared with vertex i); a\n"
    "decoded stream that was coded with --no-preserve-order is refused.\n"
    "Exit status: 0 measured, 1 sequences that cannot be read or compared, 2 usage error.\n";

struct Options {
  std::string original, reconstructed, times_path, stream_path, json_path;
  double fps = 30;
  bool have_bytes = false;
  uint64_t bytes = 0;
  bool per_frame = false;
  meshio::SequenceOptions sequence;
  meshio::ReadOptions read;
};

double to_double(const std::string& option, const std::string& text) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value))
    throw std::runtime_error(option + " needs a number, not '" + text + "'");
  return value;
}

uint64_t to_bytes(const std::string& option, const std::string& text) {
  size_t used = 0;
  unsigned long long value = 0;
  try {
    // stoull accepts a leading minus and wraps it; a byte count never has one.
    if (!text.empty() && text[0] != '-') value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size()) throw std::runtime_error(option + " needs a byte count, not '" + text + "'");
  return uint64_t(value);
}

Options parse_arguments(int argc, char** argv, bool& help) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--fps") {
      o.fps = to_double(arg, value());
      if (!(o.fps > 0)) throw std::runtime_error("--fps must be positive");
    } else if (arg == "--times") o.times_path = value();
    else if (arg == "--bytes") {
      o.bytes = to_bytes(arg, value());
      o.have_bytes = true;
    } else if (arg == "--stream") o.stream_path = value();
    else if (arg == "--json") o.json_path = value();
    else if (arg == "--per-frame") o.per_frame = true;
    else if (arg == "--allow-gaps") o.sequence.allow_gaps = true;
    else if (arg == "--max-frame-size") {
      const double mib = to_double(arg, value());
      if (!(mib > 0) || mib > 1e9) throw std::runtime_error("--max-frame-size needs a size in MiB above 0");
      o.read.max_file_bytes = uint64_t(mib * double(1 << 20));
    }
    else if (arg == "-h" || arg == "--help") {
      help = true;
      return o;
    } else if (arg == "--version") {
      d3dmc::cli::print_version("d3dmc-metrics");
      std::exit(0);
    } else if (arg.size() > 1 && arg[0] == '-') throw std::runtime_error("unknown option " + arg);
    else positional.push_back(arg);
  }
  if (positional.size() != 2)
    throw std::runtime_error("ORIGINAL and RECONSTRUCTED are required, and nothing else (got " +
                             std::to_string(positional.size()) + " arguments)");
  if (o.have_bytes && !o.stream_path.empty()) throw std::runtime_error("give --bytes or --stream, not both");
  o.original = positional[0];
  o.reconstructed = positional[1];
  return o;
}

// Mesh times in ticks, whitespace-separated; '#' starts a comment to the end of the line.
std::vector<double> read_times(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  std::vector<double> times;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream tokens(line);
    std::string token;
    while (tokens >> token) {
      size_t used = 0;
      double value = 0;
      try {
        value = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size() || !std::isfinite(value))
        throw std::runtime_error(path + ":" + std::to_string(line_number) + ": '" + token + "' is not a mesh time");
      times.push_back(value);
    }
  }
  if (in.bad()) throw std::runtime_error("cannot read " + path);
  return times;
}

// The triangles of a mesh as a sorted list of sorted vertex triples: equal for two meshes whose
// faces join the same vertex indices, whatever the face order and first corners.
std::vector<std::array<uint32_t, 3>> triangle_set(const meshio::Mesh& mesh) {
  std::vector<std::array<uint32_t, 3>> set = mesh.faces;
  for (auto& t : set) std::sort(t.begin(), t.end());
  std::sort(set.begin(), set.end());
  return set;
}

// Vertex i is compared with vertex i: that is meaningful only when both sequences join the same
// vertex indices into faces. A decoder output of a stream coded with --no-preserve-order has its
// vertices in another order (and so different faces on the same indices).
void check_same_vertex_order(const meshio::Mesh& a, const meshio::Mesh& b, const std::string& a_path,
                             const std::string& b_path) {
  if (a.positions.size() != b.positions.size() || a.faces.empty() || b.faces.empty()) return;
  if (triangle_set(a) == triangle_set(b)) return;
  throw std::runtime_error(
      b_path + " does not join the same vertices into faces as " + a_path +
      ": its vertices are in another order (a stream coded with --no-preserve-order decodes in Draco's order), "
      "so vertex i cannot be compared with vertex i. Measure a stream coded with the order kept (the default)");
}

// ---------------------------------------------------------------------------------------------
// JSON output, written by hand: the values are numbers, a few strings and flat arrays.

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"') out += "\\\"";
    else if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    } else out += ch;
  }
  return out + "\"";
}

// JSON has no NaN or infinity; an undefined value is null.
std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string json_array(const std::vector<double>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + json_number(values[i]);
  return out + "]";
}

struct Rate {
  bool known = false;
  uint64_t bytes = 0;
  double bpvf = 0;
  double kbit_per_second = 0;
};

std::string to_json(const Options& o, const metrics::SequenceMetrics& m, const Rate& rate) {
  std::ostringstream j;
  j << "{\n";
  j << "  \"original\": " << json_string(o.original) << ",\n";
  j << "  \"reconstructed\": " << json_string(o.reconstructed) << ",\n";
  j << "  \"frames\": " << m.frame_count << ",\n";
  j << "  \"vertices\": " << m.vertex_count << ",\n";
  j << "  \"fps\": " << json_number(o.fps) << ",\n";
  j << "  \"times_file\": " << (o.times_path.empty() ? "null" : json_string(o.times_path)) << ",\n";
  j << "  \"span_seconds\": " << json_number(m.duration) << ",\n";
  j << "  \"mean_distance\": " << json_number(m.mean_distance) << ",\n";
  j << "  \"hausdorff\": " << json_number(m.hausdorff) << ",\n";
  j << "  \"rmse\": " << json_number(m.rmse) << ",\n";
  j << "  \"max_error\": " << json_number(m.max_error) << ",\n";
  j << "  \"area_distance\": {\"x\": " << json_number(m.area_axis[0]) << ", \"y\": " << json_number(m.area_axis[1])
    << ", \"z\": " << json_number(m.area_axis[2]) << ", \"sum\": " << json_number(m.area_sum)
    << ", \"d_max\": " << json_number(m.d_max) << ", \"normalized\": " << json_number(m.area_normalized) << "},\n";
  j << "  \"karni_gotsman\": " << json_number(m.karni_gotsman) << ",\n";
  if (rate.known)
    j << "  \"rate\": {\"bytes\": " << rate.bytes << ", \"bpvf\": " << json_number(rate.bpvf)
      << ", \"kbit_per_second\": " << json_number(rate.kbit_per_second) << "}";
  else
    j << "  \"rate\": null";
  if (o.per_frame) {
    // area_from_previous[n] is the interval [t_{n-1}, t_n]; frame 0 has none.
    std::vector<double> area = {std::numeric_limits<double>::quiet_NaN()};
    area.insert(area.end(), m.interval_area.begin(), m.interval_area.end());
    j << ",\n  \"per_frame\": {\n";
    j << "    \"time\": " << json_array(m.times) << ",\n";
    j << "    \"mean_distance\": " << json_array(m.frame_mean_distance) << ",\n";
    j << "    \"hausdorff\": " << json_array(m.frame_hausdorff) << ",\n";
    j << "    \"rmse\": " << json_array(m.frame_rmse) << ",\n";
    j << "    \"max_error\": " << json_array(m.frame_max_error) << ",\n";
    j << "    \"area_from_previous\": " << json_array(area) << "\n  }";
  }
  j << "\n}\n";
  return j.str();
}

void write_text(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fputs(text.c_str(), stdout);
    return;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

// ---------------------------------------------------------------------------------------------
// Summary

std::string format_value(double value) {
  if (!std::isfinite(value)) return "undefined";
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

void print_summary(const Options& o, const metrics::SequenceMetrics& m, const Rate& rate) {
  std::printf("original:       %s\n", o.original.c_str());
  std::printf("reconstructed:  %s\n", o.reconstructed.c_str());
  std::printf("frames:         %zu of %zu vertices\n", m.frame_count, m.vertex_count);
  if (o.times_path.empty())
    std::printf("times:          even, %s fps, span %s s\n", format_value(o.fps).c_str(),
                format_value(m.duration).c_str());
  else
    std::printf("times:          %s, ticks of 1/%s s, span %s s\n", o.times_path.c_str(), format_value(o.fps).c_str(),
                format_value(m.duration).c_str());
  std::printf("d_m:            %s  (mean vertex distance, mean over frames)\n", format_value(m.mean_distance).c_str());
  std::printf("Hausdorff:      %s  (max over frames)\n", format_value(m.hausdorff).c_str());
  std::printf("RMSE:           %s\n", format_value(m.rmse).c_str());
  std::printf("max error:      %s\n", format_value(m.max_error).c_str());
  std::printf("area D_A:       x %s  y %s  z %s  sum %s  (length x seconds, summed over vertices)\n",
              format_value(m.area_axis[0]).c_str(), format_value(m.area_axis[1]).c_str(),
              format_value(m.area_axis[2]).c_str(), format_value(m.area_sum).c_str());
  std::printf("normalized D_A: %s  (d_max %s%s)\n", format_value(m.area_normalized).c_str(),
              format_value(m.d_max).c_str(),
              m.frame_count == 1 ? ", single frame: mean |component error| / d_max" : "");
  std::printf("KG error:       %s %%\n", format_value(m.karni_gotsman).c_str());
  if (rate.known)
    std::printf("rate:           %llu bytes, %s bpvf, %s kbit/s\n", (unsigned long long)rate.bytes,
                format_value(rate.bpvf).c_str(), format_value(rate.kbit_per_second).c_str());
  if (o.per_frame) {
    std::printf("\n%6s %12s %12s %12s %12s %12s %14s\n", "frame", "time_s", "d_m", "hausdorff", "rmse", "max_error",
                "area_from_prev");
    for (size_t n = 0; n < m.frame_count; ++n)
      std::printf("%6zu %12s %12s %12s %12s %12s %14s\n", n, format_value(m.times[n]).c_str(),
                  format_value(m.frame_mean_distance[n]).c_str(), format_value(m.frame_hausdorff[n]).c_str(),
                  format_value(m.frame_rmse[n]).c_str(), format_value(m.frame_max_error[n]).c_str(),
                  n ? format_value(m.interval_area[n - 1]).c_str() : "-");
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    bool help = false;
    o = parse_arguments(argc, argv, help);
    if (help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-metrics: %s\n%s", meshio::printable(error.what()).c_str(), kUsage);
    return 2;
  }

  try {
    const std::vector<std::string> original = meshio::list_sequence(o.original, o.sequence);
    const std::vector<std::string> reconstructed = meshio::list_sequence(o.reconstructed, o.sequence);
    if (original.size() != reconstructed.size())
      throw std::runtime_error("frame counts differ: " + o.original + " has " + std::to_string(original.size()) +
                               " frames, " + o.reconstructed + " has " + std::to_string(reconstructed.size()));

    std::vector<double> times;
    if (o.times_path.empty()) {
      times = metrics::even_times(original.size(), o.fps);
    } else {
      times = read_times(o.times_path);
      if (times.size() != original.size())
        throw std::runtime_error(o.times_path + " has " + std::to_string(times.size()) + " mesh times for " +
                                 std::to_string(original.size()) + " frames");
      // Checked here, in the file's own ticks, so the message shows the numbers as written.
      for (size_t n = 1; n < times.size(); ++n)
        if (!(times[n] > times[n - 1]))
          throw std::runtime_error(o.times_path + ": mesh time " + json_number(times[n]) + " of frame " +
                                   std::to_string(n) + " does not follow " + json_number(times[n - 1]) +
                                   " (times must increase strictly)");
      for (double& t : times) t /= o.fps;
    }

    // One frame pair in memory at a time.
    metrics::SequenceComparer comparer;
    std::vector<std::array<uint32_t, 3>> faces_a, faces_b;  // of the last frames checked
    for (size_t n = 0; n < original.size(); ++n) {
      const meshio::Mesh a = meshio::read_mesh(original[n], o.read);
      const meshio::Mesh b = meshio::read_mesh(reconstructed[n], o.read);
      // Checked at the first frame and wherever either side's faces change.
      if (n == 0 || a.faces != faces_a || b.faces != faces_b) {
        check_same_vertex_order(a, b, original[n], reconstructed[n]);
        faces_a = a.faces;
        faces_b = b.faces;
      }
      try {
        comparer.add_frame(a.positions, b.positions, times[n]);
      } catch (const std::invalid_argument& error) {
        throw std::runtime_error(original[n] + " vs " + reconstructed[n] + ": " + error.what());
      }
    }
    const metrics::SequenceMetrics m = comparer.result();

    Rate rate;
    if (o.have_bytes || !o.stream_path.empty()) {
      rate.known = true;
      if (o.have_bytes) {
        rate.bytes = o.bytes;
      } else {
        std::error_code error;
        const auto size = fs::file_size(o.stream_path, error);
        if (error) throw std::runtime_error("--stream " + o.stream_path + ": " + error.message());
        rate.bytes = uint64_t(size);
      }
      rate.bpvf = metrics::bits_per_vertex_per_frame(rate.bytes, m.vertex_count, m.frame_count);
      rate.kbit_per_second = !o.times_path.empty() && m.frame_count >= 2
                                 ? metrics::kbit_per_second(rate.bytes, m.times)
                                 : metrics::kbit_per_second(rate.bytes, m.frame_count, o.fps);
    }

    // With the JSON on stdout, the summary would corrupt it.
    if (o.json_path != "-") print_summary(o, m, rate);
    if (!o.json_path.empty()) write_text(o.json_path, to_json(o, m, rate));
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-metrics: error: %s\n", meshio::printable(error.what()).c_str());
    return 1;
  }
}
