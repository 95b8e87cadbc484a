// d3dmc-enc: the informative encoder's command line.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "canonical.h"
#include "enc_input.h"
#include "enc_usage.h"
#include "encoder.h"
#include "mesh_io.h"
#include "output_files.h"
#include "report.h"
#include "syntax.h"
#include "version.h"

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace d3dmc;

// Options given that have no effect with the others, one warning each.
std::vector<std::string> ineffective_options(const enc::EncoderConfig& config, const std::vector<std::string>& given) {
  std::vector<std::string> warnings;
  auto was_given = [&](const char* option) {
    for (const std::string& g : given)
      if (g == option) return true;
    return false;
  };
  const bool rdo = config.mode != enc::Mode::direct && config.mode != enc::Mode::fixed;
  const std::string mode = std::string("--mode ") + enc::mode_name(config.mode);
  if (was_given("--threshold") && config.mode != enc::Mode::fixed)
    warnings.push_back("--threshold has no effect with " + mode + " (only --mode fixed uses it)");
  if (!rdo)
    for (const char* option : {"--lambda", "--rd-error", "--no-intra-switch"})
      if (was_given(option)) warnings.push_back(std::string(option) + " has no effect with " + mode + " (no RD search)");
  bool targeted = false;
  for (const char* option : {"--target-bpvf", "--target-kbps", "--target-dm", "--target-da"}) targeted = targeted || was_given(option);
  if (was_given("--target-memory") && !targeted)
    warnings.push_back("--target-memory has no effect without a target (the encode streams in bounded memory)");
  return warnings;
}

int to_int(const std::string& option, const std::string& text) {
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) throw std::runtime_error(option + " needs an integer, not '" + text + "'");
  return value;
}

double to_double(const std::string& option, const std::string& text) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value)) throw std::runtime_error(option + " needs a number, not '" + text + "'");
  return value;
}

std::vector<uint32_t> read_times(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  std::vector<uint32_t> times;
  std::string token;
  while (in >> token) {
    size_t used = 0;
    unsigned long value = 0;
    try {
      value = std::stoul(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || value > 0xFFFFFFFFul)
      throw std::runtime_error(path + ": '" + token + "' is not a mesh time in ticks");
    times.push_back(uint32_t(value));
  }
  return times;
}

// Writes bytes to a path that an OutputSet gave ("-" is standard output); every write checked.
void write_bytes(const std::string& target, const std::string& shown, const std::vector<uint8_t>& bytes) {
  if (target == "-") {
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0)
      throw std::runtime_error("cannot write " + shown + " to standard output: " + std::strerror(errno));
    return;
  }
  std::ofstream out(target, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot create " + shown + ": " + std::strerror(errno));
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write " + shown + ": " + std::strerror(errno));
}

// Bytes written as they come to a path that an OutputSet gave ("-" is standard output), every
// write checked.
class ByteOutput {
 public:
  ByteOutput(const std::string& target, const std::string& shown) : shown_(shown), to_stdout_(target == "-") {
    if (to_stdout_) return;
    file_.open(target, std::ios::binary | std::ios::trunc);
    if (!file_) throw std::runtime_error("cannot create " + shown + ": " + std::strerror(errno));
  }
  void write(const std::vector<uint8_t>& bytes) {
    if (to_stdout_) {
      if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size())
        throw std::runtime_error("cannot write " + shown_ + " to standard output: " + std::strerror(errno));
      return;
    }
    file_.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!file_) throw std::runtime_error("cannot write " + shown_ + ": " + std::strerror(errno));
  }
  void close() {
    if (to_stdout_) {
      if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write " + shown_ + " to standard output: " + std::strerror(errno));
      return;
    }
    file_.close();
    if (!file_) throw std::runtime_error("cannot write " + shown_ + ": " + std::strerror(errno));
  }

 private:
  std::string shown_;
  bool to_stdout_;
  std::ofstream file_;
};

