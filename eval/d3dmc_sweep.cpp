// d3dmc-sweep: runs every RD point of a common-test-conditions file and writes one CSV.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "syntax.h"
#include "version.h"
#include "bd_table.h"
#include "ctc_config.h"
#include "results_csv.h"
#include "sweep.h"

namespace {

using namespace d3dmc::eval;

const char* kUsage =
    "usage: d3dmc-sweep CTC -o RESULTS.csv [options]\n"
    "  CTC                  common test conditions (eval/README.md describes the format)\n"
    "  -o, --output FILE    the CSV, one row per (sequence, configuration, point)\n"
    "  --threads N          points run at once (default: the machine's cores)\n"
    "  --data-root DIR      where relative sequence paths start (default: the CTC's data_root,\n"
    "                       relative to the CTC file)\n"
    "  --bd FILE            also write the BD-rate table as text\n"
    "  -q, --quiet          no progress lines\n"
    "Every d3dmc point is decoded and must equal the encoder's reconstruction; every baseline is\n"
    "decoded by its own decoder. Exit status: 0 done, 1 an input, coding or decoding error, 2 usage.\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "d3dmc-sweep: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string ctc_path, output, data_root, bd_path;
  bool have_data_root = false, quiet = false;
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--version") {
      d3dmc::cli::print_version("d3dmc-sweep", "writes and reads", d3dmc::kVersionMinor);
      return 0;
    } else if (arg == "-o" || arg == "--output") {
      output = value();
    } else if (arg == "--threads") {
      const std::string v = value();
      char* end = nullptr;
      threads = int(std::strtol(v.c_str(), &end, 10));
      if (*end != '\0' || threads < 1) usage_error("--threads needs a positive whole number, not " + v);
    } else if (arg == "--data-root") {
      data_root = value();
      have_data_root = true;
    } else if (arg == "--bd") {
      bd_path = value();
    } else if (arg == "-q" || arg == "--quiet") {
      quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      usage_error("unknown option " + arg);
    } else if (ctc_path.empty()) {
      ctc_path = arg;
    } else {
      usage_error("one CTC file only");
    }
  }
  if (ctc_path.empty()) usage_error("no CTC file");
  if (output.empty()) usage_error("no output CSV (-o)");

  try {
    Ctc ctc = read_ctc(ctc_path);
    if (have_data_root) set_data_root(&ctc, data_root);
    SweepOptions options;
    options.threads = threads;
    options.progress = quiet ? nullptr : &std::cout;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<LoadedSequence> sequences = load_sequences(ctc, options);
    const std::vector<PointResult> rows = run_sweep(ctc, sequences, options);
    write_results_csv(output, rows);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string bd = format_bd_text(ctc, compute_bd_table(ctc, rows));
    if (!bd_path.empty()) {
      std::ofstream out(bd_path);
      out << bd;
      if (!out) throw std::runtime_error("cannot write " + bd_path);
    }
    if (!quiet) std::cout << "\n" << bd;
    std::printf("%zu points in %.1f s; results in %s\n", rows.size(), seconds, output.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "d3dmc-sweep: %s\n", e.what());
    return 1;
  }
  return 0;
}
