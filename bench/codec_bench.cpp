// Encoder and decoder throughput on a real sequence, in vertex-frames per second, with ratios
// against baselines measured in the same run (the machine is noisy; ratios of medians travel
// better): encodes against the direct mode, decodes against the decode that checks every frame
// hash, the whole decoder process beside its core, and a rate target's search against one
// encode at the lambda it ends with; last, the arithmetic decoder alone (engine_bins.h), the
// bound that the cores' bins/s are to be read against.
//   d3dmc-bench [SEQUENCE_FOLDER] [repeats] [--decode-only] [--baseline-decoder DEC]
//               [--baseline-encoder ENC]
// Without a folder it takes horse-gallop from the shared sequences, or, where they are absent
// (a fresh clone), the bundled sample, and says so.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.h"
#include "decoder.h"
#include "encoder.h"
#include "engine_bins.h"
#include "mesh_io.h"
#include "syntax.h"
#include "version.h"

using namespace d3dmc;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The median of repeats timed runs.
template <typename F>
double best_of(int repeats, F&& run) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    run();
    times.push_back(seconds_since(start));
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// User and system time of this process so far (every thread's).
double cpu_seconds() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The medians of the wall and the CPU time of repeats runs.
struct Timing {
  double wall, cpu;
};
template <typename F>
Timing timed(int repeats, F&& run) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    run();
    cpu.push_back(cpu_seconds() - cpu_start);
    wall.push_back(seconds_since(start));
  }
  return {median(wall), median(cpu)};
}