// A target re-encodes the sequence, so it holds every frame (positions and faces) and up to four
// reconstructions (the encode under way and the three the search may end with): refused before
// the frames are read when that would exceed limit_mib, the first frame giving the sizes.
void check_target_memory(const enc_cli::Input& listed, const enc_cli::InputOptions& options, double limit_mib) {
  const size_t frames = listed.frame_names.size();
  if (frames == 0) return;  // the encode names what is wrong
  enc_cli::InputFrames source(listed, options);
  const meshio::Mesh first = source.read(0);
  const double bytes = double(frames) * (double(first.positions.size()) * (24.0 + 4 * 12.0) + double(first.faces.size()) * 12.0);
  const double mib = bytes / double(1 << 20);
  if (mib > limit_mib) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "a target holds every frame and its encodes in memory: %zu frames of %zu vertices take about %.4g MiB, "
                  "more than --target-memory %.4g; encode at a fixed --lambda (which streams in bounded memory), or "
                  "raise --target-memory",
                  frames, first.positions.size(), mib, limit_mib);
    throw std::runtime_error(text);
  }
}

// Outliers named with their file before the encode: refused, or warned about.
void check_outliers(const enc::OutlierReport& report, const std::vector<std::string>& files, enc::OutlierPolicy policy) {
  if (!report.any()) return;
  const std::string where = files[report.first.front().frame] + ": " + enc::describe_outliers(report);
  if (policy == enc::OutlierPolicy::refuse)
    throw std::runtime_error(where + "; a lattice over it would put the other vertices on a few lattice points "
                             "(--outliers fit fits the lattice to the rest, --outliers keep keeps it)");
  std::fprintf(stderr, "d3dmc-enc: warning: %s; %s\n", meshio::printable(where).c_str(),
               policy == enc::OutlierPolicy::fit ? "the lattice is fitted to the rest and the outliers clamped onto it"
                                                 : "the lattice spans them");
}

}  // namespace

int main(int argc, char** argv) {
  std::string input, output, recon_path, trace_path, times_path, stats_path, weld_map_path;
  bool verbose = false;
  enc_cli::InputOptions input_options;
  enc::EncoderConfig config;
  config.draco_speed = enc::kDracoSpeedSmallest;
  enc::Target target;
  int targets = 0;
  bool lambda_given = false, best_effort = false, constant_lambda = false;
  double target_memory_mib = 4096;
  auto set_target = [&](enc::Target::Kind kind, const std::string& text) {
    ++targets;
    target.kind = kind;
    target.value = to_double("a target", text);
    if (!(target.value > 0)) throw std::runtime_error("a target must be positive");
  };
  bool quiet = false;
  meshio::SequenceOptions sequence_options;
  meshio::ReadOptions read_options;
  cli::Overwrite overwrite = cli::Overwrite::ask;
  std::vector<std::string> given;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      given.push_back(arg);
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "-o" || arg == "--output") output = value();
      else if (arg == "--mode") {
        const std::string mode = value();
        if (!enc::parse_mode(mode, &config.mode))
          throw std::runtime_error("--mode is direct, fixed, rdo-ti, rdo-ti-direct or rdo, not '" + mode + "'");
      } else if (arg == "--tools") {
        std::string error;
        if (!enc::parse_tools(value(), &config.tools, &error)) throw std::runtime_error("--tools: " + error);
      } else if (arg == "--qbits") config.mv_quant_bits = to_int(arg, value());
      else if (arg == "--lambda") {
        config.lambda = to_double(arg, value());
        lambda_given = true;
      } else if (arg == "--best-effort") best_effort = true;
      else if (arg == "--constant-lambda") constant_lambda = true;
      else if (arg == "--target-memory") {
        target_memory_mib = to_double(arg, value());
        if (!(target_memory_mib > 0)) throw std::runtime_error("--target-memory must be positive");
      }
      else if (arg == "--threads") config.threads = to_int(arg, value());
      else if (arg == "--rd-error") {
        const std::string e = value();
        if (e != "squared" && e != "euclidean") throw std::runtime_error("--rd-error is squared or euclidean, not '" + e + "'");
        config.squared_error = e == "squared";
      }
      else if (arg == "--target-bpvf") set_target(enc::Target::bpvf, value());
      else if (arg == "--target-kbps") set_target(enc::Target::kbps, value());
      else if (arg == "--target-dm") set_target(enc::Target::mean_error, value());
      else if (arg == "--target-da") set_target(enc::Target::area_distance, value());
      else if (arg == "--stats") stats_path = value();
      else if (arg == "--position-bits") {
        const std::string text = value();
        config.position_bits = text == "auto" ? 0 : to_int(arg, text);
        if (text != "auto" && config.position_bits < 1)
          throw std::runtime_error("--position-bits needs 1..24 or auto, not '" + text + "'");
      }
      else if (arg == "--threshold") config.fixed_threshold = to_double(arg, value());
      else if (arg == "--gom") config.gom_length = to_int(arg, value());
      else if (arg == "--no-preserve-order") config.preserve_order = false;
      else if (arg == "--no-intra-switch") config.intra_switch = false;
      else if (arg == "--fps") {
        const int fps = to_int(arg, value());
        if (fps <= 0) throw std::runtime_error("--fps must be positive");
        config.time_scale = uint32_t(fps);
      } else if (arg == "--times") times_path = value();
      else if (arg == "--no-hash") config.frame_hash = false;
      else if (arg == "--no-texcoords") config.texcoords = false;
      else if (arg == "--texcoord-bits") config.texcoord_bits = to_int(arg, value());
      else if (arg == "--draco-speed") {
        config.draco_speed = to_int(arg, value());
        if (config.draco_speed < 0 || config.draco_speed > 10)
          throw std::runtime_error("--draco-speed is 0 to 10, not " + std::to_string(config.draco_speed));
      } else if (arg == "--outliers") {
        const std::string policy = value();
        if (policy == "refuse") config.outliers = enc::OutlierPolicy::refuse;
        else if (policy == "fit") config.outliers = enc::OutlierPolicy::fit;
        else if (policy == "keep") config.outliers = enc::OutlierPolicy::keep;
        else throw std::runtime_error("--outliers is refuse, fit or keep, not '" + policy + "'");
      } else if (arg == "--allow-gaps") sequence_options.allow_gaps = true;
      else if (arg == "--clip") input_options.animation.clip = value();
      else if (arg == "--no-weld") input_options.animation.weld = false;
      else if (arg == "--weld-map") weld_map_path = value();
      else if (arg == "--base") input_options.animation.base_mesh = value();
      else if (arg == "-v" || arg == "--verbose") verbose = true;
      else if (arg == "--max-frame-size") {
        const double mib = to_double(arg, value());
        if (!(mib > 0) || mib > 1e9) throw std::runtime_error("--max-frame-size needs a size in MiB above 0");
        read_options.max_file_bytes = uint64_t(mib * double(1 << 20));
      } else if (arg == "--recon") recon_path = value();
      else if (arg == "--trace") trace_path = value();
      else if (arg == "-y") overwrite = cli::Overwrite::yes;
      else if (arg == "-n") overwrite = cli::Overwrite::no;
      else if (arg == "-q" || arg == "--quiet") quiet = true;
      else if (arg == "-h" || arg == "--help") {
        std::fputs(enc_cli::kUsage, stdout);
        return 0;
      } else if (arg == "--version") {
        cli::print_version("d3dmc-enc", "writes", kVersionMinor);
        return 0;
      } else if (arg.size() > 1 && arg[0] == '-') throw std::runtime_error("unknown option " + arg);
      else if (input.empty()) input = arg;
      else throw std::runtime_error("more than one input given: " + arg);
    }
    if (input.empty() || output.empty()) throw std::runtime_error("an INPUT and -o STREAM are required");
    if (targets > 1) throw std::runtime_error("give one target at most (--target-bpvf, -kbps, -dm or -da)");
    if (targets == 1 && lambda_given) throw std::runtime_error("a target chooses lambda: give --lambda or a target, not both");
    if (best_effort && targets == 0) throw std::runtime_error("--best-effort needs a target");
    if (constant_lambda && target.kind != enc::Target::bpvf && target.kind != enc::Target::kbps)
      throw std::runtime_error("--constant-lambda needs a rate target (--target-bpvf or --target-kbps)");
    if (targets == 1 && (config.mode == enc::Mode::direct || config.mode == enc::Mode::fixed))
      throw std::runtime_error(std::string("a target needs an RDO mode; ") + enc::mode_name(config.mode) + " has no lambda");
    // Ranges, checked here so that they are usage errors found before any input is read.
    const int max_qbits = max_quant_bits(config.tools.any() ? 1 : 0);
    if (config.mv_quant_bits != 0 && (config.mv_quant_bits < kMinQuantBits || config.mv_quant_bits > max_qbits))
      throw std::runtime_error("--qbits is " + std::to_string(kMinQuantBits) + " to " + std::to_string(max_qbits) +
                               (config.tools.any() ? "" : " with --tools paper") + ", not " +
                               std::to_string(config.mv_quant_bits));
    if (config.position_bits > kMaxPositionBits)
      throw std::runtime_error("--position-bits is 1 to " + std::to_string(kMaxPositionBits) + " or auto, not " +
                               std::to_string(config.position_bits));
    if (!(config.lambda >= 0)) throw std::runtime_error("--lambda must not be negative");
    if (config.threads < 0) throw std::runtime_error("--threads must not be negative (0: every core)");
    if (config.gom_length < 0) throw std::runtime_error("--gom must not be negative (0: no I-mesh forced by length)");
    if (config.fixed_threshold < 0) throw std::runtime_error("--threshold must not be negative");
    if (output == input) throw std::runtime_error("-o " + output + " is the input");
    const bool gltf_input = [&] {
      std::string e = fs::path(input).extension().string();
      for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
      return e == ".glb" || e == ".gltf" || meshio::is_assimp_file(input);
    }();
    if (!gltf_input) {
      const std::string baked = " is for an input baked at --fps (.glb, .gltf, or one that Assimp reads: .dae, .fbx, ...)";
      if (!input_options.animation.clip.empty()) throw std::runtime_error("--clip" + baked);
      if (!input_options.animation.weld) throw std::runtime_error("--no-weld" + baked);
      if (!weld_map_path.empty()) throw std::runtime_error("--weld-map" + baked);
    }
    if (!weld_map_path.empty() && !input_options.animation.weld) throw std::runtime_error("--weld-map and --no-weld exclude each other");
    if (input == "-")
      throw std::runtime_error("the input is a sequence of frames, a folder or a pattern; standard input cannot hold one");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-enc: %s\n%s", meshio::printable(error.what()).c_str(), enc_cli::kUsage);
    return 2;
  }

  if (!quiet)
    for (const std::string& warning : ineffective_options(config, given))
      std::fprintf(stderr, "d3dmc-enc: warning: %s\n", warning.c_str());
  cli::install_signal_cleanup();
  try {
    const auto start = std::chrono::steady_clock::now();
    input_options.sequence = sequence_options;
    input_options.animation.read = read_options;
    input_options.animation.fps = config.time_scale;
    // Without a target the frame files are read one at a time as the encoder needs them (once to
    // check them and fit the lattice, then again to code them: from memory while the frames kept
    // fit InputFrames' budget); a target re-encodes the sequence and keeps it in memory.
    const bool targeted = target.kind != enc::Target::none;
    enc_cli::Input source = enc_cli::read_input(input, input_options, true);
    if (targeted) {
      check_target_memory(source, input_options, target_memory_mib);
      enc_cli::read_listed_frames(&source, input_options);
    }
    const std::vector<std::string>& files = source.frame_names;
    FILE* log = output == "-" ? stderr : stdout;
    if (verbose && !quiet) {
      for (const std::string& file : source.files_read) std::fprintf(log, "read %s\n", meshio::printable(file).c_str());
      for (const std::string& file : source.ignored) std::fprintf(log, "ignored %s (not a mesh file)\n", meshio::printable(file).c_str());
    }
    if (!quiet) {
      for (const auto& skipped : source.skipped)
        std::fprintf(stderr, "d3dmc-enc: skipped %s: %s\n", meshio::printable(skipped.file).c_str(),
                     meshio::printable(skipped.reason).c_str());
      for (const std::string& note : source.notes) std::fprintf(log, "%s: %s\n", meshio::printable(input).c_str(), meshio::printable(note).c_str());
    }
    auto warn_changes = [&](const std::vector<std::string>& changes) {
      for (const std::string& change : changes)
        if (!quiet)
          std::fprintf(stderr, "d3dmc-enc: warning: %s: the connectivity changes, a new group of meshes starts there\n",
                       meshio::printable(change).c_str());
    };
    if (targeted) warn_changes(enc_cli::check_frames(source));
    std::vector<std::string> inputs = std::move(source.files_read);  // not needed beyond here
    if (!times_path.empty()) inputs.push_back(times_path);
    if (!weld_map_path.empty() && source.weld.empty())
      throw std::runtime_error("--weld-map: " + input + " has no vertices to weld (the map would be the identity)");
    // Every output is checked before the encode starts and written only when all are complete.
    cli::OutputSet outputs(overwrite, std::move(inputs));
    const std::string stream_target = outputs.add(output);
    const std::string recon_target = recon_path.empty() ? "" : outputs.add(recon_path);
    const std::string stats_target = stats_path.empty() ? "" : outputs.add(stats_path);
    std::ofstream trace_file;
    if (!trace_path.empty()) {
      const std::string target = outputs.add(trace_path);
      if (target == "-") {
        config.trace = &std::cout;
      } else {
        trace_file.open(target, std::ios::binary | std::ios::trunc);
        if (!trace_file) throw std::runtime_error("cannot create " + trace_path + ": " + std::strerror(errno));
        config.trace = &trace_file;
      }
    }
    const std::string weld_map_target = weld_map_path.empty() ? "" : outputs.add(weld_map_path);
    outputs.forget_inputs();  // every output is checked against them; the frame list stays in source
    if (!times_path.empty()) config.mesh_times = read_times(times_path);
    else if (!source.times.empty()) config.mesh_times = enc_cli::ticks_of(source.times, config.time_scale, files);
    enc_cli::InputFrames frames(source, input_options);
    // The first pass: every frame checked, the outliers searched for, the lattice fitted.
    enc::SequenceLayout layout;
    if (targeted) {
      check_outliers(enc::find_outliers(source.frames), files, config.outliers);
    } else {
      enc::EncoderConfig analysis = config;
      if (analysis.outliers == enc::OutlierPolicy::refuse) analysis.outliers = enc::OutlierPolicy::fit;  // refused below, naming the file
      enc::OutlierReport report;
      layout = enc::analyse_sequence(frames, analysis, &report);
      warn_changes(frames.changes());
      check_outliers(report, files, config.outliers);
    }
    // On a terminal, a progress line for encodes that take more than a moment.
    const bool terminal = isatty(STDERR_FILENO) && !quiet;
    auto last_print = std::chrono::steady_clock::now();
    bool printed = false;
    if (terminal)
      config.progress = [&](size_t done, size_t total, uint64_t bytes) {
        const auto now = std::chrono::steady_clock::now();
        const double elapsed = std::chrono::duration<double>(now - start).count();
        if (done < total && std::chrono::duration<double>(now - last_print).count() < 0.25) return;
        if (!printed && elapsed < 1.0 && done < total) return;
        last_print = now;
        printed = true;
        const double vertex_frames = double(done) * double(frames.first_vertex_count());
        std::fprintf(stderr, "\rframes %zu/%zu  %.3f bpvf so far  %.1f s left   ", done, total,
                     8.0 * double(bytes) / vertex_frames, elapsed / double(done) * double(total - done));
        if (done == total) std::fprintf(stderr, "\n");
      };
    ByteOutput stream_out(stream_target, output);
    std::optional<ByteOutput> recon_out;
    if (!recon_path.empty()) recon_out.emplace(recon_target, recon_path);
    enc::EncodeResult result;
    enc::TargetOutcome outcome;
    if (targeted) {
      enc::TargetOptions options;
      options.best_effort = best_effort;
      options.steer = !constant_lambda;
      if (terminal) {
        // One line for the whole search: its time left from its pace over all its encodes so far.
        options.progress = [&](const enc::TargetOptions::Progress& p) {
          const auto now = std::chrono::steady_clock::now();
          const double elapsed = std::chrono::duration<double>(now - start).count();
          if (std::chrono::duration<double>(now - last_print).count() < 0.25 || elapsed < 1.0) return;
          last_print = now;
          printed = true;
          const size_t left = p.meshes_expected > p.meshes_done ? p.meshes_expected - p.meshes_done : 0;
          const std::string what = p.encode > 0 ? "encode " + std::to_string(p.encode) : std::string("probe");
          std::fprintf(stderr, "\rtarget search: %s (lambda %.3g), %zu/%zu meshes, about %.1f s left   ", what.c_str(),
                       p.lambda, p.meshes_done, p.meshes_expected, elapsed / double(p.meshes_done) * double(left));
        };
      }
      config.progress = nullptr;
      try {
        result = enc::encode_to_target(source.frames, config, target, options, &outcome);
      } catch (const enc::TargetNotMet& error) {
        if (printed) std::fprintf(stderr, "\n");
        std::fprintf(stderr, "d3dmc-enc: %s; no stream written (--best-effort writes the closest)\n",
                     meshio::printable(error.what()).c_str());
        return 1;
      }
      if (printed) std::fprintf(stderr, "\n");
      if (!outcome.met && !quiet) std::fprintf(stderr, "d3dmc-enc: warning: %s; the closest encode is written\n", outcome.advice.c_str());
      config.lambda = outcome.lambda;
      stream_out.write(result.stream);
      if (recon_out)
        for (const LatticeFrame& frame : result.reconstruction) recon_out->write(canonical_record(frame));
    } else {
      // The stream and the reconstruction are written as each mesh is coded; the frames are read
      // again one at a time.
      enc::EncodeOutput sinks;
      sinks.bytes = [&](const std::vector<uint8_t>& bytes) { stream_out.write(bytes); };
      sinks.reconstruction = [&](const LatticeFrame& frame) {
        if (recon_out) recon_out->write(canonical_record(frame));
      };
      // Quiet and without --stats, nothing reads the per-mesh statistics or the measures of the
      // reconstruction (whose per-frame values would grow with the sequence).
      if (quiet && stats_path.empty()) {
        sinks.mesh_stats = [](const enc::MeshStats&) {};
        config.measure_quality = false;
      }
      enc::SequenceEncoder encoder(config, layout, sinks);
      for (size_t i = 0; i < layout.frame_count; ++i) encoder.push(frames.read(i));
      result = encoder.finish();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (trace_file.is_open()) {
      trace_file.close();
      if (!trace_file) throw std::runtime_error("cannot write " + trace_path + ": " + std::strerror(errno));
    } else if (config.trace && !std::cout.flush()) {
      throw std::runtime_error("cannot write the trace to standard output");
    }
    stream_out.close();
    if (recon_out) recon_out->close();
    if (!weld_map_target.empty()) meshio::write_weld_map(weld_map_target, source.weld);
    if (!stats_path.empty()) {
      std::ostringstream text;
      if (fs::path(stats_path).extension() == ".csv") enc::write_csv(text, result);
      else enc::write_json(text, result, config, seconds, targeted ? &outcome : nullptr);
      const std::string bytes = text.str();
      write_bytes(stats_target, stats_path, std::vector<uint8_t>(bytes.begin(), bytes.end()));
    }
    outputs.commit();
    FILE* report = outputs.uses_stdout() ? stderr : stdout;
    if (quiet) return 0;
    std::fprintf(report, "%s: %s, lambda %g, %d position bits, %.2f s\n", output.c_str(), enc::mode_name(config.mode),
                config.lambda, result.position_bits, seconds);
    if (target.kind != enc::Target::none) {
      std::string how;
      if (outcome.stepped) how = ", in a step of the measure: a lambda at most 3 % larger gives " + std::to_string(outcome.step_above);
      if (outcome.steered) {
        char text[120];
        std::snprintf(text, sizeof text, ", lambda per mesh %.3g to %.3g", outcome.lambda_low, outcome.lambda_high);
        how += text;
      }
      if (outcome.probes > 0)
        how = " after " + std::to_string(outcome.probes) + " probe" + (outcome.probes > 1 ? "s" : "") + " of " +
              std::to_string(outcome.probe_frames) + " frames" + how;
      std::fprintf(report, "target %s %g: reached %g (%s) in %d encode%s%s\n", enc::target_name(target.kind), target.value,
                   outcome.reached, outcome.met ? "met" : "NOT met", outcome.encodes, outcome.encodes == 1 ? "" : "s", how.c_str());
    }
    enc::print_report(report, result, config, !quiet);
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) throw std::runtime_error("cannot write standard output");
    return 0;
  } catch (const cli::OutputError& error) {
    // An output refused (an input, an existing file without -y, a folder): as d3dmc-dec does.
    std::fprintf(stderr, "d3dmc-enc: %s\n", meshio::printable(error.what()).c_str());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "d3dmc-enc: %s\n", meshio::printable(error.what()).c_str());
    return 1;
  }
}