const char* kUsage =
    "usage: d3dmc-bench [SEQUENCE_FOLDER] [REPEATS]\n"
    "  SEQUENCE_FOLDER  frames to encode and decode in every mode (default: horse-gallop of the\n"
    "                   shared sequences, or the bundled sample samples/fox-walk without them)\n"
    "  REPEATS          timed runs of each measurement, the median is printed (default 3)\n"
    "  --decode-only    encode each stream once, untimed, and time only the decoding\n"
    "  --baseline-decoder DEC  also time another d3dmc-dec (e.g. an earlier build) on the same\n"
    "                   streams, interleaved with this one, and print this one's time as a ratio\n"
    "  --baseline-encoder ENC  also run another d3dmc-enc (e.g. an earlier build) and this build's\n"
    "                   on the folder, in turns, paper and all tools on 1 and 2 threads, and print\n"
    "                   this one's encode CPU time as a ratio to the baseline's\n"
    "  --dry-run        say which sequence and repeats would be benchmarked, and stop\n"
    "  --version        print the version and the stream versions it writes and reads\n"
    "The shared sequences are looked for in D3DMC_SHARED_DATA when that is set, else in the\n"
    "folder the build was configured with.\n"
    "Exit status: 0 done, 1 a run failed, 2 usage error or a sequence that cannot be read.\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  bool dry_run = false, decode_only = false;
  std::string baseline_decoder, baseline_encoder;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--decode-only") {
      decode_only = true;
      continue;
    }
    if (arg == "--baseline-decoder") {
      if (i + 1 == argc || !std::filesystem::is_regular_file(argv[i + 1])) {
        std::fprintf(stderr, "d3dmc-bench: --baseline-decoder needs a decoder program\n%s", kUsage);
        return 2;
      }
      baseline_decoder = argv[++i];
      continue;
    }
    if (arg == "--baseline-encoder") {
      if (i + 1 == argc || !std::filesystem::is_regular_file(argv[i + 1])) {
        std::fprintf(stderr, "d3dmc-bench: --baseline-encoder needs an encoder program\n%s", kUsage);
        return 2;
      }
      baseline_encoder = argv[++i];
      continue;
    }
    if (arg == "--dry-run") {
      dry_run = true;
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--version") {
      cli::print_version("d3dmc-bench", "writes and reads", kVersionMinor);
      return 0;
    }
    if (arg.size() > 1 && arg[0] == '-') {
      std::fprintf(stderr, "d3dmc-bench: unknown option %s\n%s", arg.c_str(), kUsage);
      return 2;
    }
    positional.push_back(arg);
  }
  if (positional.size() > 2) {
    std::fprintf(stderr, "d3dmc-bench: more than a folder and a repeat count given\n%s", kUsage);
    return 2;
  }
  const char* shared = std::getenv("D3DMC_SHARED_DATA");
  std::string folder = positional.size() > 0 ? positional[0]
                                             : std::string(shared && *shared ? shared : D3DMC_SHARED_DATA) + "/horse-gallop";
  if (positional.empty() && !std::filesystem::is_directory(folder)) {
    std::fprintf(stderr, "d3dmc-bench: %s is absent; benchmarking the bundled sample instead\n", folder.c_str());
    folder = std::string(D3DMC_SAMPLE_DIR) + "/fox-walk";
  }
  int repeats = 3;
  if (positional.size() > 1) {
    const std::string& text = positional[1];
    if (text.empty() || text.size() > 4 || text.find_first_not_of("0123456789") != std::string::npos ||
        std::atoi(text.c_str()) < 1) {
      std::fprintf(stderr, "d3dmc-bench: REPEATS is a count from 1 to 9999, not '%s'\n", text.c_str());
      return 2;
    }
    repeats = std::atoi(text.c_str());
  }
  if (dry_run) {
    std::printf("would benchmark %s, median of %d runs\n", folder.c_str(), repeats);
    return 0;
  }
  std::vector<meshio::Mesh> frames;
  try {
    for (const std::string& f : meshio::list_sequence(folder)) frames.push_back(meshio::read_mesh(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-bench: %s\n", e.what());
    return 2;
  }
  const double vertex_frames = double(frames.size()) * double(frames[0].positions.size());
  std::printf("%s: %zu frames x %zu vertices, median of %d runs\n\n", folder.c_str(), frames.size(),
              frames[0].positions.size(), repeats);

  struct Config {
    const char* name;
    enc::Mode mode;
    int qbits;
    int threads;
    bool tools;  // every version 1.1 tool and the encoder's defaults; else the paper's configuration
  };
  const Config configs[] = {
      {"direct, 8 bits", enc::Mode::direct, 8, 1, false},
      {"fixed, 8 bits", enc::Mode::fixed, 8, 1, false},
      {"rdo, 8 bits, 1 thread", enc::Mode::rdo, 8, 1, false},
      {"rdo, 5..11 bits, 1 thread", enc::Mode::rdo, 0, 1, false},
      {"rdo, 5..11 bits, 2 threads", enc::Mode::rdo, 0, 2, false},
      {"rdo-ti-direct, 5..11, 2 thr", enc::Mode::rdo_trilinear_direct, 0, 2, false},
      {"rdo-ti, 5..11, 2 threads", enc::Mode::rdo_trilinear, 0, 2, false},
      {"rdo + all tools, 2 threads", enc::Mode::rdo, 0, 2, true},
      {"rdo + all tools, 1 thread", enc::Mode::rdo, 0, 1, true},
  };
  auto make_config = [](const Config& c) {
    enc::EncoderConfig config;
    config.mode = c.mode;
    config.mv_quant_bits = c.qbits;
    config.threads = c.threads;
    if (!c.tools) {
      config.tools = enc::CodingTools::paper();
      config.position_bits = 14;
      config.squared_error = false;
    }
    return config;
  };
  std::printf("%-30s %10s %10s %14s %10s %10s %10s\n", "encode", "seconds", "cpu s", "vertex-frames/s", "x direct", "x rdo",
              "bpvf");
  double direct_seconds = 0, rdo_seconds = 0;
  std::vector<uint8_t> direct_stream, rdo_stream, tools_stream;
  for (const Config& c : configs) {
    const enc::EncoderConfig config = make_config(c);
    enc::EncodeResult result;
    const bool needed = c.mode == enc::Mode::direct || (c.mode == enc::Mode::rdo && c.qbits == 0 && c.threads == 2);
    if (decode_only && !needed) continue;
    const Timing timing = timed(decode_only ? 1 : repeats, [&] { result = enc::encode_sequence(frames, config); });
    const double s = timing.wall;
    if (c.mode == enc::Mode::direct) {
      direct_seconds = s;
      direct_stream = result.stream;
    }
    if (c.mode == enc::Mode::rdo && c.qbits == 0 && c.threads == 2) {
      if (c.tools) {
        tools_stream = result.stream;
      } else {
        rdo_stream = result.stream;
        rdo_seconds = s;
      }
    }
    std::printf("%-30s %10.3f %10.3f %14.3e %10.2f %10s %10.3f\n", c.name, s, timing.cpu, vertex_frames / s, s / direct_seconds,
                rdo_seconds > 0 ? (std::to_string(s / rdo_seconds).substr(0, 4)).c_str() : "-",
                8.0 * double(result.stream.size()) / vertex_frames);
  }

  // This build's d3dmc-enc and the baseline's in turns, so that both see the same load; CPU
  // time of the child processes (reading the frames included), which the load changes least.
  if (!baseline_encoder.empty() && !decode_only) {
    const std::string out = (std::filesystem::temp_directory_path() / "d3dmc-bench-encode.d3dmc").string();
    std::printf("\n%-30s %10s %10s %10s\n", "d3dmc-enc, CPU seconds", "this", "baseline", "ratio");
    for (const char* tools : {"paper", "all"})
      for (const char* threads : {"1", "2"}) {
        auto command = [&](const std::string& program) {
          // No -y: the output is removed before each run, for builds older than that option.
          std::filesystem::remove(out);
          return std::vector<std::string>{program, folder, "-o", out, "-q", "--no-hash", "--tools", tools, "--threads", threads};
        };
        std::vector<double> ours, theirs;
        for (int i = 0; i < repeats; ++i) {
          const bench::Run a = bench::measure(command(D3DMC_ENCODER));
          const bench::Run b = bench::measure(command(baseline_encoder));
          if (a.status != 0 || b.status != 0) {
            std::fprintf(stderr, "d3dmc-bench: an encode with --tools %s failed\n", tools);
            return 1;
          }
          ours.push_back(a.cpu_seconds);
          theirs.push_back(b.cpu_seconds);
        }
        const double a = median(ours), b = median(theirs);
        std::printf("%-30s %10.3f %10.3f %9.3fx\n", (std::string("--tools ") + tools + ", " + threads + " thread" +
                                                     (threads[0] == '1' ? "" : "s")).c_str(), a, b, a / b);
      }
    std::filesystem::remove(out);
  }

  // A rate target: the search against one encode at the lambda it ends with (all tools), steered
  // (the default) and at one lambda for every mesh (--constant-lambda).
  if (!decode_only) {
    enc::EncoderConfig config = make_config(configs[7]);
    config.measure_quality = false;
    const enc::Target target{enc::Target::bpvf, 0.5 * 8.0 * double(tools_stream.size()) / vertex_frames};
    std::printf("\n%-30s %10s %8s %7s %14s %10s %10s %10s\n", "target search, rdo + all tools", "seconds", "encodes",
                "probes", "probe frames", "x one", "bpvf", "target");
    for (const bool steer : {true, false}) {
      enc::TargetOutcome outcome;
      enc::TargetOptions options;
      options.best_effort = true;
      options.steer = steer;
      const double search = best_of(1, [&] { enc::encode_to_target(frames, config, target, options, &outcome); });
      enc::EncoderConfig at = config;
      at.lambda = outcome.lambda;
      const double one = best_of(1, [&] { enc::encode_sequence(frames, at); });
      std::printf("%-30s %10.3f %8d %7d %14zu %9.2fx %10.3f %10.3f %s\n", steer ? "  steered" : "  one lambda", search,
                  outcome.encodes, outcome.probes, outcome.probe_frames, search / one, outcome.reached, target.value,
                  outcome.met ? "met" : "NOT met");
    }
  }

  std::printf("\n%-34s %10s %14s %12s %10s %10s\n", "decode (one thread)", "seconds", "vertex-frames/s", "bins/s", "x hashed",
              "x direct");
  const Config& rdo_config = configs[4];
  const Config& tools_config = configs[7];
  const std::filesystem::path folder_tmp = std::filesystem::temp_directory_path() / "d3dmc-bench";
  std::filesystem::create_directories(folder_tmp);
  double direct_core = 0;
  for (const auto& [name, stream, source] :
       {std::make_tuple("direct stream", &direct_stream, &configs[0]), std::make_tuple("rdo stream", &rdo_stream, &rdo_config),
        std::make_tuple("rdo + tools", &tools_stream, &tools_config)}) {
    // The decoder core (no output, no copies): every frame hash checked, as before hashing was
    // on demand, then none.
    uint64_t bins = 0;
    auto core = [&](bool hashes) {
      dec::DecoderOptions options;
      options.check_hashes = hashes;
      options.compute_md5 = hashes;
      bins = 0;
      options.bin_count = &bins;
      dec::decode_stream(stream->data(), stream->size(), options, [](const dec::DecodedFrame&) {});
    };
    const double hashed = best_of(repeats, [&] { core(true); });
    const double bare = best_of(repeats, [&] { core(false); });
    if (direct_core == 0) direct_core = bare;
    std::printf("%-34s %10.4f %14.3e %12.3e %10.2f %10.2f\n", (std::string(name) + ", core, hashes checked").c_str(), hashed,
                vertex_frames / hashed, double(bins) / hashed, 1.0, hashed / direct_core);
    std::printf("%-34s %10.4f %14.3e %12.3e %10.2f %10.2f\n", (std::string(name) + ", core").c_str(), bare,
                vertex_frames / bare, double(bins) / bare, bare / hashed, bare / direct_core);
    // The whole d3dmc-dec process: printing every frame's hash line (hashing all), and -q.
    const std::filesystem::path file = folder_tmp / "stream.d3dmc";
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(stream->data()), std::streamsize(stream->size()));
    const std::string command = std::string(D3DMC_DECODER) + " " + file.string();
    const double printing = best_of(repeats, [&] { (void)!std::system((command + " > /dev/null").c_str()); });
    const double quiet = best_of(repeats, [&] { (void)!std::system((command + " -q > /dev/null").c_str()); });
    std::printf("%-34s %10.4f %14.3e %12.3e %10.2f %10s\n", (std::string(name) + ", d3dmc-dec").c_str(), printing,
                vertex_frames / printing, double(bins) / printing, 1.0, "-");
    std::printf("%-34s %10.4f %14.3e %12.3e %10.2f %10s\n", (std::string(name) + ", d3dmc-dec -q").c_str(), quiet,
                vertex_frames / quiet, double(bins) / quiet, quiet / printing, "-");
    // A baseline that refuses the stream (an earlier build that predates its version) is said to.
    if (!baseline_decoder.empty() && std::system((baseline_decoder + " " + file.string() + " -q > /dev/null 2>&1").c_str()) != 0) {
      std::printf("%-34s %10s   the baseline does not decode this stream\n", (std::string(name) + ", baseline -q").c_str(), "-");
    } else if (!baseline_decoder.empty()) {
      // This decoder and the baseline one in turns, so that both see the same load.
      const std::string baseline = baseline_decoder + " " + file.string() + " -q > /dev/null";
      std::vector<double> ours, theirs;
      for (int i = 0; i < repeats; ++i) {
        ours.push_back(best_of(1, [&] { (void)!std::system((command + " -q > /dev/null").c_str()); }));
        theirs.push_back(best_of(1, [&] { (void)!std::system(baseline.c_str()); }));
      }
      std::sort(ours.begin(), ours.end());
      std::sort(theirs.begin(), theirs.end());
      const double a = ours[ours.size() / 2], b = theirs[theirs.size() / 2];
      std::printf("%-34s %10.4f %14.3e %12.3e %10s %10s\n", (std::string(name) + ", baseline -q").c_str(), b,
                  vertex_frames / b, double(bins) / b, "-", "-");
      std::printf("%-34s %10.4f %14.3e %12.3e %10s %10s   %.3fx the baseline's time\n",
                  (std::string(name) + ", d3dmc-dec -q, in turns").c_str(), a, vertex_frames / a, double(bins) / a, "-", "-",
                  a / b);
    }
  }
  std::filesystem::remove_all(folder_tmp);
  // What the cores' bins/s are to be read against.
  bench::print_engine_rates(std::max(3, repeats));
  return 0;
}
